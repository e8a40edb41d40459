// eocal geolocate on the bundled example flight, end to end.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <fstream>
#include <map>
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

const std::string kExamples = eocal::testing::ExamplePath("flight");
const std::string kMeasurements = kExamples + "/measurements.csv";
const std::string kControlPoints = kExamples + "/control_points.csv";
const std::string kTruth = kExamples + "/calibration_truth.yaml";

// Mean of the east, north, up errors of one flight line's sightings, and the
// standard error of that mean (sample std / sqrt(n)), from the output.
struct ErrorStats {
  std::size_t n = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d standard_error = Eigen::Vector3d::Zero();
};

std::map<std::string, ErrorStats> ErrorsByRoute(const std::string& targets_csv) {
  io::CsvReader csv(targets_csv);
  const int id = csv.RequireColumn("route");
  const int e[3] = {csv.RequireColumn("error_east_m"), csv.RequireColumn("error_north_m"),
                    csv.RequireColumn("error_up_m")};
  std::map<std::string, std::vector<Eigen::Vector3d>> errors;
  while (csv.Next()) {
    errors[std::string(csv.field(id))].emplace_back(csv.Number(e[0]), csv.Number(e[1]),
                                                    csv.Number(e[2]));
  }
  std::map<std::string, ErrorStats> stats;
  for (const auto& [target, list] : errors) {
    ErrorStats& s = stats[target];
    s.n = list.size();
    for (const Eigen::Vector3d& v : list) s.mean += v / s.n;
    Eigen::Vector3d var = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& v : list) var += (v - s.mean).cwiseAbs2() / (s.n - 1);
    s.standard_error = (var / s.n).cwiseSqrt();
  }
  return stats;
}

