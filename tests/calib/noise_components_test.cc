// The noise estimated from the flight (calibrate --estimate-noise).
//
// First the likelihood itself: the Kalman filter over the knots with the
// estimate's error integrated out gives, to rounding, the dense Gaussian
// log-likelihood of the stacked residuals (log det V + r^T V^-1 r with V
// every observation's white covariance, the Gauss-Markov covariance between
// any two and X K X^T). Then a Monte Carlo study with fresh errors per
// flight: the gimbal's sigma twice the noise file's, the POS correlated in
// time; the factors are found, each within the std it claims, and the
// calibration's std is the spread after it.
//
// Tolerances from the sampling error of N flights: a 95 % coverage's
// standard error sqrt(0.95 * 0.05 / N) (0.022 at 100), the ratio of a
// spread to a mean std sqrt(1 / 2N) (0.07 at 100), the mean of N squared
// unit normals sqrt(2 / N) (0.14).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <thread>

#include "eocal/calib/blocks/bundle.h"
#include "eocal/calib/blocks/sensor_block.h"
#include "eocal/calib/estimators/noise_components.h"
#include "eocal/calib/pipeline/noise_estimation.h"
#include "eocal/calib/simulate/flight_simulation.h"
#include "eocal/io/scenario_file.h"
#include "calib/correlated_scenario.h"
#include "testing/examples.h"

namespace eocal::calib {
namespace {


using testing::CorrelatedFlight;

int GroupOf(int q) {
  for (int g = 0; g < kNoiseGroups; ++g) {
    if (kNoiseGroupOrder[g] == geo::kQuantities[q].group) return g;
  }
  return -1;
}

// The dense -2 log L of the model at `log_factors`, less log det K (which
// the filter leaves out: it does not depend on the factors).
double DenseMinusTwoLogLikelihood(const CalibrationProblem& problem, const SightingNoise& noise,
                                  const SensorConfig& config, const geo::SensorVector& values,
                                  const NoiseComponentModel::Parameters& log_factors) {
  const auto prepared = PrepareObservations(problem, noise, geo::SensorVector::Zero());
  const CorrelatedErrors& chain = prepared->correlated;
  const std::size_t n = prepared->size();
  const int k = config.free.size(), c = chain.size();
  Bundle bundle(prepared, config);
  bundle.SetValues(values);
  const std::vector<Bundle::Linearisation> lin = bundle.Linearise(std::vector<bool>(n, true));
  const SensorPrior prior = MakeSensorPrior(config, 200);
  const Eigen::VectorXd prior_mean = config.free.Gather(values) - prior.mean;
  Eigen::VectorXd r(3 * n);
  Eigen::MatrixXd x(3 * n, k), h = Eigen::MatrixXd::Zero(3 * n, n * c);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (int g = 0; g < kNoiseGroups; ++g) {
    SightingNoise only = noise.WhitePart();
    for (int q = 0; q < geo::kNumNoisy; ++q) {
      if (GroupOf(q) != g) only.sigma[q] = 0;
    }
    const std::vector<Eigen::Matrix3d> a = ObservationCovariances(problem, only, geo::SensorVector::Zero(), 1, true);
    for (std::size_t i = 0; i < n; ++i) v.block<3, 3>(3 * i, 3 * i) += std::exp(log_factors[g]) * a[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    x.middleRows<3>(3 * i) = lin[i].sensor_jacobian;
    r.segment<3>(3 * i) = lin[i].error - lin[i].sensor_jacobian * prior_mean;
    const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>> effect(chain.EffectOf(i), 3, c);
    const Eigen::Matrix3d w = prepared->sqrt_information[i];
    h.block(3 * i, c * i, 3, c) = w.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd(effect));
  }
  // The states' covariance: exp(-|dt| / tau) per quantity, the POS groups'
  // variance factors on their columns.
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(n * c, n * c);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      for (int q = 0; q < c; ++q) {
        const int g = GroupOf(chain.quantities[q]);
        const double tau = chain.tau_s[q] * std::exp(log_factors[kNoiseGroups + g]);
        const double dt = problem.observations[i].time_s - problem.observations[j].time_s;
        p(c * i + q, c * j + q) = std::exp(log_factors[g]) * std::exp(-std::abs(dt) / tau);
      }
    }
  }
  const Eigen::MatrixXd prior_covariance = prior.information.inverse();
  v += h * p * h.transpose() + x * prior_covariance * x.transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(v);
  const double log_det_v = 2 * Eigen::MatrixXd(llt.matrixL()).diagonal().array().log().sum();
  const double log_det_k = std::log(prior_covariance.determinant());
  return log_det_v + r.dot(llt.solve(r)) - log_det_k;
}

