// The chi-square distribution with an integer number of degrees of freedom:
// what the variance factor, the model check's score test, Monte Carlo
// coverage and calibration comparisons are judged against.
#pragma once

namespace eocal::calib {

/// P(X > x) for X chi-square with `dof` >= 1 degrees of freedom, in closed
/// form (Abramowitz and Stegun 26.4.4 and 26.4.5):
///   even dof: exp(-x/2) sum_{j < dof/2} (x/2)^j / j!
///   odd dof:  erfc(sqrt(x/2)) + exp(-x/2) sqrt(2x/pi) sum_{j < (dof-1)/2} x^j / (3 5 ... (2j+1))
/// accurate to rounding for the dof eocal uses (up to 100; x below ~1400).
double ChiSquareSurvival(double x, int dof);

/// The x with ChiSquareSurvival(x, dof) = p, for p in (0, 1), by bisection
/// to 1e-12 relative.
double ChiSquareQuantileAbove(double p, int dof);

}  // namespace eocal::calib
