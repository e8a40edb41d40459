#include "eocal/geo/terrain_intersection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"

namespace eocal::geo {
namespace {

// The longest stride along the line (m): a square the line stays in for
// longer (a line close to the vertical, or a surface without a grid) is
// taken this much at a time.
constexpr double kMaxStrideM = 2000;
// A stride ends this far (m) past the square's edge, in the next square.
constexpr double kPastTheEdgeM = 1e-6;
// The line is taken to be this much lower (m) than its interpolation says
// when it is compared with a square's highest height: a hundred times the
// interpolation's error.
constexpr double kClearanceM = 1e-4;
// The most strides a line takes: far more than 200 km of 1 cm pixels
// need at the levels; a guard against a march that does not end.
constexpr int kMaxStrides = 1 << 22;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// One point of the line: distance, height above the ellipsoid and grid
// coordinates with their rates of change along the line, and the
// surface's height below it.
struct LinePoint {
  double t = 0, h = 0, dh = 0;
  Eigen::Vector2d grid, dgrid;
  double surface = 0;
  // NaN where there is no surface; -infinity where it was not read.
  double above() const { return h - surface; }
};

// The line of sight as the march sees it: its height above the ellipsoid
// and its grid coordinates as functions of the distance t.
//
// A geodetic conversion (and, for a projected grid, a transformation) is
// most of a point's cost, and a march takes dozens of points. Both
// functions are smooth along a straight line (they curve with the Earth:
// their derivatives of order n are of order 1 / R^(n-1)), so they are
// interpolated instead: a cubic through four exact points (knots)
// `spacing` apart, computed the first time the march comes near them.
// The error is at most |f''''| spacing^4 / 24: a micrometre at 4 km.
// The crossing is confirmed on an exact point (Confirmed below).
class Line {
 public:
  Line(TerrainReader& reader, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double first_t,
       double spacing)
      : reader_(reader),
        origin_(origin),
        direction_(direction),
        first_t_(first_t),
        spacing_(spacing),
        per_spacing_(1 / spacing) {}

  // The interpolated point at t, with the surface below it if
  // `read_surface`, else -infinity (not read).
  LinePoint At(double t, bool read_surface = false) {
    const double u = (t - first_t_) * per_spacing_;
    const int segment = std::max(0, static_cast<int>(std::floor(u * (1.0 / 3))));
    if (segment != segment_) Prepare(segment);
    const double s = u - 3.0 * segment;  // in [0, 3] inside the segment
    LinePoint p;
    p.t = t;
    // Horner's rule on the cubic's coefficients, and on its derivative's.
    const Eigen::Vector3d value = ((c_[3] * s + c_[2]) * s + c_[1]) * s + c_[0];
    const Eigen::Vector3d rate = ((3 * c_[3] * s + 2 * c_[2]) * s + c_[1]) * per_spacing_;
    p.h = value[0];
    p.dh = rate[0];
    p.grid = value.tail<2>();
    p.dgrid = rate.tail<2>();
    p.surface = read_surface ? reader_.HeightAt(p.grid) : -kInfinity;
    return p;
  }
  // The point at t by an exact conversion, with the surface below it.
  LinePoint Exact(double t) const {
    const Knot k = ExactKnot(t);
    LinePoint p;
    p.t = t;
    p.h = k.h;
    p.grid = k.grid;
    p.surface = reader_.HeightAt(p.grid);
    return p;
  }
  double SurfaceAt(const LinePoint& p) const { return reader_.HeightAt(p.grid); }
  Eigen::Vector3d EcefAt(double t) const { return origin_ + t * direction_; }

 private:
  struct Knot {
    double h = 0;
    Eigen::Vector2d grid;
    bool known = false;
  };
  Knot ExactKnot(double t) const {
    const Geodetic g = GeodeticFromEcef(origin_ + t * direction_);
    return {g.height_m, reader_.GridOf(g.lat_rad * kDegPerRad, g.lon_rad * kDegPerRad), true};
  }
  const Knot& KnotAt(int k) {
    Knot& knot = knots_[static_cast<std::size_t>(k)];
    if (!knot.known) knot = ExactKnot(first_t_ + k * spacing_);
    return knot;
  }
  // The cubic through the segment's four knots (at s = 0, 1, 2, 3), of
  // the height and the grid coordinates, as coefficients of s^0 to s^3.
  void Prepare(int segment) {
    // Room for the four first: a reference into knots_ lasts until it grows.
    if (knots_.size() < static_cast<std::size_t>(3 * segment + 4)) knots_.resize(static_cast<std::size_t>(3 * segment + 4));
    Eigen::Vector3d f[4];
    for (int k = 0; k < 4; ++k) {
      const Knot& knot = KnotAt(3 * segment + k);
      f[k] << knot.h, knot.grid;
    }
    // Newton's divided differences on unit spacing, expanded.
    c_[0] = f[0];
    c_[1] = (-11 * f[0] + 18 * f[1] - 9 * f[2] + 2 * f[3]) / 6;
    c_[2] = (2 * f[0] - 5 * f[1] + 4 * f[2] - f[3]) / 2;
    c_[3] = (-f[0] + 3 * f[1] - 3 * f[2] + f[3]) / 6;
    segment_ = segment;
  }

