// How well a calibrated sighting places its target: the input noise
// propagated through the model (the propagation the estimator whitens
// with, noise_model.h), plus the calibration's covariance propagated the
// same way, and the figures a user reads off it (sigma per axis, CE90,
// LE90; circular_error.h).
#pragma once

#include <Eigen/Core>
#include <memory>

#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/sensor_config.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/sensor_model.h"
#include "eocal/geo/sighting.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {

/// A target's 1-sigma per east-north-up axis (m), CE90 and LE90 (m).
struct TargetErrorFigures {
  Eigen::Vector3d sigma_enu_m = Eigen::Vector3d::Zero();
  double ce90_m = 0, le90_m = 0;
};

/// The figures of an east-north-up covariance (m^2).
TargetErrorFigures ErrorFiguresOf(const Eigen::Matrix3d& covariance_enu_m2);

class TargetUncertainty {
 public:
  /// `values`: every term of the calibration; `noise`: the sightings' input
  /// noise; `estimated` and `covariance` (internal units^2, in `estimated`'s
  /// order): the calibration's estimate and its covariance, or empty for a
  /// calibration that has none (a format 1 file without std, or none).
  TargetUncertainty(const geo::SensorVector& values, const SightingNoise& noise,
                    const ParameterLayout& estimated = {}, const Eigen::MatrixXd& covariance = {});

  /// The two parts of the covariance (m^2) of the target of `s`, in the
  /// east-north-up frame `frame`: the input noise's (independent per
  /// sighting) and the calibration's (common to every sighting it
  /// corrects).
  struct Parts {
    Eigen::Matrix3d noise = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d calibration = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d total() const { return noise + calibration; }
  };
  Parts CovarianceInEnu(const geo::Sighting& s, const geo::EnuFrame& frame) const;

  /// The target of `s` as `geolocator` places it (to the bit what its
  /// LocateInEcef gives), its geodetic coordinates, and the two parts of its
  /// covariance in the east-north-up frame at it: what one row of
  /// `geolocate --uncertainty` needs, with the sighting's geometry and the
  /// target's geodetic conversion computed once. `geolocator` must hold
  /// this calibration's values.
  struct Located {
    Eigen::Vector3d target_in_ecef_m;
    geo::Geodetic target;
    Parts covariance;
  };
  Located LocateWithUncertainty(const geo::Sighting& s, const geo::Geolocator& geolocator) const;
  /// The same with the row's own sigmas `row_sigma` (internal units, NaN
  /// where the noise's apply) in place of the noise's.
  Located LocateWithUncertainty(const geo::Sighting& s, const geo::Geolocator& geolocator,
                                const geo::NoiseVector& row_sigma) const;

  /// A 3 x K matrix of at most kNumTerms columns (no heap allocation).
  using TermsJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, geo::kNumTerms>;
  /// The two Jacobians of the target's east-north-up position in `frame`,
  /// from one pass through the model.
  struct Jacobians {
    /// With respect to the nine measurements (SightingT order), each column
    /// times that measurement's noise sigma (m): noise_scaled *
    /// noise_scaled^T is the noise's covariance.
    geo::MeasurementsJacobian noise_scaled;
    /// With respect to the estimated terms (m per internal unit), 3 x K; no
    /// columns without a calibration covariance.
    TermsJacobian terms;
  };
  Jacobians JacobiansInEnu(const geo::Sighting& s, const geo::EnuFrame& frame) const;
  /// The same with a row's own sigmas `row_sigma` (internal units,
  /// kQuantities order, NaN where the noise's apply) scaling noise_scaled.
  Jacobians JacobiansInEnu(const geo::Sighting& s, const geo::EnuFrame& frame, const geo::NoiseVector& row_sigma) const;

  /// The 3 x K Jacobian (m per internal unit) of the target's east-north-up
  /// position in `frame` with respect to the estimated terms (JacobiansInEnu's
  /// `terms`; no columns without a calibration covariance).
  Eigen::MatrixXd TermsJacobianInEnu(const geo::Sighting& s, const geo::EnuFrame& frame) const;

  bool has_calibration_covariance() const { return covariance_.size() > 0; }
  const geo::SensorVector& values() const { return values_; }
  /// The calibration's covariance (internal units^2, the estimated terms' order).
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  /// The part of the calibration's covariance of `terms` (3 x K, as
  /// JacobiansInEnu gives): terms * C * terms^T (m^2).
  Eigen::Matrix3d CalibrationCovarianceOf(const TermsJacobian& terms) const;

  /// The model's chain as Jets, built once (target_uncertainty.cc).
  struct Chain;

 private:
  Parts PartsOf(const Jacobians& j) const;
  // The noise's sigmas with a row's own (finite ones) in their place.
  geo::NoiseVector SigmaOfRow(const geo::NoiseVector& row_sigma) const;

  geo::SensorVector values_;
  geo::NoiseVector noise_sigma_;  // internal units, kQuantities order
  ParameterLayout estimated_;
  Eigen::MatrixXd covariance_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, geo::kNumTerms, geo::kNumTerms> bounded_covariance_;
  std::shared_ptr<const Chain> chain_;  // immutable: shared by copies and threads
};

/// The reference sighting of plan and compare: a level platform (roll and
/// pitch 0) at 45 deg of latitude, `range_m` from its target along a line of
/// sight `gimbal_pitch_deg` off nadir, at the heading and gimbal azimuth
/// given (deg).
geo::Sighting ReferenceSighting(double range_m, double gimbal_pitch_deg, double heading_deg,
                                double gimbal_azimuth_deg);

/// What one sighting at a slant range will give: the largest CE90 and LE90
/// over headings and gimbal azimuths (the noise and the calibration), and
/// those of the calibration's part alone (the floor no number of sightings
/// of a stationary target goes below).
struct PredictedTargetError {
  double range_m = 0;
  double ce90_m = 0, le90_m = 0;
  double calibration_ce90_m = 0, calibration_le90_m = 0;
};

/// The reference sighting at `range_m`, over headings and gimbal azimuths on
/// a `grid_deg` grid.
PredictedTargetError PredictTargetError(const TargetUncertainty& uncertainty, double range_m,
                                        double gimbal_pitch_deg = 45, double grid_deg = 15);

}  // namespace eocal::calib
