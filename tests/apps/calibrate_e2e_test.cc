// eocal calibrate and eocal validate on the bundled example flight.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include "eocal/io/calibration_file.h"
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

const std::string kExamples = eocal::testing::ExamplePath("flight");
const std::string kMeasurements = kExamples + "/measurements.csv";
const std::string kControlPoints = kExamples + "/control_points.csv";

// Only the rows of `route` (header and comments kept).
std::string RowsOfRoute(const std::string& path, const std::string& route) {
  io::CsvReader csv(path);
  const int column = csv.RequireColumn("route");
  std::string text = csv.header_text() + "\n";
  while (csv.Next()) {
    if (csv.field(column) == route) text += std::string(csv.row_text()) + "\n";
  }
  return text;
}

void ExpectSameStatistics(const YAML::Node& yaml, const nlohmann::json& json) {
  constexpr double kRelative = 1e-12;  // same sums, printed exactly
  EXPECT_EQ(yaml["n"].as<std::size_t>(), json["n"].get<std::size_t>());
  for (const char* key : {"rms_m", "mean_m"}) {
    EXPECT_NEAR(yaml[key].as<double>(), json[key].get<double>(), kRelative * json[key].get<double>()) << key;
  }
  for (const char* group : {"sigma", "mean"}) {
    for (const char* axis : {"lon_deg", "lat_deg", "alt_m"}) {
      const double expected = json[group][axis].get<double>();
      EXPECT_NEAR(yaml[group][axis].as<double>(), expected, kRelative * std::abs(expected) + 1e-18)
          << group << "." << axis;
    }
  }
}

TEST(CalibrateEndToEnd, HeldOutFiguresEqualWhatValidatePrintsForTheSameData) {
  TempDir dir;
  const auto c = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points",
                           kControlPoints, "--holdout-routes", "L4", "-o", dir / "cal.yaml"});
  ASSERT_THAT(c, testing::Succeeded());
  EXPECT_EQ(c.err, "");
  EXPECT_THAT(c.out, HasSubstr("120 sightings solved, 40 held out"));
  EXPECT_THAT(c.out, HasSubstr("variance factor"));
  EXPECT_THAT(c.out, HasSubstr("calibration written to " + (dir / "cal.yaml")));

  const std::string held_out = dir.Write("l4.csv", RowsOfRoute(kMeasurements, "L4"));
  const auto v = RunEocal({"validate", "--measurements", held_out, "--control-points",
                           kControlPoints, "--calibration", dir / "cal.yaml", "--json",
                           dir / "stats.json"});
  ASSERT_THAT(v, testing::Succeeded());
  EXPECT_THAT(v.out, HasSubstr("(40 sightings)"));
  const nlohmann::json stats = nlohmann::json::parse(ReadFile(dir / "stats.json"));
  const YAML::Node calibration = YAML::LoadFile(dir / "cal.yaml");
  ExpectSameStatistics(calibration["holdout"]["before"], stats["before"]);
  ExpectSameStatistics(calibration["holdout"]["after"], stats["after"]);
  EXPECT_LT(stats["after"]["mean_m"].get<double>(), stats["before"]["mean_m"].get<double>());
}

TEST(CalibrateEndToEnd, WritesAFileThatGeolocateAndTheReaderAccept) {
  TempDir dir;
  ASSERT_THAT(RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points",
                      kControlPoints, "-o", dir / "cal.yaml"}), testing::Succeeded());
  const io::CalibrationFile file = io::ReadCalibrationFile(dir / "cal.yaml");
  EXPECT_EQ(file.method, "nonlinear");
  ASSERT_TRUE(file.std && file.correlation);
  EXPECT_EQ(*file.correlation, file.correlation->transpose());
  // The example's flight (level lines, four headings) separates pos_yaw and
  // gimbal_azimuth only weakly, and the file says so in the contract's terms.
  EXPECT_THAT(file.warnings, ::testing::Contains(::testing::AllOf(HasSubstr("pos_yaw"),
                                                                  HasSubstr("gimbal_azimuth"))));
  const YAML::Node yaml = YAML::LoadFile(dir / "cal.yaml");
  EXPECT_EQ(yaml["inputs"]["measurements"]["rows"].as<int>(), 160);
  EXPECT_EQ(yaml["inputs"]["measurements"]["sha256"].as<std::string>().size(), 64u);
  EXPECT_TRUE(yaml["linear"]["parameters_deg"]["pos_pitch"]);
  EXPECT_TRUE(yaml["eocal_version"]);
  const auto g = RunEocal({"geolocate", "--measurements", kMeasurements, "--calibration",
                           dir / "cal.yaml", "-o", dir / "t.csv"});
  EXPECT_THAT(g, testing::Succeeded());
}

