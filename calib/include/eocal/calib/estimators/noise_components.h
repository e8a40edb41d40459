// The noise estimated from the flight: a factor on the sigmas of each group
// of measured quantities (the POS's position, its attitude, the gimbal's
// encoders, the laser) and, where the flight determines it, a factor on
// each POS group's correlation times, by restricted maximum likelihood.
//
// The model at a solution x^ (the residuals are linear in what is left):
//
//   e_i = X_i b + H_i(theta) u(t_i) + n_i,   n_i ~ N(0, R_i(theta)),
//   R_i = sum_g s_g A_i,g,   A_i,g = E_i,g diag(sigma_g^2) E_i,g^T,
//   H_i = E_i,c diag(sigma_c sqrt(s_g(c))),
//
// e_i the observation's error in its kind's units, E_i its derivative with
// respect to the measurements, X_i with respect to the estimated terms
// (and the tie targets' offsets), b = x^ - x the estimate's error under
// the solve's priors, u the unit Gauss-Markov states of the correlated
// quantities (residuals/correlated_errors.h) with their correlation times
// times the group's factor, s_g the group's variance factor. The
// likelihood of the residuals with b integrated out under its priors,
//
//   -2 log L = log det V + e^T V^-1 e,  V = R + H P_u H^T + X K X^T,
//
// is, as the priors widen, the restricted likelihood (Harville 1977; de
// Jong 1991, the diffuse Kalman filter): the factors are not biased low by
// what the terms absorbed of the residuals, which matters when a flight
// has few independent POS errors (a few passes of a correlation time each).
// It is evaluated by a Kalman filter over the knots in time, run on the
// residuals and the columns of X at once (the gain does not depend on the
// data), so one evaluation is linear in the flight; Newton's method on its
// differenced Hessian maximises it over the logs of the factors, and the
// curvature there gives each factor's std.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "eocal/calib/blocks/bundle.h"
#include "eocal/calib/problem.h"
#include "eocal/calib/residuals/prepared_observations.h"
#include "eocal/calib/sensor_config.h"
#include "eocal/geo/measured_quantity.h"
#include "eocal/geo/sighting_noise.h"

