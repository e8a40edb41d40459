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

/// With `threads` > 1 the observations of the next knots are gathered
/// while these are eliminated; the result is the same on any count.
ChainBorder EliminateChainToBorder(int free_terms, const std::vector<ChainedRows>& observations,
                                   const CorrelatedErrors& chain, const std::vector<BlockPrior>& priors,
                                   const std::vector<double>& offsets, bool with_gradient, int threads = 1);

ReducedSystem ReduceWithChainBanded(int free_terms, const std::vector<ChainedRows>& observations,
                                    const CorrelatedErrors& chain, const std::vector<BlockPrior>& priors,
                                    const std::vector<double>& offsets, bool with_gradient, bool want_targets,
                                    int threads = 1);

}  // namespace eocal::calib::internal
