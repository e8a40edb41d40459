// CE90 and LE90: the radius of the horizontal circle, and the half-height of
// the vertical interval, that hold a target's error with probability 0.90.
//
// For an elliptical horizontal error (a zero-mean bivariate normal with
// principal sigmas s_major >= s_minor) the circle's radius has no closed
// form. The usual figures are approximations: 2.1460 sigma assumes a circle,
// and GIS libraries interpolate a 21-entry table of s_minor / s_major. eocal
// solves P(|e| <= r) = p for r: P by Gauss-Legendre quadrature of the
// conditional normal (exact to ~1e-14), r by a bracketed root search
// between the one-dimensional and the circular limits. The probability is
// a function of the ratio q = s_minor / s_major alone (CE90 = s_major g(q)),
// so a fast evaluator samples the exact g on a fine grid once and
// interpolates it (cubic Hermite, relative error below 1e-9,
// tests/calib/circular_error_test.cc) for files of millions of rows.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace eocal::calib {

/// 1.6448536...: the two-sided 90 % point of the standard normal; LE90 =
/// this x sigma_up.
inline constexpr double kLe90PerSigma = 1.6448536269514722;

/// P(|e| <= radius) for e ~ N(0, diag(sigma_major^2, sigma_minor^2)), any
/// order of the two sigmas (>= 0).
double ProbabilityWithinRadius(double sigma_major, double sigma_minor, double radius);

/// The radius r with P(|e| <= r) = probability (in (0, 1)), solved to a
/// relative 1e-12.
double CircularErrorRadius(double sigma_major, double sigma_minor, double probability = 0.9);

/// The principal sigmas (major, minor) of a 2 x 2 covariance (m^2).
Eigen::Vector2d PrincipalSigmas(const Eigen::Matrix2d& covariance);

/// CE90 of horizontal errors, fast: the exact function of the sigmas' ratio
/// sampled once (on first use, ~10 ms) and interpolated. Thread-safe.
double Ce90(double sigma_major, double sigma_minor);
/// CE90 of a 2 x 2 horizontal covariance (m^2, east-north).
double Ce90(const Eigen::Matrix2d& horizontal_covariance);

}  // namespace eocal::calib
