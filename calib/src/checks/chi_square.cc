#include "eocal/calib/checks/chi_square.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace eocal::calib {

double ChiSquareSurvival(double x, int dof) {
  if (dof < 1) throw std::invalid_argument("ChiSquareSurvival: dof must be >= 1");
  if (!(x > 0)) return 1.0;
  if (std::isinf(x)) return 0.0;
  const double half = x / 2;
  double sum = 0, term = 0;
  if (dof % 2 == 0) {
    term = 1;  // (x/2)^0 / 0!
    for (int j = 0; j < dof / 2; ++j) {
      if (j > 0) term *= half / j;
      sum += term;
    }
    return std::min(1.0, std::exp(-half) * sum);
  }
  term = 1;  // x^0 / 1
  for (int j = 0; j < (dof - 1) / 2; ++j) {
    if (j > 0) term *= x / (2 * j + 1);
    sum += term;
  }
  // The odd series starts at j = 0 with x^0/1, multiplied by sqrt(2x/pi).
  return std::min(1.0, std::erfc(std::sqrt(half)) +
                           std::exp(-half) * std::sqrt(2 * x / std::numbers::pi) * sum);
}

double ChiSquareQuantileAbove(double p, int dof) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("ChiSquareQuantileAbove: p must be in (0, 1)");
  double lo = 0, hi = dof + 10.0;
  while (ChiSquareSurvival(hi, dof) > p) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareSurvival(mid, dof) > p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace eocal::calib
