// What the data determines: the information matrix's weak directions, the
// strongly correlated pairs, and the combinations that ARE well determined,
// over any set of free terms.
//
// Terms come in different units (degrees, metres, seconds, ppm), so the
// analysis works on the information scaled by each term's characteristic
// size (geo::TermInfo::typical): D H D with D = diag(typical). In those
// units a 1-sigma of 1 means "determined no better than the size of the
// error itself", whatever the term; for the paper's five angles, all of one
// size, this is the plain information in radians.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "eocal/calib/sensor_config.h"

namespace eocal::calib {

struct ObservabilityOptions {
  /// A direction whose 1-sigma exceeds this many characteristic sizes is
  /// "poorly determined". 1: for an angle 0.05 deg = 0.87 mrad, about 4 m of
  /// geo-location at 5 km, the size of the errors being estimated.
  double weak_direction_sizes = 1.0;
  /// A term takes part in a weak direction when its share of the (scaled)
  /// unit direction vector exceeds this.
  double involvement = 0.25;
  /// Pairs whose correlation exceeds this in magnitude get a warning.
  double correlation_limit = 0.95;
};

/// A linear combination of the free terms, with its value and 1-sigma, in
/// the unit of its lead term.
struct Combination {
  ParameterLayout layout;        ///< of `coefficients`
  Eigen::VectorXd coefficients;  ///< internal units; the lead term's is 1
  geo::Term lead = geo::Term::kPosYaw;
  double value = 0;  ///< internal units of the lead term
  double std = 0;    ///< 1-sigma, internal units of the lead term

  /// In file units: "pos_yaw + gimbal_azimuth", "pos_pitch - 0.87 pos_roll",
  /// "lever_arm_x_m + 49.8 time_offset_s".
  std::string Describe() const;
  /// "<description> = <value> +/- <std> <unit>", in the lead term's file unit.
  std::string DescribeWithValue() const;
};

/// A direction the data cannot pin down.
struct WeakDirection {
  /// Unit vector over the layout in scaled coordinates (each term in its
  /// characteristic sizes), largest component positive.
  Eigen::VectorXd direction;
  /// 1-sigma along it, in characteristic sizes; infinity for an exact null
  /// direction.
  double std_sizes = 0;
  std::vector<geo::Term> involved;  ///< terms with a share > involvement
  /// Combinations orthogonal to the direction among the involved terms:
  /// what the data does determine.
  std::vector<Combination> determined;
};

/// A pair whose estimates move together (correlation > 0: their difference
/// is determined) or against each other (< 0: their sum is).
struct CorrelatedPair {
  geo::Term a = geo::Term::kPosYaw, b = geo::Term::kPosYaw;
  double correlation = 0;
  Combination determined;
};

struct Observability {
  ParameterLayout layout;          ///< the terms, order of every matrix here
  Eigen::VectorXd eigenvalues;     ///< of the scaled information, ascending
  Eigen::MatrixXd eigenvectors;    ///< columns, matching eigenvalues
  double condition_number = 0;     ///< largest / smallest scaled eigenvalue (inf if singular)
  Eigen::MatrixXd covariance;      ///< pseudo-inverse of the information (internal units^2)
  Eigen::MatrixXd correlation;
  std::vector<WeakDirection> weak_directions;
  std::vector<CorrelatedPair> correlated_pairs;
  /// One sentence per weak direction and per correlated pair not already
  /// named by one, naming the terms' keys and the determined combination.
  std::vector<std::string> warnings;

  /// Whether some weak direction involves every one of `terms`.
  bool Confounds(const std::vector<geo::Term>& terms) const;
};

/// Analyses `information` over `layout` (whitened, 1 / internal unit^2) at
/// the estimate `values` (for the values of the determined combinations).
Observability AnalyseObservability(const Eigen::MatrixXd& information,
                                   const ParameterLayout& layout, const geo::SensorVector& values,
                                   const ObservabilityOptions& options = {});

/// `internal` (internal units of `t`) as "0.1234 deg", "1.234 m", ...
std::string FormatTermValue(geo::Term t, double internal);

}  // namespace eocal::calib
