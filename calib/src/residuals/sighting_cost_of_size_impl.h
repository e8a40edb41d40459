// The sighting cost for a free-term block of K terms, its automatic
// derivatives with ceres::Jet. Internal to eocal::calib: each K is
// instantiated in a translation unit of its own (calib/CMakeLists.txt says why).
#pragma once

#include <ceres/jet.h>

#include <memory>
#include <stdexcept>
#include <vector>

#include "eocal/calib/residuals/sighting_residual.h"

namespace eocal::calib::internal {

template <int K, bool kAdjusted>
class SizedSightingCost final : public SightingCost {
 public:
  SizedSightingCost(const SightingResidual& residual, const std::vector<char>* excluded, std::size_t index)
      : SightingCost(K, kAdjusted, excluded, index), residual_(residual) {}

  bool EvaluateAlways(double const* const* parameters, double* residuals, double** jacobians) const override {
    const bool want_terms = jacobians != nullptr && jacobians[0] != nullptr;
    const bool want_target = kAdjusted && jacobians != nullptr && jacobians[1] != nullptr;
    if (!want_terms && !want_target) {
      if constexpr (kAdjusted) return residual_(parameters[0], parameters[1], residuals);
      return residual_(parameters[0], residuals);
    }
    // Forward-mode: one derivative per free term. The target's offset
    // enters linearly, r = W (e(terms) - offset): its Jacobian is -W.
    using Jet = ceres::Jet<double, K>;
    Jet terms[K], r[3];
    for (int k = 0; k < K; ++k) terms[k] = Jet(parameters[0][k], k);
    if constexpr (kAdjusted) {
      if (!residual_.WithOffset(terms, parameters[1], r)) return false;
    } else {
      if (!residual_(terms, r)) return false;
    }
    for (int i = 0; i < 3; ++i) {
      residuals[i] = r[i].a;
      if (want_terms) {
        for (int k = 0; k < K; ++k) jacobians[0][i * K + k] = r[i].v[k];
      }
      if constexpr (kAdjusted) {
        if (want_target) {
          for (int j = 0; j < 3; ++j) jacobians[1][i * 3 + j] = -residual_.sqrt_information()(i, j);
        }
      }
    }
    return true;
  }

 private:
  SightingResidual residual_;
};

template <int K, bool kAdjusted>
class SizedSightingCosts final : public SightingCosts {
  using Cost = SizedSightingCost<K, kAdjusted>;

 public:
  // Raw storage for `capacity` costs, each constructed in place: a cost
  // can be neither copied nor moved (ceres::CostFunction), and Ceres keeps
  // pointers to them.
  explicit SizedSightingCosts(std::size_t capacity)
      : capacity_(capacity), storage_(std::allocator<Cost>().allocate(capacity)) {}
  ~SizedSightingCosts() override {
    std::destroy_n(storage_, size_);
    std::allocator<Cost>().deallocate(storage_, capacity_);
  }
  SizedSightingCosts(const SizedSightingCosts&) = delete;
  SizedSightingCosts& operator=(const SizedSightingCosts&) = delete;

  void Add(const SightingResidual& residual, const std::vector<char>* excluded, std::size_t index) override {
    if (size_ == capacity_) throw std::logic_error("SightingCosts: over capacity");
    std::construct_at(storage_ + size_, residual, excluded, index);
    ++size_;
  }
  const SightingCost& operator[](std::size_t i) const override { return storage_[i]; }
  SightingCost& operator[](std::size_t i) override { return storage_[i]; }
  std::size_t size() const override { return size_; }

 private:
  std::size_t capacity_;
  std::size_t size_ = 0;
  Cost* storage_;
};

template <int K>
std::unique_ptr<SightingCosts> MakeSightingCostsOfSize(bool adjusted_target, std::size_t capacity) {
  if (adjusted_target) return std::make_unique<SizedSightingCosts<K, true>>(capacity);
  return std::make_unique<SizedSightingCosts<K, false>>(capacity);
}

template <int K>
ceres::CostFunction* MakeSightingCostOfSize(const SightingResidual& residual, bool adjusted_target) {
  if (adjusted_target) return new SizedSightingCost<K, true>(residual, nullptr, 0);
  return new SizedSightingCost<K, false>(residual, nullptr, 0);
}

}  // namespace eocal::calib::internal
