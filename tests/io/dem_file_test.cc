// Terrain from a GeoTIFF (io/dem_file.h) and the first crossing of a line
// of sight with it (geo/terrain_intersection.h), checked against surfaces
// whose truth is known exactly.
#include "eocal/io/dem_file.h"

#include <GeographicLib/UTMUPS.hpp>
#include <gdal.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eocal/geo/geolocator.h"
#include "eocal/geo/pointing.h"
#include "eocal/geo/terrain_intersection.h"
#include "eocal/geo/units.h"
#include "eocal/io/dem_writer.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using geo::kDegPerRad;
using geo::kRadPerDeg;

// An angle-only sighting of `target` from a level platform at `platform`,
// with every sensor term zero (the encoders point exactly at it).
geo::Sighting SightingOf(const geo::Geodetic& platform, double heading_deg, const Eigen::Vector3d& target) {
  geo::Sighting s;
  s.lat_rad = platform.lat_rad;
  s.lon_rad = platform.lon_rad;
  s.height_m = platform.height_m;
  s.yaw_rad = heading_deg * kRadPerDeg;
  const geo::SensorModel model = geo::SensorModelFrom(geo::SensorVector::Zero());
  const geo::GimbalReading<double> reading = geo::PointAt(s, geo::EcefFromGeodetic(platform), target, model);
  s.gimbal_azimuth_rad = reading.gimbal_azimuth_rad;
  s.gimbal_pitch_rad = reading.gimbal_pitch_rad;
  s.range_m = 0;  // not used: the line of sight is
  return s;
}

// A geographic grid at (lon0, lat0) (its top-left corner), `step_deg` square pixels.
DemGrid GeographicGrid(int width, int height, double lon0, double lat0, double dlon, double dlat) {
  DemGrid grid;
  grid.width = width;
  grid.height = height;
  grid.crs_from_pixel = {lon0, dlon, 0, lat0, 0, -dlat};
  grid.heights.resize(static_cast<std::size_t>(width) * height);
  return grid;
}

// The pixel centre (col, row)'s longitude and latitude.
std::pair<double, double> CentreOf(const DemGrid& g, int col, int row) {
  return {g.crs_from_pixel[0] + g.crs_from_pixel[1] * (col + 0.5), g.crs_from_pixel[3] + g.crs_from_pixel[5] * (row + 0.5)};
}

TEST(DemTerrain, PutsEveryTargetOnATiltedPlaneWithin5mm) {
  // Heights linear in the grid's coordinates: bilinear interpolation is
  // then exact, and so is the truth at any point.
  constexpr double lon0 = 10.0, lat0 = 45.05, d = 0.0002;
  DemGrid grid = GeographicGrid(300, 300, lon0, lat0, d, d);
  auto plane = [&](double lon, double lat) {
    const double gx = (lon - lon0) / d - 0.5, gy = (lat0 - lat) / d - 0.5;
    return 300 + 0.5 * gx - 0.8 * gy;
  };
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width; ++col) {
      const auto [lon, lat] = CentreOf(grid, col, row);
      grid.heights[static_cast<std::size_t>(row) * grid.width + col] = plane(lon, lat);
    }
  }
  testing::TempDir dir;
  WriteGeoTiff(dir / "plane.tif", grid);
  const std::unique_ptr<geo::Terrain> terrain = OpenDem(dir / "plane.tif");
  const std::unique_ptr<geo::TerrainReader> reader = terrain->NewReader();
  const geo::Geolocator geolocator;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.1, 0.9), bearing(0, 360);
  for (int k = 0; k < 40; ++k) {
    const double lon = lon0 + u(rng) * 300 * d, lat = lat0 - u(rng) * 300 * d;
    const Eigen::Vector3d target = geo::EcefFromGeodetic({lat * kRadPerDeg, lon * kRadPerDeg, plane(lon, lat)});
    // 2-6 km away, 1.5-4 km up: grazing angles from 15 to 60 deg.
    const geo::EnuFrame at_target({lat * kRadPerDeg, lon * kRadPerDeg, plane(lon, lat)});
    const double b = bearing(rng) * kRadPerDeg, distance = 2000 + 4000 * u(rng);
    const geo::Geodetic platform = geo::GeodeticFromEcef(at_target.EcefFromEnu(
        {distance * std::sin(b), distance * std::cos(b), 1500 + 2500 * u(rng)}));
    const geo::Sighting s = SightingOf(platform, bearing(rng), target);
    const std::optional<geo::TerrainCrossing> crossing = geolocator.LocateOnTerrain(s, *terrain, *reader);
    ASSERT_TRUE(crossing) << "target " << k;
    EXPECT_LT((crossing->point_in_ecef_m - target).norm(), 5e-3) << "target " << k;
  }
}

