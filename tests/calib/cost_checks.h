// Checks of a Ceres cost's derivatives shared by the calib tests.
#pragma once

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace eocal::calib::testing {

/// Expects `cost`'s Jacobians at `parameters` to be Ceres' central
/// differences, column by column: each within `tolerance` of its column's
/// size (`target_tolerance` for block 1, a target's offset, when a kind's
/// offset enters through a fixed linearisation). The checker's own test is
/// per entry, relative to the entry: a near-zero one (3e-4 per metre for a
/// lever arm across a long line of sight) misses it by the central
/// differences' ~1e-10 of rounding, so each column is judged against its
/// own size instead.
inline void ExpectJacobiansMatchNumericDifferences(const ceres::CostFunction& cost,
                                                   const std::vector<const double*>& parameters,
                                                   const std::string& what, double tolerance = 1e-7,
                                                   double target_tolerance = 1e-7) {
  ceres::NumericDiffOptions numeric;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(&cost, no_manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(parameters.data(), 1e-7, &results);
  ASSERT_TRUE(results.return_value) << what;
  for (std::size_t b = 0; b < results.jacobians.size(); ++b) {
    const double allowed = b == 1 ? target_tolerance : tolerance;
    for (Eigen::Index c = 0; c < results.jacobians[b].cols(); ++c) {
      const double scale = results.numeric_jacobians[b].col(c).norm();
      EXPECT_LE((results.jacobians[b].col(c) - results.numeric_jacobians[b].col(c)).norm(), allowed * scale + 1e-12)
          << what << ", block " << b << ", column " << c << ": " << results.error_log;
    }
  }
}

}  // namespace eocal::calib::testing
