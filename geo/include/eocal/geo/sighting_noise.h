// The random errors of a sighting's measured quantities.
#pragma once

#include <Eigen/Core>

#include "eocal/geo/measured_quantity.h"

namespace eocal::geo {

/// A value per quantity with a random error (the first kNumNoisy of
/// kQuantities), in their order.
using NoiseVector = Eigen::Matrix<double, kNumNoisy, 1>;
/// The derivative of a target's three coordinates with respect to the
/// quantities with a random error (metres per internal unit).
using MeasurementsJacobian = Eigen::Matrix<double, 3, kNumNoisy>;

/// 1-sigma random errors of the measured quantities that have one, normal
/// and independent between quantities, in eocal's internal units (radians,
/// metres). The default is each quantity's Table 1 sigma
/// (measured_quantity.h), independent from one sighting to the next.
///
/// A quantity with a correlation time tau > 0 has an error that is a
/// first-order Gauss-Markov process in the sightings' time:
/// cov(e(t_i), e(t_j)) = sigma^2 exp(-|t_i - t_j| / tau) (docs/formats.md,
/// the noise file). tau = 0 is independent (white) noise.
struct SightingNoise {
  /// Indexed by IndexOf(Quantity), for the noisy quantities.
  NoiseVector sigma = Table1();
  /// Each quantity's correlation time (s); 0: independent between sightings.
  NoiseVector correlation_time_s = NoiseVector::Zero();

  /// Some quantity's error is correlated in time.
  bool IsCorrelated() const { return (correlation_time_s.array() > 0).any(); }
  /// The same sigmas with every correlated quantity's set to zero: what is
  /// independent from one sighting to the next.
  SightingNoise WhitePart() const {
    SightingNoise white = *this;
    for (int i = 0; i < kNumNoisy; ++i) {
      if (correlation_time_s[i] > 0) white.sigma[i] = 0;
    }
    white.correlation_time_s.setZero();
    return white;
  }

  double& operator[](Quantity q) { return sigma[IndexOf(q)]; }
  double operator[](Quantity q) const { return sigma[IndexOf(q)]; }

  /// The paper's Table 1 (each row's table1_sigma), internal units.
  static NoiseVector Table1() {
    NoiseVector v;
    for (int i = 0; i < kNumNoisy; ++i) v[i] = kQuantities[i].table1_sigma * kQuantities[i].internal_per_file_unit;
    return v;
  }
};

}  // namespace eocal::geo