TEST(NoiseComponentModel, TheFilterGivesTheDenseRestrictedLikelihood) {
  const geo::Scenario truth = CorrelatedFlight(4.0, 60);
  std::mt19937_64 rng(11);
  const CalibrationProblem problem = AddMeasurementNoise(FlyScenario(truth, truth.seed), truth, rng).problem;
  ASSERT_GT(problem.observations.size(), 30u);
  ASSERT_LT(problem.observations.size(), 400u);
  const SensorConfig config{ParameterLayout::PaperAngles(), geo::SensorVector::Zero(), {}};
  NoiseComponentInputs in;
  in.problem = &problem;
  in.observations = PrepareObservations(problem, truth.noise, geo::SensorVector::Zero());
  in.config = config;
  in.values = truth.truth;
  in.noise = truth.noise;
  const NoiseComponentModel model(in, {});
  for (const NoiseComponentModel::Parameters& at :
       {NoiseComponentModel::Parameters{}, NoiseComponentModel::Parameters{0.3, -0.4, 1.2, 0.1, 0.5, -0.7}}) {
    const double dense = DenseMinusTwoLogLikelihood(problem, truth.noise, config, truth.truth, at);
    EXPECT_NEAR(model.MinusTwoLogLikelihood(at), dense, 1e-7 * std::abs(dense) + 1e-6);
  }
  // Every group is in the model; both POS groups carry a correlation time.
  for (int j = 0; j < NoiseComponentModel::kParameters; ++j) EXPECT_TRUE(model.estimable()[j]) << j;
}

struct NoiseStudy {
  int flights = 0;
  int gimbal_within_15_percent = 0;
  std::array<double, kNoiseGroups> mean_z2{};  // of each determined factor's error over its std
  std::array<int, kNoiseGroups> determined{};
  double coverage = 0;
  Eigen::VectorXd spread_over_std;
};