// Where the line's interpolation is off by more than the tolerance at the
// crossing (knots 100 km apart: decimetres), the crossing is found again
// on exact points, and stays within 5 mm of the truth.
TEST(DemTerrain, ACrossingTheInterpolationMissesIsFoundOnExactPoints) {
  constexpr double lon0 = 10.0, lat0 = 45.05, d = 0.0002;
  DemGrid grid = GeographicGrid(100, 100, lon0, lat0, d, d);
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width; ++col) grid.heights[static_cast<std::size_t>(row) * grid.width + col] = 300 + 0.5 * col;
  }
  testing::TempDir dir;
  WriteGeoTiff(dir / "ramp.tif", grid);
  const std::unique_ptr<geo::Terrain> terrain = OpenDem(dir / "ramp.tif");
  const std::unique_ptr<geo::TerrainReader> reader = terrain->NewReader();
  const auto [lon, lat] = CentreOf(grid, 40, 60);
  const Eigen::Vector3d target = geo::EcefFromGeodetic({lat * kRadPerDeg, lon * kRadPerDeg, 320});
  const geo::EnuFrame at_target({lat * kRadPerDeg, lon * kRadPerDeg, 320});
  const Eigen::Vector3d origin = at_target.EcefFromEnu({-30000, 12000, 9000});
  geo::TerrainIntersectionOptions far_knots;
  far_knots.knot_spacing_m = 100e3;
  for (const geo::TerrainIntersectionOptions& options : {geo::TerrainIntersectionOptions{}, far_knots}) {
    const auto met = geo::FirstCrossing(*terrain, *reader, origin, (target - origin).normalized(), options);
    ASSERT_TRUE(met) << "knots " << options.knot_spacing_m << " m apart";
    EXPECT_LT((met->point_in_ecef_m - target).norm(), 5e-3) << "knots " << options.knot_spacing_m << " m apart";
  }
}

