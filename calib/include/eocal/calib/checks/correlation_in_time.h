// The residual check for errors correlated in time: after a solve, do the
// decorrelated residuals of sightings consecutive in time still go
// together? Under the noise model they are independent unit normals
// (Bundle::Evaluate); a POS error the noise file calls white but that
// wanders over minutes makes each sighting's residual like the one before,
// and every std the solve reports optimistic.
//
//   rho = sum_pairs sum_rows v_i v_j / sum_pairs sum_rows (v_i^2 + v_j^2) / 2
//   z   = sum_pairs sum_rows v_i v_j / sqrt(sum_pairs sum_rows (v_i v_j)^2)
//
// over the pairs (i, j) of kept sightings consecutive in time within a pass
// (a route's sightings, broken where the gap to the next is more than ten
// times the route's median gap). Under the model each product has mean 0
// and the products are uncorrelated, so z is ~N(0, 1) whatever the scale of
// the residuals (the variance factor's business); errors correlated in time
// make it large and positive.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "eocal/calib/problem.h"

namespace eocal::calib {

struct CorrelationInTime {
  double lag1 = 0;          ///< rho, the pooled lag-1 correlation
  double z = 0;             ///< its test statistic, ~N(0, 1) under the model
  std::size_t pairs = 0;    ///< consecutive pairs tested
  std::size_t passes = 0;   ///< the passes they come from
  bool significant = false; ///< z above the one-sided p < 0.001 point (3.09)
  /// The factor by which a std from these residuals is likely optimistic
  /// (LikelyOptimism).
  double optimism = 1;
};

/// How much larger the std of a pass's mean is than independence says, when
/// the residuals' correlation at lags 1 and 2 is `lag1` and `lag2` and a
/// pass has `per_pass` sightings: with rho(L) = f a^L (a part f of each
/// residual's variance decaying by a per sighting, a = lag2 / lag1, the rest
/// independent) a mean of n has 1 + 2 f sum_{L<n} (1 - L/n) a^L times the
/// variance independence says; its square root. 1 without correlation.
double LikelyOptimism(double lag1, double lag2, double per_pass);

/// The one-sided p < 0.001 point of a standard normal.
inline constexpr double kCorrelationInTimeZ = 3.090232;

/// The check over the observations of `problem` marked in `kept`, with their
/// decorrelated residuals `decorrelated` (rows past each kind's zero).
CorrelationInTime CheckCorrelationInTime(const CalibrationProblem& problem,
                                         const std::vector<Eigen::Vector3d>& decorrelated,
                                         const std::vector<bool>& kept);

}  // namespace eocal::calib
