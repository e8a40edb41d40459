// eocal locate through the program (docs/command_line.md).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eocal/io/csv_reader.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/examples.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using testing::RunEocal;
using testing::TempDir;

const std::string kFlight = eocal::testing::ExamplePath("flight");

TEST(LocateEndToEnd, OneRowPerTargetWithinItsUncertaintyOfTheControlPointItNames) {
  // The example flight's two points, 80 sightings each, located with a
  // calibration solved from the same flight. Each lies within 4 sigma per
  // axis of its control point (6 values: 0.04 % chance of a miss).
  TempDir dir;
  ASSERT_THAT(RunEocal({"calibrate", "--measurements", kFlight + "/measurements.csv", "--control-points",
                      kFlight + "/control_points.csv", "-o", dir / "c.yaml"}), testing::Succeeded());
  const auto r = RunEocal({"locate", "--measurements", kFlight + "/measurements.csv", "--calibration", dir / "c.yaml",
                           "--control-points", kFlight + "/control_points.csv", "-o", dir / "t.csv", "--geojson",
                           dir / "t.geojson"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("located 2 targets from 160 sightings"));
  EXPECT_THAT(r.out, HasSubstr("more sightings do not reduce that part"));
  io::CsvReader csv(dir / "t.csv");
  EXPECT_EQ(csv.header_text().rfind("target_id,lat_deg,lon_deg,height_m,sigma_east_m,sigma_north_m,sigma_up_m,ce90_m,"
                                    "le90_m,sightings,error_east_m,error_north_m,error_up_m",
                                    0),
            0u);
  const int sightings = csv.RequireColumn("sightings"), share = csv.RequireColumn("calibration_share");
  const int sigma[3] = {csv.RequireColumn("sigma_east_m"), csv.RequireColumn("sigma_north_m"),
                        csv.RequireColumn("sigma_up_m")};
  const int error[3] = {csv.RequireColumn("error_east_m"), csv.RequireColumn("error_north_m"),
                        csv.RequireColumn("error_up_m")};
  int rows = 0;
  while (csv.Next()) {
    ++rows;
    EXPECT_EQ(csv.Number(sightings), 80);
    EXPECT_GT(csv.Number(share), 0);
    EXPECT_LT(csv.Number(share), 1);
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(csv.Number(error[k])), 4 * csv.Number(sigma[k])) << k;
  }
  EXPECT_EQ(rows, 2);
  std::ifstream in(dir / "t.geojson");
  const nlohmann::json map = nlohmann::json::parse(in);
  ASSERT_EQ(map["features"].size(), 2u);
  EXPECT_GT(map["features"][0]["properties"]["ce90_m"].get<double>(), 0);
}

TEST(LocateEndToEnd, AFileWithoutTargetIdsIsBadInputAndWritesNothing) {
  TempDir dir;
  const std::string no_ids = dir.Write("m.csv",
                                       "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
                                       "gimbal_pitch_deg,range_m\n45,125,3000,0,0,0,0,30,3400\n");
  const auto r = RunEocal({"locate", "--measurements", no_ids, "-o", dir / "t.csv"});
  EXPECT_THAT(r, testing::RefusedAsBadInput("target_id"));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
}

TEST(LocateEndToEnd, ATargetWhoseSightingsDriftApartIsNamedInAWarning) {
  // The example flight with P3's ranges lengthened by up to 100 m over its
  // sightings (Table 1's range noise is 5 m), located with the true
  // calibration: P3's sightings no longer agree with one point, P1's still
  // do. (Without a calibration both fail: the installation errors move each
  // sighting differently.)
  TempDir dir;
  std::ifstream in(kFlight + "/measurements.csv");
  std::string line, out;
  std::getline(in, line);
  out += line + "\n";
  int k = 0;
  while (std::getline(in, line)) {
    if (line.rfind("P3,", 0) == 0) {
      const std::size_t comma = line.rfind(',');
      const double range = std::stod(line.substr(comma + 1)) + 100.0 * k++ / 79;
      line = line.substr(0, comma + 1) + std::to_string(range);
    }
    out += line + "\n";
  }
  ASSERT_EQ(k, 80);
  const std::string drifting = dir.Write("m.csv", out);
  const auto r = RunEocal({"locate", "--measurements", drifting, "--calibration", kFlight + "/calibration_truth.yaml",
                           "-o", dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("warning: target P3 (80 sightings"));
  EXPECT_THAT(r.out, HasSubstr("do not agree with one point"));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("warning: target P1")));
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

// The example's 10 Hz flight with the POS correlated in time: located with
// the noise file that says so, each control point's CE90 is the generalised
// least-squares one, several times what a file calling the same errors
// independent claims (its ~1,000 sightings share their POS error); the
// Monte Carlo test (tests/calib/correlated_flight_test.cc) shows it holds
// 90 % of the targets. Without time_s such a noise file is bad input.
TEST(LocateEndToEnd, WithThePosCorrelatedInTimeTheCe90IsTheGeneralisedLeastSquaresOne) {
  TempDir dir;
  ASSERT_THAT(RunEocal({"simulate", eocal::testing::ExamplePath("correlated_flight.yaml"), "-o", dir / "f"}),
              testing::Succeeded());
  const std::string correlated = eocal::testing::ExamplePath("correlated_noise.yaml");
  // Without a calibration the CE90 is the sightings' noise alone: what the
  // correlation changes (a calibration's covariance, common to every
  // sighting, is added the same either way).
  auto locate = [&](const std::string& noise, const std::string& out) {
    return RunEocal({"locate", "--measurements", dir / "f/measurements.csv", "--noise", noise, "-o", out});
  };
  const auto honest = locate(correlated, dir / "h.csv");
  ASSERT_THAT(honest, testing::Succeeded());
  EXPECT_THAT(honest.out, HasSubstr("generalised least-squares ones over its sightings in time"));
  ASSERT_THAT(locate(eocal::testing::ExamplePath("noise_modern.yaml"), dir / "w.csv"), testing::Succeeded());
  auto ce90 = [](const std::string& path) {
    io::CsvReader csv(path);
    const int column = csv.RequireColumn("ce90_m");
    std::vector<double> values;
    while (csv.Next()) values.push_back(std::stod(std::string(csv.field(column))));
    return values;
  };
  const std::vector<double> h = ce90(dir / "h.csv"), w = ce90(dir / "w.csv");
  ASSERT_EQ(h.size(), 2u);
  ASSERT_EQ(w.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) EXPECT_GT(h[t], 3 * w[t]) << t;

  // The same rows without their time_s column.
  io::CsvReader csv(dir / "f/measurements.csv");
  const int time = csv.RequireColumn("time_s");
  std::ofstream untimed(dir / "untimed.csv");
  std::string header = csv.header_text();
  untimed << header.replace(header.find("time_s,"), 7, "") << "\n";
  while (csv.Next()) {
    std::string row(csv.row_text());
    const std::size_t start = row.find(std::string(csv.field(time)));
    untimed << row.erase(start, csv.field(time).size() + 1) << "\n";
  }
  untimed.close();
  const auto bad = RunEocal({"locate", "--measurements", dir / "untimed.csv", "--noise", correlated, "-o", dir / "u.csv"});
  EXPECT_THAT(bad, testing::ExitedWith(2));
  EXPECT_THAT(bad.err, HasSubstr(dir / "untimed.csv:2: " + correlated + " gives errors a correlation time"));
  EXPECT_THAT(bad.err, HasSubstr("(the file has no time_s column)"));
}

}  // namespace
}  // namespace eocal
