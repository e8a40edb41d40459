// The terms beyond the paper's five angles (docs/geometry.md, the terms): every
// one is recovered from a flight that determines it, and the flights that
// do not determine a pair are warned about by the pair's keys.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "calib/synthetic.h"
#include "eocal/calib/pipeline/calibrate.h"

namespace eocal::calib {
namespace {

using geo::kRadPerDeg;
using geo::Term;

// A clockwise orbit of 3 km at `up_m` above the point, banked 25 deg at 60 m/s.
std::vector<geo::Sighting> Orbit(const geo::EnuFrame& frame, double up_m, int n = 120) {
  std::vector<geo::Sighting> poses;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n, heading = t / kRadPerDeg + 90;
    poses.push_back(testing::MovingPose(frame, 3000 * std::sin(t), 3000 * std::cos(t), up_m, 25, 2, heading, 60,
                                        heading, 0, 60 / 3000.0 / kRadPerDeg));
  }
  return poses;
}

void Append(std::vector<geo::Sighting>& to, const std::vector<geo::Sighting>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

class ExtendedTerms : public ::testing::Test {
 protected:
  Target cp_ = testing::PaperSimulationPoint();
  geo::EnuFrame frame_{cp_.position};
  geo::SensorVector truth_ = testing::EveryTermTruth();

  // Every term free but those named; the five angles start from the linear
  // estimate, the rest from zero.
  static CalibrateOptions Estimating(const std::vector<Term>& free, const geo::SightingNoise& noise) {
    CalibrateOptions o;
    o.method = Method::kNonlinear;
    o.noise = noise;
    o.sensor.free = ParameterLayout(free);
    return o;
  }
  static std::vector<Term> All() { return ParameterLayout::AllTerms().terms(); }
  static std::vector<Term> AnglesAnd(std::vector<Term> extra) {
    extra.insert(extra.end(), geo::kPaperAngles.begin(), geo::kPaperAngles.end());
    return extra;
  }
  // The truth of the terms in `free` only: the data hold nothing the solve
  // does not model.
  geo::SensorVector Only(const std::vector<Term>& free) const {
    return ParameterLayout(free).Scatter(ParameterLayout(free).Gather(truth_), geo::SensorVector::Zero());
  }
  CalibrationResult Solve(const std::vector<geo::Sighting>& poses, const std::vector<Term>& free, int seed) const {
    return Calibrate(testing::MakeProblem(cp_, poses, Only(free), testing::ModernNoise(), seed),
                     Estimating(free, testing::ModernNoise()));
  }
  // Whether some warning names every one of `keys`.
  static bool Warned(const CalibrationResult& r, const std::vector<std::string>& keys) {
    return std::any_of(r.warnings.begin(), r.warnings.end(), [&](const std::string& w) {
      return std::all_of(keys.begin(), keys.end(), [&](const std::string& k) { return w.find(k) != std::string::npos; });
    });
  }
};

TEST_F(ExtendedTerms, NoiseFreeSightingsRecoverEveryTermToANanounitFromAFlightThatDeterminesThemAll) {
  geo::SightingNoise none;
  none.sigma.setZero();
  const CalibrationProblem problem = testing::MakeProblem(cp_, testing::EveryTermPoses(frame_), truth_, none, 1);
  CalibrateOptions options = Estimating(All(), testing::ModernNoise());  // the whitening only
  options.nonlinear.loss = Loss::kNone;
  // Noise-free: run Gauss-Newton down to rounding, not to what a user sees.
  options.nonlinear.max_iterations = 100;
  options.nonlinear.function_tolerance = 1e-20;
  options.nonlinear.gradient_tolerance = 1e-20;
  options.nonlinear.parameter_tolerance = 1e-16;
  options.nonlinear.default_prior_sizes = 0;
  const CalibrationResult r = Calibrate(problem, options);
  ASSERT_TRUE(r.nonlinear.has_value()) << r.nonlinear_failure;
  EXPECT_TRUE(r.observability.weak_directions.empty()) << r.warnings.front();
  for (const geo::TermInfo& t : geo::kTerms) {
    const double error_in_file_units =
        (geo::At(r.nonlinear->values, t.term) - geo::At(truth_, t.term)) / t.internal_per_file_unit;
    // A nanounit of each, but for the range scale: 1e-9 ppm is 1e-15 of the
    // range, below what doubles resolve of a target 5 km from a platform
    // 6.4e6 m from the Earth's centre (1.4e-9 m, 3e-13 of the range, per
    // sighting; ~1e-14 over the flight's 500 sightings): 1e-8 ppm there.
    const double tolerance = t.term == Term::kRangeScale ? 1e-8 : 1e-9;
    EXPECT_LT(std::abs(error_in_file_units), tolerance) << t.key << " (" << t.unit << ")";
  }
}

TEST_F(ExtendedTerms, LeverArmXAndTimeOffsetAreConfoundedAtOneSpeedOnStraightLines) {
  // Body x is the direction of travel: l_x and v dt both move every target
  // along the track, by l_x and by v dt. A second speed tells them apart.
  std::vector<geo::Sighting> poses;
  for (int k = 0; k < 40; ++k) {
    const double along = -5000 + 250.0 * k;
    for (const double up : {2000.0, 3500.0}) {
      poses.push_back(testing::MovingPose(frame_, along, 2500, up, 0, 0, 90, 50, 90, 0, 0));
      poses.push_back(testing::MovingPose(frame_, -along, -2500, up, 0, 0, 270, 50, 270, 0, 0));
      poses.push_back(testing::MovingPose(frame_, 2500, -along, up, 0, 0, 180, 50, 180, 0, 0));
      poses.push_back(testing::MovingPose(frame_, -2500, along, up, 0, 0, 0, 50, 0, 0, 0));
    }
  }
  const std::vector<Term> free = AnglesAnd({Term::kLeverArmX, Term::kTimeOffset});
  const CalibrationResult r = Solve(poses, free, 3);
  EXPECT_TRUE(Warned(r, {"lever_arm_x_m", "time_offset_s"})) << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(r.observability.Confounds({Term::kLeverArmX, Term::kTimeOffset}));

  // Flown at 40 and 80 m/s instead, the pair is determined.
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double scale = i % 2 ? 0.8 : 1.6;
    poses[i].vel_north_mps *= scale, poses[i].vel_east_mps *= scale;
  }
  const CalibrationResult two_speeds = Solve(poses, free, 3);
  EXPECT_FALSE(two_speeds.observability.Confounds({Term::kLeverArmX, Term::kTimeOffset}));
  EXPECT_FALSE(Warned(two_speeds, {"lever_arm_x_m", "time_offset_s"})) << ::testing::PrintToString(two_speeds.warnings);
}

TEST_F(ExtendedTerms, RangeBiasAndRangeScaleAreConfoundedAtOneRange) {
  // An orbit at one radius and height keeps the range nearly constant: rho s
  // and b are the same displacement along the line of sight. Two heights
  // separate them.
  std::vector<geo::Sighting> poses = Orbit(frame_, 3000);
  const std::vector<Term> free = AnglesAnd({Term::kRangeBias, Term::kRangeScale});
  const CalibrationResult r = Solve(poses, free, 5);
  EXPECT_TRUE(Warned(r, {"range_bias_m", "range_scale_ppm"})) << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(r.observability.Confounds({Term::kRangeBias, Term::kRangeScale}));
  Append(poses, Orbit(frame_, 7000));
  // Still correlated (an offset and a slope over ranges of 4.2 and 7.6 km
  // correlate by -mean(r) / rms(r) = -0.96), but each is determined.
  const CalibrationResult two_heights = Solve(poses, free, 5);
  EXPECT_FALSE(two_heights.observability.Confounds({Term::kRangeBias, Term::kRangeScale}))
      << ::testing::PrintToString(two_heights.warnings);
}

TEST_F(ExtendedTerms, RangeBiasAndLeverArmZAreConfoundedLookingStraightDown) {
  // Straight down the line of sight is the body's z axis: l_z and b move the
  // target the same way. Oblique sightings separate them.
  std::vector<geo::Sighting> poses;
  for (int k = 0; k < 60; ++k) {
    const double along = -300 + 10.0 * k;  // overflying the point: gimbal pitch within 6 deg of nadir
    for (const double up : {2500.0, 3500.0}) {
      poses.push_back(testing::MovingPose(frame_, along, 100, up, 0, 0, 90, 50, 90, 0, 0));
      poses.push_back(testing::MovingPose(frame_, 100, along, up, 0, 0, 0, 50, 0, 0, 0));
    }
  }
  const std::vector<Term> free = {Term::kPosRoll, Term::kPosPitch, Term::kRangeBias, Term::kLeverArmZ};
  const CalibrationResult r = Solve(poses, free, 7);
  EXPECT_TRUE(Warned(r, {"range_bias_m", "lever_arm_z_m"})) << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(r.observability.Confounds({Term::kRangeBias, Term::kLeverArmZ}));
}

TEST_F(ExtendedTerms, PitchIndexAndGimbalPitchAreConfoundedWhenTheAzimuthSpansLittle) {
  // Inbound toward the point, nose on: the gimbal azimuth stays near 0,
  // where the encoder's pitch axis is the body's y axis, about which the
  // pitch installation error turns too. An orbit sweeps the azimuth.
  std::vector<geo::Sighting> poses;
  for (int k = 0; k < 40; ++k) {
    const double range = 9000 - 150.0 * k;
    poses.push_back(testing::MovingPose(frame_, 0, -range, 3000, 0, 1, 0, 50, 0, 0, 0));
    poses.push_back(testing::MovingPose(frame_, 0, range, 2500, 0, 1, 180, 50, 180, 0, 0));
    poses.push_back(testing::MovingPose(frame_, range, 0, 3000, 0, 1, 270, 50, 270, 0, 0));
    poses.push_back(testing::MovingPose(frame_, -range, 0, 2500, 0, 1, 90, 50, 90, 0, 0));
  }
  const std::vector<Term> free = AnglesAnd({Term::kGimbalPitchIndex});
  const CalibrationResult r = Solve(poses, free, 9);
  EXPECT_TRUE(Warned(r, {"gimbal_pitch_index", "gimbal_pitch "})) << ::testing::PrintToString(r.warnings);
  EXPECT_TRUE(r.observability.Confounds({Term::kGimbalPitchIndex, Term::kGimbalPitch}));
  Append(poses, Orbit(frame_, 3000));
  const CalibrationResult swept = Solve(poses, free, 9);
  EXPECT_FALSE(swept.observability.Confounds({Term::kGimbalPitchIndex, Term::kGimbalPitch}))
      << ::testing::PrintToString(swept.warnings);
}

}  // namespace
}  // namespace eocal::calib