// Flat ground at 100 m but for one pixel 200 m high at (100, 100), and a
// level line of sight through the grid point `through` at `height_m`,
// along the grid direction `along` (columns, rows), its march starting
// `back_m` before it. Returns where it meets the terrain, in grid
// coordinates, and checks that it is on the surface there and above it
// before (sampled every millimetre over the last 5 m) and how long it is
// below the surface there (m).
struct PeakClip {
  Eigen::Vector2d met;
  double below_m = 0;
  double cell_m = 0;
};
PeakClip ClipThePeak(const Eigen::Vector2d& through, const Eigen::Vector2d& along, double height_m, double back_m) {
  constexpr double lon0 = 10.0, lat0 = 45.05, d = 0.0002;
  DemGrid grid = GeographicGrid(200, 200, lon0, lat0, d, d);
  for (double& h : grid.heights) h = 100;
  grid.heights[static_cast<std::size_t>(100) * grid.width + 100] = 200;
  testing::TempDir dir;
  WriteGeoTiff(dir / "peak.tif", grid);
  const std::unique_ptr<geo::Terrain> terrain = OpenDem(dir / "peak.tif");
  const std::unique_ptr<geo::TerrainReader> reader = terrain->NewReader();
  const double lon = lon0 + d * (through.x() + 0.5), lat = lat0 - d * (through.y() + 0.5);
  const geo::EnuFrame here({lat * kRadPerDeg, lon * kRadPerDeg, height_m});
  // A column east and a row south, on the ground here.
  const geo::Geodetic east_of = geo::GeodeticFromEcef(here.EcefFromEnu({1, 0, 0}));
  const geo::Geodetic north_of = geo::GeodeticFromEcef(here.EcefFromEnu({0, 1, 0}));
  const double metres_per_col = d / (east_of.lon_rad * kDegPerRad - lon);
  const double metres_per_row = d / (north_of.lat_rad * kDegPerRad - lat);
  const Eigen::Vector3d origin = here.EcefFromEnu({0, 0, 0});
  const Eigen::Vector3d direction =
      (here.EcefFromEnu({along.x() * metres_per_col, -along.y() * metres_per_row, 0}) - origin).normalized();
  const Eigen::Vector3d from = origin - back_m * direction;
  const std::optional<geo::TerrainCrossing> crossing = geo::FirstCrossing(*terrain, *reader, from, direction);
  PeakClip clip;
  clip.cell_m = terrain->cell_size_m();
  if (!crossing) {
    ADD_FAILURE() << "no crossing";
    return clip;
  }
  const geo::Geodetic at = geo::GeodeticFromEcef(crossing->point_in_ecef_m);
  clip.met = reader->GridOf(at.lat_rad * kDegPerRad, at.lon_rad * kDegPerRad);
  EXPECT_NEAR(at.height_m, reader->HeightAt(clip.met), 1e-3);
  for (double t = crossing->distance_m - 5; t < crossing->distance_m + 5; t += 1e-3) {
    const geo::Geodetic p = geo::GeodeticFromEcef(from + t * direction);
    const double surface = reader->HeightAt(reader->GridOf(p.lat_rad * kDegPerRad, p.lon_rad * kDegPerRad));
    if (p.height_m <= surface) clip.below_m += 1e-3;
    if (t < crossing->distance_m - 1e-3) {
      EXPECT_GT(p.height_m, surface) << t << " m out";
      if (p.height_m <= surface) break;
    }
  }
  return clip;
}

// A line that only clips the corner of the peak (the bilinear surface is
// above it for a few metres of a 27 m diagonal) meets the peak: each cell
// it crosses is tested whole, where steps of half a cell would straddle
// the clip most of the time and meet the ground beyond. Along the grid's
// diagonal u + v = 0.1 from the peak the surface is 190 m at the cell's
// edges and at most 190.25 m (at u = v = 0.05): a level line at 190.15 m
// through that point clips it there. (Its height rises d^2 / 2R either
// side: 2 mm 150 m away.)
TEST(DemTerrain, MeetsAPeakItOnlyClipsTheCornerOf) {
  for (const double back_m : {150.0, 153.5, 158.4, 162.7}) {  // where the march starts its strides
    const PeakClip clip = ClipThePeak({100.05, 100.05}, {1, -1}, 190.15, back_m);
    EXPECT_NEAR(clip.met.x() + clip.met.y(), 200.1, 1e-3) << back_m << " m back: met at " << clip.met.transpose();
    EXPECT_GT(clip.met.x(), 100.01) << back_m << " m back: met at " << clip.met.transpose();
    EXPECT_LT(clip.met.x(), 100.05) << back_m << " m back: met at " << clip.met.transpose();
    EXPECT_GT(clip.below_m, 0) << back_m << " m back";
    EXPECT_LT(clip.below_m, 0.25 * clip.cell_m) << back_m << " m back";
  }
}

