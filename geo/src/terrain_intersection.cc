#include "eocal/geo/terrain_intersection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"

namespace eocal::geo {
namespace {

// The line is marched between exact points this far apart (m); between
// them the height above the ellipsoid and the grid coordinates are
// interpolated linearly. Both are smooth along a straight line: the
// height's error is (spacing)^2 / (8 R) = 5 mm at 500 m, the grid's of the
// same order for any projection, and the crossing is refined on exact
// points, so the interpolation decides only in which step the crossing
// lies.
constexpr double kExactSpacingM = 500;
// A step advances at most this fraction of a cell across the ground: a
// line of sight cannot cross a cell's ridge unseen.
constexpr double kCellFractionPerStep = 0.5;
// For a line close to the vertical the ground advance is small and steps
// would be many: it is floored at this fraction of the step (a vertical
// step of 1 / 0.05 = 20 half cells, while crossing at most half a cell).
constexpr double kMinGroundFraction = 0.05;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// One point of the line: distance, height above the ellipsoid, grid
// coordinates, and the surface's height below it.
struct LinePoint {
  double t = 0, h = 0;
  Eigen::Vector2d grid;
  double surface = 0;
  // NaN where there is no surface; +infinity where it was not read, the
  // line being known to be above it.
  double above() const { return h - surface; }
};

class Line {
 public:
  Line(TerrainReader& reader, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction)
      : reader_(reader), origin_(origin), direction_(direction) {}

  LinePoint Exact(double t) const {
    LinePoint p = ExactAbove(t);
    p.surface = reader_.HeightAt(p.grid);
    return p;
  }
  double SurfaceAt(const LinePoint& p) const { return reader_.HeightAt(p.grid); }
  // A point the line is known to be above (a bound of the surface says
  // so): its surface not read (-infinity), which saves reading the raster
  // where the line passes high over it.
  LinePoint ExactAbove(double t) const {
    const Geodetic g = GeodeticFromEcef(origin_ + t * direction_);
    LinePoint p;
    p.t = t;
    p.h = g.height_m;
    p.grid = reader_.GridOf(g.lat_rad * kDegPerRad, g.lon_rad * kDegPerRad);
    p.surface = -kInfinity;
    return p;
  }
  // Between two exact points a and b; the surface read unless the line
  // is known to be above it there.
  LinePoint Between(const LinePoint& a, const LinePoint& b, double t, bool read_surface = true) const {
    const double w = (t - a.t) / (b.t - a.t);
    LinePoint p;
    p.t = t;
    p.h = a.h + w * (b.h - a.h);
    p.grid = a.grid + w * (b.grid - a.grid);
    p.surface = read_surface ? reader_.HeightAt(p.grid) : -kInfinity;
    return p;
  }
  Eigen::Vector3d At(double t) const { return origin_ + t * direction_; }

