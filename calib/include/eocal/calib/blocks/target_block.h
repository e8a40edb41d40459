// The blocks of the targets: how each target enters the bundle, its frame,
// and what the information keeps of it once it is eliminated.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace eocal::calib {

/// A target's reference position and its east-north-up axes, shared by its
/// observations. The residuals are in metres east, north and up of it.
struct TargetFrame {
  Eigen::Matrix3d enu_from_ecef = Eigen::Matrix3d::Identity();
  Eigen::Vector3d reference_in_ecef_m = Eigen::Vector3d::Zero();
};

/// How a target enters the bundle.
enum class TargetBlockKind {
  /// Exact (a control point without a survey sigma): no parameter block.
  kFixed,
  /// A control point surveyed with sigma_m > 0: a block of its east-north-up
  /// offset from the survey (3, metres) with the prior N(0, sigma_m^2 I),
  /// shared by all its observations. The prior is one more observation of
  /// the block's three coordinates: it takes no degree of freedom.
  kSurveyed,
  /// A tie target: a block of its offset from where it was placed, with no
  /// prior; its three coordinates are fitted to its observations alone and
  /// take three degrees of freedom.
  kTie,
};

/// The elimination group of the targets' blocks in a Schur solve (the
/// sensor block is group 1): each touches the sensor block alone.
inline constexpr int kTargetEliminationGroup = 0;

/// What the information over the sensor terms leaves of an adjusted
/// target: its 3x3 information H_pp (observations and prior) and its cross
/// term H_ps with the free terms (3 x K). The target's covariance is
/// H_pp^-1 + H_pp^-1 H_ps C H_ps^T H_pp^-1 for C the terms' covariance.
struct TargetInformation {
  Eigen::Matrix3d h_pp = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd h_ps;
};

/// The covariance (m^2, east-north-up) of an adjusted target's offset, from
/// its information and the free terms' covariance `terms_covariance`.
Eigen::Matrix3d TargetCovariance(const TargetInformation& target, const Eigen::MatrixXd& terms_covariance);

}  // namespace eocal::calib
