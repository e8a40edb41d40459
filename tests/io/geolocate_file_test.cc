#include "eocal/io/geolocate_file.h"
#include "eocal/io/dem_writer.h"
#include "eocal/io/dem_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <stdexcept>
#include <numbers>

#include "eocal/io/csv_reader.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::ReadFile;
using testing::TempDir;

const std::string kInput =
    "# flight 7\n"
    "note,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
    "gimbal_pitch_deg,range_m,operator\n"
    "\"first, nadir\",44.95,124.58,3155,0,0,0,0,0,3000,ann\n"
    "second,44.95,124.58,3155,0,0,0,0,90,3000,bob\n";

TEST(GeolocateFile, KeepsEveryInputColumnAndRowOrderAndAppendsTheTarget) {
  TempDir dir;
  const std::string in = dir.Write("m.csv", kInput);
  const GeolocateFileSummary summary = GeolocateFile(in, dir / "t.csv", geo::Geolocator());
  EXPECT_EQ(summary.rows, 2u);

  CsvReader out(dir / "t.csv");
  EXPECT_EQ(out.header_text(),
            "note,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
            "gimbal_pitch_deg,range_m,operator,target_lat_deg,target_lon_deg,target_height_m");
  ASSERT_TRUE(out.Next());
  EXPECT_THAT(std::string(out.row_text()),
              ::testing::StartsWith("\"first, nadir\",44.95,124.58,3155,0,0,0,0,0,3000,ann,"));
  // Nadir: straight below, 3000 m down.
  EXPECT_NEAR(out.Number(out.RequireColumn("target_lat_deg")), 44.95, 1e-10);
  EXPECT_NEAR(out.Number(out.RequireColumn("target_lon_deg")), 124.58, 1e-10);
  EXPECT_NEAR(out.Number(out.RequireColumn("target_height_m")), 155, 1e-6);
  ASSERT_TRUE(out.Next());
  EXPECT_EQ(out.field(0), "second");
  EXPECT_GT(out.Number(out.RequireColumn("target_lat_deg")), 44.95);  // forward = north
  EXPECT_FALSE(out.Next());
}

TEST(GeolocateFile, RefusesToOverwriteItsInput) {
  TempDir dir;
  const std::string in = dir.Write("m.csv", kInput);
  EXPECT_THAT(InputErrorOf([&] { GeolocateFile(in, in, geo::Geolocator()); }),
              HasSubstr("would overwrite the input"));
  EXPECT_EQ(ReadFile(in), kInput);
}