// Where the line clips the peak's corner off the middle of the cell's
// chord: from (0, 0.1) to (0.095, 0) from the peak the surface is 190 m,
// 190.49 m and 190.5 m at the chord's ends and middle, and 190.553 m at
// 76 % of it. At 190.52 m the line is above the surface at all three,
// and below it between 58 % and 95 % of the chord: the parabola through
// the three finds it.
TEST(DemTerrain, MeetsAPeakWhereItDipsBelowOffTheMiddleOfACell) {
  const PeakClip clip = ClipThePeak({100.0, 100.1}, {0.095, -0.1}, 190.52, 150);
  EXPECT_GT(clip.met.x(), 100.0 + 0.5 * 0.095) << "met at " << clip.met.transpose();
  EXPECT_LT(clip.met.x(), 100.0 + 0.76 * 0.095) << "met at " << clip.met.transpose();
  EXPECT_GT(clip.below_m, 0);
}

// Flat ground at 100 m with a wall `wall_m` high across six columns from
// `wall_col`; the platform, 1200 m up above column `platform_col`, looks at
// a point on the ground at column `target_col` beyond it, which it hides.
void ExpectTheWallHidesTheTarget(int width, int wall_col, double wall_m, int platform_col, int target_col) {
  constexpr double lon0 = 10.0, lat0 = 45.05, d = 0.0002;
  DemGrid grid = GeographicGrid(width, 200, lon0, lat0, d, d);
  for (int row = 0; row < grid.height; ++row) {
    for (int col = 0; col < grid.width; ++col) {
      grid.heights[static_cast<std::size_t>(row) * grid.width + col] =
          col >= wall_col && col <= wall_col + 5 ? wall_m : 100;
    }
  }
  testing::TempDir dir;
  WriteGeoTiff(dir / "ridge.tif", grid);
  const std::unique_ptr<geo::Terrain> terrain = OpenDem(dir / "ridge.tif");
  const std::unique_ptr<geo::TerrainReader> reader = terrain->NewReader();
  const auto [target_lon, target_lat] = CentreOf(grid, target_col, 100);
  const Eigen::Vector3d hidden = geo::EcefFromGeodetic({target_lat * kRadPerDeg, target_lon * kRadPerDeg, 100});
  const auto [platform_lon, platform_lat] = CentreOf(grid, platform_col, 100);
  const geo::Geodetic platform{platform_lat * kRadPerDeg, platform_lon * kRadPerDeg, 1200};
  const geo::Sighting s = SightingOf(platform, 90, hidden);
  const std::optional<geo::TerrainCrossing> crossing = geo::Geolocator().LocateOnTerrain(s, *terrain, *reader);
  ASSERT_TRUE(crossing);
  const geo::Geodetic met = geo::GeodeticFromEcef(crossing->point_in_ecef_m);
  const Eigen::Vector2d at = reader->GridOf(met.lat_rad * kDegPerRad, met.lon_rad * kDegPerRad);
  // On the wall's western face (between the pixel centres before it and
  // its first, where the bilinear surface rises), above the ground, well
  // short of the target.
  EXPECT_GT(at.x(), wall_col - 1);
  EXPECT_LT(at.x(), wall_col);
  EXPECT_GT(met.height_m, 100);
  EXPECT_LT(met.height_m, wall_m);
  // On the surface, to the crossing's accuracy along the line (0.1 mm)
  // times the face's slope (over a 15.7 m pixel).
  EXPECT_NEAR(met.height_m, reader->HeightAt(at), 1e-4 * (wall_m - 100) / 15.7);
  // The first crossing: every point of the line before it, a metre apart, is above the surface.
  const Eigen::Vector3d origin = geo::EcefFromGeodetic(platform);
  for (double t = 1; t < crossing->distance_m - 0.01; t += 1) {
    const geo::Geodetic p = geo::GeodeticFromEcef(origin + t * crossing->direction_in_ecef);
    const double surface = reader->HeightAt(reader->GridOf(p.lat_rad * kDegPerRad, p.lon_rad * kDegPerRad));
    ASSERT_FALSE(p.height_m <= surface) << "the line is on or below the terrain " << t << " m out";
  }
}

// The wall begins a 16-pixel square (column 96): the march passes over
// squares whose highest point the line is above, not over the one before
// it, which holds the wall's first column on its far edge.
TEST(DemTerrain, StopsAtARidgeInFrontOfTheTargetItHides) {
  ExpectTheWallHidesTheTarget(200, 96, 600, 10, 160);
}

