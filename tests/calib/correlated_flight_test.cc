// A reported uncertainty is a promise, with the POS's errors correlated in
// time: over flights with fresh Gauss-Markov errors (the example's 10 Hz
// flight and the same lines at 0.1 Hz; correlation times 30 s and 300 s),
// the solve that knows the correlation reports the spread it has.
//
// Tolerances from the sampling error of the trials: the coverage of a 95 %
// region over N trials has a standard error sqrt(0.95 * 0.05 / N) (0.013 at
// 300, 0.010 at 500), and the ratio of a spread to a mean std sqrt(1 / 2N)
// (0.04 at 300).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "eocal/calib/blocks/bundle.h"
#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/pipeline/term_selection.h"
#include "eocal/calib/simulate/flight_plan.h"
#include "eocal/calib/simulate/flight_simulation.h"
#include "eocal/calib/simulate/monte_carlo.h"
#include "eocal/calib/simulate/simulation.h"
#include "eocal/calib/targets/locate.h"
#include "eocal/geo/geolocator.h"
#include "eocal/io/scenario_file.h"
#include "calib/correlated_scenario.h"
#include "testing/examples.h"

namespace eocal::calib {
namespace {


using testing::CorrelatedFlight;

MonteCarloSummary Study(const geo::Scenario& s, int trials) {
  MonteCarloOptions options;
  options.trials = trials;
  options.seed = 77;
  options.threads = 2;
  options.convergence_points = 0;
  return RunMonteCarlo(s, options);
}

void ExpectHonest(const MonteCarloSummary& m) {
  const int n = m.trials;
  const ReportedUncertainty& r = m.huber_reported;
  EXPECT_EQ(m.nonlinear_huber.failures, 0);
  std::printf("%d trials, %zu sightings: coverage %.3f, mean Mahalanobis^2 %.2f, spread / reported std", n,
              m.solve_sightings, r.coverage_95, r.mean_mahalanobis2);
  for (int j = 0; j < m.layout.size(); ++j) std::printf(" %.2f", m.nonlinear_huber.std[j] / r.mean_std[j]);
  std::printf(" (CRLB / reported %.2f)\n", m.crlb_std[0] / r.mean_std[0]);
  EXPECT_NEAR(r.coverage_95, 0.95, 0.03) << "mean Mahalanobis^2 " << r.mean_mahalanobis2 << " over " << n;
  for (int j = 0; j < m.layout.size(); ++j) {
    const double ratio = m.nonlinear_huber.std[j] / r.mean_std[j];
    EXPECT_GT(ratio, 0.85) << geo::InfoOf(m.layout.term(j)).key << " spread / reported std";
    EXPECT_LT(ratio, 1.15) << geo::InfoOf(m.layout.term(j)).key << " spread / reported std";
  }
}

TEST(CorrelatedFlight, AtTenHertzAndTauThreeHundredSecondsTheReportedStdIsTheSpread) {
  ExpectHonest(Study(CorrelatedFlight(0.1, 300), 300));
}

TEST(CorrelatedFlight, AtTenHertzAndTauThirtySecondsTheReportedStdIsTheSpread) {
  ExpectHonest(Study(CorrelatedFlight(0.1, 30), 300));
}

TEST(CorrelatedFlight, AtATenthOfAHertzTheReportedStdIsTheSpread) {
  ExpectHonest(Study(CorrelatedFlight(10, 300), 300));
  ExpectHonest(Study(CorrelatedFlight(10, 30), 300));
}

// Sightings without a range (the laser off on a fraction of them, or on
// every pass) with the POS correlated in time: the angle-only rows, two
// across the line of sight, share the chain's POS states like the ranged
// ones, and the std stays the spread at the rates users log.
geo::Scenario WithoutRange(geo::Scenario s, double laser_off_fraction) {
  s.laser_off_fraction = laser_off_fraction;
  return s;
}

TEST(CorrelatedFlight, AtTenHertzWithHalfTheSightingsWithoutARangeTheReportedStdIsTheSpread) {
  ExpectHonest(Study(WithoutRange(CorrelatedFlight(0.1, 300), 0.5), 300));
}

TEST(CorrelatedFlight, AtOneHertzWithNoRangeAtAllTheReportedStdIsTheSpread) {
  ExpectHonest(Study(WithoutRange(CorrelatedFlight(1, 100), 1.0), 300));
}

// The two ways of solving with the chain, Ceres' sparse one (the states as
// parameter blocks) and the bundle's own (the states eliminated in time
// order each step), find the same minimum: the same generalised
// least-squares estimate, to far below its std.
TEST(Bundle, CeresAndTheTimeOrderedEliminationFindTheSameGeneralisedLeastSquaresEstimate) {
  const geo::Scenario truth = CorrelatedFlight(0.1, 100);
  std::mt19937_64 rng(3);
  const CalibrationProblem problem = AddMeasurementNoise(FlyScenario(truth, truth.seed), truth, rng).problem;
  const auto prepared = PrepareObservations(problem, truth.noise, geo::SensorVector::Zero());
  const SensorConfig config{ParameterLayout::PaperAngles(), geo::SensorVector::Zero(), {}};
  BundleOptions own, ceres;
  own.loss = ceres.loss = Loss::kNone;
  ceres.eliminate_chain_in_time_order = false;
  Bundle a(prepared, config, own), b(prepared, config, ceres);
  ASSERT_TRUE(a.Solve().converged);
  ASSERT_TRUE(b.Solve().converged);
  const std::vector<bool> all(problem.observations.size(), true);
  const Eigen::MatrixXd covariance = a.Information(all, false, true).inverse();
  const Eigen::VectorXd d = config.free.Gather(a.values()) - config.free.Gather(b.values());
  for (int j = 0; j < 5; ++j) EXPECT_LT(std::abs(d[j]), 1e-3 * std::sqrt(covariance(j, j))) << j;
}

// Per-row sigmas: the passes N1 and S1 flown with a POS three times worse
// (a GNSS outage, a poor IMU alignment), their rows saying so, the errors
// sigma(t) u(t) with u Gauss-Markov. With the rows' sigmas the reported
// std is the spread; with the noise file's alone it would not be.
struct RowSigmaStudy {
  double coverage = 0;
  Eigen::VectorXd spread_over_std;
};

RowSigmaStudy StudyWithWorsePasses(bool give_row_sigma, int flights) {
  const geo::Scenario truth = CorrelatedFlight(0.1, 100);
  geo::Scenario white = truth;
  white.noise = truth.noise.WhitePart();
  const SimulatedFlight flight = FlyScenario(truth, truth.seed);
  CalibrateOptions options;
  options.noise = truth.noise;
  options.holdout_routes = {"V1", "V2"};
  options.check_model = false;
  options.method = Method::kNonlinear;
  const ParameterLayout layout = ParameterLayout::PaperAngles();
  std::vector<Eigen::VectorXd> errors;
  Eigen::VectorXd mean_std = Eigen::VectorXd::Zero(5);
  int covered = 0;
  for (int f = 0; f < flights; ++f) {
    std::mt19937_64 rng(9000 + f);
    CalibrationProblem p = AddMeasurementNoise(flight, white, rng).problem;
    std::vector<double> times;
    for (const Observation& o : p.observations) times.push_back(o.time_s);
    const std::vector<geo::NoiseVector> e = DrawCorrelatedErrors(times, truth.noise, rng);
    for (std::size_t i = 0; i < p.observations.size(); ++i) {
      const bool worse = p.observations[i].route == "N1" || p.observations[i].route == "S1";
      geo::NoiseVector row = geo::NoiseVector::Constant(std::numeric_limits<double>::quiet_NaN());
      for (int q = 0; q < 6; ++q) {
        p.observations[i].sighting[geo::kQuantities[q].quantity] += (worse ? 3 : 1) * e[i][q];
        if (worse) row[q] = 3 * truth.noise.sigma[q];
      }
      if (give_row_sigma) p.row_sigma.push_back(row);
    }
    const CalibrationResult r = Calibrate(p, options);
    const Eigen::VectorXd error = layout.Gather(r.nonlinear->values) - layout.Gather(truth.truth);
    covered += error.dot(r.nonlinear->covariance.ldlt().solve(error)) < 11.0705 ? 1 : 0;  // chi2(5) 95 %
    errors.push_back(error);
    mean_std += r.nonlinear->covariance.diagonal().cwiseSqrt() / flights;
  }
  RowSigmaStudy study;
  study.coverage = static_cast<double>(covered) / flights;
  Eigen::VectorXd spread = Eigen::VectorXd::Zero(5);
  for (const Eigen::VectorXd& e : errors) spread += e.cwiseAbs2() / flights;
  study.spread_over_std = spread.cwiseSqrt().cwiseQuotient(mean_std);
  return study;
}

TEST(RowSigma, PassesFlownWithAWorsePosThatSaySoGiveTheSpreadTheyClaim) {
  const RowSigmaStudy given = StudyWithWorsePasses(true, 500);
  std::printf("row sigmas given: coverage %.3f, spread / std %.2f %.2f %.2f %.2f %.2f\n", given.coverage,
              given.spread_over_std[0], given.spread_over_std[1], given.spread_over_std[2], given.spread_over_std[3],
              given.spread_over_std[4]);
  EXPECT_NEAR(given.coverage, 0.95, 0.03);
  for (int j = 0; j < 5; ++j) {
    EXPECT_GT(given.spread_over_std[j], 0.85) << j;
    EXPECT_LT(given.spread_over_std[j], 1.15) << j;
  }
  // Without them the noise file's sigma is a third of those passes' error.
  const RowSigmaStudy ignored = StudyWithWorsePasses(false, 100);
  EXPECT_LT(ignored.coverage, 0.85);
}

// How many of `flights` fresh flights of `truth_noise` the residual check
// fires on when calibrate is given `file_noise`.
int ResidualCheckFires(const geo::Scenario& truth, const geo::SightingNoise& file_noise, int flights) {
  const SimulatedFlight flight = FlyScenario(truth, truth.seed);
  CalibrateOptions options;
  options.noise = file_noise;
  options.holdout_routes = {"V1", "V2"};
  options.check_model = false;
  options.method = Method::kNonlinear;
  int fired = 0;
  for (int f = 0; f < flights; ++f) {
    std::mt19937_64 rng(1000 + f);
    const CalibrationResult result = Calibrate(AddMeasurementNoise(flight, truth, rng).problem, options);
    EXPECT_TRUE(result.correlation_in_time.has_value());
    const bool warned = std::any_of(result.warnings.begin(), result.warnings.end(), [](const std::string& w) {
      return w.find("correlated in time") != std::string::npos;
    });
    EXPECT_EQ(warned, result.correlation_in_time && result.correlation_in_time->significant);
    // The decorrelated residuals' chi-square over its degrees of freedom:
    // 1 with a standard deviation sqrt(2 / dof) (0.018 at ~6,000) when the
    // file is right; far above it when it is not.
    const NonlinearSummary& s = *result.nonlinear_summary;
    if (file_noise.correlation_time_s == truth.noise.correlation_time_s) {
      EXPECT_NEAR(s.variance_factor, 1.0, 5 * std::sqrt(2.0 / s.degrees_of_freedom)) << "flight " << f;
    }
    fired += warned ? 1 : 0;
  }
  return fired;
}

// 60 flights each: the check is at p < 0.001, so on a right noise model it
// fires on ~0.06 of them; >= 1 in 60 (1.7 %) would be a false-alarm rate
// far above its level.
TEST(ResidualCheck, AWhiteNoiseFileOnCorrelatedErrorsAtTenHertzIsFoundInAlmostEveryFlight) {
  const geo::Scenario truth = CorrelatedFlight(0.1, 300);
  geo::SightingNoise white = truth.noise;
  white.correlation_time_s.setZero();
  EXPECT_GE(ResidualCheckFires(truth, white, 60), 57);
}

TEST(ResidualCheck, TheRightCorrelatedFileOrWhiteErrorsRaiseNoAlarm) {
  const geo::Scenario truth = CorrelatedFlight(0.1, 300);
  EXPECT_LE(ResidualCheckFires(truth, truth.noise, 60), 1);
  geo::Scenario white = truth;
  white.noise.correlation_time_s.setZero();
  EXPECT_LE(ResidualCheckFires(white, white.noise, 60), 1);
}

// The planner sees what a logging rate buys: ten times the sightings per
// pass shrink the std a white solve would claim by sqrt(10), the honest one
// much less (only the gimbal's and the laser's independent noise averages
// down; the POS's, shared within a pass shorter than its correlation
// times, does not).
TEST(PlanFlight, MoreSightingsPerPassShrinkTheStdAsIfWhiteButNotTheHonestOne) {
  const PlanSummary slow = PlanFlight(CorrelatedFlight(1.0, 300), 1, {}, ParameterLayout::PaperAngles());
  const PlanSummary fast = PlanFlight(CorrelatedFlight(0.1, 300), 1, {}, ParameterLayout::PaperAngles());
  ASSERT_EQ(fast.predicted_std_if_white.size(), 5);
  for (int j = 0; j < 5; ++j) {
    EXPECT_NEAR(slow.predicted_std_if_white[j] / fast.predicted_std_if_white[j], std::sqrt(10.0), 0.35) << j;
    EXPECT_LT(slow.predicted_std[j] / fast.predicted_std[j], 0.6 * std::sqrt(10.0)) << j;
    EXPECT_GT(fast.predicted_std[j] / fast.predicted_std_if_white[j], 2.0) << j;
  }
}

// --estimate auto on flights that have only the five angles: how many of
// `flights` it adds a term to when given `file_noise`.
int AutoAddsATerm(const geo::Scenario& truth, const geo::SightingNoise& file_noise, int flights) {
  const SimulatedFlight flight = FlyScenario(truth, truth.seed);
  CalibrateOptions options;
  options.noise = file_noise;
  options.holdout_routes = {"V1", "V2"};
  options.method = Method::kNonlinear;
  int added = 0;
  for (int f = 0; f < flights; ++f) {
    std::mt19937_64 rng(5000 + f);
    const AutoEstimate a = EstimateAutomatically(AddMeasurementNoise(flight, truth, rng).problem, options);
    added += a.path.size() > 1 ? 1 : 0;
  }
  return added;
}

// Each flight's model check tests the nine other terms with a family-wise
// false-alarm probability of 0.001 (Bonferroni): with the right noise model
// a flight with none adds one in ~0.1 % of flights, so 2 of 40 (5 %, the
// issue's bound) would be far above it; the white file adds terms that are
// not there in nearly every flight.
TEST(EstimateAuto, WithTheRightCorrelatedFileAddsNoTermThatIsNotInTheFlight) {
  const geo::Scenario truth = CorrelatedFlight(0.1, 300);
  EXPECT_LE(AutoAddsATerm(truth, truth.noise, 40), 2);
  geo::SightingNoise white = truth.noise;
  white.correlation_time_s.setZero();
  EXPECT_GE(AutoAddsATerm(truth, white, 10), 8);
}

}  // namespace
}  // namespace eocal::calib

