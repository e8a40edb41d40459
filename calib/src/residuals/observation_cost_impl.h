// The observation costs' automatic derivatives with ceres::Jet. Internal to
// eocal::calib. Included by the translation units that instantiate them:
// one per fixed block size K (observation_cost_of_size_impl.h;
// calib/CMakeLists.txt says why) and the dynamic fallback's
// (dynamic_observation_cost.cc), and by nothing else, so that no unit
// without their inlining limits instantiates a Jet chain.
#pragma once

#include <ceres/jet.h>

#include <algorithm>
#include <array>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

#include "eocal/calib/residuals/observation_cost.h"
#include "eocal/calib/residuals/observation_kinds.h"

namespace eocal::calib::internal {

inline bool SameValue(double a, double b) { return a == b; }
template <int N>
bool SameValue(const ceres::Jet<double, N>& a, const ceres::Jet<double, N>& b) {
  return a.a == b.a && a.v == b.v;  // Jet's operator== compares the value alone
}

/// The sensor model of `sensor` with the free terms `free_terms`. It does
/// not depend on the observation, and Ceres evaluates every residual of a
/// pass at the same parameters: so it is built once per thread and value,
/// not once per observation (the rotations are ~40 % of a residual). The
/// cache is keyed on every term's value, derivatives included, and the
/// active set, so a model is reused only for exactly the terms it was
/// built from.
template <typename T>
const geo::SensorModelT<T>& ModelOf(const SensorBlock& sensor, const T* free_terms) {
  struct Cache {
    geo::SensorVector held;
    geo::TermSet active;
    std::vector<geo::Term> free;
    std::array<T, geo::kNumTerms> free_values;
    geo::SensorModelT<T> model;
    bool valid = false;
  };
  static thread_local Cache cache;
  const ParameterLayout& layout = sensor.layout;
  const int k = layout.size();
  bool same =
      cache.valid && cache.active == sensor.active && cache.held == sensor.held && cache.free == layout.terms();
  for (int i = 0; same && i < k; ++i) same = SameValue(free_terms[i], cache.free_values[i]);
  if (!same) {
    geo::SensorVectorT<T> terms = sensor.held.template cast<T>();
    for (int i = 0; i < k; ++i) geo::At(terms, layout.term(i)) = cache.free_values[i] = free_terms[i];
    cache.held = sensor.held;
    cache.active = sensor.active;
    cache.free = layout.terms();
    cache.model = geo::SensorModelT<T>(terms, sensor.active);
    cache.valid = true;
  }
  return cache.model;
}

/// r = W e for the kind's rows.
template <int kRows, typename T>
void Whiten(const Eigen::Matrix3d& w, const T* e, T* r) {
  const Eigen::Map<const Eigen::Matrix<T, kRows, 1>> error(e);
  Eigen::Map<Eigen::Matrix<T, kRows, 1>> residual(r);
  if constexpr (kRows == 3) {
    residual = w * error;
  } else {
    residual = w.topLeftCorner<kRows, kRows>() * error;
  }
}

/// What every cost of kind `Kind` shares: which observation, of what.
template <class Kind, bool kAdjusted>
class KindCost : public ObservationCost {
 public:
  static constexpr int kRows = Kind::kRows;
  KindCost(int free_terms, const PreparedObservations* observations, const SensorBlock* sensor, std::size_t index,
           const std::vector<char>* excluded)
      : ObservationCost(kRows, free_terms, kAdjusted, excluded, index),
        observations_(observations),
        sensor_(sensor),
        index_(index) {}

 protected:
  // The residual (doubles, no derivatives).
  void Residual(double const* const* parameters, double* residuals) const {
    double e[kRows];
    Kind::Error(*observations_, index_, ModelOf(*sensor_, parameters[0]), e);
    if constexpr (kAdjusted) Kind::AddTarget(*observations_, index_, parameters[1], e);
    Whiten<kRows>(observations_->sqrt_information[index_], e, residuals);
  }
  // The residual of Jets whose derivatives the caller seeded in `terms`.
  template <typename Jet>
  void Residual(const Jet* terms, const double* offset, Jet* r) const {
    Jet e[kRows];
    Kind::Error(*observations_, index_, ModelOf(*sensor_, terms), e);
    if constexpr (kAdjusted) Kind::AddTarget(*observations_, index_, offset, e);
    Whiten<kRows>(observations_->sqrt_information[index_], e, r);
  }
  // W A, row-major rows x 3.
  void TargetJacobian(double* out) const {
    const Eigen::Matrix3d& w = observations_->sqrt_information[index_];
    if constexpr (Kind::kOffsetEntersAsMinusIdentity) {
      // r = W (e - offset): -W exactly.
      for (int i = 0; i < kRows; ++i) {
        for (int j = 0; j < 3; ++j) out[i * 3 + j] = -w(i, j);
      }
    } else {
      Eigen::Matrix<double, kRows, 3, Eigen::RowMajor> a;
      Kind::TargetJacobian(*observations_, index_, a.data());
      Eigen::Map<Eigen::Matrix<double, kRows, 3, Eigen::RowMajor>> whitened(out);
      whitened = w.topLeftCorner<kRows, kRows>() * a;
    }
  }

