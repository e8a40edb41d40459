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
  /// `geometry`: the sighting's measurements (geo::GeometryOf); `target`
  /// and `sensor` must outlive the residual; `sqrt_information`: W above (1/m).
  SightingResidual(const geo::SightingGeometry<double>& geometry, const TargetFrame* target,
                   const Eigen::Matrix3d& sqrt_information, const SensorBlock* sensor)
      : geometry_(geometry), target_(target), sqrt_information_(sqrt_information), sensor_(sensor) {}

  /// A fixed target: r = W E^T (target_in_ecef - reference).
  template <typename T>
  bool operator()(const T* const free_terms, T* residuals) const {
    Eigen::Map<geo::Vector3<T>> r(residuals);
    r = sqrt_information_ * ErrorInEnu(free_terms);
    return true;
  }

  /// A target the bundle adjusts: r = W (E^T (target_in_ecef - reference) - offset).
  template <typename T>
  bool operator()(const T* const free_terms, const T* const offset_enu_m, T* residuals) const {
    Eigen::Map<geo::Vector3<T>> r(residuals);
    const Eigen::Map<const geo::Vector3<T>> offset(offset_enu_m);
    const geo::Vector3<T> error_in_enu = ErrorInEnu(free_terms) - offset;
    r = sqrt_information_ * error_in_enu;
    return true;
  }

  const SensorBlock& sensor() const { return *sensor_; }

 private:
  template <typename T>
  geo::Vector3<T> ErrorInEnu(const T* const free_terms) const {
    geo::SensorVectorT<T> terms = sensor_->held.template cast<T>();
    const ParameterLayout& layout = sensor_->layout;
    for (int i = 0; i < layout.size(); ++i) geo::At(terms, layout.term(i)) = free_terms[i];
    const geo::Vector3<T> target_in_ecef =
        geo::TargetInEcef(geometry_, geo::SensorModelT<T>(terms, sensor_->active));
    // Subtract before rotating: the difference is small, the positions are
    // not. (Materialised: a lazy product would subtract again per row.)
    const geo::Vector3<T> error_in_ecef = target_in_ecef - target_->reference_in_ecef_m;
    return target_->enu_from_ecef * error_in_ecef;
  }

  geo::SightingGeometry<double> geometry_;
  const TargetFrame* target_;
  Eigen::Matrix3d sqrt_information_;
  const SensorBlock* sensor_;
};

/// The Ceres cost of `residual` (copied) with automatic derivatives: one
/// parameter block of `sensor().layout.size()` free terms (1 to
/// geo::kNumTerms), and a second one of 3 for the target's offset when
/// `adjusted_target`. The caller owns the result.
ceres::CostFunction* MakeSightingCost(const SightingResidual& residual, bool adjusted_target);

}  // namespace eocal::calib