// The march passes over 256-pixel chunks whose highest point the line is
// above: a wall just inside the next chunk is not passed over.
TEST(DemTerrain, StopsAtARidgeJustInsideTheNextChunk) {
  ExpectTheWallHidesTheTarget(640, 260, 1000, 200, 400);
}

TEST(DemTerrain, ProjectedAndGeographicGridsOfOneTerrainGiveTheSameTargets) {
  // A smooth terrain defined in UTM zone 32N metres, sampled every 10 m on
  // a UTM grid and on a geographic grid of the same spacing. Bilinear
  // interpolation errs by at most (h^2 / 8)(|H_EE| + |H_NN|) = 3 mm in
  // height for h = 10 m; along a line 20-60 deg above the ground that is
  // under 1 cm, so targets agree within 3 cm.
  constexpr double e0 = 580000, n0 = 4985000;  // near 10 deg E, 45 deg N
  auto terrain_height = [&](double e, double n) {
    return 200 + 40 * std::sin((e - e0) / 700) * std::cos((n - n0) / 500);
  };
  DemGrid utm;
  utm.width = utm.height = 500;
  utm.crs = "EPSG:32632";
  utm.crs_from_pixel = {e0, 10, 0, n0 + 5000, 0, -10};
  utm.heights.resize(500 * 500);
  for (int row = 0; row < 500; ++row) {
    for (int col = 0; col < 500; ++col) {
      utm.heights[static_cast<std::size_t>(row) * 500 + col] = terrain_height(e0 + 10 * (col + 0.5), n0 + 5000 - 10 * (row + 0.5));
    }
  }
  double lat_south, lon_west, lat_north, lon_east;
  GeographicLib::UTMUPS::Reverse(32, true, e0, n0, lat_south, lon_west);
  GeographicLib::UTMUPS::Reverse(32, true, e0 + 5000, n0 + 5000, lat_north, lon_east);
  const double dlat = 10 / 111132.0, dlon = 10 / (111320.0 * std::cos(lat_north * kRadPerDeg));
  const int width = static_cast<int>((lon_east - lon_west) / dlon) + 40;
  const int height = static_cast<int>((lat_north - lat_south) / dlat) + 40;
  DemGrid geographic = GeographicGrid(width, height, lon_west - 20 * dlon, lat_north + 20 * dlat, dlon, dlat);
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const auto [lon, lat] = CentreOf(geographic, col, row);
      int zone;
      bool north;
      double e, n;
      GeographicLib::UTMUPS::Forward(lat, lon, zone, north, e, n, 32);
      geographic.heights[static_cast<std::size_t>(row) * width + col] = terrain_height(e, n);
    }
  }
  testing::TempDir dir;
  WriteGeoTiff(dir / "utm.tif", utm);
  WriteGeoTiff(dir / "geographic.tif", geographic);
  const std::unique_ptr<geo::Terrain> in_utm = OpenDem(dir / "utm.tif"), in_degrees = OpenDem(dir / "geographic.tif");
  const std::unique_ptr<geo::TerrainReader> utm_reader = in_utm->NewReader(), degree_reader = in_degrees->NewReader();
  const geo::Geolocator geolocator;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.2, 0.8), bearing(0, 360);
  for (int k = 0; k < 30; ++k) {
    const double e = e0 + 5000 * u(rng), n = n0 + 5000 * u(rng);
    double lat, lon;
    GeographicLib::UTMUPS::Reverse(32, true, e, n, lat, lon);
    const geo::Geodetic truth{lat * kRadPerDeg, lon * kRadPerDeg, terrain_height(e, n)};
    const geo::EnuFrame at_target(truth);
    const double b = bearing(rng) * kRadPerDeg, distance = 1500 + 2000 * u(rng);
    const geo::Geodetic platform = geo::GeodeticFromEcef(at_target.EcefFromEnu(
        {distance * std::sin(b), distance * std::cos(b), 1000 + 2000 * u(rng)}));
    const geo::Sighting s = SightingOf(platform, bearing(rng), geo::EcefFromGeodetic(truth));
    const auto a = geolocator.LocateOnTerrain(s, *in_utm, *utm_reader);
    const auto g = geolocator.LocateOnTerrain(s, *in_degrees, *degree_reader);
    ASSERT_TRUE(a && g) << "target " << k << " utm " << bool(a) << " degrees " << bool(g);
    EXPECT_LT((a->point_in_ecef_m - g->point_in_ecef_m).norm(), 0.03) << "target " << k;
    EXPECT_LT((a->point_in_ecef_m - geo::EcefFromGeodetic(truth)).norm(), 0.03) << "target " << k;
  }
}

