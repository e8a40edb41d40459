// What the data determines: the information matrix's weak directions, the
// strongly correlated pairs, and the combinations that ARE well determined.
#pragma once

#include <string>
#include <vector>

#include "eocal/calib/linear_estimator.h"

namespace eocal::calib {

struct ObservabilityOptions {
  /// A direction of parameter space whose standard deviation (from the
  /// information matrix) exceeds this is "nearly unobservable". 0.05 deg =
  /// 0.87 mrad, about 4 m of geo-location at 5 km: the size of the errors
  /// being estimated, so such a direction is not usefully determined.
  double weak_direction_std_rad = 0.05 * geo::kRadPerDeg;
  /// A parameter takes part in a weak direction when its share of the unit
  /// direction vector exceeds this.
  double involvement = 0.25;
  /// Pairs whose correlation exceeds this in magnitude get a warning.
  double correlation_limit = 0.95;
};

/// A linear combination c^T d of the five errors, with its value and 1-sigma.
struct Combination {
  Vector5d coefficients = Vector5d::Zero();
  double value_rad = 0;
  double std_rad = 0;
  /// e.g. "pos_yaw + gimbal_azimuth" or "pos_pitch - 0.87 pos_roll".
  std::string Describe() const;
};

/// A direction the data cannot pin down.
struct WeakDirection {
  Vector5d direction = Vector5d::Zero();  ///< unit vector, largest component positive
  double std_rad = 0;                     ///< infinity for an exact null direction
  std::vector<geo::Parameter> involved;   ///< parameters with a share > involvement
  /// Combinations orthogonal to the direction among the involved parameters:
  /// what the data does determine.
  std::vector<Combination> determined;
};

/// A pair whose estimates move together (correlation > 0: their difference
/// is determined) or against each other (< 0: their sum is).
struct CorrelatedPair {
  geo::Parameter a, b;
  double correlation = 0;
  Combination determined;
};

struct Observability {
  Vector5d eigenvalues = Vector5d::Zero();     ///< of the information, ascending (1/rad^2)
  Matrix5d eigenvectors = Matrix5d::Zero();    ///< columns, matching eigenvalues
  double condition_number = 0;                 ///< largest / smallest eigenvalue (inf if singular)
  Matrix5d covariance_rad2 = Matrix5d::Zero(); ///< pseudo-inverse of the information
  Matrix5d correlation = Matrix5d::Identity();
  std::vector<WeakDirection> weak_directions;
  std::vector<CorrelatedPair> correlated_pairs;
  /// One sentence per weak direction and per correlated pair not already
  /// named by one, naming the parameter keys and the determined combination.
  std::vector<std::string> warnings;
};

/// Analyses `information` (whitened, 1/rad^2) at the estimate `estimate_rad`
/// (used for the values of the determined combinations).
Observability AnalyseObservability(const Matrix5d& information,
                                   const geo::InstallationErrors& estimate_rad,
                                   const ObservabilityOptions& options = {});

/// The correlation matrix of a covariance (zero rows and columns stay zero,
/// with a unit diagonal).
Matrix5d CorrelationOf(const Matrix5d& covariance);

}  // namespace eocal::calib
