// The block of the sensor terms: the free terms of a solve, the values of
// the held ones, and the priors on the free ones.
#pragma once

#include <Eigen/Core>
#include <utility>

#include "eocal/calib/sensor_config.h"
#include "eocal/geo/sensor_model.h"

namespace eocal::calib {

/// What every residual of one solve shares: which terms are free and the
/// values of the held ones. Its parameter block holds the free terms in
/// ParameterLayout order, internal units (a block of exactly the free terms:
/// the five-angle solve's Jets carry five derivatives, whatever the
/// catalogue holds).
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

/// The Gaussian prior on the free terms, as one residual A (x - mean)
/// (ceres::NormalPrior) whose A^T A is `information`: the user's prior
/// (SensorConfig::prior) on the terms it covers and a weak default prior
/// of `default_prior_sizes` characteristic sizes on every other free term
/// (0: none). Rows of A for terms without any prior are zero.
struct SensorPrior {
  Eigen::MatrixXd information;  ///< K x K, 1 / internal unit^2
  Eigen::MatrixXd sqrt_information;  ///< A, K x K
  Eigen::VectorXd mean;         ///< K, internal units
  bool empty() const { return information.size() == 0 || information.isZero(0); }
};
SensorPrior MakeSensorPrior(const SensorConfig& config, double default_prior_sizes);

}  // namespace eocal::calib
