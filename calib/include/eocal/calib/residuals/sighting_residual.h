// The Ceres residual of one sighting of a target.
//
//   r = W * (E^T * (target_in_ecef(terms) - reference_in_ecef) - offset_enu)     (3 values, whitened)
//
// target_in_ecef(terms) is the one model (geo::TargetInEcef) with the sensor
// terms applied; `terms` is the SensorVector of the held values with the free
// ones taken from the parameter block. E is the east-north-up axes at the
// target's reference position (columns, in ECEF), so E^T(...) is the
// geo-location error in metres east, north and up. offset_enu is zero for a
// fixed target, and the target's own parameter block (its east-north-up
// offset from the reference, metres) for one the bundle adjusts. W is the
// square-root information of that error, W^T W = S^-1, with S its 3x3
// covariance propagated from the input noise (calib/noise_model.h). The
// squared norm of r is the error's Mahalanobis distance, chi-square with 3
// degrees of freedom when the noise model is right.
//
// Parameter blocks:
//   free[K]     the free sensor terms in ParameterLayout order, internal units
//   offset[3]   (adjusted targets only) east, north, up offset from the reference (m)
#pragma once

#include <ceres/cost_function.h>
#include <ceres/jet.h>

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <utility>

#include "eocal/calib/sensor_config.h"
#include "eocal/geo/model.h"

namespace eocal::calib {

/// What every residual of one solve shares: which terms are free and the
/// values of the held ones.
struct SensorBlock {
  SensorBlock() = default;
  SensorBlock(ParameterLayout free, const geo::SensorVector& held_values)
      : layout(std::move(free)), held(held_values), active(geo::NonzeroTerms(held_values)) {
    for (const geo::Term t : layout.terms()) active[geo::IndexOf(t)] = true;
  }
  ParameterLayout layout;
  geo::SensorVector held = geo::SensorVector::Zero();
  /// The free terms and the non-zero held ones: what the chain must apply.
  geo::TermSet active;
};

/// A target's reference position and its east-north-up axes, shared by its
/// sightings.
struct TargetFrame {
  Eigen::Matrix3d enu_from_ecef = Eigen::Matrix3d::Identity();
  Eigen::Vector3d reference_in_ecef_m = Eigen::Vector3d::Zero();
};

class SightingResidual {
 public:
  /// The sighting's `geometry` (geo::GeometryOf), its target, its
  /// square-root information W (1/m) and the sensor block: all shared with
  /// the other residuals of a solve, and all must outlive the residual.
  SightingResidual(const geo::SightingGeometry<double>* geometry, const TargetFrame* target,
                   const Eigen::Matrix3d* sqrt_information, const SensorBlock* sensor)
      : geometry_(geometry), target_(target), sqrt_information_(sqrt_information), sensor_(sensor) {}

  /// A fixed target: r = W E^T (target_in_ecef - reference).
  template <typename T>
  bool operator()(const T* const free_terms, T* residuals) const {
    Eigen::Map<geo::Vector3<T>> r(residuals);
    const geo::Vector3<T> error_in_enu = ErrorInEnu(free_terms);
    r = *sqrt_information_ * error_in_enu;
    return true;
  }

  /// A target the bundle adjusts: r = W (E^T (target_in_ecef - reference) - offset).
  template <typename T>
  bool operator()(const T* const free_terms, const T* const offset_enu_m, T* residuals) const {
    Eigen::Map<geo::Vector3<T>> r(residuals);
    const Eigen::Map<const geo::Vector3<T>> offset(offset_enu_m);
    const geo::Vector3<T> error_in_enu = ErrorInEnu(free_terms) - offset;
    r = *sqrt_information_ * error_in_enu;
    return true;
  }

  /// As above with the offset held (doubles) and the terms possibly Jets:
  /// the residual is linear in the offset, dr/d(offset) = -W exactly, so its
  /// derivatives need no Jets of their own.
  template <typename T>
  bool WithOffset(const T* const free_terms, const double* offset_enu_m, T* residuals) const {
    Eigen::Map<geo::Vector3<T>> r(residuals);
    const Eigen::Map<const Eigen::Vector3d> offset(offset_enu_m);
    const geo::Vector3<T> error_in_enu = ErrorInEnu(free_terms) - offset.template cast<T>();
    r = *sqrt_information_ * error_in_enu;
    return true;
  }

  const SensorBlock& sensor() const { return *sensor_; }
  const Eigen::Matrix3d& sqrt_information() const { return *sqrt_information_; }

