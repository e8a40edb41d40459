// The Ceres cost of one observation, of any kind, whitened:
//
//   r = W (e(terms) + A offset)          (rows of the kind, dimensionless)
//
// e is the kind's error (residuals/ranged_sighting.h, ...) with the held
// terms' values and the free ones from the sensor block, differentiated by
// Jets through the one model; A its constant Jacobian with respect to the
// target's offset block, when the bundle adjusts the target; W the
// square-root information of its covariance (PreparedObservations). One
// mechanism for every kind, as COLMAP's CovarianceWeightedCostFunctor is.
//
// Parameter blocks:
//   free[K]     the free sensor terms in ParameterLayout order, internal units
//   offset[3]   (adjusted targets only) east, north, up offset from the reference (m)
#pragma once

#include <ceres/cost_function.h>

#include <cstddef>
#include <memory>
#include <vector>

#include "eocal/calib/blocks/sensor_block.h"
#include "eocal/calib/residuals/prepared_observations.h"

namespace eocal::calib {

/// Ceres sees zero (residual and Jacobian) while the observation is
/// excluded (the outlier rounds set it aside: nothing is taken out of the
/// problem); EvaluateAlways is the residual whatever the exclusion, with
/// the target's Jacobian (W A, rows x 3) in jacobians[1] when asked.
class ObservationCost : public ceres::CostFunction {
 public:
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const final;
  virtual bool EvaluateAlways(double const* const* parameters, double* residuals, double** jacobians) const = 0;
  int rows() const { return num_residuals(); }

 protected:
  ObservationCost(int rows, int free_terms, bool adjusted_target, const std::vector<char>* excluded,
                  std::size_t index);

 private:
  const std::vector<char>* excluded_;  // null: never excluded
  std::size_t index_;
};

/// The costs of one solve of one kind and block size, stored contiguously
/// (one allocation, not two per observation). Costs never move: Ceres holds
/// pointers to them.
class ObservationCosts {
 public:
  virtual ~ObservationCosts() = default;
  /// Adds the cost of observation `index` of the prepared observations,
  /// excluded while (*excluded)[index] is true (null: never). At most the
  /// capacity given at construction.
  virtual void Add(std::size_t index, const std::vector<char>* excluded) = 0;
  virtual const ObservationCost& operator[](std::size_t i) const = 0;
  virtual std::size_t size() const = 0;
};

/// Storage for `capacity` costs of observations of `kind` of `observations`
/// (which, with `sensor`, must outlive them) with `sensor.layout.size()`
/// free terms (1 or more: a size the build has no fixed-size code for is
/// evaluated by the dynamic fallback, slower and the same), with a target
/// block when `adjusted_target`.
std::unique_ptr<ObservationCosts> MakeObservationCosts(ObservationKind kind, bool adjusted_target,
                                                       std::size_t capacity, const PreparedObservations* observations,
                                                       const SensorBlock* sensor);

/// One cost of its own (never excluded), holding a copy of observation `i`
/// of `observations` (and of its target's frame) and of `sensor`; the
/// caller owns it. For tests and one-off uses; `dynamic` forces the
/// dynamic-size fallback (to test it against the fixed sizes).
ceres::CostFunction* MakeObservationCost(const PreparedObservations& observations, std::size_t i,
                                         const SensorBlock& sensor, bool adjusted_target, bool dynamic = false);

/// The number of free terms the build has fixed-size (fastest) code for:
/// 1 to this many (calib/CMakeLists.txt, from the term catalogue).
int LargestFixedBlockSize();

}  // namespace eocal::calib