TEST(DemTerrain, ALineThatMeetsNoTerrainHasNoCrossing) {
  constexpr double lon0 = 10.0, lat0 = 45.05, d = 0.0002;
  DemGrid grid = GeographicGrid(100, 100, lon0, lat0, d, d);
  for (double& h : grid.heights) h = 100;
  for (int col = 0; col < 100; ++col) grid.heights[static_cast<std::size_t>(50) * 100 + col] = NAN;  // a row of no-data
  testing::TempDir dir;
  WriteGeoTiff(dir / "small.tif", grid);
  const std::unique_ptr<geo::Terrain> terrain = OpenDem(dir / "small.tif");
  const std::unique_ptr<geo::TerrainReader> reader = terrain->NewReader();
  const auto [lon, lat] = CentreOf(grid, 50, 20);
  const geo::Geodetic platform{lat * kRadPerDeg, lon * kRadPerDeg, 1000};
  const Eigen::Vector3d origin = geo::EcefFromGeodetic(platform);
  const geo::EnuFrame here(platform);
  // Up; out of the grid (a point 30 km away); onto the no-data row; straight down (met).
  const Eigen::Vector3d up = here.ecef_from_enu() * Eigen::Vector3d(0.1, 0, 1).normalized();
  const Eigen::Vector3d away = (here.EcefFromEnu({30000, 0, -900}) - origin).normalized();
  const auto [gap_lon, gap_lat] = CentreOf(grid, 50, 50);
  const Eigen::Vector3d gap = (geo::EcefFromGeodetic({gap_lat * kRadPerDeg, gap_lon * kRadPerDeg, 100}) - origin).normalized();
  const Eigen::Vector3d down = -here.ecef_from_enu().col(2);
  EXPECT_FALSE(geo::FirstCrossing(*terrain, *reader, origin, up));
  EXPECT_FALSE(geo::FirstCrossing(*terrain, *reader, origin, away));
  EXPECT_FALSE(geo::FirstCrossing(*terrain, *reader, origin, gap));
  const auto met = geo::FirstCrossing(*terrain, *reader, origin, down);
  ASSERT_TRUE(met);
  EXPECT_NEAR(met->distance_m, 900, 1e-3);
}