TEST(CalibrateEndToEnd, GeometryThatDeterminesNothingIsExitOneWithAdvice) {
  TempDir dir;
  const std::string m = dir.Write(
      "m.csv",
      "target_id,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
      "gimbal_pitch_deg,range_m\n"
      "P1,44.975,124.58,3155,0,0,90,90,45,4200\n"
      "P1,44.975,124.58,3155,0,0,90,90,45,4201\n"
      "P1,44.975,124.58,3155,0,0,90,90,45,4202\n");
  const auto r = RunEocal({"calibrate", "--measurements", m, "--control-points", kControlPoints,
                           "-o", dir / "cal.yaml"});
  EXPECT_THAT(r, testing::ExitedWith(1));
  EXPECT_THAT(r.err, HasSubstr("eocal: cannot calibrate: the solve set has 3 sightings from 1"));
  EXPECT_THAT(r.err, HasSubstr("45, 135, 225 and 315 degrees"));
  EXPECT_FALSE(std::filesystem::exists(dir / "cal.yaml"));
}

TEST(CalibrateEndToEnd, BadInputsAreExitTwoNamingWhere) {
  TempDir dir;
  const std::string m = dir.Write(
      "m.csv",
      "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,"
      "gimbal_pitch_deg,range_m,target_id\n"
      "44.975,124.58,3155,0,0,90,90,45,4200,P7\n");
  auto r = RunEocal({"calibrate", "--measurements", m, "--control-points", kControlPoints, "-o",
                     dir / "cal.yaml"});
  EXPECT_THAT(r, testing::RefusedAsBadInput(m + ": sightings of targets with no control point in " +
                               kControlPoints + ": P7 (1 row, first line 2)"));
  EXPECT_THAT(r.err, HasSubstr("--ignore-unknown-targets"));

  const std::string noise = dir.Write("noise.yaml", "format: eocal-noise/1\nnoise: {lat_deg: 1}\n");
  r = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                "--noise", noise, "-o", dir / "cal.yaml"});
  EXPECT_THAT(r, testing::RefusedAsBadInput(noise + ":2:8: missing key 'lon_deg'"));

  r = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                "--holdout-routes", "L9", "-o", dir / "cal.yaml"});
  EXPECT_THAT(r, testing::RefusedAsBadInput("no sighting has route 'L9'"));

  r = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                "--method", "quadratic", "-o", dir / "cal.yaml"});
  EXPECT_THAT(r, testing::ExitedWith(2));
  r = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                "-o", kMeasurements});
  EXPECT_THAT(r, testing::RefusedAsBadInput("would overwrite the input"));
}

TEST(CalibrateEndToEnd, ANoiseFileChangesTheReportedPrecision) {
  TempDir dir;
  const std::string noise = dir.Write(
      "noise.yaml",
      "format: eocal-noise/1\n"
      "noise: {lat_deg: 0.0002, lon_deg: 0.00024, height_m: 20, roll_deg: 0.04, pitch_deg: 0.04,\n"
      "        yaw_deg: 0.1, gimbal_azimuth_deg: 0.054, gimbal_pitch_deg: 0.054, range_m: 10}\n");
  ASSERT_THAT(RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points",
                      kControlPoints, "-o", dir / "a.yaml"}), testing::Succeeded());
  ASSERT_THAT(RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points",
                      kControlPoints, "--noise", noise, "-o", dir / "b.yaml"}), testing::Succeeded());
  const io::CalibrationFile a = io::ReadCalibrationFile(dir / "a.yaml");
  const io::CalibrationFile b = io::ReadCalibrationFile(dir / "b.yaml");
  // Every sigma doubled: the covariance scales by 4, the std by 2, and the
  // variance factor by 1/4 (the data did not change), which warns.
  EXPECT_NEAR(geo::At(*b.std, geo::Term::kPosPitch) / geo::At(*a.std, geo::Term::kPosPitch), 2.0, 0.02);
  EXPECT_THAT(b.warnings, ::testing::Contains(HasSubstr("variance factor")));
}

