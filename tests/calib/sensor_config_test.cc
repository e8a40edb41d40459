// What a calibration estimates, and a file's estimate taken into the
// library's order.
#include "eocal/calib/sensor_config.h"

#include <gtest/gtest.h>

namespace eocal::calib {
namespace {

using geo::Term;

// A file whose `estimated` lists its terms in another order than the
// catalogue's (a hand-edited file) gives the same covariance, term by term.
TEST(InLayoutOrder, AFilesEstimateInAnyOrderIsTheSameCovarianceTermByTerm) {
  const std::vector<Term> file_order = {Term::kRangeBias, Term::kPosYaw, Term::kTimeOffset};
  Eigen::MatrixXd c(3, 3);
  c << 4, 0.5, 0.1,  //
      0.5, 1, -0.2,  //
      0.1, -0.2, 9;
  const TermCovariance t = InLayoutOrder(file_order, c);
  ASSERT_EQ(t.layout.size(), 3);
  EXPECT_EQ(t.layout.term(0), Term::kPosYaw);
  EXPECT_EQ(t.layout.term(2), Term::kTimeOffset);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      EXPECT_EQ(t.covariance(t.layout.IndexOf(file_order[a]), t.layout.IndexOf(file_order[b])), c(a, b));
    }
  }
  EXPECT_EQ(InLayoutOrder(file_order, Eigen::MatrixXd()).layout.size(), 0);
}

}  // namespace
}  // namespace eocal::calib
