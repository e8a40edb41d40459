// eocal geolocate on sightings without a range: their targets where the
// line of sight meets --ground-height-m or a --dem GeoTIFF, end to end.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "eocal/geo/pointing.h"
#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"
#include "eocal/io/csv_reader.h"
#include "eocal/io/dem_writer.h"
#include "eocal/io/number.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"

namespace eocal {
namespace {

using geo::kDegPerRad;
using geo::kRadPerDeg;
using ::testing::HasSubstr;
using testing::RunEocal;
using testing::TempDir;

constexpr double kLon0 = 10.0, kLat0 = 45.05, kStep = 0.0002;  // the tilted plane's grid
double Plane(double lon, double lat) {
  return 300 + 0.5 * ((lon - kLon0) / kStep - 0.5) - 0.8 * ((kLat0 - lat) / kStep - 0.5);
}

// A measurements row of a level platform at `platform` heading north
// looking at `target` (every term zero), with `range` as written.
std::string RowLookingAt(const geo::Geodetic& platform, const geo::Geodetic& target, const std::string& range) {
  geo::Sighting s;
  s.lat_rad = platform.lat_rad;
  s.lon_rad = platform.lon_rad;
  s.height_m = platform.height_m;
  const geo::GimbalReading<double> r = geo::PointAt(s, geo::EcefFromGeodetic(platform), geo::EcefFromGeodetic(target),
                                                    geo::SensorModelFrom(geo::SensorVector::Zero()));
  std::ostringstream row;
  row << io::FormatDouble(platform.lat_rad * kDegPerRad) << ',' << io::FormatDouble(platform.lon_rad * kDegPerRad)
      << ',' << io::FormatDouble(platform.height_m) << ",0,0,0," << io::FormatDouble(r.gimbal_azimuth_rad * kDegPerRad)
      << ',' << io::FormatDouble(r.gimbal_pitch_rad * kDegPerRad) << ',' << range << '\n';
  return row.str();
}

constexpr const char* kHeader = "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n";

TEST(TerrainEndToEnd, PlacesSightingsWithoutARangeOnFlatGroundAndCountsThoseThatMeetNone) {
  TempDir dir;
  const geo::Geodetic platform{45 * kRadPerDeg, 10 * kRadPerDeg, 3000};
  const geo::Geodetic target{45.01 * kRadPerDeg, 10.01 * kRadPerDeg, 250};
  // Ranged, angle-only, and angle-only looking at a point above the aircraft (no crossing).
  const geo::Geodetic sky{45.01 * kRadPerDeg, 10.01 * kRadPerDeg, 5000};
  const std::string csv = dir.Write("m.csv", std::string(kHeader) + RowLookingAt(platform, target, "3000") +
                                                 RowLookingAt(platform, target, "") + RowLookingAt(platform, sky, ""));
  const auto refused = RunEocal({"geolocate", "--measurements", csv, "-o", dir / "t.csv"});
  EXPECT_THAT(refused, testing::RefusedAsBadInput("m.csv:3:"));
  const auto r = RunEocal({"geolocate", "--measurements", csv, "--ground-height-m", "250", "--uncertainty",
                           "-o", dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("1 sightings without a range placed where their line of sight meets flat ground at "
                               "ellipsoidal height 250 m"));
  EXPECT_THAT(r.out, HasSubstr("1 sightings without a range have a line of sight that meets no terrain (first: line 4)"));
  io::CsvReader out(dir / "t.csv");
  const int lat = out.RequireColumn("target_lat_deg"), lon = out.RequireColumn("target_lon_deg"),
            h = out.RequireColumn("target_height_m"), ce90 = out.RequireColumn("ce90_m");
  ASSERT_TRUE(out.Next());  // the ranged row: wherever its range puts it
  ASSERT_TRUE(out.Next());
  const Eigen::Vector3d placed = geo::EcefFromGeodetic({out.Number(lat) * kRadPerDeg, out.Number(lon) * kRadPerDeg, out.Number(h)});
  EXPECT_LT((placed - geo::EcefFromGeodetic(target)).norm(), 5e-3);
  // Table 1's angles at ~3.3 km and 63 deg below the horizon: metres, not zero, not infinite.
  EXPECT_GT(out.Number(ce90), 0.1);
  EXPECT_LT(out.Number(ce90), 1000);
  ASSERT_TRUE(out.Next());
  EXPECT_EQ(out.field(lat), "");
  EXPECT_EQ(out.field(ce90), "");
}

TEST(TerrainEndToEnd, PlacesSightingsWithoutARangeOnADemWithin5mm) {
  TempDir dir;
  io::DemGrid grid;
  grid.width = grid.height = 300;
  grid.crs_from_pixel = {kLon0, kStep, 0, kLat0, 0, -kStep};
  grid.heights.resize(300 * 300);
  for (int row = 0; row < 300; ++row) {
    for (int col = 0; col < 300; ++col) {
      grid.heights[static_cast<std::size_t>(row) * 300 + col] = Plane(kLon0 + kStep * (col + 0.5), kLat0 - kStep * (row + 0.5));
    }
  }
  io::WriteGeoTiff(dir / "plane.tif", grid);
  std::string rows = kHeader;
  std::vector<geo::Geodetic> targets;
  for (int k = 0; k < 10; ++k) {
    const double lat = kLat0 - (0.01 + 0.004 * k), lon = kLon0 + 0.05 - 0.003 * k;
    targets.push_back({lat * kRadPerDeg, lon * kRadPerDeg, Plane(lon, lat)});
    rows += RowLookingAt({(lat - 0.02) * kRadPerDeg, (lon + 0.01 * (k % 3 - 1)) * kRadPerDeg, 2500}, targets.back(), "");
  }
  const std::string csv = dir.Write("m.csv", rows);
  const auto r = RunEocal({"geolocate", "--measurements", csv, "--dem", dir / "plane.tif", "-o", dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("10 sightings without a range placed where their line of sight meets the DEM"));
  io::CsvReader out(dir / "t.csv");
  const int lat = out.RequireColumn("target_lat_deg"), lon = out.RequireColumn("target_lon_deg"),
            h = out.RequireColumn("target_height_m");
  for (const geo::Geodetic& truth : targets) {
    ASSERT_TRUE(out.Next());
    const Eigen::Vector3d placed = geo::EcefFromGeodetic({out.Number(lat) * kRadPerDeg, out.Number(lon) * kRadPerDeg, out.Number(h)});
    EXPECT_LT((placed - geo::EcefFromGeodetic(truth)).norm(), 5e-3);
  }
  // The same DEM read as heights above mean sea level, the geoid 47 m above the ellipsoid: higher targets.
  const auto msl = RunEocal({"geolocate", "--measurements", csv, "--dem", dir / "plane.tif",
                             "--dem-geoid-separation-m", "47", "-o", dir / "t2.csv"});
  ASSERT_THAT(msl, testing::Succeeded());
  io::CsvReader raised(dir / "t2.csv");
  const int h2 = raised.RequireColumn("target_height_m");
  ASSERT_TRUE(raised.Next());
  EXPECT_GT(raised.Number(h2), targets.front().height_m + 40);
  EXPECT_THAT(RunEocal({"geolocate", "--measurements", csv, "--dem", dir / "m.csv", "-o", dir / "t3.csv"}),
              testing::RefusedAsBadInput("GDAL cannot read it as a raster"));
  // A DEM whose compressed tiles are damaged (the middle fifth of the file
  // overwritten) opens, and is refused where a line of sight reads it: one
  // line naming the file, none of GDAL's own messages.
  std::string bytes = testing::ReadFile(dir / "plane.tif");
  std::fill(bytes.begin() + static_cast<long>(bytes.size() * 2 / 5), bytes.begin() + static_cast<long>(bytes.size() * 3 / 5),
            '\xff');
  const std::string damaged = dir.Write("damaged.tif", bytes);
  EXPECT_THAT(RunEocal({"geolocate", "--measurements", csv, "--dem", damaged, "-o", dir / "t4.csv"}),
              testing::RefusedAsBadInput("damaged.tif"));
  EXPECT_FALSE(std::filesystem::exists(dir / "t4.csv"));
}

TEST(TerrainEndToEnd, LocateCombinesSightingsWithoutARangeWhereTheyMeetTheGround) {
  TempDir dir;
  const geo::Geodetic target{45.01 * kRadPerDeg, 10.01 * kRadPerDeg, 250};
  std::string rows = "target_id," + std::string(kHeader);
  for (int k = 0; k < 6; ++k) {
    const double a = k * 60 * kRadPerDeg;
    const geo::Geodetic platform{(45.01 + 0.03 * std::cos(a)) * kRadPerDeg, (10.01 + 0.04 * std::sin(a)) * kRadPerDeg, 3000};
    rows += "T," + RowLookingAt(platform, target, "");
  }
  const geo::Geodetic sky{45.01 * kRadPerDeg, 10.01 * kRadPerDeg, 5000};
  rows += "T," + RowLookingAt({45 * kRadPerDeg, 10 * kRadPerDeg, 3000}, sky, "");  // meets no ground
  const std::string csv = dir.Write("m.csv", rows);
  EXPECT_THAT(RunEocal({"locate", "--measurements", csv, "-o", dir / "t.csv"}), testing::RefusedAsBadInput("m.csv:2:"));
  const auto r = RunEocal({"locate", "--measurements", csv, "--ground-height-m", "250", "-o", dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("6 sightings without a range placed where their line of sight meets flat ground"));
  EXPECT_THAT(r.out, HasSubstr("1 sightings without a range meet no terrain and were not used (first: line 8)"));
  io::CsvReader out(dir / "t.csv");
  ASSERT_TRUE(out.Next());
  const Eigen::Vector3d placed = geo::EcefFromGeodetic({out.Number(out.RequireColumn("lat_deg")) * kRadPerDeg,
                                                        out.Number(out.RequireColumn("lon_deg")) * kRadPerDeg,
                                                        out.Number(out.RequireColumn("height_m"))});
  EXPECT_LT((placed - geo::EcefFromGeodetic(target)).norm(), 5e-3);  // noise-free sightings
  // With the POS's errors correlated in time (a format 2 noise file, the rows
  // a second apart): the same target, by the generalised least squares.
  std::string timed = "time_s,target_id," + std::string(kHeader);
  std::istringstream lines(rows);
  std::string line;
  std::getline(lines, line);  // the header
  for (int k = 0; std::getline(lines, line); ++k) timed += std::to_string(k) + "," + line + "\n";
  const std::string timed_csv = dir.Write("timed.csv", timed);
  ASSERT_THAT(RunEocal({"locate", "--measurements", timed_csv, "--ground-height-m", "250", "--noise",
                        std::string(EOCAL_SOURCE_DIR) + "/examples/correlated_noise.yaml", "-o", dir / "tc.csv"}),
              testing::Succeeded());
  io::CsvReader correlated(dir / "tc.csv");
  ASSERT_TRUE(correlated.Next());
  const Eigen::Vector3d again = geo::EcefFromGeodetic({correlated.Number(correlated.RequireColumn("lat_deg")) * kRadPerDeg,
                                                       correlated.Number(correlated.RequireColumn("lon_deg")) * kRadPerDeg,
                                                       correlated.Number(correlated.RequireColumn("height_m"))});
  EXPECT_LT((again - geo::EcefFromGeodetic(target)).norm(), 5e-3);
}

}  // namespace
}  // namespace eocal