TEST(CalibrateEndToEnd, GeoJsonMapsTheControlPointsAndTheTargetsBeforeAndAfter) {
  TempDir dir;
  const auto r = RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points",
                           kControlPoints, "--holdout-routes", "L4", "-o", dir / "cal.yaml",
                           "--geojson", dir / "map.geojson"});
  ASSERT_THAT(r, testing::Succeeded());
  const nlohmann::json map = nlohmann::json::parse(ReadFile(dir / "map.geojson"));
  ASSERT_EQ(map["features"].size(), 2u + 2 * 160);
  std::map<std::string, int> kinds;
  double before_m = 0, after_m = 0;
  int holdout = 0;
  for (const nlohmann::json& f : map["features"]) {
    const std::string kind = f["properties"]["kind"];
    ++kinds[kind];
    if (kind == "target_before") before_m += f["properties"]["error_m"].get<double>();
    if (kind == "target_after") {
      after_m += f["properties"]["error_m"].get<double>();
      holdout += f["properties"]["set"] == "holdout";
    }
  }
  EXPECT_EQ(kinds["control_point"], 2);
  EXPECT_EQ(kinds["target_before"], 160);
  EXPECT_EQ(kinds["target_after"], 160);
  EXPECT_EQ(holdout, 40);
  EXPECT_LT(after_m, before_m);
}

TEST(CalibrateEndToEnd, ARowLoggedTwiceIsRefusedNamingBothLines) {
  TempDir dir;
  std::string text = ReadFile(kMeasurements);
  const std::size_t second_row = text.find('\n', text.find('\n') + 1) + 1;  // line 3
  const std::size_t third_row = text.find('\n', second_row) + 1;
  text.insert(third_row, text.substr(second_row, third_row - second_row));  // line 4 = line 3
  const std::string m = dir.Write("m.csv", text);
  const auto r = RunEocal({"calibrate", "--measurements", m, "--control-points", kControlPoints,
                           "-o", dir / "cal.yaml"});
  EXPECT_THAT(r, testing::RefusedAsBadInput(m + ":4: repeats line 3"));
}

TEST(CalibrateEndToEnd, UnknownTargetsCanBeIgnoredAndAreCountedAndSilentPointsWarned) {
  TempDir dir;
  std::string text = ReadFile(kMeasurements);
  const std::size_t first_row = text.find('\n') + 1;
  text.replace(first_row, 2, "P9");  // the first sighting now names an unknown point
  const std::string m = dir.Write("m.csv", text);
  const std::string g = dir.Write(
      "g.csv", ReadFile(kControlPoints) + "P5,44.96,124.59,150,0.2\n");  // sighted by nobody
  auto r = RunEocal({"calibrate", "--measurements", m, "--control-points", g, "-o", dir / "cal.yaml"});
  EXPECT_THAT(r, testing::RefusedAsBadInput("P9 (1 row, first line 2)"));
  r = RunEocal({"calibrate", "--measurements", m, "--control-points", g, "--ignore-unknown-targets",
                "-o", dir / "cal.yaml"});
  ASSERT_THAT(r, testing::Succeeded());
  const io::CalibrationFile cal = io::ReadCalibrationFile(dir / "cal.yaml");
  EXPECT_THAT(cal.warnings, ::testing::Contains(HasSubstr("1 sightings of targets with no control point were ignored: P9")));
  EXPECT_THAT(cal.warnings, ::testing::Contains(HasSubstr("control point P5 has no sightings")));
}

