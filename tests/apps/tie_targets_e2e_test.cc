// Tie targets through the program (docs/command_line.md, calibrate): simulate the
// tie-target example, calibrate with --tie-targets, and read what the
// calibration file, --targets-out and the map say.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>

#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"
#include "eocal/io/control_points.h"
#include "eocal/io/csv_reader.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/examples.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::ReadFile;
using testing::RunEocal;
using testing::TempDir;

const std::string kExamples = eocal::testing::ExamplePath("");

class TieTargetFlight : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto sim = RunEocal({"simulate", kExamples + "tie_targets.yaml", "-o", dir_ / "flight"});
    ASSERT_THAT(sim, testing::Succeeded());
    ASSERT_THAT(sim.out, HasSubstr("and 13 tie targets"));
  }
  std::vector<std::string> Calibrate(const std::string& output) const {
    return {"calibrate", "--measurements", dir_ / "flight/measurements.csv", "--control-points",
            dir_ / "flight/control_points.csv", "--noise", kExamples + "noise_modern.yaml",
            "--holdout-routes", "V1", "-o", dir_ / output};
  }
  TempDir dir_;
};

TEST_F(TieTargetFlight, WithoutTheFlagTheirIdsAreBadInputNamingThem) {
  const auto r = RunEocal(Calibrate("c.yaml"));
  EXPECT_THAT(r, testing::RefusedAsBadInput("sightings of targets with no control point"));
  EXPECT_THAT(r.err, HasSubstr("T01 (24 rows"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "c.yaml"));
}

TEST_F(TieTargetFlight, TheFileListsEachSolvedTieNearItsTruthAndTheOneLeftOutWithWhy) {
  auto args = Calibrate("c.yaml");
  args.insert(args.end(), {"--tie-targets", "--targets-out", dir_ / "targets.csv", "--geojson", dir_ / "map.geojson"});
  const auto r = RunEocal(args);
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("12 of 13 tie targets solved for"));
  EXPECT_THAT(r.out, HasSubstr("tie target T13 is left out: its 3 sightings' lines of sight lie within"));

  const YAML::Node truth = YAML::LoadFile(dir_ / "flight/truth.yaml");
  std::map<std::string, geo::Geodetic> true_position;
  for (const YAML::Node& t : truth["tie_targets"]) {
    true_position[t["id"].as<std::string>()] = {t["lat_deg"].as<double>() * geo::kRadPerDeg,
                                                t["lon_deg"].as<double>() * geo::kRadPerDeg,
                                                t["height_m"].as<double>()};
  }
  ASSERT_EQ(true_position.size(), 13u);
  const YAML::Node file = YAML::LoadFile(dir_ / "c.yaml");
  const YAML::Node ties = file["tie_targets"];
  ASSERT_EQ(ties.size(), 12u);
  for (const YAML::Node& t : ties) {
    const std::string id = t["id"].as<std::string>();
    const geo::Geodetic solved{t["lat_deg"].as<double>() * geo::kRadPerDeg,
                               t["lon_deg"].as<double>() * geo::kRadPerDeg, t["height_m"].as<double>()};
    const Eigen::Vector3d d = geo::EnuFrame(true_position.at(id)).EnuFromEcef(geo::EcefFromGeodetic(solved));
    const double std_m[3] = {t["std_east_m"].as<double>(), t["std_north_m"].as<double>(), t["std_up_m"].as<double>()};
    // Each axis within 4 sigma (12 x 3 values: 0.2 % chance of a miss).
    for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(d[k]), 4 * std_m[k]) << id << " axis " << k;
    EXPECT_EQ(t["sightings"].as<int>(), 24) << id;
  }
  const YAML::Node left_out = file["tie_targets_left_out"];
  ASSERT_EQ(left_out.size(), 1u);
  EXPECT_EQ(left_out[0]["id"].as<std::string>(), "T13");
  EXPECT_LT(left_out[0]["spread_deg"].as<double>(), 20);
  // The control point is not listed as a tie target, and A's survey sigma
  // (2 cm) makes it adjusted.
  ASSERT_TRUE(file["control_points_adjusted"]);
  EXPECT_EQ(file["control_points_adjusted"].size(), 1u);
  EXPECT_EQ(file["control_points_adjusted"][0]["id"].as<std::string>(), "A");

  // --targets-out: the same rows, and a control-points file to the reader.
  const std::vector<io::ControlPoint> as_points = io::ReadControlPoints(dir_ / "targets.csv");
  ASSERT_EQ(as_points.size(), 12u);
  for (std::size_t k = 0; k < as_points.size(); ++k) {
    EXPECT_EQ(as_points[k].id, ties[k]["id"].as<std::string>());
    EXPECT_DOUBLE_EQ(as_points[k].position.lat_rad * geo::kDegPerRad, ties[k]["lat_deg"].as<double>());
  }
  // The map: the tie targets as features of their own kind.
  std::ifstream map_file(dir_ / "map.geojson");
  const nlohmann::json map = nlohmann::json::parse(map_file);
  int tie_features = 0, left_out_sightings = 0;
  for (const auto& f : map["features"]) {
    tie_features += f["properties"]["kind"] == "tie_target";
    left_out_sightings += f["properties"].value("set", "") == "left_out";
  }
  EXPECT_EQ(tie_features, 12);
  EXPECT_EQ(left_out_sightings, 2 * 3);  // T13's 3 sightings, before and after
}