 private:
  template <typename T>
  geo::Vector3<T> ErrorInEnu(const T* const free_terms) const {
    const geo::Vector3<T> target_in_ecef = geo::TargetInEcef(*geometry_, ModelOf(free_terms));
    // Subtract before rotating: the difference is small, the positions are
    // not. (Materialised: a lazy product would subtract again per row.)
    const geo::Vector3<T> error_in_ecef = target_in_ecef - target_->reference_in_ecef_m;
    return target_->enu_from_ecef * error_in_ecef;
  }

  // The sensor model of the terms (their rotations and the rest) does not
  // depend on the sighting, and Ceres evaluates every residual of a pass at
  // the same parameters: so it is built once per thread and value, not once
  // per sighting (the rotations are ~40 % of a residual). The cache is keyed
  // on every term's value, derivatives included, and the active set, so a
  // model is reused only for exactly the terms it was built from.
  template <typename T>
  const geo::SensorModelT<T>& ModelOf(const T* const free_terms) const {
    struct Cache {
      geo::SensorVector held;
      geo::TermSet active;
      std::vector<geo::Term> free;
      std::array<T, geo::kNumTerms> free_values;
      geo::SensorModelT<T> model;
      bool valid = false;
    };
    static thread_local Cache cache;
    const ParameterLayout& layout = sensor_->layout;
    const int k = layout.size();
    bool same = cache.valid && cache.active == sensor_->active && cache.held == sensor_->held &&
                cache.free == layout.terms();
    for (int i = 0; same && i < k; ++i) same = SameValue(free_terms[i], cache.free_values[i]);
    if (!same) {
      geo::SensorVectorT<T> terms = sensor_->held.template cast<T>();
      for (int i = 0; i < k; ++i) geo::At(terms, layout.term(i)) = cache.free_values[i] = free_terms[i];
      cache.held = sensor_->held;
      cache.active = sensor_->active;
      cache.free = layout.terms();
      cache.model = geo::SensorModelT<T>(terms, sensor_->active);
      cache.valid = true;
    }
    return cache.model;
  }
  static bool SameValue(double a, double b) { return a == b; }
  template <int N>
  static bool SameValue(const ceres::Jet<double, N>& a, const ceres::Jet<double, N>& b) {
    return a.a == b.a && a.v == b.v;  // Jet's operator== compares the value alone
  }

  const geo::SightingGeometry<double>* geometry_;
  const TargetFrame* target_;
  const Eigen::Matrix3d* sqrt_information_;
  const SensorBlock* sensor_;
};

/// The Ceres cost of one sighting, with automatic derivatives: a parameter
/// block of `sensor().layout.size()` free terms (1 to geo::kNumTerms), and a
/// second one of 3 for the target's offset when the target is adjusted.
/// Ceres sees zero (residual and Jacobian) while the sighting is excluded
/// (the outlier rounds set it aside: nothing is taken out of the problem);
/// EvaluateAlways is the residual whatever the exclusion.
class SightingCost : public ceres::CostFunction {
 public:
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const final;
  virtual bool EvaluateAlways(double const* const* parameters, double* residuals, double** jacobians) const = 0;

 protected:
  SightingCost(int free_terms, bool adjusted_target, const std::vector<char>* excluded, std::size_t index);

 private:
  const std::vector<char>* excluded_;  // null: never excluded
  std::size_t index_;
};

/// The sighting costs of one solve, of one block size, stored contiguously
/// (one allocation, not two per sighting). Costs never move: Ceres holds
/// pointers to them.
class SightingCosts {
 public:
  virtual ~SightingCosts() = default;
  /// Adds the cost of `residual` (copied), excluded while (*excluded)[index]
  /// is true (null: never). At most the capacity given at construction.
  virtual void Add(const SightingResidual& residual, const std::vector<char>* excluded, std::size_t index) = 0;
  virtual const SightingCost& operator[](std::size_t i) const = 0;
  virtual SightingCost& operator[](std::size_t i) = 0;
  virtual std::size_t size() const = 0;
};

/// Storage for `capacity` costs of `free_terms` free terms (1 to
/// geo::kNumTerms), with a target block when `adjusted_target`.
std::unique_ptr<SightingCosts> MakeSightingCosts(int free_terms, bool adjusted_target, std::size_t capacity);

/// One cost of its own (never excluded), holding copies of what it is made
/// of; the caller owns it. For tests and one-off uses: a solve keeps its
/// residuals' shared data once (SightingCosts).
ceres::CostFunction* MakeSightingCost(const geo::SightingGeometry<double>& geometry, const TargetFrame& target,
                                      const Eigen::Matrix3d& sqrt_information, const SensorBlock& sensor,
                                      bool adjusted_target);

}  // namespace eocal::calib