// The advice the refusal gives works in validate and report too: the flag
// skips the unknown target's sightings and a note counts them.
TEST(CalibrateEndToEnd, ValidateAndReportTakeTheIgnoreUnknownTargetsTheirRefusalAdvises) {
  TempDir dir;
  std::string text = ReadFile(kMeasurements);
  const std::size_t first_row = text.find('\n') + 1;
  text.replace(first_row, 2, "P9");
  const std::string m = dir.Write("m.csv", text);
  ASSERT_THAT(RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints, "-o",
                        dir / "cal.yaml"}),
              testing::Succeeded());
  const std::vector<std::vector<std::string>> commands = {
      {"validate", "--measurements", m, "--control-points", kControlPoints, "--calibration", dir / "cal.yaml"},
      {"report", "--measurements", m, "--control-points", kControlPoints, "--calibration", dir / "cal.yaml", "-o",
       dir / "r.html"}};
  for (std::vector<std::string> command : commands) {
    const auto refused = RunEocal(command);
    EXPECT_THAT(refused, testing::RefusedAsBadInput("P9 (1 row, first line 2); add them to the control points, or "
                                                    "pass --ignore-unknown-targets"))
        << command[0];
    command.push_back("--ignore-unknown-targets");
    const auto r = RunEocal(command);
    ASSERT_THAT(r, testing::Succeeded()) << command[0];
    EXPECT_THAT(r.out, HasSubstr("note: 1 sightings name a target with no control point in " + kControlPoints +
                                 " and are not used (--ignore-unknown-targets): P9 (1 row, first line 2)"))
        << command[0];
  }
  // A flight with no held-out route and no tie target: its plan view has no
  // legend entry for either (issue 25: empty legend entries).
  const std::string page = ReadFile(dir / "r.html");
  EXPECT_THAT(page, HasSubstr(">aircraft, solve routes<"));
  EXPECT_THAT(page, Not(HasSubstr(">aircraft, held-out routes<")));
  EXPECT_THAT(page, Not(HasSubstr(">tie targets<")));
}

TEST(CalibrateEndToEnd, AFailedNonlinearSolveIsExitOneAndWritesTheSoundLinearEstimateOnlyOnRequest) {
  // Noise on the range alone: each sighting's error covariance has rank 1,
  // so no residual can be whitened and the nonlinear solve cannot run; the
  // paper's unweighted linear estimate can.
  TempDir dir;
  const std::string noise = dir.Write(
      "noise.yaml",
      "format: eocal-noise/1\n"
      "noise: {lat_deg: 0, lon_deg: 0, height_m: 0, roll_deg: 0, pitch_deg: 0, yaw_deg: 0,\n"
      "        gimbal_azimuth_deg: 0, gimbal_pitch_deg: 0, range_m: 5}\n");
  const std::string m = dir.Write("m.csv", ReadFile(kMeasurements));
  const std::string g = dir.Write("g.csv", "id,lat_deg,lon_deg,height_m\nP1,44.9517639,124.5797389,155\n"
                                           "P3,44.9523944,124.5809611,155\n");
  const std::vector<std::string> args = {"calibrate", "--measurements", m, "--control-points", g, "--noise", noise,
                                         "-o", dir / "cal.yaml"};
  const auto r = RunEocal(args);
  EXPECT_THAT(r, testing::ExitedWith(1));
  EXPECT_EQ(r.out.rfind("verdict: failed\n  cause: the nonlinear estimate failed: the noise model leaves", 0), 0u)
      << r.out.substr(0, 300);
  EXPECT_THAT(r.err, HasSubstr("eocal: calibration failed: the nonlinear estimate failed"));
  EXPECT_FALSE(std::filesystem::exists(dir / "cal.yaml"));
  // What to do is in the inputs: no command would fix them.
  EXPECT_THAT(r.out, HasSubstr("  next: fix what the failure names and calibrate again"));
  EXPECT_EQ(testing::AdviceCommandIn(r.out), "");

  // Written on request: the linear estimate, its status and why.
  std::vector<std::string> write = args;
  write.push_back("--write-failed");
  ASSERT_THAT(RunEocal(write), testing::ExitedWith(1));
  const io::CalibrationFile cal = io::ReadCalibrationFile(dir / "cal.yaml");
  EXPECT_EQ(cal.method, "linear");
  EXPECT_EQ(cal.status, "failed");
  EXPECT_THAT(cal.status_cause, HasSubstr("the nonlinear estimate failed"));
  EXPECT_TRUE(cal.values.allFinite());
  EXPECT_THAT(cal.warnings, ::testing::Contains(HasSubstr("the nonlinear estimate failed")));
  EXPECT_EQ(ReadFile(dir / "cal.yaml").find("nan"), std::string::npos);
}