namespace eocal::calib {
namespace {

// locate with the POS correlated in time: each control point of the example
// flight located from all its sightings (the calibration exact, so that the
// error is the sightings' alone), over fresh flights. With the correlation
// times the generalised least-squares CE90 and LE90 hold 90 % of the
// targets; taking the sightings as independent, far fewer.
struct LocateCoverage {
  double ce90 = 0, le90 = 0;
};

LocateCoverage LocateCoverageOver(const geo::Scenario& truth, bool with_correlation, int flights) {
  const SimulatedFlight flight = FlyScenario(truth, truth.seed);
  const geo::Geolocator geolocator(truth.truth);
  const TargetUncertainty uncertainty(truth.truth, truth.noise);
  int inside_ce = 0, inside_le = 0, located_targets = 0;
  for (int f = 0; f < flights; ++f) {
    std::mt19937_64 rng(3000 + f);
    const CalibrationProblem p = AddMeasurementNoise(flight, truth, rng).problem;
    std::vector<geo::Sighting> sightings;
    std::vector<int> target_of;
    SightingCorrelation correlation;
    if (with_correlation) correlation.correlation_time_s = truth.noise.correlation_time_s;
    for (const Observation& o : p.observations) {
      sightings.push_back(o.sighting);
      target_of.push_back(o.target);
      correlation.time_s.push_back(o.time_s);
    }
    const std::vector<LocatedTarget> located = LocateTargets(sightings, target_of, static_cast<int>(p.targets.size()),
                                                             geolocator, uncertainty, 1, correlation);
    for (std::size_t t = 0; t < p.targets.size(); ++t) {
      if (located[t].sightings == 0) continue;
      const Eigen::Vector3d error =
          geo::EnuFrame(p.targets[t].position).EnuFromEcef(geo::EcefFromGeodetic(located[t].position));
      const TargetErrorFigures figures = ErrorFiguresOf(located[t].covariance());
      inside_ce += error.head<2>().norm() <= figures.ce90_m;
      inside_le += std::abs(error.z()) <= figures.le90_m;
      ++located_targets;
    }
  }
  std::printf("%d targets located (%s): within CE90 %.3f, LE90 %.3f\n", located_targets,
              with_correlation ? "with the correlation times" : "as if independent",
              static_cast<double>(inside_ce) / located_targets, static_cast<double>(inside_le) / located_targets);
  return {static_cast<double>(inside_ce) / located_targets, static_cast<double>(inside_le) / located_targets};
}

// At 10 Hz and at 0.1 Hz, 300 flights each, two targets a flight: the fraction's standard error is
// sqrt(0.09 / 600) = 0.012, so the 0.87-0.93 is +/- 2.5 of it.
TEST(Locate, WithThePosCorrelatedInTimeCe90AndLe90HoldNinetyPercentOfTheTargets) {
  for (const double every_s : {0.1, 10.0}) {
    for (const double tau_s : {300.0, 30.0}) {
      const LocateCoverage honest = LocateCoverageOver(CorrelatedFlight(every_s, tau_s), true, 300);
      EXPECT_GE(honest.ce90, 0.87) << "every " << every_s << " s, tau " << tau_s;
      EXPECT_LE(honest.ce90, 0.93) << "every " << every_s << " s, tau " << tau_s;
      EXPECT_GE(honest.le90, 0.87) << "every " << every_s << " s, tau " << tau_s;
      EXPECT_LE(honest.le90, 0.93) << "every " << every_s << " s, tau " << tau_s;
    }
  }
  // As if independent, the std averages the POS's error down over ~1000
  // sightings that share it.
  const LocateCoverage white = LocateCoverageOver(CorrelatedFlight(0.1, 300), false, 50);
  EXPECT_LT(white.ce90, 0.6);
}

}  // namespace
}  // namespace eocal::calib
