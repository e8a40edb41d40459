// What every bundle over the same observations shares, computed once.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "eocal/calib/blocks/target_block.h"
#include "eocal/calib/problem.h"
#include "eocal/calib/residuals/correlated_errors.h"
#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/residuals/observation_kind.h"
#include "eocal/geo/model.h"

namespace eocal::calib {

/// The observations of a problem, ready for the residuals: each one's kind,
/// its geometry (geo::GeometryOf), the square-root information W of its
/// error's covariance S (W = L^-1 with L L^T = S, lower triangular, so that
/// W^T W = S^-1; the top-left rows x rows of a 3 x 3, the rest zero) and its
/// target; the targets' frames and how each enters the bundle. A solve, its
/// model check and an evaluation at another estimate then cost no second
/// pass over the observations' trigonometry.
/// What an observation of a kind other than a ranged sighting needs beside
/// its geometry, computed once by its kind's Prepare.
struct ObservationExtras {
  /// Two unit vectors across the line of sight to the target's reference
  /// (east-north-up at the target; columns), and its distance from the
  /// platform (m): where a sighting without a range is compared.
  Eigen::Matrix<double, 3, 2> across_enu = Eigen::Matrix<double, 3, 2>::Zero();
  double distance_m = 0;
  /// An image observation's measurement, and the derivative of its error
  /// (pixels) with respect to the target's east-north-up offset (2 x 3,
  /// at the terms the noise is propagated at).
  ImagePoint image;
  Eigen::Matrix<double, 2, 3> image_target_jacobian = Eigen::Matrix<double, 2, 3>::Zero();
};

struct PreparedObservations {
  std::vector<ObservationKind> kind;
  std::vector<geo::SightingGeometry<double>> geometry;
  std::vector<Eigen::Matrix3d> sqrt_information;
  std::vector<int> target;
  /// Per observation when some kind needs them (empty otherwise).
  std::vector<ObservationExtras> extras;
  std::vector<TargetFrame> frames;
  /// Per target: how it enters the bundle, and its survey's 1-sigma per
  /// axis (m) for a kSurveyed one (0 otherwise).
  std::vector<TargetBlockKind> target_block;
  std::vector<double> target_sigma_m;
  bool has_motion = false;
  /// The part of the noise correlated in time, when the noise has one
  /// (then sqrt_information whitens the rest alone); empty otherwise.
  CorrelatedErrors correlated;
  /// Why they cannot be whitened (a singular covariance, naming the
  /// observation's line); empty when they can.
  std::string failure;
  std::size_t size() const { return target.size(); }
};

/// Rows of each kind's error (residuals/observation_kinds.h).
int RowsOf(ObservationKind kind);

/// Prepares the observations of `problem` with their error covariances
/// (ObservationCovariances: the top-left rows x rows of each 3 x 3), over
/// `threads` threads.
std::shared_ptr<const PreparedObservations> PrepareObservations(const CalibrationProblem& problem,
                                                                const std::vector<Eigen::Matrix3d>& covariances,
                                                                int threads = 1);

/// Prepares the observations of `problem` with the noise `noise`
/// propagated at the terms `at` (NoisePropagatedAt): as above with
/// ObservationCovariances when nothing is correlated in time; otherwise
/// whitened by the white part of the noise, with the correlated part as
/// CorrelatedErrors (each observation's time_s its time).
std::shared_ptr<const PreparedObservations> PrepareObservations(const CalibrationProblem& problem,
                                                                const SightingNoise& noise,
                                                                const geo::SensorVector& at, int threads = 1);

}  // namespace eocal::calib
