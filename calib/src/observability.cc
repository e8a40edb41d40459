#include "eocal/calib/observability.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>

namespace eocal::calib {
namespace {

std::string Key(int i) { return std::string(geo::kParameters[i].key); }

std::string Degrees(double rad) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4f", rad * geo::kDegPerRad);
  return text;
}

Combination Evaluate(const Vector5d& c, const Matrix5d& covariance,
                     const geo::InstallationErrors& estimate) {
  Combination out;
  out.coefficients = c;
  out.value_rad = c.dot(estimate);
  out.std_rad = std::sqrt(std::max(0.0, c.dot(covariance * c)));
  return out;
}

}  // namespace

std::string Combination::Describe() const {
  std::string text;
  for (int i = 0; i < geo::kNumParameters; ++i) {
    const double c = coefficients[i];
    if (std::abs(c) < 1e-12) continue;
    const bool unit = std::abs(std::abs(c) - 1) < 0.005;
    char coefficient[32];
    std::snprintf(coefficient, sizeof coefficient, "%.2f ", std::abs(c));
    if (text.empty()) {
      text += (c < 0 ? "-" : "");
    } else {
      text += (c < 0 ? " - " : " + ");
    }
    if (!unit) text += coefficient;
    text += Key(i);
  }
  return text;
}

Matrix5d CorrelationOf(const Matrix5d& covariance) {
  Matrix5d correlation = Matrix5d::Identity();
  for (int i = 0; i < geo::kNumParameters; ++i) {
    for (int j = 0; j < geo::kNumParameters; ++j) {
      const double d = std::sqrt(covariance(i, i) * covariance(j, j));
      if (i != j) correlation(i, j) = d > 0 ? covariance(i, j) / d : 0;
    }
  }
  return correlation;
}

Observability AnalyseObservability(const Matrix5d& information,
                                   const geo::InstallationErrors& estimate_rad,
                                   const ObservabilityOptions& options) {
  Observability o;
  const Eigen::SelfAdjointEigenSolver<Matrix5d> eigen(information);
  o.eigenvalues = eigen.eigenvalues().cwiseMax(0.0);
  o.eigenvectors = eigen.eigenvectors();
  const double largest = o.eigenvalues[geo::kNumParameters - 1];
  o.condition_number = o.eigenvalues[0] > 0 ? largest / o.eigenvalues[0]
                                            : std::numeric_limits<double>::infinity();
  // Pseudo-inverse: directions with no information carry no variance here;
  // they are reported as weak directions instead.
  const double floor = 1e-12 * largest;
  for (int k = 0; k < geo::kNumParameters; ++k) {
    if (o.eigenvalues[k] > floor) {
      o.covariance_rad2 += o.eigenvectors.col(k) * o.eigenvectors.col(k).transpose() / o.eigenvalues[k];
    }
  }
  o.correlation = CorrelationOf(o.covariance_rad2);

  const double weakest_information =
      1.0 / (options.weak_direction_std_rad * options.weak_direction_std_rad);
  std::vector<std::pair<int, int>> named_pairs;
  for (int k = 0; k < geo::kNumParameters; ++k) {
    if (o.eigenvalues[k] >= weakest_information) continue;
    WeakDirection w;
    w.direction = o.eigenvectors.col(k);
    int top = 0;
    w.direction.cwiseAbs().maxCoeff(&top);
    if (w.direction[top] < 0) w.direction = -w.direction;
    w.std_rad = o.eigenvalues[k] > floor ? 1 / std::sqrt(o.eigenvalues[k])
                                         : std::numeric_limits<double>::infinity();
    for (int i = 0; i < geo::kNumParameters; ++i) {
      if (std::abs(w.direction[i]) > options.involvement) w.involved.push_back(geo::kParameters[i].index);
    }
    // For each other involved parameter i: d_i - (w_i / w_top) d_top is
    // orthogonal to w, hence determined.
    for (const geo::Parameter i : w.involved) {
      if (i == top) continue;
      Vector5d c = Vector5d::Zero();
      c[i] = 1;
      c[top] = -w.direction[i] / w.direction[top];
      w.determined.push_back(Evaluate(c, o.covariance_rad2, estimate_rad));
      named_pairs.emplace_back(std::min<int>(i, top), std::max<int>(i, top));
    }
    std::string text;
    if (w.involved.size() < 2) {
      text = Key(top) + " is poorly determined by this geometry (1-sigma " +
             (std::isinf(w.std_rad) ? std::string("unbounded") : Degrees(w.std_rad) + " deg") + ")";
    } else {
      text = "poorly separated:";
      for (std::size_t m = 0; m < w.involved.size(); ++m) {
        text += (m == 0 ? " " : m + 1 == w.involved.size() ? " and " : ", ") + Key(w.involved[m]);
      }
      text += " (1-sigma along their weak direction " +
              (std::isinf(w.std_rad) ? std::string("unbounded") : Degrees(w.std_rad) + " deg") +
              "); well determined:";
      for (std::size_t m = 0; m < w.determined.size(); ++m) {
        const Combination& c = w.determined[m];
        text += (m == 0 ? " " : "; ") + c.Describe() + " = " + Degrees(c.value_rad) + " +/- " +
                Degrees(c.std_rad) + " deg";
      }
    }
    o.warnings.push_back(text);
    o.weak_directions.push_back(std::move(w));
  }

  for (int a = 0; a < geo::kNumParameters; ++a) {
    for (int b = a + 1; b < geo::kNumParameters; ++b) {
      const double r = o.correlation(a, b);
      if (std::abs(r) <= options.correlation_limit) continue;
      CorrelatedPair pair{geo::kParameters[a].index, geo::kParameters[b].index, r, {}};
      Vector5d c = Vector5d::Zero();
      c[a] = 1;
      c[b] = r > 0 ? -1 : 1;  // moving together: the difference is determined
      pair.determined = Evaluate(c, o.covariance_rad2, estimate_rad);
      o.correlated_pairs.push_back(pair);
      bool already_named = false;
      for (const auto& p : named_pairs) already_named |= (p == std::make_pair(a, b));
      if (already_named) continue;
      char correlation[16];
      std::snprintf(correlation, sizeof correlation, "%.3f", r);
      o.warnings.push_back(Key(a) + " and " + Key(b) + " are correlated " + correlation +
                           "; their " + (r > 0 ? "difference " : "sum ") +
                           pair.determined.Describe() + " = " +
                           Degrees(pair.determined.value_rad) + " +/- " +
                           Degrees(pair.determined.std_rad) + " deg is well determined");
    }
  }
  return o;
}

}  // namespace eocal::calib