// `flights` fresh flights of `truth` with the gimbal's sigma twice the noise
// file's, calibrated with --estimate-noise from the file.
NoiseStudy StudyWithTheGimbalTwiceTheFile(const geo::Scenario& file, int flights) {
  geo::Scenario truth = file;
  truth.noise[geo::Quantity::kGimbalAzimuth] *= 2;
  truth.noise[geo::Quantity::kGimbalPitch] *= 2;
  const std::array<double, kNoiseGroups> true_factor{1, 1, 2, 1};
  const SimulatedFlight flight = FlyScenario(truth, truth.seed);
  CalibrateOptions options;
  options.noise = file.noise;
  options.holdout_routes = {"V1", "V2"};
  options.check_model = false;
  options.method = Method::kNonlinear;
  const ParameterLayout layout = ParameterLayout::PaperAngles();
  // The flights on two threads (each solve on one): each flight's result
  // in its own slot, summed in flight order after.
  struct Flight {
    bool ok = false;
    std::string failure;
    std::array<NoiseComponent, kNoiseGroups> groups;
    Eigen::VectorXd error, std;
    double mahalanobis2 = 0;
  };
  std::vector<Flight> results(flights);
  auto fly = [&](int first) {
    for (int f = first; f < flights; f += 2) {
      std::mt19937_64 rng(7000 + f);
      const CalibrationProblem p = AddMeasurementNoise(flight, truth, rng).problem;
      const CalibrationWithEstimatedNoise r = CalibrateEstimatingNoise(p, options);
      Flight& out = results[f];
      out.failure = r.estimate.failure;
      if (!r.result.nonlinear) continue;
      out.ok = true;
      out.groups = r.estimate.components.groups;
      out.error = layout.Gather(r.result.nonlinear->values) - layout.Gather(truth.truth);
      out.std = r.result.nonlinear->covariance.diagonal().cwiseSqrt();
      out.mahalanobis2 = out.error.dot(r.result.nonlinear->covariance.ldlt().solve(out.error));
    }
  };
  std::thread other(fly, 1);
  fly(0);
  other.join();
  NoiseStudy study;
  study.flights = flights;
  Eigen::VectorXd mean_std = Eigen::VectorXd::Zero(5), spread = Eigen::VectorXd::Zero(5);
  int covered = 0;
  for (int f = 0; f < flights; ++f) {
    const Flight& r = results[f];
    EXPECT_TRUE(r.failure.empty()) << "flight " << f << ": " << r.failure;
    if (!r.ok) {
      ADD_FAILURE() << "flight " << f << ": no nonlinear estimate";
      continue;
    }
    for (int g = 0; g < kNoiseGroups; ++g) {
      const NoiseComponent& c = r.groups[g];
      if (!c.determined) continue;
      ++study.determined[g];
      const double z = (c.sigma_factor - true_factor[g]) / c.sigma_factor_std;
      study.mean_z2[g] += z * z;
    }
    study.gimbal_within_15_percent += std::abs(r.groups[2].sigma_factor / 2 - 1) <= 0.15 ? 1 : 0;
    covered += r.mahalanobis2 < 11.0705 ? 1 : 0;  // chi2(5) 95 %
    spread += r.error.cwiseAbs2() / flights;
    mean_std += r.std / flights;
  }
  for (int g = 0; g < kNoiseGroups; ++g) study.mean_z2[g] /= std::max(1, study.determined[g]);
  study.coverage = static_cast<double>(covered) / flights;
  study.spread_over_std = spread.cwiseSqrt().cwiseQuotient(mean_std);
  std::printf("%d flights: gimbal within 15 %% in %d; determined %d %d %d %d, mean z^2 %.2f %.2f %.2f %.2f; "
              "coverage %.3f, spread / std %.2f %.2f %.2f %.2f %.2f\n",
              flights, study.gimbal_within_15_percent, study.determined[0], study.determined[1], study.determined[2],
              study.determined[3], study.mean_z2[0], study.mean_z2[1], study.mean_z2[2], study.mean_z2[3],
              study.coverage, study.spread_over_std[0], study.spread_over_std[1], study.spread_over_std[2],
              study.spread_over_std[3], study.spread_over_std[4]);
  return study;
}

void ExpectFoundAndHonest(const NoiseStudy& s) {
  EXPECT_GE(s.gimbal_within_15_percent, 0.9 * s.flights);
  EXPECT_EQ(s.determined[2], s.flights) << "the gimbal's factor is determined in every flight";
  for (int g = 0; g < kNoiseGroups; ++g) {
    if (s.determined[g] < 30) continue;  // too few to test the std on
    const double band = 3 * std::sqrt(2.0 / s.determined[g]);
    EXPECT_NEAR(s.mean_z2[g], 1.0, band) << NoiseGroupKey(kNoiseGroupOrder[g]) << ": its std is not its spread";
  }
  EXPECT_NEAR(s.coverage, 0.95, 3 * std::sqrt(0.95 * 0.05 / s.flights));
  for (int j = 0; j < 5; ++j) {
    EXPECT_NEAR(s.spread_over_std[j], 1.0, 3 * std::sqrt(0.5 / s.flights)) << j;
  }
}

TEST(EstimateNoise, AtTenHertzTheGimbalsTwiceTooSmallSigmaIsFoundAndTheStdIsTheSpreadAfter) {
  ExpectFoundAndHonest(StudyWithTheGimbalTwiceTheFile(CorrelatedFlight(0.1, 30), 100));
}

}  // namespace
}  // namespace eocal::calib
