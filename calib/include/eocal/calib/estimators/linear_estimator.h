// The paper's linear estimate of the installation errors (section 2.4.2,
// equations 15-22).
//
// Per sighting, with a = ned_from_body (eq. 17, as the POS reports it),
// m = body_from_view * [0 0 R]^T (eq. 16) and n = ecef_from_ned^T * (T - P)
// (eq. 15: the control point T seen from the platform P, in NED), the exact
// model n = Rpos * a * (l + Rgim * m) is linearised in the five small angles:
//
//   y = n - a (l + m) = X d,   d = [pos_yaw, pos_pitch, pos_roll, gimbal_azimuth, gimbal_pitch]
//
// With v = a (l + m) (l the lever arm, zero in the paper), the columns of
// the 3 x 5 block X are
//
//   pos_yaw        [-v2,  v1,  0 ]      = e_down  x v
//   pos_pitch      [ v3,  0,  -v1]      = e_east  x v
//   pos_roll       [ 0,  -v3,  v2]      = e_north x v
//   gimbal_azimuth a [-m2, m1, 0 ]      = a (e_z x m)
//   gimbal_pitch   a [ m3, 0, -m1]      = a (e_y x m)
//
// (calib/README.md lists where the printed eq. (20) differs). The blocks of
// all sightings are stacked into a 3N x 5 system and solved by least squares
// through a Householder QR of X followed by an SVD of its 5 x 5 R factor:
// rank-revealing, and never forming the inverse of X^T X.
#pragma once

#include <Eigen/Core>

#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/problem.h"
#include "eocal/calib/sensor_config.h"
#include "eocal/geo/sensor_model.h"

namespace eocal::calib {

/// The paper's method knows five angles, in geo::kPaperAngles order; these
/// small types are its own (everything else works over a ParameterLayout).
using Matrix5d = Eigen::Matrix<double, 5, 5>;
using Vector5d = Eigen::Matrix<double, 5, 1>;

/// The paper's five angles of `values`, in geo::kPaperAngles order.
Vector5d PaperAnglesOf(const geo::SensorVector& values);
/// `values` with the paper's five angles replaced by `angles_rad`.
geo::SensorVector WithPaperAngles(geo::SensorVector values, const Vector5d& angles_rad);
/// Where a nonlinear solve of `config` starts from the linear estimate
/// `angles_rad`: the config's values, with its free angles replaced.
geo::SensorVector SeedFromLinear(const SensorConfig& config, const Vector5d& angles_rad);

/// One sighting's block of the linear system: X (3 x 5) and y (3), in NED
/// at the platform (metres per radian, metres).
struct LinearBlock {
  Eigen::Matrix<double, 3, 5> x;
  Eigen::Vector3d y;
};

/// The block of sighting `s`, whose POS reference point is
/// `platform_in_ecef_m`, sighting the point `target_in_ecef_m`, with every
/// other term held at `held` (its five angles are ignored): eq. 15-17 with
/// the held terms applied, so that a = ned_from_body of the state the
/// latency points at, m = rho' * the line of sight through the gimbal's
/// terms, l the lever arm and n the point seen from the platform less v_ned dt.
LinearBlock PaperLinearBlock(const geo::Sighting& s, const Eigen::Vector3d& platform_in_ecef_m,
                             const Eigen::Vector3d& target_in_ecef_m,
                             const geo::SensorVector& held = geo::SensorVector::Zero());

struct LinearOptions {
  /// Singular values of X below this fraction of the largest count as zero:
  /// the directions they span are left at zero (a minimum-norm solution)
  /// and reported as not determined.
  double rank_tolerance = 1e-9;
  /// Threads for building X and the covariance (the result does not depend
  /// on how many).
  int num_threads = 1;
};

struct LinearSummary {
  /// The five angles (radians, geo::kPaperAngles order).
  Vector5d angles_rad = Vector5d::Zero();
  /// Covariance of angles_rad (rad^2) propagated from the input noise
  /// through the least-squares solution (the "sandwich" G X^T S X G, with
  /// S the sightings' covariances): the paper's estimator is unweighted, so
  /// its precision is not (X^T W X)^-1.
  Matrix5d covariance_rad2 = Matrix5d::Zero();
  int rank = 0;                        ///< numerical rank of X
  Vector5d singular_values = Vector5d::Zero();  ///< of X, largest first (m/rad)
  double rms_residual_m = 0;           ///< of y - X d, per component
};

/// The paper's estimate from every observation of `problem`, every other
/// term held at `held`; `covariances` are the observations' target
/// covariances (ObservationCovariances), used only for the precision of the
/// estimate (empty: covariance_rad2 stays zero).
LinearSummary EstimateLinear(const CalibrationProblem& problem,
                             const std::vector<Eigen::Matrix3d>& covariances,
                             const LinearOptions& options = {},
                             const geo::SensorVector& held = geo::SensorVector::Zero());

/// As above, propagating `noise` for the covariances.
LinearSummary EstimateLinear(const CalibrationProblem& problem, const SightingNoise& noise,
                             const LinearOptions& options = {},
                             const geo::SensorVector& held = geo::SensorVector::Zero());

}  // namespace eocal::calib
