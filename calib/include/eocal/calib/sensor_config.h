// What a calibration estimates and what it holds: COLMAP's split of *what*
// (this config) from *how* (the estimators' options) and *what came out*
// (their summaries).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "eocal/geo/sensor_model.h"

namespace eocal::calib {

/// The free terms of a solve, in catalogue order, and where each sits in
/// the free vector that the Ceres problem holds. Everything an estimator
/// reports (covariance, information, correlation) is over this layout.
class ParameterLayout {
 public:
  /// Nothing free.
  ParameterLayout();
  /// `free` in any order; kept in catalogue order, each term once.
  explicit ParameterLayout(const std::vector<geo::Term>& free);
  /// The paper's five angles: the default of `calibrate`.
  static ParameterLayout PaperAngles();
  /// Every term of the catalogue.
  static ParameterLayout AllTerms();

  int size() const { return static_cast<int>(terms_.size()); }
  bool empty() const { return terms_.empty(); }
  const std::vector<geo::Term>& terms() const { return terms_; }
  geo::Term term(int i) const { return terms_[i]; }
  /// The position of `t` in the free vector, or -1 when it is held.
  int IndexOf(geo::Term t) const { return index_[geo::IndexOf(t)]; }
  bool Contains(geo::Term t) const { return IndexOf(t) >= 0; }
  /// All five of the paper's angles are free.
  bool HasPaperAngles() const;

  /// The free terms' values out of `values`.
  Eigen::VectorXd Gather(const geo::SensorVector& values) const;
  /// `values` with the free terms replaced by `free`.
  geo::SensorVector Scatter(const Eigen::VectorXd& free, geo::SensorVector values) const;
  /// Each free term's characteristic size (TermInfo::typical), internal units.
  Eigen::VectorXd TypicalSizes() const;
  /// The keys, comma-separated: "pos_yaw,pos_pitch,...".
  std::string Keys() const;

  bool operator==(const ParameterLayout& other) const { return terms_ == other.terms_; }

 private:
  std::vector<geo::Term> terms_;
  std::array<int, geo::kNumTerms> index_;
};

/// A Gaussian prior on some of the terms: a lab calibration, or an earlier
/// flight's estimate (docs/command_line.md, calibrate, `--prior`).
struct TermPrior {
  std::vector<geo::Term> terms;  ///< the keys it covers, in the order of mean and covariance
  Eigen::VectorXd mean;          ///< internal units
  Eigen::MatrixXd covariance;    ///< internal units^2, positive definite
  std::string source;            ///< where it came from, for the file and the messages
  /// The prior on the terms of `layout` it covers: the marginal (the
  /// sub-vector and sub-matrix, a Gaussian's marginal), ordered as `layout`.
  TermPrior On(const ParameterLayout& layout) const;
  bool empty() const { return terms.empty(); }
};

/// What a calibration estimates and from where it starts.
struct SensorConfig {
  /// The estimated terms (default: the paper's five angles).
  ParameterLayout free = ParameterLayout::PaperAngles();
  /// Every term's value (internal units): the held terms keep theirs, and
  /// the free ones start there (the paper's angles start from the linear
  /// estimate instead, when it is computed).
  geo::SensorVector values = geo::SensorVector::Zero();
  /// A prior on some of the estimated terms (none by default). The terms it
  /// covers get no default prior (BundleOptions::default_prior_sizes): theirs
  /// is this one.
  TermPrior prior;
};

/// A covariance over some terms, in the order of their layout (catalogue
/// order): what a calibration file's estimate is to the library.
struct TermCovariance {
  ParameterLayout layout;      ///< the terms (empty: no covariance)
  Eigen::MatrixXd covariance;  ///< internal units^2, in layout's order
};

/// `covariance` over `terms` (any order, each once) in the order of
/// ParameterLayout(terms); empty when `covariance` is.
TermCovariance InLayoutOrder(const std::vector<geo::Term>& terms, const Eigen::MatrixXd& covariance);

/// The square roots of the covariance's diagonal, as a SensorVector over
/// `layout` (held terms 0).
geo::SensorVector StdOf(const ParameterLayout& layout, const Eigen::MatrixXd& covariance);

/// The correlation matrix of a covariance (zero rows and columns stay zero,
/// with a unit diagonal).
Eigen::MatrixXd CorrelationOf(const Eigen::MatrixXd& covariance);

}  // namespace eocal::calib
