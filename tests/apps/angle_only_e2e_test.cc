// Sightings without a range through the files (docs/formats.md): a flight
// simulated with the laser off on half its sightings (laser_off_fraction)
// or on all (angle_only_routes), calibrated from its measurements file. The
// std it states must be the spread it has (Monte Carlo), and a flight
// without ranges can only know less.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <fstream>
#include <sstream>

#include "eocal/geo/sensor_model.h"
#include "eocal/geo/units.h"
#include "eocal/io/calibration_file.h"
#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/table1_truth.h"

namespace eocal {
namespace {

using testing::RunEocal;
using testing::TempDir;

const std::string kData = std::string(EOCAL_SOURCE_DIR) + "/tests/apps/data/";

// Today's instruments (examples/noise_modern.yaml).
const std::string kModernNoise = std::string(EOCAL_SOURCE_DIR) + "/examples/noise_modern.yaml";
constexpr const char* kModernNoiseBlock =
    "noise: { lat_deg: 2.7e-7, lon_deg: 3.8e-7, height_m: 0.05, roll_deg: 0.005, pitch_deg: 0.005,\n"
    "         yaw_deg: 0.008, gimbal_azimuth_deg: 0.003, gimbal_pitch_deg: 0.003, range_m: 0.5 }";

// klv_flight.yaml flown with today's instrument noise, `extra` added
// before its segments.
std::string Scenario(const TempDir& dir, const std::string& name, const std::string& extra) {
  std::ifstream in(kData + "klv_flight.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::size_t noise = s.find("noise:"), end = s.find("}", noise);
  s.replace(noise, end + 1 - noise, kModernNoiseBlock);
  s.replace(s.find("segments:"), 9, extra + "\nsegments:");
  return dir.Write(name, s);
}

struct Solved {
  double mahalanobis2 = 0;
  Eigen::VectorXd std;
};

Solved Calibrate(const TempDir& dir, const std::string& scenario, int seed) {
  const std::string out = dir / ("flight" + std::to_string(seed));
  EXPECT_THAT(RunEocal({"simulate", scenario, "-o", out, "--seed", std::to_string(seed)}), testing::Succeeded());
  EXPECT_THAT(RunEocal({"calibrate", "--measurements", out + "/measurements.csv", "--control-points",
                        out + "/control_points.csv", "--noise", kModernNoise, "-o", out + "/c.yaml"}),
              testing::Succeeded());
  const io::CalibrationFile c = io::ReadCalibrationFile(out + "/c.yaml");
  const Eigen::MatrixXd covariance = *c.Covariance();
  Eigen::VectorXd error(static_cast<Eigen::Index>(c.estimated.size()));
  const geo::SensorVector truth = testing::Table1Truth();
  for (std::size_t i = 0; i < c.estimated.size(); ++i) {
    error[static_cast<Eigen::Index>(i)] = geo::At(c.values, c.estimated[i]) - geo::At(truth, c.estimated[i]);
  }
  return {error.dot(covariance.ldlt().solve(error)), covariance.diagonal().cwiseSqrt()};
}

// 40 flights of today's instrument noise each with the laser off on half
// the sightings (at random) and on all: mean Mahalanobis^2 of the five angles 5 (the mean of 40
// chi-square 5 has sd 0.5: band 3 sd), and the flights without any range
// know no angle better, on average, than with half of them, within 0.1 %.
// (Over one control point the ranges tell the five angles almost nothing:
// the two flights' stds differ by 0.03-0.05 %, the angle-only one's the
// smaller, because the two kinds' residuals are whitened by propagations
// that are not nested exactly, the angle-only one across the line to the
// point, the ranged one in three dimensions; and flight by flight each
// std also moves with its own robust weights by a few tenths of a
// percent.)
TEST(AngleOnlyEndToEnd, HalfAndAllWithoutARangeClaimTheSpreadTheyHaveAndNoRangeKnowsLess) {
  TempDir dir;
  const std::string half = Scenario(dir, "half.yaml", "laser_off_fraction: 0.5");
  const std::string none = Scenario(dir, "none.yaml", "angle_only_routes: [N, S, E, W, OR, OL]");
  constexpr int kFlights = 40;
  double sum_half = 0, sum_none = 0;
  Eigen::VectorXd ratio = Eigen::VectorXd::Zero(5);
  for (int k = 0; k < kFlights; ++k) {
    const Solved h = Calibrate(dir, half, 3000 + k), n = Calibrate(dir, none, 3000 + k);
    ASSERT_EQ(h.std.size(), 5);
    ASSERT_EQ(n.std.size(), 5);
    sum_half += h.mahalanobis2;
    sum_none += n.mahalanobis2;
    ratio += n.std.cwiseQuotient(h.std) / kFlights;
  }
  EXPECT_NEAR(sum_half / kFlights, 5, 3 * std::sqrt(10.0 / kFlights));
  EXPECT_NEAR(sum_none / kFlights, 5, 3 * std::sqrt(10.0 / kFlights));
  for (int t = 0; t < 5; ++t) EXPECT_GE(ratio[t], 0.999) << "term " << t;
}

TEST(AngleOnlyEndToEnd, AnAngleOnlyRouteThatIsNoSegmentsIsRefusedNamingIt) {
  TempDir dir;
  const std::string bad = Scenario(dir, "bad.yaml", "angle_only_routes: [N, X]");
  EXPECT_THAT(RunEocal({"simulate", bad, "-o", dir / "out"}), testing::RefusedAsBadInput("'X' is no segment's route"));
}

}  // namespace
}  // namespace eocal