// A DEM is read where lines of sight pass, not on opening: a flight over a
// corner of a large raster reads that corner. Measured by what GDAL's
// block cache holds (the tiles read): nothing after opening, and after a
// line of sight across one corner only the tiles near its track.
TEST(DemTerrain, OpeningReadsNoPixelAndALineOfSightOnlyTheTilesNearItsTrack) {
  constexpr double lon0 = 10.0, lat0 = 45.05, d = 0.00005;  // 4 m x 5.6 m pixels
  constexpr int kSize = 2048;                               // 8 x 8 tiles of 256 x 256 doubles
  DemGrid grid = GeographicGrid(kSize, kSize, lon0, lat0, d, d);
  for (int row = 0; row < kSize; ++row) {
    for (int col = 0; col < kSize; ++col) {
      grid.heights[static_cast<std::size_t>(row) * kSize + col] = 200 + 50 * std::sin(col / 40.0) * std::cos(row / 55.0);
    }
  }
  testing::TempDir dir;
  WriteGeoTiff(dir / "large.tif", grid);
  const double raster_bytes = 8.0 * kSize * kSize;
  const GIntBig before = GDALGetCacheUsed64();
  const std::unique_ptr<geo::Terrain> terrain = OpenDem(dir / "large.tif");
  const std::unique_ptr<geo::TerrainReader> reader = terrain->NewReader();
  EXPECT_EQ(GDALGetCacheUsed64(), before) << "opening read pixels";
  // From above pixel (300, 300) to a point on the surface at (450, 300).
  const auto [lon, lat] = CentreOf(grid, 300, 300);
  const auto [target_lon, target_lat] = CentreOf(grid, 450, 300);
  const double target_height = grid.heights[static_cast<std::size_t>(300) * kSize + 450];
  const geo::Geodetic platform{lat * kRadPerDeg, lon * kRadPerDeg, 1500};
  const Eigen::Vector3d origin = geo::EcefFromGeodetic(platform);
  const Eigen::Vector3d target = geo::EcefFromGeodetic({target_lat * kRadPerDeg, target_lon * kRadPerDeg, target_height});
  const auto met = geo::FirstCrossing(*terrain, *reader, origin, (target - origin).normalized());
  ASSERT_TRUE(met);
  EXPECT_LT((met->point_in_ecef_m - target).norm(), 0.05);
  const double read = static_cast<double>(GDALGetCacheUsed64() - before);
  EXPECT_GT(read, 0);
  // The chunks within one of the track's (3 x 3 tiles of 64) and no more.
  EXPECT_LE(read, 9.0 / 64 * raster_bytes + 1e6) << read / raster_bytes << " of the raster read";
}

// A line of sight is marched cell by cell near the surface: pixels of a
// nanometre (a broken geotransform) would take forever, and are refused
// on opening.
TEST(DemTerrain, RefusesPixelsSmallerThanACentimetre) {
  DemGrid grid = GeographicGrid(10, 10, 10.0, 45.0, 1e-9, 1e-9);
  for (double& h : grid.heights) h = 100;
  testing::TempDir dir;
  WriteGeoTiff(dir / "tiny.tif", grid);
  EXPECT_THAT(testing::InputErrorOf([&] { OpenDem(dir / "tiny.tif"); }),
              ::testing::AllOf(::testing::HasSubstr("tiny.tif"), ::testing::HasSubstr("pixels of 0.01 m or more")));
}

// A raster of nothing but no-data meets no line of sight.
TEST(DemTerrain, ARasterOfOnlyNoDataMeetsNoLine) {
  DemGrid grid = GeographicGrid(50, 50, 10.0, 45.01, 0.0002, 0.0002);
  for (double& h : grid.heights) h = NAN;
  testing::TempDir dir;
  WriteGeoTiff(dir / "empty.tif", grid);
  const std::unique_ptr<geo::Terrain> terrain = OpenDem(dir / "empty.tif");
  const std::unique_ptr<geo::TerrainReader> reader = terrain->NewReader();
  const auto [lon, lat] = CentreOf(grid, 25, 25);
  const geo::Geodetic platform{lat * kRadPerDeg, lon * kRadPerDeg, 1000};
  const geo::EnuFrame here(platform);
  EXPECT_FALSE(geo::FirstCrossing(*terrain, *reader, geo::EcefFromGeodetic(platform), -here.ecef_from_enu().col(2)));
}

TEST(DemTerrain, RefusesARasterWithoutGeoreferencingNamingTheFile) {
  testing::TempDir dir;
  const std::string text = dir.Write("not_a_raster.tif", "hello\n");
  EXPECT_THAT(testing::InputErrorOf([&] { OpenDem(text); }),
              ::testing::AllOf(::testing::HasSubstr("not_a_raster.tif"), ::testing::HasSubstr("GDAL cannot read")));
}

}  // namespace
}  // namespace eocal::io
