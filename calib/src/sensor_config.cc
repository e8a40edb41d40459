#include "eocal/calib/sensor_config.h"

#include <algorithm>
#include <cmath>

namespace eocal::calib {

ParameterLayout::ParameterLayout() { index_.fill(-1); }

ParameterLayout::ParameterLayout(const std::vector<geo::Term>& free) : ParameterLayout() {
  std::array<bool, geo::kNumTerms> chosen{};
  for (const geo::Term t : free) chosen[geo::IndexOf(t)] = true;
  for (const geo::TermInfo& info : geo::kTerms) {
    if (!chosen[geo::IndexOf(info.term)]) continue;
    index_[geo::IndexOf(info.term)] = static_cast<int>(terms_.size());
    terms_.push_back(info.term);
  }
}

ParameterLayout ParameterLayout::PaperAngles() {
  return ParameterLayout(std::vector<geo::Term>(geo::kPaperAngles.begin(), geo::kPaperAngles.end()));
}

ParameterLayout ParameterLayout::AllTerms() {
  std::vector<geo::Term> all;
  for (const geo::TermInfo& info : geo::kTerms) all.push_back(info.term);
  return ParameterLayout(all);
}

bool ParameterLayout::HasPaperAngles() const {
  return std::all_of(geo::kPaperAngles.begin(), geo::kPaperAngles.end(),
                     [this](geo::Term t) { return Contains(t); });
}

Eigen::VectorXd ParameterLayout::Gather(const geo::SensorVector& values) const {
  Eigen::VectorXd free(size());
  for (int i = 0; i < size(); ++i) free[i] = geo::At(values, terms_[i]);
  return free;
}

geo::SensorVector ParameterLayout::Scatter(const Eigen::VectorXd& free,
                                           geo::SensorVector values) const {
  for (int i = 0; i < size(); ++i) geo::At(values, terms_[i]) = free[i];
  return values;
}

Eigen::VectorXd ParameterLayout::TypicalSizes() const {
  Eigen::VectorXd typical(size());
  for (int i = 0; i < size(); ++i) typical[i] = geo::InfoOf(terms_[i]).typical;
  return typical;
}

std::string ParameterLayout::Keys() const {
  std::string keys;
  for (const geo::Term t : terms_) {
    if (!keys.empty()) keys.push_back(',');
    keys.append(geo::KeyOf(t));
  }
  return keys;
}

geo::SensorVector StdOf(const ParameterLayout& layout, const Eigen::MatrixXd& covariance) {
  geo::SensorVector std_values = geo::SensorVector::Zero();
  if (covariance.rows() != layout.size()) return std_values;
  for (int i = 0; i < layout.size(); ++i) {
    geo::At(std_values, layout.term(i)) = std::sqrt(std::max(0.0, covariance(i, i)));
  }
  return std_values;
}

Eigen::MatrixXd CorrelationOf(const Eigen::MatrixXd& covariance) {
  const Eigen::Index n = covariance.rows();
  Eigen::MatrixXd correlation = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      const double d = std::sqrt(covariance(i, i) * covariance(j, j));
      if (i != j) correlation(i, j) = d > 0 ? covariance(i, j) / d : 0;
    }
  }
  return correlation;
}

TermCovariance InLayoutOrder(const std::vector<geo::Term>& terms, const Eigen::MatrixXd& covariance) {
  TermCovariance out;
  if (covariance.size() == 0 || terms.empty()) return out;
  out.layout = ParameterLayout(terms);
  const int n = out.layout.size();
  std::vector<int> at(terms.size());
  for (std::size_t a = 0; a < terms.size(); ++a) at[a] = out.layout.IndexOf(terms[a]);
  out.covariance = Eigen::MatrixXd::Zero(n, n);
  for (std::size_t a = 0; a < terms.size(); ++a) {
    for (std::size_t b = 0; b < terms.size(); ++b) out.covariance(at[a], at[b]) = covariance(a, b);
  }
  return out;
}

}  // namespace eocal::calib

namespace eocal::calib {

TermPrior TermPrior::On(const ParameterLayout& layout) const {
  std::vector<int> kept;  // positions in this prior, in layout order
  TermPrior on;
  on.source = source;
  for (const geo::Term t : layout.terms()) {
    const auto it = std::find(terms.begin(), terms.end(), t);
    if (it == terms.end()) continue;
    kept.push_back(static_cast<int>(it - terms.begin()));
    on.terms.push_back(t);
  }
  const int m = static_cast<int>(kept.size());
  on.mean.resize(m);
  on.covariance.resize(m, m);
  for (int a = 0; a < m; ++a) {
    on.mean[a] = mean[kept[a]];
    for (int b = 0; b < m; ++b) on.covariance(a, b) = covariance(kept[a], kept[b]);
  }
  return on;
}

}  // namespace eocal::calib