  TerrainReader& reader_;
  const Eigen::Vector3d& origin_;
  const Eigen::Vector3d& direction_;
  double first_t_, spacing_, per_spacing_;
  std::vector<Knot> knots_;
  int segment_ = -1;      // the segment c_ is of
  Eigen::Vector3d c_[4];  // its cubic's coefficients (height, grid x, grid y)
};

// The crossing between `above` (above the surface) and `below` (on or below
// it), points of `point(t)`: regula falsi with the Illinois modification,
// which converges superlinearly on the smooth, piecewise-bilinear surface.
template <typename PointAt>
double Refine(const PointAt& point, LinePoint above, LinePoint below, double tolerance_m) {
  double fa = above.above(), fb = below.above();
  int side = 0;
  for (int iteration = 0; iteration < 100 && below.t - above.t > tolerance_m; ++iteration) {
    double t = (above.t * fb - below.t * fa) / (fb - fa);
    // Keep inside, and bisect when the secant would hug one end.
    const double span = below.t - above.t;
    if (!(t > above.t + 0.01 * span && t < below.t - 0.01 * span)) t = above.t + 0.5 * span;
    const LinePoint p = point(t);
    const double f = p.above();
    if (!std::isfinite(f)) {  // no-data inside the bracket: halve towards the known side
      below = p;
      fb = -0.0;
      continue;
    }
    if (f > 0) {
      above = p;
      fa = f;
      if (side == +1) fb *= 0.5;
      side = +1;
    } else {
      below = p;
      fb = f;
      if (side == -1) fa *= 0.5;
      side = -1;
    }
    if (std::abs(f) < 1e-9) return p.t;
  }
  return 0.5 * (above.t + below.t);
}

// The crossing at `t_cross`, found on the interpolated line, checked on
// an exact point: where the interpolation is within the tolerance of it
// there (always, but for a grid whose coordinates jump, or knots set far
// apart), the crossing stands. Otherwise it is found again on exact
// points: bracketed 5 cm either side, then 50 cm, ... up to 500 m, and
// refined. Nothing when no exact bracket is found.
std::optional<double> Confirmed(Line& line, double t_cross, double max_t, double cell_m, double tolerance_m) {
  const LinePoint exact = line.Exact(t_cross), interpolated = line.At(t_cross);
  if (std::abs(exact.h - interpolated.h) <= tolerance_m &&
      (exact.grid - interpolated.grid).norm() * cell_m <= tolerance_m) {
    return t_cross;
  }
  for (double margin = 0.05; margin < 1e3; margin *= 10) {
    const LinePoint above = line.Exact(std::max(0.0, t_cross - margin));
    const LinePoint below = line.Exact(std::min(max_t, t_cross + margin));
    if (above.above() > 0 && below.above() <= 0) {
      return Refine([&](double t) { return line.Exact(t); }, above, below, tolerance_m);
    }
  }
  return std::nullopt;
}

// The distance along the line from `p` to the edge of the square (i, j)
// of side `side` it is in, capped at kMaxStrideM: from the line's rate
// across the grid at p and, over more than kSecantM, again from its mean
// rate over that distance. (The ground track curves with the Earth: the
// first estimate overshoots by up to d^2 / 2R, which the next square's
// test covers by starting that much before (kBackPerM) up to a few
// hundred metres, and a tenth of a metre at 2 km.)
constexpr double kSecantM = 100;
constexpr double kBackPerM = 1e-4, kBackM = 1e-3;
double DistanceToTheEdge(Line& line, const LinePoint& p, std::int64_t i, std::int64_t j, double side) {
  auto distance = [&](const Eigen::Vector2d& rate) {
    double d = kMaxStrideM;
    for (int axis = 0; axis < 2; ++axis) {
      const double v = rate[axis];
      if (v == 0 || !std::isfinite(v)) continue;
      const double lo = static_cast<double>(axis == 0 ? i : j) * side;
      d = std::min(d, ((v > 0 ? lo + side : lo) - p.grid[axis]) / v);
    }
    return std::max(d, 0.0);
  };
  const double first = distance(p.dgrid);
  if (!(first > kSecantM)) return first;
  return distance((line.At(p.t + first).grid - p.grid) / first);
}

// The line's lowest height (m) from `back` before p to `ahead` after it:
// the height along a straight line is convex (it is the distance to the
// ellipsoid, a convex surface), so it is above its tangent at p.
double LowestHeight(const LinePoint& p, double back, double ahead) {
  return std::min(p.h - p.dh * back, p.h + p.dh * ahead) - kClearanceM;
}

// Where the line first meets the surface from `a` to b_t, in one cell
// (nothing if `a` is not above it): bracketed where the line is on or
// below the surface in the middle or at the end, or where the parabola
// through the three dips below it (within a cell the bilinear surface
// along the line is a parabola, and so, to the Earth's curvature over a
// cell, is the line's height above it); refined on the interpolated line
// and confirmed on exact points.
std::optional<double> CrossingInCell(Line& line, const LinePoint& a, double b_t, double cell_m,
                                     const TerrainIntersectionOptions& options) {
  const double fa = a.above();
  if (!(fa > 0)) return std::nullopt;
  const LinePoint m = line.At(0.5 * (a.t + b_t), true), b = line.At(b_t, true);
  const double fm = m.above(), fb = b.above();
  std::optional<std::pair<LinePoint, LinePoint>> bracket;
  if (fm <= 0) {  // false where it is NaN
    bracket = {a, m};
  } else if (fm > 0 && fb <= 0) {
    bracket = {m, b};
  } else if (std::isfinite(fm) && std::isfinite(fb)) {
    // The parabola f(s) = fa + beta s + gamma s^2 on s in [0, 1].
    const double gamma = 2 * (fa + fb - 2 * fm), beta = fb - fa - gamma;
    const double s = gamma > 0 ? -beta / (2 * gamma) : -1;
    if (s > 0 && s < 1 && fa + s * (beta + gamma * s) <= 0) {
      const LinePoint lowest = line.At(a.t + s * (b_t - a.t), true);
      if (lowest.above() <= 0) bracket = {a, lowest};
    }
  }
  if (!bracket) return std::nullopt;
  const double t_cross =
      Refine([&](double t) { return line.At(t, true); }, bracket->first, bracket->second, options.tolerance_m);
  return Confirmed(line, t_cross, options.max_distance_m, cell_m, options.tolerance_m);
}

}  // namespace

std::optional<TerrainCrossing> FirstCrossing(const Terrain& terrain, TerrainReader& reader,
                                             const Eigen::Vector3d& origin_in_ecef_m,
                                             const Eigen::Vector3d& direction_in_ecef,
                                             const TerrainIntersectionOptions& options) {
  const Geodetic start = GeodeticFromEcef(origin_in_ecef_m);
  const Eigen::Vector3d up(std::cos(start.lat_rad) * std::cos(start.lon_rad),
                           std::cos(start.lat_rad) * std::sin(start.lon_rad), std::sin(start.lat_rad));
  const double rise = direction_in_ecef.dot(up);  // sine of the line's elevation at the origin
  const double highest = terrain.max_height_m(), lowest = terrain.min_height_m();
  double first_t = 0;
  if (start.height_m > highest) {
    if (rise >= 0) return std::nullopt;  // rising from above every height
    // Along a straight line the height above the ellipsoid is at least
    // h0 + rise * t (the ellipsoid curves away from it): nothing is met
    // before that reaches the highest surface (a metre before: a vertical
    // line is there on it).
    first_t = std::max(0.0, (start.height_m - highest) / -rise - 1);
  }
  if (first_t > options.max_distance_m) return std::nullopt;
  Line line(reader, origin_in_ecef_m, direction_in_ecef, first_t, options.knot_spacing_m);
  const int top = reader.levels();
  LinePoint p = line.At(first_t);
  if (first_t == 0) {
    // Starts on or below the surface? Read only where the finest square's
    // highest height does not say (the platform is kilometres from where
    // it looks: its square is seldom read otherwise).
    const bool known_above = top > 0 && std::abs(p.grid.x()) < 1e15 && std::abs(p.grid.y()) < 1e15 &&
                             p.h > reader.LevelMax(1, static_cast<std::int64_t>(std::floor(p.grid.x() / 4)),
                                                   static_cast<std::int64_t>(std::floor(p.grid.y() / 4)));
    if (!known_above && line.SurfaceAt(p) >= p.h) return std::nullopt;
  }

  // Down the levels where the line may meet the surface in a square, up
  // where it has passed over one; at level 0 each cell is tested.
  int level = top;
  double back = 0;  // how far before p its square may begin (the last stride's overshoot)
  for (int stride = 0; stride < kMaxStrides && p.t < options.max_distance_m; ++stride) {
    const double side = TerrainLevelSide(level), per_side = 1.0 / TerrainLevelSide(level);
    const bool on_grid = std::abs(p.grid.x()) < 1e15 && std::abs(p.grid.y()) < 1e15;  // false for NaN
    // Off the grid and going further off, below or climbing above every
    // surface: nothing more to meet.
    if (on_grid && reader.LeavesTheGrid(p.grid, p.grid + 1000 * p.dgrid)) return std::nullopt;
    if (p.h < lowest || (p.h > highest && p.dh > 0)) return std::nullopt;
    const std::int64_t i = on_grid ? static_cast<std::int64_t>(std::floor(p.grid.x() * per_side)) : 0;
    const std::int64_t j = on_grid ? static_cast<std::int64_t>(std::floor(p.grid.y() * per_side)) : 0;
    const double ahead = on_grid ? DistanceToTheEdge(line, p, i, j, side) : kMaxStrideM;
    const double next_t = std::min(p.t + ahead + kPastTheEdgeM, options.max_distance_m);
    if (level > 0 && on_grid && !(LowestHeight(p, back, next_t - p.t) > reader.LevelMax(level, i, j))) {
      --level;  // it may meet the surface in this square: look at its quarters
      continue;
    }
    if (level == 0 && on_grid) {
      // The cell, from where the last stride may have entered it.
      const LinePoint from = line.At(std::max(p.t - back, first_t), true);
      if (const std::optional<double> t_cross =
              CrossingInCell(line, from.above() > 0 ? from : line.At(p.t, true), next_t, terrain.cell_size_m(), options)) {
        TerrainCrossing crossing;
        crossing.distance_m = *t_cross;
        crossing.point_in_ecef_m = line.EcefAt(crossing.distance_m);
        crossing.direction_in_ecef = direction_in_ecef;
        return crossing;
      }
    }
    // Clear of this square: on to the next, a level up where that is in
    // another square of the level above (the one it is in was looked into).
    back = kBackPerM * (next_t - p.t) + kBackM;
    p = line.At(next_t);
    if (level < top && on_grid) {
      const double per_up = 0.25 * per_side;
      if (std::floor(p.grid.x() * per_up) != std::floor(0.25 * static_cast<double>(i)) ||
          std::floor(p.grid.y() * per_up) != std::floor(0.25 * static_cast<double>(j))) {
        ++level;
      }
    }
  }
  return std::nullopt;
}

Eigen::Vector3d SurfaceNormalEnu(TerrainReader& reader, double lat_deg, double lon_deg) {
  // WGS-84's radii of curvature at the latitude: metres per radian north
  // (meridian) and east (prime vertical times cos(lat)).
  constexpr double a = 6378137.0, f = 1 / 298.257223563, e2 = f * (2 - f);
  const double lat = lat_deg * kRadPerDeg, sin_lat = std::sin(lat);
  const double w = std::sqrt(1 - e2 * sin_lat * sin_lat);
  const double north_m_per_deg = a * (1 - e2) / (w * w * w) * kRadPerDeg;
  const double east_m_per_deg = a / w * std::cos(lat) * kRadPerDeg;
  auto height = [&](double east_m, double north_m) {
    return reader.HeightAt(reader.GridOf(lat_deg + north_m / north_m_per_deg, lon_deg + east_m / east_m_per_deg));
  };
  // Central differences a metre either side; one-sided where one side is unknown.
  auto slope = [&](double he_plus, double he_minus, double h0) {
    if (std::isfinite(he_plus) && std::isfinite(he_minus)) return 0.5 * (he_plus - he_minus);
    if (std::isfinite(he_plus) && std::isfinite(h0)) return he_plus - h0;
    if (std::isfinite(he_minus) && std::isfinite(h0)) return h0 - he_minus;
    return 0.0;
  };
  const double h0 = height(0, 0);
  const double d_east = slope(height(1, 0), height(-1, 0), h0);
  const double d_north = slope(height(0, 1), height(0, -1), h0);
  return Eigen::Vector3d(-d_east, -d_north, 1).normalized();
}

namespace {
class FlatTerrainReader final : public TerrainReader {
 public:
  explicit FlatTerrainReader(double height_m) : height_m_(height_m) {}
  Eigen::Vector2d GridOf(double, double) override { return Eigen::Vector2d::Zero(); }
  double HeightAt(const Eigen::Vector2d&) override { return height_m_; }

 private:
  double height_m_;
};
}  // namespace

std::unique_ptr<TerrainReader> FlatTerrain::NewReader() const {
  return std::make_unique<FlatTerrainReader>(height_m_);
}

}  // namespace eocal::geo
