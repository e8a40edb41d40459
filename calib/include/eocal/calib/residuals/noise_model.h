// The random errors of the nine measured quantities, and what they do to a
// geo-located target.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "eocal/calib/problem.h"

#include "eocal/geo/sensor_model.h"
#include "eocal/geo/sighting.h"
#include "eocal/geo/sighting_noise.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {

using geo::SightingNoise;

/// The 3x3 covariance (m^2) of a sighting's geo-located target in the
/// east-north-up frame `frame`, propagated to first order from `noise`
/// through the model (with the sensor terms `terms` applied), plus `extra_sigma_m`^2 on
/// each axis (the control point's survey uncertainty). The platform
/// position's derivatives come from GeographicLib (the radii of curvature
/// and the local axes); the rest is the model, differentiated by Jets.
Eigen::Matrix3d TargetCovarianceInEnu(const geo::Sighting& s, const geo::EnuFrame& frame,
                                      const geo::SensorVector& terms,
                                      const SightingNoise& noise, double extra_sigma_m = 0);

/// The 3 x 9 Jacobian of the target's east-north-up position in `frame`
/// (metres) with respect to the nine measurements (SightingT order, radians
/// and metres).
geo::MeasurementsJacobian TargetJacobianInEnu(const geo::Sighting& s,
                                                const geo::EnuFrame& frame,
                                                const geo::SensorVector& terms);

/// The terms the input noise is propagated at, from the terms `values` of a
/// solve: the held values, with the paper's five angles at zero. The angles
/// are milliradians, which change the propagation by parts in a thousand
/// (a few percent at 3 degrees), so both estimators, every solve of a
/// Monte Carlo study and every prefix of a report share one whitening,
/// computed before any angle is estimated.
geo::SensorVector NoisePropagatedAt(const geo::SensorVector& values);

/// Each observation's error covariance, propagated with the sensor terms
/// `at` (NoisePropagatedAt) by its kind's rule (residuals/observation_kinds.h;
/// for a ranged sighting TargetCovarianceInEnu in its target's
/// east-north-up frame, m^2): the top-left rows x rows of each 3 x 3, over
/// `threads` threads. The input noise alone: a control point's survey error
/// is common to all its observations, not independent per observation, so
/// the bundle adjusts the point (blocks/target_block.h) and the linear
/// estimate adds it to its sandwich per point (estimators/linear_estimator.h),
/// instead of each observation carrying it.
///
/// Each row's own sigmas (CalibrationProblem::row_sigma) replace the
/// noise's for that row; with `white_part`, only the part independent in
/// time is propagated (SightingNoise::WhitePart of each row's noise).
std::vector<Eigen::Matrix3d> ObservationCovariances(const CalibrationProblem& problem, const SightingNoise& noise,
                                                    const geo::SensorVector& at = geo::SensorVector::Zero(),
                                                    int threads = 1, bool white_part = false);

}  // namespace eocal::calib
