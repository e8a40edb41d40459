// The time-ordered elimination of a chain of POS error states
// (chain_elimination.cc), for ReduceWithChain and the bundle's own solve.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "eocal/calib/blocks/pos_error_chain.h"

namespace eocal::calib::internal {

/// The normal equations over the border (the K free terms, then three
/// coordinates per target block) with the states eliminated and the
/// targets' priors added: H and g, and which blocks the observations touch.
struct ChainBorder {
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
  std::vector<char> used;
};

ChainBorder EliminateChainToBorder(int free_terms, const std::vector<ChainedRows>& observations,
                                   const CorrelatedErrors& chain, const std::vector<BlockPrior>& priors,
                                   const std::vector<double>& offsets, bool with_gradient);

ReducedSystem ReduceWithChainBanded(int free_terms, const std::vector<ChainedRows>& observations,
                                    const CorrelatedErrors& chain, const std::vector<BlockPrior>& priors,
                                    const std::vector<double>& offsets, bool with_gradient, bool want_targets);

}  // namespace eocal::calib::internal