TEST(GeolocateFile, BadRowHalfWayLeavesNoOutputAndThePreviousOneIntact) {
  TempDir dir;
  const std::string in = dir.Write("m.csv", kInput + "third,44.95,124.58,3155,0,0,0,0,0,-1,cy\n");
  const std::string out = dir.Write("t.csv", "yesterday's targets\n");
  EXPECT_THAT(InputErrorOf([&] { GeolocateFile(in, out, geo::Geolocator()); }),
              HasSubstr(in + ":5:"));
  EXPECT_EQ(ReadFile(out), "yesterday's targets\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            2);
}

TEST(GeolocateFile, RefusesAnInputThatAlreadyHasTargetColumns) {
  TempDir dir;
  const std::string in = dir.Write("m.csv",
                                   "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,"
                                   "gimbal_azimuth_deg,gimbal_pitch_deg,range_m,"
                                   "target_lat_deg\n");
  EXPECT_THAT(InputErrorOf([&] { GeolocateFile(in, dir / "t.csv", geo::Geolocator()); }),
              HasSubstr("already has a 'target_lat_deg' column"));
}


// A file of `rows` sightings over several batches and chunks: row i has
// note r<i>, a range of 3000 + i m, and target_id P for every third row,
// Q<i> (no such point) for every seventh, none otherwise; `bad_row`, if
// given, has a negative range.
std::string ManyRows(int rows, int bad_row = -1) {
  std::string text = "note,target_id,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
                     "gimbal_pitch_deg,range_m\n";
  for (int i = 0; i < rows; ++i) {
    const std::string id = i % 3 == 0 ? "P" : i % 7 == 0 ? "Q" + std::to_string(i) : "";
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on a chain of + here.
    text.append("r").append(std::to_string(i)).append(",").append(id).append(",44.95,124.58,3155,0,0,");
    text.append(std::to_string(i % 360)).append(",0,30,").append(std::to_string(i == bad_row ? -1 : 3000 + i));
    text.append("\n");
  }
  return text;
}

TEST(GeolocateFile, ManyBatchesComeOutInInputOrderEachRowWithItsOwnColumnsAndCounts) {
  // 20,000 rows: two full batches of 8192 and a part one, in chunks shared
  // by two threads. The uncertainty columns echo the row's range, so a row
  // written with another row's columns shows.
  TempDir dir;
  constexpr int kRows = 20000;
  const std::string in = dir.Write("m.csv", ManyRows(kRows));
  const std::vector<ControlPoint> points = {{"P", {44.95 * std::numbers::pi / 180, 124.58 * std::numbers::pi / 180, 0}, {}, 0}};
  const geo::Geolocator geolocator;
  const RowUncertainty echo = [&](const geo::Sighting& s, const geo::NoiseVector&) {
    const Eigen::Vector3d target = geolocator.LocateInEcef(s);
    return LocatedWithUncertainty{target, geo::GeodeticFromEcef(target), {s.range_m, 1, 2, 3, 4}};
  };
  const GeolocateFileSummary summary =
      GeolocateFile(in, dir / "t.csv", geolocator, points, dir / "t.geojson", echo);
  EXPECT_EQ(summary.rows, static_cast<std::size_t>(kRows));
  std::size_t with_point = 0, unknown = 0;
  for (int i = 0; i < kRows; ++i) {
    with_point += i % 3 == 0;
    unknown += i % 3 != 0 && i % 7 == 0;
  }
  EXPECT_EQ(summary.rows_with_control_point, with_point);
  EXPECT_EQ(summary.rows_with_unknown_target, unknown);
  EXPECT_EQ(summary.first_unknown_target, "Q7");  // the first in file order

  CsvReader out(dir / "t.csv");
  const std::size_t sigma_east = out.RequireColumn("sigma_east_m"), error_east = out.RequireColumn("error_east_m");
  for (int i = 0; i < kRows; ++i) {
    ASSERT_TRUE(out.Next()) << "row " << i;
    ASSERT_EQ(out.field(0), "r" + std::to_string(i));
    ASSERT_EQ(out.Number(sigma_east), 3000 + i) << "row " << i;
    ASSERT_EQ(out.field(error_east).empty(), i % 3 != 0) << "row " << i;
  }
  EXPECT_FALSE(out.Next());
  const std::string geojson = ReadFile(dir / "t.geojson");
  int features = 0;
  for (std::size_t at = 0; (at = geojson.find("\"Feature\"", at)) != std::string::npos; ++at) ++features;
  EXPECT_EQ(features, kRows);
  EXPECT_THAT(geojson, HasSubstr("\"row\":20001"));
}

TEST(GeolocateFile, ABadRowInALaterBatchOrAFailingUncertaintyLeavesNoOutput) {
  TempDir dir;
  const std::string out = dir.Write("t.csv", "yesterday's targets\n");
  // Row 19,000 (line 19,002) is read while the helper thread works on the
  // batch before.
  const std::string bad = dir.Write("bad.csv", ManyRows(20000, 19000));
  EXPECT_THAT(InputErrorOf([&] { GeolocateFile(bad, out, geo::Geolocator()); }), HasSubstr(bad + ":19002:"));
  EXPECT_EQ(ReadFile(out), "yesterday's targets\n");
  // An error inside the work of either thread comes out as itself.
  const std::string good = dir.Write("good.csv", ManyRows(20000));
  const RowUncertainty failing = [](const geo::Sighting& s, const geo::NoiseVector&) -> LocatedWithUncertainty {
    if (s.range_m == 3000 + 12345) throw std::runtime_error("no covariance for row 12345");
    return {};
  };
  EXPECT_THROW(
      {
        try {
          GeolocateFile(good, out, geo::Geolocator(), {}, "", failing);
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "no covariance for row 12345");
          throw;
        }
      },
      std::runtime_error);
  EXPECT_EQ(ReadFile(out), "yesterday's targets\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 3);
}

// ManyRows(rows) with row `row`'s line replaced by `line`.
std::string WithRow(std::string text, int row, const std::string& line) {
  std::size_t begin = text.find('\n') + 1;
  for (int i = 0; i < row; ++i) begin = text.find('\n', begin) + 1;
  return text.replace(begin, text.find('\n', begin) - begin, line);
}

TEST(GeolocateFile, TheFirstBadLineOfTheFileIsTheOneReportedWhicheverThreadMeetsIt) {
  // Rows are split and parsed on two threads in chunks of 128, while the
  // calling thread reads the next batch of 8192 lines: a bad row found
  // early in a later chunk, or an unreadable line (a NUL byte) found while
  // an earlier batch is still parsed, must not hide the earlier one.
  TempDir dir;
  const std::string rows = ManyRows(20000);
  const std::string negative_range = "bad,,44.95,124.58,3155,0,0,0,0,30,-1";
  std::string nul_byte = "nul,,44.95,124.58,3155,0,0,0,0,30,3";
  nul_byte.push_back('\0');
  struct Case {
    int first_row;
    std::string first;
    int later_row;
    std::string later;
    std::string expected;
  };
  const Case cases[] = {
      {700, negative_range, 3000, negative_range, ":702:"},   // one batch, chunks 5 and 23
      {3000, negative_range, 700 + 8192, negative_range, ":3002:"},  // two batches
      // A bad row, then an unreadable line that ends the same batch (8192 on).
      {8300, negative_range, 8500, nul_byte, ":8302:"},
      {8300, nul_byte, 8500, negative_range, ":8302:"},  // and the other way round
  };
  for (const Case& c : cases) {
    const std::string in = dir.Write("m.csv", WithRow(WithRow(rows, c.first_row, c.first), c.later_row, c.later));
    const std::string message = InputErrorOf([&] { GeolocateFile(in, dir / "t.csv", geo::Geolocator()); });
    EXPECT_THAT(message, HasSubstr(in + c.expected)) << "first bad row " << c.first_row;
    EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
  }
}

TEST(GeolocateFile, TheRadiansCheckSeesTheAnglesOfEveryChunk) {
  // Every angle within +/-2 pi, yet yaw spans 3 "degrees" only across
  // chunks: rows 15,000 to 15,999 (none the first chunk of its batch) have
  // 3.5, the others 0.5. Radians in degree columns; no chunk spans both.
  TempDir dir;
  std::string text = "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n";
  for (int i = 0; i < 20000; ++i) {
    text.append("44.95,124.58,3155,0.01,0.02,").append(i < 15000 || i >= 16000 ? "0.5" : "3.5").append(",0.1,0.5,3000\n");
  }
  const std::string in = dir.Write("m.csv", text);
  EXPECT_THAT(InputErrorOf([&] { GeolocateFile(in, dir / "t.csv", geo::Geolocator()); }),
              HasSubstr("look like radians"));
}

}  // namespace
}  // namespace eocal::io

