// Tie targets: unsurveyed features solved for with the calibration. The
// scenario is examples/tie_targets.yaml (one control point, twelve tie
// targets each orbited once, T13 seen from one short line), at today's
// noise, where nothing hides a wrong covariance.
#include "eocal/calib/pipeline/tie_targets.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "calib/synthetic.h"
#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/simulate/flight_simulation.h"
#include "eocal/calib/simulate/monte_carlo.h"
#include "eocal/calib/pipeline/term_selection.h"
#include "eocal/io/scenario_file.h"
#include "testing/examples.h"

namespace eocal::calib {
namespace {

const std::string kExamples = eocal::testing::ExamplePath("");

const geo::Scenario& TieScenario() {
  static const geo::Scenario* scenario = new geo::Scenario(io::ReadScenarioFile(kExamples + "tie_targets.yaml"));
  return *scenario;
}

const SimulatedFlight& TieFlight() {
  static const SimulatedFlight* flight = new SimulatedFlight(FlyScenario(TieScenario(), TieScenario().seed));
  return *flight;
}

CalibrateOptions TieOptions() {
  CalibrateOptions options;
  options.noise = TieScenario().noise;
  options.holdout_routes = {"V1"};
  options.check_model = false;
  return options;
}

// The index of the target named `id`.
int TargetNamed(const CalibrationProblem& problem, const std::string& id) {
  for (std::size_t p = 0; p < problem.targets.size(); ++p) {
    if (problem.targets[p].id == id) return static_cast<int>(p);
  }
  return -1;
}

TEST(PlaceTieTargets, AnOrbitedTargetIsPlacedNearTheTruthAndOneSeenAlongOneLineIsLeftOutSayingWhy) {
  const SimulatedFlight& flight = TieFlight();
  std::vector<std::size_t> all(flight.problem.observations.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const std::vector<TiePlacement> ties = PlaceTieTargets(flight.problem, all, TieScenario().truth);
  ASSERT_EQ(ties.size(), 13u);
  for (const TiePlacement& t : ties) {
    const Target& truth = flight.problem.targets[t.target];
    const double miss = geo::EnuFrame(truth.position).EnuFromEcef(geo::EcefFromGeodetic(t.position)).norm();
    if (truth.id == "T13") {
      // Three sightings from a 300 m line 4.5 km away: a few degrees apart.
      EXPECT_LT(t.spread_deg, 20);
      EXPECT_NE(t.left_out.find("within"), std::string::npos) << t.left_out;
      continue;
    }
    EXPECT_TRUE(t.left_out.empty()) << truth.id << ": " << t.left_out;
    EXPECT_EQ(t.sightings, 24u);
    // An orbit sees it from every side: the spread is the cone's full angle.
    EXPECT_GT(t.spread_deg, 60) << truth.id;
    // With the true terms (noise free flight) the mean is the truth.
    EXPECT_LT(miss, 1e-3) << truth.id;
  }
}

TEST(PlaceTieTargets, ATargetSeenFromOnePoseIsLeftOutSayingSo) {
  CalibrationProblem problem = TieFlight().problem;
  const int t01 = TargetNamed(problem, "T01");
  std::vector<std::size_t> set;
  for (std::size_t i = 0; i < problem.observations.size(); ++i) {
    // One sighting of T01 stays in the set.
    if (problem.observations[i].target != t01 || std::find_if(set.begin(), set.end(), [&](std::size_t j) {
          return problem.observations[j].target == t01;
        }) == set.end()) {
      set.push_back(i);
    }
  }
  const std::vector<TiePlacement> ties = PlaceTieTargets(problem, set, geo::SensorVector::Zero());
  const auto it = std::find_if(ties.begin(), ties.end(), [&](const TiePlacement& t) { return t.target == t01; });
  ASSERT_NE(it, ties.end());
  EXPECT_EQ(it->sightings, 1u);
  EXPECT_EQ(it->left_out.rfind("seen in 1 sighting", 0), 0u) << it->left_out;
}

TEST(TieTargets, ASingleSightingTieIsLeftOutOfTheCalibrationWithAWarningNamingIt) {
  CalibrationProblem problem = TieFlight().problem;
  // T01 keeps one sighting.
  const int t01 = TargetNamed(problem, "T01");
  bool kept = false;
  std::erase_if(problem.observations, [&](const Observation& o) {
    if (o.target != t01) return false;
    if (!kept) return !(kept = true);
    return true;
  });
  const CalibrationResult r = Calibrate(problem, TieOptions());
  bool warned = false;
  for (const std::string& w : r.warnings) warned |= w.rfind("tie target T01 is left out: seen in 1 sighting", 0) == 0;
  EXPECT_TRUE(warned);
  for (const TieTarget& t : r.tie_targets) EXPECT_NE(t.target, t01);
  EXPECT_EQ(r.tie_targets.size(), 11u);  // T02-T12; T13 is left out too
  for (const std::size_t i : r.solve_set) EXPECT_NE(problem.observations[i].target, t01);
}

TEST(TieTargets, WithoutControlPointsTheAnglesComeFromTheTiesAndTheRunSaysSo) {
  CalibrationProblem problem = TieFlight().problem;
  const int a = TargetNamed(problem, "A");
  std::erase_if(problem.observations, [&](const Observation& o) { return o.target == a; });
  CalibrateOptions options = TieOptions();
  options.holdout_routes.clear();
  const CalibrationResult r = Calibrate(problem, options);
  ASSERT_TRUE(r.nonlinear);
  EXPECT_FALSE(r.linear);  // the paper's estimate needs control points
  bool said = false;
  for (const std::string& w : r.warnings) said |= w.rfind("no control point in the solve", 0) == 0;
  EXPECT_TRUE(said);
  // Noise-free sightings of the truth: the bundle recovers it, but for the
  // default prior's pull towards zero, its share of the information (~1e-5)
  // of the angles (~4e-3 rad): 4e-8 rad.
  const Eigen::VectorXd error = r.nonlinear->layout.Gather(r.nonlinear->values) -
                                r.nonlinear->layout.Gather(TieScenario().truth);
  EXPECT_LT(error.cwiseAbs().maxCoeff(), 1e-7);
}

// Six tie targets 1 km apart and no control point, each sighted from
// `poses` (relative to it); the five angles and the lever arm estimated.
CalibrationResult TiesAloneWithTheLeverArm(std::vector<geo::Sighting> (*poses)(const geo::EnuFrame&)) {
  const Target origin = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(origin.position);
  CalibrationProblem problem;
  problem.has_motion = true;
  geo::SensorVector truth = testing::PaperTable1Errors();
  geo::At(truth, geo::Term::kLeverArmX) = 0.4;
  geo::At(truth, geo::Term::kLeverArmZ) = 0.3;
  for (int t = 0; t < 6; ++t) {
    Target tie = origin;
    tie.id = "T" + std::to_string(t + 1);
    tie.position = geo::GeodeticFromEcef(frame.EcefFromEnu({1000.0 * (t % 3), 1000.0 * (t / 3), 10.0 * t}));
    tie.kind = calib::TargetKind::kTie;
    const CalibrationProblem one = testing::MakeProblem(tie, poses(geo::EnuFrame(tie.position)), truth,
                                                        testing::ModernNoise(), 40 + t);
    problem.targets.push_back(tie);
    for (Observation o : one.observations) {
      o.target = t;
      problem.observations.push_back(o);
    }
  }
  CalibrateOptions options;
  options.noise = testing::ModernNoise();
  options.check_model = false;
  options.sensor.free = ParameterLayout({geo::Term::kPosYaw, geo::Term::kPosPitch, geo::Term::kPosRoll,
                                         geo::Term::kGimbalAzimuth, geo::Term::kGimbalPitch, geo::Term::kLeverArmX,
                                         geo::Term::kLeverArmY, geo::Term::kLeverArmZ});
  return Calibrate(problem, options);
}

// Lines east and west of the target, both flown north, level: one heading.
std::vector<geo::Sighting> BothSidesOneHeading(const geo::EnuFrame& frame) {
  std::vector<geo::Sighting> poses;
  for (int k = 0; k < 30; ++k) {
    const double along = -5000 + 10000.0 * (k + 0.5) / 30;
    poses.push_back(testing::PoseAt(frame, 2500, along, 3000, 0, 1.5, 0));
    poses.push_back(testing::PoseAt(frame, -2500, along, 3000, 0, 1.5, 0));
  }
  return poses;
}

std::vector<geo::Sighting> WellPosed(const geo::EnuFrame& frame) { return testing::WellPosedPoses(frame, 10); }

TEST(TieTargets, FlownInOneHeadingTheLeverArmIsACommonShiftOfTheTiesAndIsNamedAsNotDetermined) {
  // In one heading and level, a lever arm is the same east-north-up offset
  // of every sighting: every tie target takes it up, and the sightings say
  // nothing about it. The solve then wanders along that valley (and the
  // angles' own in one heading) and does not converge: the failure names
  // the terms. Flown in four headings and orbits, the lever arm turns with
  // the aircraft and is determined.
  auto lever_arm_keys_in = [](const std::string& text) {
    int named = 0;
    for (const char* key : {"lever_arm_x_m", "lever_arm_y_m", "lever_arm_z_m"}) named += text.find(key) != std::string::npos;
    return named;
  };
  std::string said;
  try {
    for (const std::string& w : TiesAloneWithTheLeverArm(&BothSidesOneHeading).warnings) said += w + "\n";
  } catch (const CalibrationError& e) {
    said = e.what();
    EXPECT_NE(said.find("the sightings do not determine every term"), std::string::npos) << said;
  }
  EXPECT_EQ(lever_arm_keys_in(said), 3) << said;
  const CalibrationResult well_posed = TiesAloneWithTheLeverArm(&WellPosed);
  std::string warnings;
  for (const std::string& w : well_posed.warnings) warnings += w + "\n";
  EXPECT_EQ(lever_arm_keys_in(warnings), 0) << warnings;
  // And it recovers the lever arm within 4 sigma (noise only; no survey).
  const geo::SensorVector std = well_posed.nonlinear->Std();
  EXPECT_NEAR(geo::At(well_posed.nonlinear->values, geo::Term::kLeverArmX), 0.4, 4 * geo::At(std, geo::Term::kLeverArmX));
  EXPECT_NEAR(geo::At(well_posed.nonlinear->values, geo::Term::kLeverArmZ), 0.3, 4 * geo::At(std, geo::Term::kLeverArmZ));
}

TEST(TieTargets, SightingsOfManyTieTargetsInterleavedGiveTheSameCalibrationAsInRuns) {
  // 20 tie targets and 300 sightings each, in runs (a tracker holding one
  // target after another: at most 15 targets per 4096-sighting chunk of a
  // pass) and interleaved round-robin (all 20 in every chunk, past the 16
  // the pass searches by list before it keeps a hash map). The sums differ
  // in order only: estimates, covariance and tie positions agree to 1e-9
  // of their sigmas.
  const Target origin = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(origin.position);
  CalibrationProblem runs;
  runs.has_motion = true;
  for (int t = 0; t < 20; ++t) {
    Target tie = origin;
    tie.id = "T" + std::to_string(t + 1);
    tie.position = geo::GeodeticFromEcef(frame.EcefFromEnu({700.0 * (t % 5), 700.0 * (t / 5), 5.0 * t}));
    tie.kind = calib::TargetKind::kTie;
    const CalibrationProblem one = testing::MakeProblem(tie, testing::WellPosedPoses(geo::EnuFrame(tie.position), 50),
                                                        testing::PaperTable1Errors(), testing::ModernNoise(), 70 + t);
    runs.targets.push_back(tie);
    for (Observation o : one.observations) {
      o.target = t;
      runs.observations.push_back(o);
    }
  }
  CalibrationProblem interleaved = runs;
  interleaved.observations.clear();
  const std::size_t per_tie = 300;
  for (std::size_t k = 0; k < per_tie; ++k) {
    for (std::size_t t = 0; t < 20; ++t) interleaved.observations.push_back(runs.observations[t * per_tie + k]);
  }
  CalibrateOptions options;
  options.noise = testing::ModernNoise();
  options.check_model = false;
  const CalibrationResult a = Calibrate(runs, options), b = Calibrate(interleaved, options);
  ASSERT_TRUE(a.nonlinear && b.nonlinear);
  ASSERT_EQ(a.tie_targets.size(), 20u);
  ASSERT_EQ(b.tie_targets.size(), 20u);
  const Eigen::VectorXd sigma = a.nonlinear->covariance.diagonal().cwiseSqrt();
  const Eigen::VectorXd da = a.nonlinear->layout.Gather(a.nonlinear->values) - b.nonlinear->layout.Gather(b.nonlinear->values);
  EXPECT_LT(da.cwiseQuotient(sigma).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((a.nonlinear->covariance - b.nonlinear->covariance).norm(), 1e-9 * a.nonlinear->covariance.norm());
  for (std::size_t t = 0; t < 20; ++t) {
    const Eigen::Vector3d d = geo::EcefFromGeodetic(a.tie_targets[t].position) - geo::EcefFromGeodetic(b.tie_targets[t].position);
    EXPECT_LT(d.norm(), 1e-6 * std::sqrt(a.tie_targets[t].covariance_enu_m2.trace())) << t;
    EXPECT_LT((a.tie_targets[t].covariance_enu_m2 - b.tie_targets[t].covariance_enu_m2).norm(),
              1e-9 * a.tie_targets[t].covariance_enu_m2.norm()) << t;
  }
}

// One noisy flight of the scenario, calibrated.
struct TieTrial {
  Eigen::VectorXd error;  // estimate - truth, the five angles (rad)
  Eigen::MatrixXd covariance;
  std::vector<double> tie_mahalanobis;  // per tie target: its 3-D error against its covariance
  std::vector<double> tie_z;            // per tie target and axis: error / std
  bool t13_left_out = false;
};

TieTrial RunTieTrial(int trial) {
  std::mt19937_64 rng(5000 + trial);
  const NoisyFlight noisy = AddMeasurementNoise(TieFlight(), TieScenario(), rng);
  const CalibrationResult r = Calibrate(noisy.problem, TieOptions());
  TieTrial t;
  const EstimateReport& e = *r.nonlinear;
  t.error = e.layout.Gather(e.values) - e.layout.Gather(TieScenario().truth);
  t.covariance = e.covariance;
  for (const TieTarget& tie : r.tie_targets) {
    const Target& truth = TieFlight().problem.targets[tie.target];
    const Eigen::Vector3d d = geo::EnuFrame(truth.position).EnuFromEcef(geo::EcefFromGeodetic(tie.position));
    t.tie_mahalanobis.push_back(d.dot(tie.covariance_enu_m2.ldlt().solve(d)));
    for (int k = 0; k < 3; ++k) t.tie_z.push_back(d[k] / std::sqrt(tie.covariance_enu_m2(k, k)));
  }
  for (const TiePlacement& p : r.tie_placements) {
    t.t13_left_out |= TieFlight().problem.targets[p.target].id == "T13" && !p.left_out.empty();
  }
  return t;
}

TEST(TieTargets, TheAnglesAndTheTiePositionsScatterAsTheirCovariancesSay) {
  // 100 trials (the issue asks for 30; 100 makes the bands tighter): the
  // sample std's relative error is 1/sqrt(2 x 99) = 7 %, so 30 % is four of
  // its sigmas; the mean of chi-square(5) has a standard error of
  // sqrt(10 / 100) = 0.32 and [3.5, 7.5] is +/- 4.7 of them. Over 1200 tie
  // positions the mean chi-square(3) has a standard error of
  // sqrt(6 / 1200) = 0.071: [2.6, 3.4] is +/- 5.6 of them. |z| > 4 has
  // probability 6.3e-5 per axis: 0.23 expected in 3600, and more than 2
  // has probability 0.002.
  constexpr int kTrials = 100;
  std::vector<TieTrial> trials;
  for (int t = 0; t < kTrials; ++t) trials.push_back(RunTieTrial(t));
  const int k = static_cast<int>(trials[0].error.size());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(k), reported = Eigen::VectorXd::Zero(k);
  double mahalanobis = 0, tie_mahalanobis = 0;
  std::size_t ties = 0, beyond_four = 0;
  for (const TieTrial& t : trials) {
    EXPECT_TRUE(t.t13_left_out);
    ASSERT_EQ(t.tie_mahalanobis.size(), 12u);
    mean += t.error / kTrials;
    reported += t.covariance.diagonal() / kTrials;
    mahalanobis += t.error.dot(t.covariance.ldlt().solve(t.error)) / kTrials;
    for (const double m : t.tie_mahalanobis) tie_mahalanobis += m, ++ties;
    for (const double z : t.tie_z) beyond_four += std::abs(z) > 4;
  }
  for (int i = 0; i < k; ++i) {
    double spread = 0;
    for (const TieTrial& t : trials) spread += std::pow(t.error[i] - mean[i], 2) / (kTrials - 1);
    const double ratio = std::sqrt(spread / reported[i]);
    EXPECT_GT(ratio, 0.7) << "angle " << i;
    EXPECT_LT(ratio, 1.3) << "angle " << i;
    // No bias: the mean error within 4 of its standard errors.
    EXPECT_LT(std::abs(mean[i]), 4 * std::sqrt(reported[i] / kTrials)) << "angle " << i;
  }
  EXPECT_GT(mahalanobis, 3.5);
  EXPECT_LT(mahalanobis, 7.5);
  tie_mahalanobis /= static_cast<double>(ties);
  EXPECT_GT(tie_mahalanobis, 2.6);
  EXPECT_LT(tie_mahalanobis, 3.4);
  EXPECT_LE(beyond_four, 2u);
}

TEST(TieTargets, AutoFindsARangeBiasAndALatencyInTheBundleAndRecoversThem) {
  // The tie-target flight with a 1.8 m range bias and a 45 ms latency
  // (orbits of two radii and heights separate them from the angles):
  // --estimate auto adds exactly these two and the bundle recovers both
  // within 4 sigma.
  geo::Scenario scenario = TieScenario();
  geo::At(scenario.truth, geo::Term::kRangeBias) = 1.8;
  geo::At(scenario.truth, geo::Term::kTimeOffset) = 0.045;
  const SimulatedFlight flight = FlyScenario(scenario, scenario.seed);
  std::mt19937_64 rng(9);
  const NoisyFlight noisy = AddMeasurementNoise(flight, scenario, rng);
  const AutoEstimate a = EstimateAutomatically(noisy.problem, TieOptions());
  const EstimateReport& e = a.result.chosen();
  ASSERT_EQ(e.layout.size(), 7);
  EXPECT_TRUE(e.layout.Contains(geo::Term::kRangeBias));
  EXPECT_TRUE(e.layout.Contains(geo::Term::kTimeOffset));
  const geo::SensorVector std = e.Std();
  for (const geo::Term t : e.layout.terms()) {
    EXPECT_NEAR(geo::At(e.values, t), geo::At(scenario.truth, t), 4 * geo::At(std, t)) << geo::KeyOf(t);
  }
  EXPECT_EQ(a.result.tie_targets.size(), 12u);
}

TEST(TieTargets, TheMonteCarloPlacesThemAsCalibrateDoesMeetsTheBoundAndCoversNinetyFivePercent) {
  // 200 trials: RMSE's sampling error is 1/sqrt(2 x 200) = 5 %, so a band of
  // +/- 20 % around the bound is four of it; the coverage's binomial
  // standard error is sqrt(0.95 x 0.05 / 200) = 0.015, [0.9, 0.99] is
  // -3.3 to +2.6 of it.
  MonteCarloOptions options;
  options.trials = 200;
  options.seed = 3;
  const MonteCarloSummary mc = RunMonteCarlo(TieScenario(), options);
  ASSERT_TRUE(mc.linear);
  for (int i = 0; i < 5; ++i) {
    const double ratio = mc.nonlinear_huber.rmse[i] / mc.crlb_std[i];
    EXPECT_GT(ratio, 0.8) << i;
    EXPECT_LT(ratio, 1.2) << i;
  }
  EXPECT_GT(mc.huber_reported.coverage_95, 0.9);
  EXPECT_LT(mc.huber_reported.coverage_95, 0.99);
  // The paper's estimate knows no tie target: from A's 40 sightings alone
  // its yaw is several times worse than the bundle's. (Given the tie
  // targets' true positions, as the Monte Carlo once did, it came out
  // better than the bound.)
  EXPECT_GT(mc.linear->rmse[0], 2 * mc.nonlinear_huber.rmse[0]);
  EXPECT_GT(mc.linear->rmse[0], mc.crlb_std[0]);
}

}  // namespace
}  // namespace eocal::calib