// Case 7 of the verdicts: five sightings. Before: exit 0 and "pos_yaw +
// gimbal_azimuth = 1.1255 +/- 2.0638 deg is well determined". Now the
// default prior sets every std, which the verdict calls a failure, and no
// combination with a 1-sigma of degrees is called determined.
TEST(CalibrateEndToEnd, FiveSightingsDetermineNothingAndTheVerdictSaysSo) {
  TempDir dir;
  std::string five = ReadFile(kMeasurements);
  std::size_t end = 0;
  for (int line = 0; line < 6; ++line) end = five.find('\n', end) + 1;
  const std::string m = dir.Write("m5.csv", five.substr(0, end));
  const auto r = RunEocal({"calibrate", "--measurements", m, "--control-points", kControlPoints, "-o", dir / "c.yaml"});
  EXPECT_THAT(r, testing::ExitedWith(1));
  EXPECT_THAT(r.out, ::testing::StartsWith("verdict: failed\n  cause: the flight does not measure pos_yaw"));
  EXPECT_THAT(r.out, Not(HasSubstr("well determined")));
  EXPECT_THAT(r.out, HasSubstr("not determined either"));
  EXPECT_FALSE(std::filesystem::exists(dir / "c.yaml"));
}

// Case 7 of the verdicts: one heading. Before: no advice on what to fly,
// although plan on the same geometry says a second heading at right
// angles. Now the verdict's next step is plan's.
TEST(CalibrateEndToEnd, OneHeadingIsAdvisedTheSecondHeadingPlanWouldAdvise) {
  TempDir dir;
  const std::string m = dir.Write("l1.csv", RowsOfRoute(kMeasurements, "L1"));
  const auto r = RunEocal({"calibrate", "--measurements", m, "--control-points", kControlPoints, "-o", dir / "c.yaml"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, ::testing::StartsWith("verdict: calibrated with warnings\n  cause: the flight does not separate"));
  const std::size_t next = r.out.find("\n  next: ");
  ASSERT_NE(next, std::string::npos);
  EXPECT_THAT(r.out.substr(next, r.out.find('\n', next + 1) - next), HasSubstr("fly a second heading at right angles"));
  const YAML::Node file = YAML::LoadFile(dir / "c.yaml");
  EXPECT_EQ(file["status"].as<std::string>(), "calibrated with warnings");
  EXPECT_THAT(file["verdict"]["next"].as<std::string>(), HasSubstr("fly a second heading at right angles"));
}

// A format 1 calibration (no inputs, options or variance factor beside the
// contract's keys) validates as before: it once threw "invalid node" on the
// keys validate reads to recognise its solve routes. The table keeps the
// contract's longitude and latitude in degrees beside the metres.
TEST(CalibrateEndToEnd, ValidateReadsAFormatOneCalibrationAndPrintsTheContractsColumns) {
  const auto v = RunEocal({"validate", "--measurements", kMeasurements, "--control-points", kControlPoints,
                           "--calibration", kExamples + "/calibration_truth.yaml"});
  ASSERT_THAT(v, testing::Succeeded());
  EXPECT_THAT(v.out, ::testing::StartsWith("verdict: the calibration fits this flight"));
  EXPECT_THAT(v.out, HasSubstr("lon (deg)"));
  EXPECT_THAT(v.out, HasSubstr("lat (deg)"));
  EXPECT_THAT(v.out, HasSubstr("(160 sightings)"));
}

TEST(CalibrateEndToEnd, TheBundledTable1NoiseFileIsTheDefault) {
  TempDir dir;
  ASSERT_THAT(RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points",
                      kControlPoints, "-o", dir / "a.yaml"}), testing::Succeeded());
  ASSERT_THAT(RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points",
                      kControlPoints, "--noise",
                      eocal::testing::ExamplePath("noise_table1.yaml"), "-o",
                      dir / "b.yaml"}), testing::Succeeded());
  const io::CalibrationFile a = io::ReadCalibrationFile(dir / "a.yaml");
  const io::CalibrationFile b = io::ReadCalibrationFile(dir / "b.yaml");
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(*a.std, *b.std);
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

