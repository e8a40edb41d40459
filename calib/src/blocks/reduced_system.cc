#include "eocal/calib/blocks/reduced_system.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>

namespace eocal::calib {

NormalEquationSums::NormalEquationSums(int free_terms, bool with_gradient)
    : k_(free_terms),
      with_gradient_(with_gradient),
      h_ss_(Eigen::MatrixXd::Zero(free_terms, free_terms)),
      g_s_(Eigen::VectorXd::Zero(free_terms)) {}

NormalEquationSums::BlockSums& NormalEquationSums::Of(int block) {
  if (block != last_) {
    last_slot_ = -1;
    if (slot_of_.empty()) {
      const auto it = std::find(blocks_.begin(), blocks_.end(), block);
      if (it != blocks_.end()) last_slot_ = static_cast<int>(it - blocks_.begin());
    } else if (const auto it = slot_of_.find(block); it != slot_of_.end()) {
      last_slot_ = it->second;
    }
    if (last_slot_ < 0) {
      last_slot_ = static_cast<int>(blocks_.size());
      blocks_.push_back(block);
      block_sums_.emplace_back().h_ps = Eigen::MatrixXd::Zero(3, k_);
      if (blocks_.size() == 17) {
        for (int s = 0; s < 17; ++s) slot_of_.emplace(blocks_[s], s);
      } else if (blocks_.size() > 17) {
        slot_of_.emplace(block, last_slot_);
      }
    }
    last_ = block;
  }
  return block_sums_[last_slot_];
}

template <int kRows>
void NormalEquationSums::AddRows(const WhitenedRows& rows, double w) {
  const int k = k_;
  using SensorJacobian = Eigen::Matrix<double, kRows, Eigen::Dynamic, Eigen::RowMajor, kRows, geo::kNumTerms>;
  const Eigen::Map<const SensorJacobian> j(rows.sensor_jacobian, kRows, k);
  const Eigen::Map<const Eigen::Matrix<double, kRows, 1>> r(rows.residual);
  // J^T J of a few rows, upper triangle: cheaper written out than a
  // general dynamic-size product.
  for (int x = 0; x < k; ++x) {
    for (int y = x; y < k; ++y) {
      double sum = j(0, x) * j(0, y);
      for (int i = 1; i < kRows; ++i) sum += j(i, x) * j(i, y);
      h_ss_(x, y) += w * sum;
    }
  }
  if (with_gradient_) g_s_.noalias() += w * (j.transpose() * r);
  if (rows.block < 0) return;
  const Eigen::Matrix<double, kRows, 3> j_p =
      Eigen::Map<const Eigen::Matrix<double, kRows, 3, Eigen::RowMajor>>(rows.target_jacobian);
  BlockSums& b = Of(rows.block);
  b.h_pp.noalias() += w * (j_p.transpose() * j_p);
  b.h_ps.noalias() += w * (j_p.transpose() * j);
  if (with_gradient_) b.g_p.noalias() += w * (j_p.transpose() * r);
}

void NormalEquationSums::Add(const WhitenedRows& rows, double w) {
  switch (rows.rows) {
    case 1:
      return AddRows<1>(rows, w);
    case 2:
      return AddRows<2>(rows, w);
    default:
      return AddRows<3>(rows, w);
  }
}

void NormalEquationSums::Merge(const NormalEquationSums& other) {
  h_ss_ += other.h_ss_;
  g_s_ += other.g_s_;
  for (std::size_t s = 0; s < other.blocks_.size(); ++s) {
    BlockSums& b = Of(other.blocks_[s]);
    b.h_pp += other.block_sums_[s].h_pp;
    b.h_ps += other.block_sums_[s].h_ps;
    b.g_p += other.block_sums_[s].g_p;
  }
}

ReducedSystem Reduce(const NormalEquationSums& sums, const std::vector<BlockPrior>& priors,
                     const std::vector<double>& offsets) {
  const int k = sums.free_terms();
  ReducedSystem out;
  Eigen::MatrixXd& h = out.information;
  Eigen::VectorXd& g = out.gradient;
  h = sums.h_ss();
  g = sums.g_s();
  h.triangularView<Eigen::StrictlyLower>() = h.transpose();
  // Each block in block order (not the order met: the sums of every block
  // are subtracted from S in one order, whatever the observations' order).
  const std::size_t blocks = priors.size();
  std::vector<int> slot(blocks, -1);
  for (std::size_t s = 0; s < sums.blocks().size(); ++s) slot[sums.blocks()[s]] = static_cast<int>(s);
  out.targets.resize(blocks);
  for (std::size_t a = 0; a < blocks; ++a) {
    NormalEquationSums::BlockSums b;
    b.h_ps = Eigen::MatrixXd::Zero(3, k);
    if (slot[a] >= 0) b = sums.block_sums()[slot[a]];
    // The block's prior (offset / sigma) joins its block.
    if (priors[a].sigma_m > 0) {
      const double sigma = priors[a].sigma_m;
      b.h_pp.diagonal().array() += 1.0 / (sigma * sigma);
      if (sums.with_gradient()) b.g_p += Eigen::Map<const Eigen::Vector3d>(offsets.data() + 3 * a) / (sigma * sigma);
    } else if (b.h_pp.isZero(0.0)) {
      continue;  // a tie target none of whose observations is summed
    }
    const Eigen::LLT<Eigen::Matrix3d> llt(b.h_pp);
    const Eigen::MatrixXd solved = llt.solve(b.h_ps);  // H_pp^-1 H_ps
    h.noalias() -= b.h_ps.transpose() * solved;
    if (sums.with_gradient()) g.noalias() -= solved.transpose() * b.g_p;
    out.targets[a].h_pp = b.h_pp;
    out.targets[a].h_ps = std::move(b.h_ps);
  }
  h = 0.5 * (h + h.transpose());
  return out;
}

Eigen::Matrix3d TargetCovariance(const TargetInformation& target, const Eigen::MatrixXd& terms_covariance) {
  const Eigen::Matrix3d h_pp_inverse = target.h_pp.inverse();
  const Eigen::MatrixXd b = h_pp_inverse * target.h_ps;  // 3 x K
  Eigen::Matrix3d c = h_pp_inverse + b * terms_covariance * b.transpose();
  return 0.5 * (c + c.transpose());
}

}  // namespace eocal::calib