namespace eocal::io {
namespace {

// Rows without a range on flat ground, over several batches (both threads
// each with its own terrain reader; the ThreadSanitizer build runs this):
// every target on the ground, in order, the ones looking up counted.
void ExpectRowsWithoutARangeMeetTheGroundOnBothThreadsInOrder(const geo::Terrain& ground) {
  testing::TempDir dir;
  std::string text = "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n";
  constexpr int kRows = 20000;  // over two batches of 8192
  for (int k = 0; k < kRows; ++k) {
    // Every 1000th looks above the horizon (gimbal pitch 120 deg): no ground.
    const int pitch = k % 1000 == 999 ? 120 : 30 + k % 40;
    text += "44.95,124.58,3155,0,0,0," + std::to_string(k % 360) + "," + std::to_string(pitch) + ",\n";
  }
  const std::string in = dir.Write("m.csv", text);
  TerrainGeolocation terrain;
  terrain.terrain = &ground;
  const GeolocateFileSummary summary =
      GeolocateFile(in, dir / "t.csv", geo::Geolocator(), {}, "", {}, {}, terrain);
  EXPECT_EQ(summary.rows, static_cast<std::size_t>(kRows));
  EXPECT_EQ(summary.rows_on_terrain, static_cast<std::size_t>(kRows - kRows / 1000));
  EXPECT_EQ(summary.rows_without_crossing, static_cast<std::size_t>(kRows / 1000));
  EXPECT_EQ(summary.first_line_without_crossing, 1001u);  // the header is line 1
  CsvReader out(dir / "t.csv");
  const int azimuth = out.RequireColumn("gimbal_azimuth_deg"), h = out.RequireColumn("target_height_m");
  for (int k = 0; k < kRows; ++k) {
    ASSERT_TRUE(out.Next());
    ASSERT_EQ(out.Number(azimuth), k % 360) << "row " << k;
    if (k % 1000 == 999) {
      EXPECT_EQ(out.field(h), "");
    } else {
      EXPECT_NEAR(out.Number(h), 155, 1e-3) << "row " << k;
    }
  }
}

TEST(GeolocateFile, RowsWithoutARangeMeetTheTerrainOnBothThreadsInOrder) {
  ExpectRowsWithoutARangeMeetTheGroundOnBothThreadsInOrder(geo::FlatTerrain(155));
}

// The same ground as a DEM of 4 x 4 chunks, 12 km either side (the
// shallowest line meets the ground 7.4 km out): both threads' readers
// compute the chunks' bounds and read blocks through the one shared dataset.
TEST(GeolocateFile, RowsWithoutARangeMeetADemOnBothThreadsInOrder) {
  DemGrid grid;
  grid.width = grid.height = 1024;
  grid.crs_from_pixel = {124.58 - 512 * 0.0003, 0.0003, 0, 44.95 + 512 * 0.0003, 0, -0.0003};
  grid.heights.assign(1024 * 1024, 155.0);
  testing::TempDir dir;
  WriteGeoTiff(dir / "ground.tif", grid);
  ExpectRowsWithoutARangeMeetTheGroundOnBothThreadsInOrder(*OpenDem(dir / "ground.tif"));
}

}  // namespace
}  // namespace eocal::io