TEST_F(TieTargetFlight, TheReportListsTheTieTargetsTheOneLeftOutAndThePriorsShares) {
  const auto r = RunEocal({"report", "--measurements", dir_ / "flight/measurements.csv", "--control-points",
                           dir_ / "flight/control_points.csv", "--noise", kExamples + "noise_modern.yaml",
                           "--holdout-routes", "V1", "--tie-targets", "-o", dir_ / "report.html"});
  ASSERT_THAT(r, testing::Succeeded());
  const std::string html = ReadFile(dir_ / "report.html");
  EXPECT_THAT(html, HasSubstr("12 of 13 tie targets solved for"));
  EXPECT_THAT(html, HasSubstr("The bundle's points"));
  for (const char* id : {"<td>T01</td>", "<td>T12</td>", "<td>T13</td>", "<td>A</td>"}) EXPECT_THAT(html, HasSubstr(id));
  // The priors' table only when a prior is given (issue 25: the default
  // prior alone says only that the flight measured everything).
  EXPECT_THAT(html, Not(HasSubstr("Priors: what the flight measured")));
  EXPECT_THAT(html, HasSubstr("CE90 and LE90 of the held-out targets after correction"));  // V1 over A
  EXPECT_THAT(html, HasSubstr("<strong>Verdict: "));
  // The plan view names the tie targets (issue 25: it drew unnamed triangles).
  EXPECT_THAT(html, HasSubstr("<text>T05</text>"));
  EXPECT_LT(html.find("<strong>Verdict: "), html.find("Did it work?"));
  EXPECT_LT(html.find("Did it work?"), html.find("Estimates (1-sigma)"));
  const std::string prior = dir_.Write("prior.yaml", "format: eocal-prior/1\nmean: { pos_pitch: -0.2 }\nstd: { pos_pitch: 0.01 }\n");
  ASSERT_THAT(RunEocal({"report", "--measurements", dir_ / "flight/measurements.csv", "--control-points",
                        dir_ / "flight/control_points.csv", "--noise", kExamples + "noise_modern.yaml",
                        "--holdout-routes", "V1", "--tie-targets", "--prior", prior, "-o", dir_ / "report_prior.html"}),
              testing::Succeeded());
  EXPECT_THAT(ReadFile(dir_ / "report_prior.html"), HasSubstr("Priors: what the flight measured"));
  // Without the flag the tie targets' ids are bad input, as for calibrate.
  const auto bad = RunEocal({"report", "--measurements", dir_ / "flight/measurements.csv", "--control-points",
                             dir_ / "flight/control_points.csv", "-o", dir_ / "r2.html"});
  EXPECT_THAT(bad, testing::ExitedWith(2));
}

TEST_F(TieTargetFlight, TargetsOutWithoutTieTargetsAndNoControlPointsWithoutThemAreBadInput) {
  auto args = Calibrate("c.yaml");
  args.insert(args.end(), {"--targets-out", dir_ / "t.csv"});
  const auto a = RunEocal(args);
  EXPECT_THAT(a, testing::RefusedAsBadInput("--targets-out writes the tie targets: it needs --tie-targets"));
  const auto b = RunEocal({"calibrate", "--measurements", dir_ / "flight/measurements.csv", "-o", dir_ / "c.yaml"});
  EXPECT_THAT(b, testing::RefusedAsBadInput("--control-points is required (or --tie-targets"));
  auto c = Calibrate("c.yaml");
  c.insert(c.end(), {"--tie-targets", "--ignore-unknown-targets"});
  EXPECT_THAT(RunEocal(c), testing::ExitedWith(2));  // one or the other
}

}  // namespace
}  // namespace eocal