  const PreparedObservations* observations_;
  const SensorBlock* sensor_;
  std::size_t index_;
};

/// A block of K free terms: forward mode, one derivative per free term.
template <class Kind, int K, bool kAdjusted>
class SizedObservationCost final : public KindCost<Kind, kAdjusted> {
  using Base = KindCost<Kind, kAdjusted>;

 public:
  SizedObservationCost(const PreparedObservations* observations, const SensorBlock* sensor, std::size_t index,
                       const std::vector<char>* excluded)
      : Base(K, observations, sensor, index, excluded) {}

  bool EvaluateAlways(double const* const* parameters, double* residuals, double** jacobians) const override {
    const bool want_terms = jacobians != nullptr && jacobians[0] != nullptr;
    const bool want_target = kAdjusted && jacobians != nullptr && jacobians[1] != nullptr;
    if (!want_terms && !want_target) {
      this->Residual(parameters, residuals);
      return true;
    }
    using Jet = ceres::Jet<double, K>;
    Jet terms[K], r[Base::kRows];
    for (int k = 0; k < K; ++k) terms[k] = Jet(parameters[0][k], k);
    this->Residual(terms, kAdjusted ? parameters[1] : nullptr, r);
    for (int i = 0; i < Base::kRows; ++i) {
      residuals[i] = r[i].a;
      if (want_terms) {
        for (int k = 0; k < K; ++k) jacobians[0][i * K + k] = r[i].v[k];
      }
    }
    if (want_target) this->TargetJacobian(jacobians[1]);
    return true;
  }
};

/// Any number of free terms: in passes of kStride derivatives at a time
/// (as ceres::DynamicAutoDiffCostFunction does). The fallback for a block
/// size the build has no fixed-size code for: slower, never wrong.
template <class Kind, bool kAdjusted>
class DynamicObservationCost final : public KindCost<Kind, kAdjusted> {
  using Base = KindCost<Kind, kAdjusted>;
  static constexpr int kStride = 4;

 public:
  DynamicObservationCost(int free_terms, const PreparedObservations* observations, const SensorBlock* sensor,
                         std::size_t index, const std::vector<char>* excluded)
      : Base(free_terms, observations, sensor, index, excluded), free_terms_(free_terms) {}

  bool EvaluateAlways(double const* const* parameters, double* residuals, double** jacobians) const override {
    const bool want_terms = jacobians != nullptr && jacobians[0] != nullptr;
    const bool want_target = kAdjusted && jacobians != nullptr && jacobians[1] != nullptr;
    this->Residual(parameters, residuals);
    if (want_terms) {
      using Jet = ceres::Jet<double, kStride>;
      std::vector<Jet> terms(free_terms_);
      Jet r[Base::kRows];
      for (int first = 0; first < free_terms_; first += kStride) {
        for (int k = 0; k < free_terms_; ++k) {
          terms[k] = Jet(parameters[0][k]);
          if (k >= first && k < first + kStride) terms[k].v[k - first] = 1;
        }
        this->Residual(terms.data(), kAdjusted ? parameters[1] : nullptr, r);
        for (int i = 0; i < Base::kRows; ++i) {
          for (int k = first; k < std::min(free_terms_, first + kStride); ++k) {
            jacobians[0][i * free_terms_ + k] = r[i].v[k - first];
          }
        }
      }
    }
    if (want_target) this->TargetJacobian(jacobians[1]);
    return true;
  }

 private:
  int free_terms_;
};

/// Contiguous storage of costs of one type, each constructed in place: a
/// cost can be neither copied nor moved (ceres::CostFunction), and Ceres
/// keeps pointers to them.
template <class Cost>
class CostStore final : public ObservationCosts {
 public:
  template <typename Make>
  CostStore(std::size_t capacity, Make make)
      : capacity_(capacity), storage_(std::allocator<Cost>().allocate(capacity)), make_(std::move(make)) {}
  ~CostStore() override {
    std::destroy_n(storage_, size_);
    std::allocator<Cost>().deallocate(storage_, capacity_);
  }
  CostStore(const CostStore&) = delete;
  CostStore& operator=(const CostStore&) = delete;

  void Add(std::size_t index, const std::vector<char>* excluded) override {
    if (size_ == capacity_) throw std::logic_error("ObservationCosts: over capacity");
    make_(storage_ + size_, index, excluded);
    ++size_;
  }
  const ObservationCost& operator[](std::size_t i) const override { return storage_[i]; }
  std::size_t size() const override { return size_; }

 private:
  std::size_t capacity_;
  Cost* storage_;
  std::size_t size_ = 0;
  std::function<void(Cost*, std::size_t, const std::vector<char>*)> make_;
};

}  // namespace eocal::calib::internal
