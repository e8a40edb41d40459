// The model-adequacy test after a solve: for every term NOT estimated, do
// the data call for it? The score (Lagrange-multiplier) test, from the
// whitened residuals r and Jacobians at the solution (no term re-solved):
//
//   J the columns of the estimated terms, j_k that of term k,
//   g = j_k^T r - j_k^T J (J^T J)^-1 J^T r     the efficient score (the second
//                                               part ~0 at the solution)
//   V = j_k^T j_k - j_k^T J (J^T J)^-1 J^T j_k  its variance (k's information
//                                               left once the estimated terms move)
//   T = g^2 / (f V)                             chi-square with 1 degree of freedom
//
// where f is the variance factor of the solve, so that a noise model wrong
// by a constant factor neither invents a term nor hides one (with f = 1, T
// is the textbook g^2 / V). A term is flagged when its p = P(chi2_1 > T) is
// below family_p over the number of terms tested (Bonferroni: the chance of
// any false flag on clean data stays below family_p). -g / V is the one-step
// estimate of the term, what adding it would change; 1/sqrt(V / f) its
// 1-sigma.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "eocal/calib/blocks/bundle.h"
#include "eocal/calib/problem.h"
#include "eocal/calib/sensor_config.h"

namespace eocal::calib {

struct ModelCheckOptions {
  /// The family-wise false-alarm probability over the terms tested.
  double family_p = 0.001;
  /// A term whose information left once the estimated terms move (V) is
  /// below this fraction of its own (j_k^T j_k) is confounded with them: its
  /// multiple correlation exceeds sqrt(1 - this), and the data could not
  /// tell it from them even if they called for it.
  double min_efficient_share = 1e-6;
  /// Threads for the pass over the sightings' Jacobians.
  int num_threads = 1;
};

/// The check of one term not estimated.
struct TermCheck {
  geo::Term term = geo::Term::kPosYaw;
  enum class Status {
    kTested,             ///< score and p computed
    kNeedsMotion,        ///< the measurements have no velocity and rate columns
    kNoEffect,           ///< the term moves no sighting (its Jacobian is zero)
    kConfounded,         ///< indistinguishable from the estimated terms here
  };
  Status status = Status::kTested;
  double score = 0;           ///< T
  double p_value = 1;         ///< P(chi2_1 > T)
  bool flagged = false;       ///< p below the Bonferroni threshold
  /// Multiple correlation with the estimated terms: sqrt(1 - V / j_k^T j_k).
  double correlation = 0;
  /// The estimated term it is most correlated with (when any is estimated),
  /// and that correlation (were it estimated too).
  geo::Term most_correlated_with = geo::Term::kPosYaw;
  double pairwise_correlation = 0;
  double one_step_estimate = 0;  ///< -g / V, internal units
  double one_step_std = 0;       ///< sqrt(f / V), internal units
  /// Why it was not tested, or "" when it was.
  std::string why_not_tested;
};

struct ModelCheck {
  std::vector<TermCheck> terms;  ///< every term not estimated, catalogue order
  int tested = 0;
  double threshold_p = 0;        ///< family_p / tested
  double variance_factor = 1;    ///< f
  /// The sightings it was computed on: "kept" (not outliers) or "all, plain
  /// loss" (the robust solve set aside too many, see Calibrate).
  std::string sightings = "kept";

  /// The flagged terms, the most significant first.
  std::vector<const TermCheck*> Flagged() const;
  /// The check of `t`, or nullptr when it was estimated.
  const TermCheck* Of(geo::Term t) const;
};

/// Checks the terms not in `estimated` at `values` (the solution, every
/// term), from the observations marked in `use`, whitened by `covariances`.
/// `variance_factor` is the solve's (1 when unknown). With adjusted control
/// points (survey sigma > 0) the test is on the normal equations reduced
/// over them (Bundle::NormalEquations), at the solution's shifts
/// `target_offsets` (NonlinearSummary::target_offsets; empty: zero).
ModelCheck CheckModel(const CalibrationProblem& problem, const std::vector<Eigen::Matrix3d>& covariances,
                      const geo::SensorVector& values, const ParameterLayout& estimated,
                      const std::vector<bool>& use, double variance_factor,
                      const ModelCheckOptions& options = {}, const std::vector<double>& target_offsets = {});
/// As above, on observations already prepared (PrepareObservations) for a solve.
ModelCheck CheckModel(const std::shared_ptr<const PreparedObservations>& sightings, const geo::SensorVector& values,
                      const ParameterLayout& estimated, const std::vector<bool>& use, double variance_factor,
                      const ModelCheckOptions& options = {}, const std::vector<double>& target_offsets = {});

/// One line for a flagged term: "time_offset_s: score 412, p < 1e-12; the
/// data call for it (about 0.0490 s): rerun with --estimate <keys>,time_offset_s".
std::string DescribeFlag(const TermCheck& check, const ParameterLayout& estimated);

/// "p < 1e-12", "p = 3.2e-05", "p = 0.41".
std::string DescribeP(double p);

}  // namespace eocal::calib
