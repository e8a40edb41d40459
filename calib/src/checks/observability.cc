#include "eocal/calib/checks/observability.h"

#include "eocal/calib/blocks/scaled_inverse.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace eocal::calib {
namespace {

std::string Key(geo::Term t) { return std::string(geo::KeyOf(t)); }

// Characteristic sizes and file scales agree for the terms of `terms`: one
// unit and one size, so plain sums and differences are meaningful.
bool AlikeTerms(const std::vector<geo::Term>& terms) {
  for (const geo::Term t : terms) {
    const geo::TermInfo &a = geo::InfoOf(t), &b = geo::InfoOf(terms.front());
    if (a.unit != b.unit || a.typical != b.typical) return false;
  }
  return true;
}

Combination Evaluate(const ParameterLayout& layout, const Eigen::VectorXd& c, geo::Term lead,
                     const Eigen::MatrixXd& covariance, const geo::SensorVector& values) {
  Combination out;
  out.layout = layout;
  out.coefficients = c;
  out.lead = lead;
  out.value = c.dot(layout.Gather(values));
  out.std = std::sqrt(std::max(0.0, c.dot(covariance * c)));
  return out;
}

// Whether the combination `c` is determined: its 1-sigma within the size
// a weak direction is judged by (weak_direction_sizes of its lead term's
// characteristic size: 0.05 deg for an angle). A flight of five sightings
// "determines" pos_yaw + gimbal_azimuth to +/- 2 deg, which is no claim to
// make.
bool IsDetermined(const Combination& c, const ObservabilityOptions& options) {
  return c.std <= options.weak_direction_sizes * geo::InfoOf(c.lead).typical;
}

// "; well determined: ...", or what is not, for the combinations `cs`.
std::string DeterminedList(const std::vector<Combination>& cs, const ObservabilityOptions& options) {
  std::string well, not_well;
  for (const Combination& c : cs) {
    std::string& list = IsDetermined(c, options) ? well : not_well;
    list += (list.empty() ? " " : "; ") + c.DescribeWithValue();
  }
  std::string text;
  if (!well.empty()) text += "; well determined:" + well;
  if (!not_well.empty()) text += "; not determined either (1-sigma beyond its lead term's size):" + not_well;
  return text;
}

// The weak direction of eigenvector k (below the weakest information),
// with the combinations orthogonal to it that are determined, and its
// warning; the pairs it names join `named_pairs`.
WeakDirection WeakDirectionOf(const Observability& o, int k, double floor, const ObservabilityOptions& options,
                              const geo::SensorVector& values, std::vector<std::pair<int, int>>& named_pairs,
                              std::string& warning) {
  const ParameterLayout& layout = o.layout;
  const int n = layout.size();
  const Eigen::VectorXd d = layout.TypicalSizes();
  WeakDirection w;
  w.direction = o.eigenvectors.col(k);
  int top = 0;
  w.direction.cwiseAbs().maxCoeff(&top);
  if (w.direction[top] < 0) w.direction = -w.direction;
  w.std_sizes = o.eigenvalues[k] > floor ? 1 / std::sqrt(o.eigenvalues[k]) : std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    if (std::abs(w.direction[i]) > options.involvement) w.involved.push_back(layout.term(i));
  }
  // For each other involved term i: in scaled coordinates z = x / typical,
  // z_i - (w_i / w_top) z_top is orthogonal to w, hence determined. In
  // internal units, with term i's coefficient 1:
  //   x_i - (w_i / w_top) (typical_i / typical_top) x_top.
  for (const geo::Term t : w.involved) {
    const int i = layout.IndexOf(t);
    if (i == top) continue;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    c[i] = 1;
    c[top] = -w.direction[i] / w.direction[top] * d[i] / d[top];
    w.determined.push_back(Evaluate(layout, c, t, o.covariance, values));
    named_pairs.emplace_back(std::min(i, top), std::max(i, top));
  }
  // 1-sigma along the direction, as each involved term moves along it.
  std::string along;
  if (std::isinf(w.std_sizes)) {
    along = "unbounded";
  } else if (AlikeTerms(w.involved)) {
    along = FormatTermValue(w.involved.front(), w.std_sizes * geo::InfoOf(w.involved.front()).typical);
  } else {
    for (const geo::Term t : w.involved) {
      const int i = layout.IndexOf(t);
      along += (along.empty() ? "" : ", ") + Key(t) + " " + FormatTermValue(t, w.std_sizes * d[i] * std::abs(w.direction[i]));
    }
  }
  if (w.involved.size() < 2) {
    warning = Key(layout.term(top)) + " is poorly determined by this geometry (1-sigma " + along + ")";
    return w;
  }
  warning = "poorly separated:";
  for (std::size_t m = 0; m < w.involved.size(); ++m) {
    warning += (m == 0 ? " " : m + 1 == w.involved.size() ? " and " : ", ") + Key(w.involved[m]);
  }
  warning += " (1-sigma along their weak direction " + along + ")" + DeterminedList(w.determined, options);
  return w;
}