namespace eocal::calib {

/// The groups a factor is estimated for: geo::QuantityGroup's first four.
inline constexpr int kNoiseGroups = 4;
inline constexpr std::array<geo::QuantityGroup, kNoiseGroups> kNoiseGroupOrder{
    geo::QuantityGroup::kPosPosition, geo::QuantityGroup::kPosAttitude, geo::QuantityGroup::kGimbal,
    geo::QuantityGroup::kLaser};
/// "pos_position", "pos_attitude", "gimbal", "laser": the keys of the
/// calibration file's noise_estimated block.
const char* NoiseGroupKey(geo::QuantityGroup group);

/// With more estimated terms and tie-target coordinates than this, the
/// tie targets are held at their solved positions (the filter carries every
/// column of X; a flight of many tie targets sees each many times, so what
/// they absorb is a small share of its degrees of freedom).
inline constexpr int kLargestRestrictedColumns = 64;  // the filter's columns less the residual's

struct NoiseComponentOptions {
  /// Also estimate a factor on each POS group's correlation times (one per
  /// group, on every correlated quantity of it), where the noise gives the
  /// group a correlation time.
  bool estimate_correlation_times = true;
  /// A factor whose log has a std above this is not determined by the
  /// flight and is held at 1 (the noise given): 0.5 is a sigma known to
  /// no better than +/- 25 % (the std of log sigma is half that of log
  /// variance), a correlation time to +/- 50 %.
  double undetermined_log_std = 0.5;
  /// The prior std (m) of a tie target's offset in the likelihood: wide
  /// against any placement error, so that the target's three coordinates
  /// take their degrees of freedom as the restricted likelihood has it.
  double tie_prior_sigma_m = 1000;
};

/// One group's estimate.
struct NoiseComponent {
  geo::QuantityGroup group = geo::QuantityGroup::kPosPosition;
  /// The group has a nonzero sigma to scale (a group with none is left as given).
  bool present = false;
  /// The flight determines the factor (its log's std at most
  /// undetermined_log_std); otherwise it is held at 1.
  bool determined = false;
  double sigma_factor = 1, sigma_factor_std = 0;
  /// The noise given correlates the group's errors in time.
  bool correlated = false;
  bool tau_determined = false;
  double tau_factor = 1, tau_factor_std = 0;
};

struct NoiseComponents {
  std::array<NoiseComponent, kNoiseGroups> groups;
  /// -2 log of the restricted likelihood at the estimate, and at the noise
  /// given (all factors 1).
  double minus_two_log_likelihood = 0;
  double minus_two_log_likelihood_given = 0;
  /// The observations it was estimated from, and whether the tie targets
  /// were in the restriction (false: held at their solved positions).
  std::size_t observations = 0;
  bool ties_restricted = true;
  int iterations = 0;
  /// Why there is no estimate (a likelihood that is not finite, a solver
  /// that failed); empty when there is one.
  std::string failure;
};

/// What the estimate needs of a solve: its prepared observations (with the
/// noise `noise` propagated at `at`), the problem they came from, the
/// solution (every term's value and the adjusted targets' offsets, as
/// NonlinearSummary holds them) and the observations it kept.
struct NoiseComponentInputs {
  const CalibrationProblem* problem = nullptr;
  std::shared_ptr<const PreparedObservations> observations;
  SensorConfig config;
  geo::SensorVector values = geo::SensorVector::Zero();
  std::vector<double> target_offsets;
  std::vector<bool> kept;
  SightingNoise noise;
  geo::SensorVector at = geo::SensorVector::Zero();
  /// The solve's default prior (NonlinearOptions::default_prior_sizes).
  double default_prior_sizes = 200;
  /// Factors held at 1 from the start, in NoiseComponentModel's parameter
  /// order (the groups', then the two POS correlation times'): what an
  /// earlier round of the same flight found undetermined.
  std::array<bool, kNoiseGroups + 2> held{};
  int num_threads = 1;
};

/// The model above, built once from a solve; its likelihood at any factors.
class NoiseComponentModel {
 public:
  NoiseComponentModel(const NoiseComponentInputs& inputs, const NoiseComponentOptions& options);
  ~NoiseComponentModel();
  NoiseComponentModel(const NoiseComponentModel&) = delete;
  NoiseComponentModel& operator=(const NoiseComponentModel&) = delete;

  /// The parameters: log s_g per group (kNoiseGroupOrder), then the log of
  /// the POS position's and attitude's correlation-time factors.
  static constexpr int kParameters = kNoiseGroups + 2;
  using Parameters = std::array<double, kParameters>;
  /// -2 log of the restricted likelihood (up to a constant that does not
  /// depend on the parameters); +infinity where it cannot be evaluated.
  double MinusTwoLogLikelihood(const Parameters& log_factors) const;

  /// Which parameters the data can say something of: a group with a nonzero
  /// sigma, a POS group correlated in time (and asked for).
  const std::array<bool, kParameters>& estimable() const { return estimable_; }
  std::size_t observations() const;
  bool ties_restricted() const;

 private:
  struct Data;
  std::unique_ptr<Data> data_;
  std::array<bool, kParameters> estimable_{};
};

/// The factors that maximise the restricted likelihood, each with its std;
/// a factor the flight does not determine is held at 1 and said so.
NoiseComponents EstimateNoiseComponents(const NoiseComponentInputs& inputs, const NoiseComponentOptions& options = {});

/// `noise` with each group's sigmas times its sigma factor and its
/// correlation times times its tau factor.
SightingNoise ScaledNoise(const SightingNoise& noise, const NoiseComponents& components);
/// The same on the problem's per-row sigmas (CalibrationProblem::row_sigma).
void ScaleRowSigmas(CalibrationProblem& problem, const NoiseComponents& components);

}  // namespace eocal::calib