TEST(CalibrateEndToEnd, TheSameInputsGiveTheSameFileByteForByte) {
  // The example flight's two control points are surveyed (sigma_m 0.2 m),
  // so the bundle adjusts both: Ceres' Schur elimination, threaded, would
  // add their rows in either order and the files would differ in the last
  // digits (seen before the bundle kept it to one thread).
  testing::TempDir dir;
  std::string first;
  for (int run = 0; run < 4; ++run) {
    const auto r = testing::RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points",
                                      kControlPoints, "--threads", "2", "-o", dir / "c.yaml"});
    ASSERT_THAT(r, testing::Succeeded());
    const std::string file = testing::ReadFile(dir / "c.yaml");
    if (run == 0) first = file;
    EXPECT_EQ(file, first) << "run " << run;
  }
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

// The example flight with its rows reversed (so the held-out L4 comes
// first and every route's time runs backwards), and the range of four
// solve-set rows shortened by 400 m: a nearer return the robust solve must
// name by its line in this file.
TEST(CalibrateEndToEnd, AFileInAnyOrderCalibratesAsTheSortedOneAndNamesItsOwnOutlierLines) {
  TempDir dir;
  std::vector<std::string> rows;
  std::string header;
  {
    std::ifstream in(kMeasurements);
    std::getline(in, header);
    for (std::string line; std::getline(in, line);) rows.push_back(line);
  }
  ASSERT_EQ(rows.size(), 160u);
  const std::vector<std::string> reversed(rows.rbegin(), rows.rend());
  // Lines (from 1, header 1) of the rows to corrupt in each file: rows 10,
  // 50, 70 and 100 of the original are on L1-L3.
  auto shorten = [](std::string row) {
    const std::size_t comma = row.rfind(',');
    const double range = std::stod(row.substr(comma + 1));
    row.resize(comma + 1);
    return row.append(std::to_string(range - 400));
  };
  std::vector<std::string> sorted_rows = rows, reversed_rows = reversed;
  std::set<std::size_t> sorted_lines, reversed_lines;
  for (const std::size_t k : {10u, 50u, 70u, 100u}) {
    sorted_rows[k] = shorten(sorted_rows[k]);
    sorted_lines.insert(k + 2);
    reversed_rows[159 - k] = shorten(reversed_rows[159 - k]);
    reversed_lines.insert(159 - k + 2);
  }
  auto write = [&](const std::string& name, const std::vector<std::string>& body) {
    std::string text = header;
    text.push_back('\n');
    for (const std::string& r : body) text.append(r).push_back('\n');
    return dir.Write(name, text);
  };
  const std::string a = write("sorted.csv", sorted_rows), b = write("reversed.csv", reversed_rows);
  for (const auto& [input, output] : {std::pair{a, dir / "a.yaml"}, std::pair{b, dir / "b.yaml"}}) {
    const auto r = RunEocal({"calibrate", "--measurements", input, "--control-points", kControlPoints,
                             "--holdout-routes", "L4", "-o", output});
    ASSERT_THAT(r, testing::Succeeded());
  }
  const io::CalibrationFile ca = io::ReadCalibrationFile(dir / "a.yaml"), cb = io::ReadCalibrationFile(dir / "b.yaml");
  for (const geo::Term t : geo::kPaperAngles) {
    // The same sightings: the same estimate, to the solver's tolerance.
    EXPECT_NEAR(geo::At(ca.values, t), geo::At(cb.values, t), 1e-9) << geo::KeyOf(t);
  }
  auto lines_of = [](const io::CalibrationFile& c) {
    std::set<std::size_t> lines;
    for (const io::CalibrationOutlier& o : c.outliers) lines.insert(o.line);
    return lines;
  };
  EXPECT_EQ(lines_of(ca), sorted_lines);
  EXPECT_EQ(lines_of(cb), reversed_lines);
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

// --estimate-noise on the example's 10 Hz flight simulated with the
// gimbal's sigma twice the noise file's: the file records the factor, within
// a few of its std of 2 (the Monte Carlo test, tests/calib/
// noise_components_test.cc, shows the std is the spread), solves with the
// estimated noise and says so; without the flag nothing is estimated.
TEST(CalibrateEstimateNoise, TheGimbalsTwiceTooSmallSigmaIsFoundRecordedAndSolvedWith) {
  TempDir dir;
  std::string scenario = ReadFile(eocal::testing::ExamplePath("correlated_flight.yaml"));
  const std::string given = "gimbal_azimuth_deg: 0.003, gimbal_pitch_deg: 0.003";
  ASSERT_NE(scenario.find(given), std::string::npos);
  scenario.replace(scenario.find(given), given.size(), "gimbal_azimuth_deg: 0.006, gimbal_pitch_deg: 0.006");
  std::ofstream(dir / "flight.yaml") << scenario;
  ASSERT_THAT(RunEocal({"simulate", dir / "flight.yaml", "-o", dir / "f"}), testing::Succeeded());
  const std::vector<std::string> inputs = {"calibrate", "--measurements", dir / "f/measurements.csv",
                                           "--control-points", dir / "f/control_points.csv", "--holdout-routes",
                                           "V1,V2", "--noise", eocal::testing::ExamplePath("correlated_noise.yaml")};
  std::vector<std::string> estimate = inputs, plain = inputs;
  for (const std::string& a : {std::string("--estimate-noise"), std::string("-o"), dir / "e.yaml"}) estimate.push_back(a);
  for (const std::string& a : {std::string("-o"), dir / "p.yaml"}) plain.push_back(a);
  const auto e = RunEocal(estimate);
  ASSERT_THAT(e, testing::Succeeded());
  EXPECT_THAT(e.out, HasSubstr("--estimate-noise (restricted maximum likelihood"));
  EXPECT_THAT(e.out, HasSubstr("the noise was estimated from the flight"));
  const YAML::Node file = YAML::LoadFile(dir / "e.yaml");
  const YAML::Node gimbal = file["noise_estimated"]["estimate"]["groups"]["gimbal"];
  ASSERT_TRUE(gimbal) << ReadFile(dir / "e.yaml");
  EXPECT_TRUE(gimbal["determined"].as<bool>());
  const double factor = gimbal["sigma_factor"].as<double>(), std = gimbal["sigma_factor_std"].as<double>();
  EXPECT_GT(std, 0);
  EXPECT_LT(std, 0.1);
  EXPECT_NEAR(factor, 2.0, 4 * std);
  // The noise solved with is the estimate; the file's own is kept beside it.
  EXPECT_NEAR(file["noise"]["gimbal_azimuth_deg"].as<double>(), 0.003 * factor, 1e-9);
  EXPECT_DOUBLE_EQ(file["noise_estimated"]["estimate"]["noise_given"]["gimbal_azimuth_deg"].as<double>(), 0.003);
  EXPECT_NEAR(file["noise_estimated"]["noise"]["gimbal_azimuth_deg"].as<double>(), 0.003 * factor, 1e-9);
  // The file serves as --noise: solved with it, the estimate holds (the
  // next estimate's factors are all 1 within their std).
  std::vector<std::string> again = inputs;
  again[again.size() - 1] = dir / "e.yaml";
  for (const std::string& a : {std::string("--estimate-noise"), std::string("-o"), dir / "e2.yaml"}) again.push_back(a);
  ASSERT_THAT(RunEocal(again), testing::Succeeded());
  const YAML::Node second = YAML::LoadFile(dir / "e2.yaml")["noise_estimated"]["estimate"]["groups"]["gimbal"];
  EXPECT_NEAR(second["sigma_factor"].as<double>(), 1.0, 3 * second["sigma_factor_std"].as<double>());
  const auto p = RunEocal(plain);
  ASSERT_THAT(p, testing::Succeeded());
  EXPECT_FALSE(YAML::LoadFile(dir / "p.yaml")["noise_estimated"]);
  // Under the estimate the residuals are the size the noise says (the
  // variance factor 1 within 5 of its std, sqrt(2 / ~6,000)); under the
  // file's they are far larger.
  EXPECT_NEAR(file["variance_factor"].as<double>(), 1.0, 0.1);
  EXPECT_GT(YAML::LoadFile(dir / "p.yaml")["variance_factor"].as<double>(), 1.5);
}

}  // namespace
}  // namespace eocal
