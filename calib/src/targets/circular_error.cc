#include "eocal/calib/targets/circular_error.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace eocal::calib {
namespace {

constexpr int kNodes = 64;

// Gauss-Legendre nodes and weights on [-1, 1] (Golub-Welsch: the
// eigenvalues of the Jacobi matrix of the Legendre recurrence, and the
// first components of its eigenvectors).
struct GaussLegendre {
  std::array<double, kNodes> x{}, w{};
  GaussLegendre() {
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(kNodes, kNodes);
    for (int k = 1; k < kNodes; ++k) {
      const double b = k / std::sqrt(4.0 * k * k - 1.0);
      j(k, k - 1) = j(k - 1, k) = b;
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(j);
    for (int k = 0; k < kNodes; ++k) {
      x[k] = eigen.eigenvalues()[k];
      w[k] = 2 * eigen.eigenvectors()(0, k) * eigen.eigenvectors()(0, k);
    }
  }
};

const GaussLegendre& Quadrature() {
  static const GaussLegendre rule;
  return rule;
}

double StandardNormalDensity(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi); }

}  // namespace

double ProbabilityWithinRadius(double sigma_major, double sigma_minor, double radius) {
  double a = std::abs(sigma_major), b = std::abs(sigma_minor);
  if (a < b) std::swap(a, b);
  if (!(radius > 0)) return 0;
  if (a == 0) return 1;
  // Condition on the minor axis' standardised error z: the major axis must
  // then fall within +/- sqrt(r^2 - b^2 z^2), with probability
  // erf(sqrt(r^2 - b^2 z^2) / (sqrt(2) a)); integrate over z's density where
  // |z| <= r / b. When that limit is within 8.5 (the density beyond is
  // < 1e-15), z = L sin(u) takes the square root's edge away:
  // sqrt(r^2 - b^2 L^2 sin^2 u) = r cos u, dz = L cos u du.
  const GaussLegendre& q = Quadrature();
  const double limit = b > 0 ? radius / b : std::numeric_limits<double>::infinity();
  double sum = 0;
  if (limit <= 8.5) {
    const double half = std::numbers::pi / 2;
    for (int k = 0; k < kNodes; ++k) {
      const double u = half * q.x[k], c = std::cos(u);
      sum += q.w[k] * half * StandardNormalDensity(limit * std::sin(u)) * std::erf(radius * c / (std::sqrt(2.0) * a)) *
             limit * c;
    }
  } else {
    const double half = 8.5;
    for (int k = 0; k < kNodes; ++k) {
      const double z = half * q.x[k];
      sum += q.w[k] * half * StandardNormalDensity(z) *
             std::erf(std::sqrt(std::max(0.0, radius * radius - b * b * z * z)) / (std::sqrt(2.0) * a));
    }
  }
  return std::clamp(sum, 0.0, 1.0);
}

double CircularErrorRadius(double sigma_major, double sigma_minor, double probability) {
  double a = std::abs(sigma_major), b = std::abs(sigma_minor);
  if (a < b) std::swap(a, b);
  if (a == 0) return 0;
  // The root lies between the one-dimensional radius (b = 0) and the
  // circular one (b = a): P is monotone in r and in b.
  const double one_dimensional = std::sqrt(2.0) * a * [&] {
    // erf(x) = p by Newton from a start that is close for p in (0, 1).
    double x = 1.0;
    for (int i = 0; i < 60; ++i) {
      const double step = (std::erf(x) - probability) / (2 / std::sqrt(std::numbers::pi) * std::exp(-x * x));
      x -= step;
      if (std::abs(step) < 1e-15 * x) break;
    }
    return x;
  }();
  const double circular = a * std::sqrt(-2 * std::log(1 - probability));
  double lo = one_dimensional, hi = circular;
  double f_lo = ProbabilityWithinRadius(a, b, lo) - probability, f_hi = ProbabilityWithinRadius(a, b, hi) - probability;
  if (f_lo >= 0) return lo;
  if (f_hi <= 0) return hi;
  // Illinois (regula falsi with the stale end's value halved).
  int side = 0;
  for (int i = 0; i < 100 && hi - lo > 1e-12 * hi; ++i) {
    const double r = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
    const double f = ProbabilityWithinRadius(a, b, r) - probability;
    if (f == 0) return r;
    if (f < 0) {
      lo = r, f_lo = f;
      if (side == -1) f_hi /= 2;
      side = -1;
    } else {
      hi = r, f_hi = f;
      if (side == 1) f_lo /= 2;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

Eigen::Vector2d PrincipalSigmas(const Eigen::Matrix2d& covariance) {
  // Eigen's closed form for a 2 x 2 (the iterative solver costs several
  // times as much, and this runs once per row of geolocate --uncertainty).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen;
  eigen.computeDirect(0.5 * (covariance + covariance.transpose()), Eigen::EigenvaluesOnly);
  const Eigen::Vector2d v = eigen.eigenvalues().cwiseMax(0.0);
  return {std::sqrt(v[1]), std::sqrt(v[0])};
}

namespace {

// g(q) = CE90 / s_major as a function of q = s_minor / s_major in [0, 1],
// sampled exactly at kSamples + 1 points with its slope (central
// differences of the exact function at a step far below the grid's), and
// interpolated by cubic Hermite pieces.
class Ce90Curve {
 public:
  static constexpr int kSamples = 512;
  Ce90Curve() {
    for (int k = 0; k <= kSamples; ++k) {
      const double q = static_cast<double>(k) / kSamples;
      g_[k] = CircularErrorRadius(1.0, q, 0.9);
      const double h = 1e-5;
      const double lo = std::max(0.0, q - h), hi = std::min(1.0, q + h);
      slope_[k] = (CircularErrorRadius(1.0, hi, 0.9) - CircularErrorRadius(1.0, lo, 0.9)) / (hi - lo);
    }
  }
  double operator()(double q) const {
    const double t = std::clamp(q, 0.0, 1.0) * kSamples;
    const int k = std::min(kSamples - 1, static_cast<int>(t));
    const double s = t - k, h = 1.0 / kSamples;
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * g_[k] + (s3 - 2 * s2 + s) * h * slope_[k] + (-2 * s3 + 3 * s2) * g_[k + 1] +
           (s3 - s2) * h * slope_[k + 1];
  }

 private:
  std::array<double, kSamples + 1> g_{}, slope_{};
};

}  // namespace

double Ce90(double sigma_major, double sigma_minor) {
  static const Ce90Curve curve;
  double a = std::abs(sigma_major), b = std::abs(sigma_minor);
  if (a < b) std::swap(a, b);
  if (a == 0) return 0;
  return a * curve(b / a);
}

double Ce90(const Eigen::Matrix2d& horizontal_covariance) {
  const Eigen::Vector2d s = PrincipalSigmas(horizontal_covariance);
  return Ce90(s[0], s[1]);
}

}  // namespace eocal::calib