// The pairs correlated beyond the limit, each with the combination that is
// determined; a warning for each no weak direction already named.
void CorrelatedPairs(const ObservabilityOptions& options, const geo::SensorVector& values,
                     const std::vector<std::pair<int, int>>& named_pairs, Observability& o) {
  const ParameterLayout& layout = o.layout;
  const int n = layout.size();
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const double r = o.correlation(a, b);
      if (std::abs(r) <= options.correlation_limit) continue;
      // Moving together: the difference is determined; against: the sum.
      // Terms of one unit and size add plainly; others in their 1-sigmas.
      Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
      c[a] = 1;
      const double sign = r > 0 ? -1 : 1;
      c[b] = AlikeTerms({layout.term(a), layout.term(b)})
                 ? sign
                 : sign * std::sqrt(o.covariance(a, a) / std::max(o.covariance(b, b), 1e-300));
      CorrelatedPair pair{layout.term(a), layout.term(b), r, Evaluate(layout, c, layout.term(a), o.covariance, values)};
      o.correlated_pairs.push_back(pair);
      if (std::find(named_pairs.begin(), named_pairs.end(), std::make_pair(a, b)) != named_pairs.end()) continue;
      char correlation[16];
      std::snprintf(correlation, sizeof correlation, "%.3f", r);
      o.warnings.push_back(Key(layout.term(a)) + " and " + Key(layout.term(b)) + " are correlated " + correlation +
                           "; their " + (r > 0 ? "difference " : "sum ") + pair.determined.DescribeWithValue() +
                           (IsDetermined(pair.determined, options)
                                ? " is well determined"
                                : " is not determined either (its 1-sigma beyond " +
                                      FormatTermValue(pair.determined.lead,
                                                      options.weak_direction_sizes * geo::InfoOf(pair.determined.lead).typical) +
                                      ")"));
    }
  }
}

}  // namespace

std::string FormatTermValue(geo::Term t, double internal) {
  const geo::TermInfo& info = geo::InfoOf(t);
  char text[48];
  std::snprintf(text, sizeof text, "%.*f %s", info.decimals, internal / info.internal_per_file_unit,
                std::string(info.unit).c_str());
  return text;
}

std::string Combination::Describe() const {
  // In file units: x_internal = x_file * s, so the coefficient of term k in
  // the lead's file unit is c_k s_k / s_lead.
  const double lead_scale = geo::InfoOf(lead).internal_per_file_unit;
  std::string text;
  for (int i = 0; i < layout.size(); ++i) {
    const double c = coefficients[i] * geo::InfoOf(layout.term(i)).internal_per_file_unit / lead_scale;
    if (std::abs(c) < 1e-12) continue;
    const bool unit = std::abs(std::abs(c) - 1) < 0.005;
    char coefficient[32];
    std::snprintf(coefficient, sizeof coefficient, "%.3g ", std::abs(c));
    if (text.empty()) {
      text += (c < 0 ? "-" : "");
    } else {
      text += (c < 0 ? " - " : " + ");
    }
    if (!unit) text += coefficient;
    text += Key(layout.term(i));
  }
  return text;
}

std::string Combination::DescribeWithValue() const {
  const geo::TermInfo& info = geo::InfoOf(lead);
  char text[96];
  std::snprintf(text, sizeof text, " = %.*f +/- %.*f %s", info.decimals,
                value / info.internal_per_file_unit, info.decimals,
                std / info.internal_per_file_unit, std::string(info.unit).c_str());
  return Describe() + text;
}

bool Observability::Confounds(const std::vector<geo::Term>& terms) const {
  return std::any_of(weak_directions.begin(), weak_directions.end(), [&](const WeakDirection& w) {
    return std::all_of(terms.begin(), terms.end(), [&](geo::Term t) {
      return std::find(w.involved.begin(), w.involved.end(), t) != w.involved.end();
    });
  });
}

Observability AnalyseObservability(const Eigen::MatrixXd& information,
                                   const ParameterLayout& layout, const geo::SensorVector& values,
                                   const ObservabilityOptions& options) {
  Observability o;
  o.layout = layout;
  const int n = layout.size();
  // Pseudo-inverse: directions with no information carry no variance here;
  // they are reported as weak directions instead.
  const ScaledInverse inverse = InvertScaled(information, layout.TypicalSizes(), 1e-12);
  o.eigenvalues = inverse.eigenvalues.cwiseMax(0.0);
  o.eigenvectors = inverse.eigenvectors;
  const double largest = n ? o.eigenvalues[n - 1] : 0.0;
  o.condition_number = n && o.eigenvalues[0] > 0 ? largest / o.eigenvalues[0]
                                                 : std::numeric_limits<double>::infinity();
  const double floor = 1e-12 * largest;
  o.covariance = inverse.inverse;
  o.correlation = CorrelationOf(o.covariance);

  const double weakest_information = 1.0 / (options.weak_direction_sizes * options.weak_direction_sizes);
  std::vector<std::pair<int, int>> named_pairs;
  for (int k = 0; k < n; ++k) {
    if (o.eigenvalues[k] >= weakest_information) continue;
    std::string warning;
    o.weak_directions.push_back(WeakDirectionOf(o, k, floor, options, values, named_pairs, warning));
    o.warnings.push_back(warning);
  }
  CorrelatedPairs(options, values, named_pairs, o);
  return o;
}

}  // namespace eocal::calib