TEST(GeolocateEndToEnd, WritesOneTargetPerSightingWithoutACalibration) {
  TempDir dir;
  const auto r = RunEocal({"geolocate", "--measurements", kMeasurements, "-o", dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("geolocated 160 sightings before correction"));
  EXPECT_THAT(r.out, HasSubstr(dir / "t.csv"));
  io::CsvReader in(kMeasurements), out(dir / "t.csv");
  EXPECT_EQ(out.header_text(), in.header_text() + ",target_lat_deg,target_lon_deg,target_height_m");
  while (in.Next()) {
    ASSERT_TRUE(out.Next());
    EXPECT_THAT(std::string(out.row_text()),
                ::testing::StartsWith(std::string(in.row_text()) + ","));
  }
  EXPECT_FALSE(out.Next());
}

TEST(GeolocateEndToEnd, TheTrueCalibrationRemovesTheBiasThatIsThereWithoutIt) {
  // The example was made with known installation errors and the paper's
  // noise. The errors bias each flight line's mean error one way (lines on
  // opposite sides of a point the opposite way, so it shows per line, not
  // per point). Test it as a chi-square: the sum over lines and axes of
  // (mean / standard error)^2 has 12 degrees of freedom when only noise is
  // left; its 99.9 % point is 32.91.
  constexpr double kChiSquare999For12Dof = 32.91;
  TempDir dir;
  const auto before = RunEocal({"geolocate", "--measurements", kMeasurements, "--control-points",
                                kControlPoints, "-o", dir / "before.csv"});
  ASSERT_THAT(before, testing::Succeeded());
  const auto after = RunEocal({"geolocate", "--measurements", kMeasurements, "--control-points",
                               kControlPoints, "--calibration", kTruth, "-o", dir / "after.csv"});
  ASSERT_THAT(after, testing::Succeeded());
  EXPECT_THAT(after.out, HasSubstr("160 sightings have error columns"));

  auto chi_square = [](const std::map<std::string, ErrorStats>& stats) {
    double sum = 0;
    for (const auto& [route, s] : stats) {
      EXPECT_EQ(s.n, 40u) << route;
      sum += s.mean.cwiseQuotient(s.standard_error).squaredNorm();
    }
    return sum;
  };
  const auto stats_after = ErrorsByRoute(dir / "after.csv");
  ASSERT_EQ(stats_after.size(), 4u);
  EXPECT_LT(chi_square(stats_after), kChiSquare999For12Dof) << "bias left after correction";
  EXPECT_GT(chi_square(ErrorsByRoute(dir / "before.csv")), 3 * kChiSquare999For12Dof)
      << "the uncorrected example should be plainly biased";
}

TEST(GeolocateEndToEnd, LeverArmFlagShiftsEveryTarget) {
  TempDir dir;
  ASSERT_THAT(RunEocal({"geolocate", "--measurements", kMeasurements, "--control-points",
                      kControlPoints, "-o", dir / "a.csv"}), testing::Succeeded());
  ASSERT_THAT(RunEocal({"geolocate", "--measurements", kMeasurements, "--control-points",
                      kControlPoints, "--lever-arm-m", "0,0,-10", "-o", dir / "b.csv"}), testing::Succeeded());
  // 10 m up the body z axis (up, for a nearly level aircraft): the error's up
  // component grows by about 10 m.
  const auto a = ErrorsByRoute(dir / "a.csv"), b = ErrorsByRoute(dir / "b.csv");
  for (const auto& [target, s] : a) EXPECT_NEAR(b.at(target).mean.z() - s.mean.z(), 10.0, 0.1);
}

TEST(GeolocateEndToEnd, UnknownTargetIdsAreReportedNotDropped) {
  TempDir dir;
  const std::string cp =
      dir.Write("g.csv", "id,lat_deg,lon_deg,height_m\nP1,44.9517639,124.5797389,155\n");
  const auto r = RunEocal(
      {"geolocate", "--measurements", kMeasurements, "--control-points", cp, "-o", dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("80 sightings have error columns"));
  EXPECT_THAT(r.out, HasSubstr("warning: 80 sightings name a target_id not in"));
}

TEST(GeolocateEndToEnd, GeoJsonHasOnePointPerSightingWithItsError) {
  TempDir dir;
  const auto r = RunEocal({"geolocate", "--measurements", kMeasurements, "--control-points",
                           kControlPoints, "-o", dir / "t.csv", "--geojson", dir / "t.geojson"});
  ASSERT_THAT(r, testing::Succeeded());
  const nlohmann::json map = nlohmann::json::parse(testing::ReadFile(dir / "t.geojson"));
  EXPECT_EQ(map["type"], "FeatureCollection");
  ASSERT_EQ(map["features"].size(), 160u);
  io::CsvReader csv(dir / "t.csv");
  const int e = csv.RequireColumn("error_east_m"), n = csv.RequireColumn("error_north_m"),
            u = csv.RequireColumn("error_up_m"), lat = csv.RequireColumn("target_lat_deg"),
            lon = csv.RequireColumn("target_lon_deg");
  for (const nlohmann::json& f : map["features"]) {
    ASSERT_TRUE(csv.Next());
    EXPECT_EQ(f["type"], "Feature");
    EXPECT_EQ(f["geometry"]["type"], "Point");
    // RFC 7946: longitude, latitude, height.
    EXPECT_DOUBLE_EQ(f["geometry"]["coordinates"][0].get<double>(), csv.Number(lon));
    EXPECT_DOUBLE_EQ(f["geometry"]["coordinates"][1].get<double>(), csv.Number(lat));
    EXPECT_EQ(f["properties"]["row"].get<std::size_t>(), csv.line_number());
    const double error =
        std::sqrt(csv.Number(e) * csv.Number(e) + csv.Number(n) * csv.Number(n) + csv.Number(u) * csv.Number(u));
    EXPECT_NEAR(f["properties"]["error_m"].get<double>(), error, 1e-9 * (1 + error));
    EXPECT_TRUE(f["properties"].contains("route"));
  }
}

TEST(GeolocateEndToEnd, GeoJsonOverTheInputIsRefused) {
  TempDir dir;
  const std::string copy = dir.Write("m.csv", testing::ReadFile(kMeasurements));
  const auto r = RunEocal({"geolocate", "--measurements", copy, "-o", dir / "t.csv", "--geojson", copy});
  EXPECT_THAT(r, testing::ExitedWith(2));
  EXPECT_EQ(testing::ReadFile(copy), testing::ReadFile(kMeasurements));
}

TEST(GeolocateEndToEnd, UncertaintyColumnsFollowTheTargetAndNinetyPercentOfTargetsFallWithinCe90AndLe90) {
  // The example flight (Table 1 noise) with its true calibration: the error
  // of each sighting is its noise, whose CE90 and LE90 hold 90 % of them.
  // 160 sightings: the binomial standard error is 2.4 %, the band 3.5 of it.
  TempDir dir;
  const auto r = RunEocal({"geolocate", "--measurements", kMeasurements, "--calibration", kTruth, "--control-points",
                           kControlPoints, "--uncertainty", "-o", dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("the input noise (the paper's Table 1) alone (no calibration covariance)"));
  io::CsvReader csv(dir / "t.csv");
  const int height = csv.RequireColumn("target_height_m");
  const int se = csv.RequireColumn("sigma_east_m"), sn = csv.RequireColumn("sigma_north_m"),
            su = csv.RequireColumn("sigma_up_m"), ce = csv.RequireColumn("ce90_m"), le = csv.RequireColumn("le90_m");
  const int ee = csv.RequireColumn("error_east_m"), en = csv.RequireColumn("error_north_m"),
            eu = csv.RequireColumn("error_up_m");
  EXPECT_EQ(se, height + 1);  // right after the target columns, before the errors
  EXPECT_EQ(ee, le + 1);
  int rows = 0, within_ce90 = 0, within_le90 = 0;
  while (csv.Next()) {
    ++rows;
    const double major = std::max(csv.Number(se), csv.Number(sn));
    // Between the line's and the circle's radius of the larger sigma.
    EXPECT_GE(csv.Number(ce), 1.6448 * major);
    EXPECT_LE(csv.Number(ce), 2.1460 * major);
    EXPECT_NEAR(csv.Number(le), 1.6448536269514722 * csv.Number(su), 1e-12 * csv.Number(le));
    within_ce90 += std::hypot(csv.Number(ee), csv.Number(en)) <= csv.Number(ce);
    within_le90 += std::abs(csv.Number(eu)) <= csv.Number(le);
  }
  ASSERT_EQ(rows, 160);
  EXPECT_NEAR(within_ce90 / 160.0, 0.90, 3.5 * std::sqrt(0.09 / 160));
  EXPECT_NEAR(within_le90 / 160.0, 0.90, 3.5 * std::sqrt(0.09 / 160));
}

TEST(GeolocateEndToEnd, EachRowsOwnSigmaColumnsReplaceTheNoisesInItsUncertainty) {
  // The example rows with a POS position 20 m (1-sigma, each axis) in the
  // sigma columns: every row's CE90 is at least the line's radius of it
  // (1.6448 x 20 m) and its LE90 of the up sigma at least 1.6448 x 20 m;
  // without the columns, the Table 1 noise's, far smaller.
  TempDir dir;
  io::CsvReader in(kMeasurements);
  std::ofstream out(dir / "m.csv");
  out << in.header_text() << ",sigma_north_m,sigma_east_m,sigma_down_m,sigma_roll_deg,sigma_pitch_deg,sigma_yaw_deg\n";
  while (in.Next()) out << in.row_text() << ",20,20,20,0.02,0.02,0.05\n";
  out.close();
  for (const auto& [measurements, result] : {std::pair{dir / "m.csv", "with.csv"}, std::pair{kMeasurements, "plain.csv"}}) {
    const auto r = RunEocal({"geolocate", "--measurements", measurements, "--calibration", kTruth, "--uncertainty",
                             "-o", dir / result});
    ASSERT_THAT(r, testing::Succeeded());
    if (measurements != kMeasurements) {
      EXPECT_THAT(r.out, HasSubstr("each row's own sigma columns (sigma_*) replace"));
    }
  }
  io::CsvReader with(dir / "with.csv"), plain(dir / "plain.csv");
  const int ce = with.RequireColumn("ce90_m"), le = with.RequireColumn("le90_m");
  EXPECT_GE(with.RequireColumn("target_sigma_east_m"), 0);  // the input's sigma_east_m is the POS's
  int rows = 0;
  while (with.Next() && plain.Next()) {
    ++rows;
    EXPECT_GE(with.Number(ce), 1.6448 * 20);
    EXPECT_GE(with.Number(le), 1.6448 * 20);
    EXPECT_GT(with.Number(ce), 1.5 * plain.Number(plain.RequireColumn("ce90_m")));
  }
  EXPECT_EQ(rows, 160);
}

TEST(GeolocateEndToEnd, ACalibrationsCovarianceAddsToEveryTargetsUncertainty) {
  TempDir dir;
  ASSERT_THAT(RunEocal({"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints, "-o",
                      dir / "c.yaml"}), testing::Succeeded());
  for (const auto& [calibration, out] : {std::pair{kTruth, "truth.csv"}, std::pair{dir / "c.yaml", "cal.csv"}}) {
    const auto r = RunEocal({"geolocate", "--measurements", kMeasurements, "--calibration", calibration,
                             "--uncertainty", "-o", dir / out});
    ASSERT_THAT(r, testing::Succeeded());
  }
  io::CsvReader a(dir / "truth.csv"), b(dir / "cal.csv");
  const int ce_a = a.RequireColumn("ce90_m"), ce_b = b.RequireColumn("ce90_m");
  int larger = 0;
  while (a.Next() && b.Next()) {
    EXPECT_GE(b.Number(ce_b), a.Number(ce_a) * (1 - 1e-6));
    larger += b.Number(ce_b) > a.Number(ce_a) * 1.001;
  }
  EXPECT_EQ(larger, 160);
  // The target columns are the same, to the byte, with and without
  // --uncertainty (which computes the target with its covariance).
  ASSERT_THAT(RunEocal({"geolocate", "--measurements", kMeasurements, "--calibration", dir / "c.yaml", "-o",
                      dir / "plain.csv"}), testing::Succeeded());
  io::CsvReader plain(dir / "plain.csv"), with(dir / "cal.csv");
  const int lat = plain.RequireColumn("target_lat_deg");
  ASSERT_EQ(with.RequireColumn("target_lat_deg"), lat);
  int rows = 0;
  while (plain.Next() && with.Next()) {
    ++rows;
    for (int k = lat; k < lat + 3; ++k) ASSERT_EQ(plain.field(k), with.field(k)) << "row " << rows;
  }
  EXPECT_EQ(rows, 160);
  // --noise without --uncertainty is a mistake, said so.
  const auto bad = RunEocal({"geolocate", "--measurements", kMeasurements, "--noise",
                             eocal::testing::ExamplePath("noise_modern.yaml"), "-o", dir / "x.csv"});
  EXPECT_THAT(bad, testing::RefusedAsBadInput("--noise is the input noise of --uncertainty"));
}

}  // namespace
}  // namespace eocal
