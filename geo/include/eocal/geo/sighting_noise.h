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

/// 1-sigma random errors of the measured quantities that have one, assumed
/// independent and normal, in eocal's internal units (radians, metres). The
/// default is each quantity's Table 1 sigma (measured_quantity.h).
struct SightingNoise {
  /// Indexed by IndexOf(Quantity), for the noisy quantities.
  NoiseVector sigma = Table1();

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