 private:
  TerrainReader& reader_;
  const Eigen::Vector3d& origin_;
  const Eigen::Vector3d& direction_;
};

// The crossing between `above` (above the surface) and `below` (on or below
// it), both exact: regula falsi with the Illinois modification, which
// converges superlinearly on the smooth, piecewise-bilinear surface.
double Refine(const Line& line, LinePoint above, LinePoint below, double tolerance_m) {
  double fa = above.above(), fb = below.above();
  int side = 0;
  for (int iteration = 0; iteration < 100 && below.t - above.t > tolerance_m; ++iteration) {
    double t = (above.t * fb - below.t * fa) / (fb - fa);
    // Keep inside, and bisect when the secant would hug one end.
    const double span = below.t - above.t;
    if (!(t > above.t + 0.01 * span && t < below.t - 0.01 * span)) t = above.t + 0.5 * span;
    const LinePoint p = line.Exact(t);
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

// The crossing in the step from `previous` (above) to `p` (on or below),
// both interpolated between the exact points a and b. Found first on the
// interpolated line (cheap: no geodetic conversion), whose crossing is
// within the interpolation's millimetres of the true one; then bracketed
// by two exact points a few centimetres either side and refined on exact
// points. Where those do not bracket it (a surface that folds within the
// centimetres), the step's own ends are refined on exact points, widened
// if need be. Nothing when no exact bracket is found.
std::optional<double> RefineBracket(const Line& line, const LinePoint& a, const LinePoint& b, const LinePoint& previous,
                                    const LinePoint& p, double step, double tolerance_m) {
  // On the interpolated line: regula falsi (Illinois) between previous and p.
  double lo = previous.t, hi = p.t, f_lo = previous.above(), f_hi = p.above();
  int side = 0;
  // To a centimetre: the exact bracket below is five times wider.
  const double interpolated_tolerance_m = std::max(tolerance_m, 0.01);
  for (int k = 0; k < 60 && hi - lo > interpolated_tolerance_m; ++k) {
    double t = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
    const double f = line.Between(a, b, t).above();
    if (!std::isfinite(f)) break;
    if (f > 0) {
      lo = t;
      f_lo = f;
      if (side == +1) f_hi *= 0.5;
      side = +1;
    } else {
      hi = t;
      f_hi = f;
      if (side == -1) f_lo *= 0.5;
      side = -1;
    }
  }
  constexpr double kMargin = 0.05;  // m along the line: ten times the interpolation's error
  const double guess = 0.5 * (lo + hi);
  LinePoint above = line.Exact(std::max(0.0, guess - kMargin)), below = line.Exact(guess + kMargin);
  if (!(above.above() > 0 && below.above() <= 0)) {
    above = line.Exact(previous.t);
    below = line.Exact(p.t);
    for (int k = 0; k < 4 && !(above.above() > 0) && above.t > 0; ++k) above = line.Exact(std::max(0.0, above.t - step));
    for (int k = 0; k < 4 && !(below.above() <= 0); ++k) below = line.Exact(below.t + step);
    if (!(above.above() > 0 && below.above() <= 0)) return std::nullopt;
  }
  return Refine(line, above, below, tolerance_m);
}

// How far the line may advance from `point` without meeting the surface:
// the half-cell step, or more where the point is above a bound of the
// surface around it: nothing can be met before the line has moved the
// bound's reach across the grid or come down to its height (at the rates
// of the exact points around it; a margin for their change along the way).
double ClearAdvance(TerrainReader& reader, const LinePoint& point, double grid_rate, double height_rate,
                    double step) {
  constexpr double kMargin = 0.99;
  double advance = step;
  if (!std::isfinite(point.grid.x())) return advance;
  HeightBound bounds[kMaxHeightBounds];
  const int n = reader.HeightBoundsAround(point.grid, bounds);
  for (int k = 0; k < n; ++k) {
    if (!(point.h > bounds[k].height_m)) continue;
    const double across = grid_rate > 0 ? bounds[k].reach / grid_rate : kInfinity;
    const double down = height_rate < 0 ? (point.h - bounds[k].height_m) / -height_rate : kInfinity;
    advance = std::max(advance, kMargin * std::min(across, down));
  }
  return advance;
}

}  // namespace

std::optional<TerrainCrossing> FirstCrossing(const Terrain& terrain, TerrainReader& reader,
                                             const Eigen::Vector3d& origin_in_ecef_m,
                                             const Eigen::Vector3d& direction_in_ecef,
                                             const TerrainIntersectionOptions& options) {
  const Line line(reader, origin_in_ecef_m, direction_in_ecef);
  const Geodetic start = GeodeticFromEcef(origin_in_ecef_m);
  const Eigen::Vector3d up(std::cos(start.lat_rad) * std::cos(start.lon_rad),
                           std::cos(start.lat_rad) * std::sin(start.lon_rad), std::sin(start.lat_rad));
  const double rise = direction_in_ecef.dot(up);  // sine of the line's elevation at the origin
  const double highest = terrain.max_height_m(), lowest = terrain.min_height_m();
  double t = 0;
  if (start.height_m > highest) {
    if (rise >= 0) return std::nullopt;  // rising from above every height
    // Along a straight line the height above the ellipsoid is at least
    // h0 + rise * t (the ellipsoid curves away from it): nothing is met
    // before that reaches the highest surface.
    t = (start.height_m - highest) / -rise;
  }
  if (t > options.max_distance_m) return std::nullopt;
  const double ground_fraction = std::max(std::sqrt(std::max(0.0, 1 - rise * rise)), kMinGroundFraction);
  const double step = std::min(kCellFractionPerStep * terrain.cell_size_m() / ground_fraction, kExactSpacingM);

  LinePoint a = line.Exact(t);
  if (t == 0 && a.above() <= 0) return std::nullopt;  // starts on or below the surface
  LinePoint previous = a;
  while (a.t < options.max_distance_m) {
    // Its surface read only when the march reaches it.
    LinePoint b = line.ExactAbove(std::min(a.t + kExactSpacingM, options.max_distance_m));
    // Off the grid and going further off: nothing more to meet.
    if (reader.LeavesTheGrid(a.grid, b.grid)) return std::nullopt;
    // How fast the line moves across the grid and down, between a and b.
    const double grid_rate = (b.grid - a.grid).norm() / (b.t - a.t);
    const double height_rate = (b.h - a.h) / (b.t - a.t);
    bool jumped = false;
    for (;;) {
      const double advance = ClearAdvance(reader, previous, grid_rate, height_rate, step);
      const double s = previous.t + advance;
      if (s > b.t && advance > step) {
        // Clear of the surface past b: on to an exact point there (a
        // step's advance stops at b).
        if (s >= options.max_distance_m) return std::nullopt;
        a = line.ExactAbove(s);
        previous = a;
        jumped = true;
        break;
      }
      // Past a bound (clear), the line is known to be above where it lands.
      const bool clear = advance > step, last = s >= b.t;
      if (last && !clear) b.surface = line.SurfaceAt(b);
      const LinePoint p = last ? b : line.Between(a, b, s, !clear);
      const double f = p.above();
      if (f <= 0 && previous.above() > 0) {  // false where either is NaN
        if (const std::optional<double> t_cross = RefineBracket(line, a, b, previous, p, step, options.tolerance_m)) {
          TerrainCrossing crossing;
          crossing.distance_m = *t_cross;
          crossing.point_in_ecef_m = line.At(crossing.distance_m);
          crossing.direction_in_ecef = direction_in_ecef;
          return crossing;
        }
      }
      previous = p;
      // Below every surface: it was not met where it is known.
      if (p.h < lowest) return std::nullopt;
      if (last) break;
    }
    if (jumped) continue;
    // Climbing above every surface: it is not met any more.
    if (b.h > highest && b.h > a.h) return std::nullopt;
    a = b;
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
