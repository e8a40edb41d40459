// The flight's order of a measurements file in any order: time within each
// route, the routes as the file first names them.
#include "eocal/calib/pipeline/flight_order.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace eocal::calib {
namespace {

Observation At(const std::string& route, double time_s, std::size_t line) {
  Observation o;
  o.route = route;
  o.time_s = time_s;
  o.line = line;
  return o;
}

TEST(InFlightOrder, TwoSortiesWhoseClocksBothStartAtZeroStayApartEachInTimeOrder) {
  CalibrationProblem p;
  // Sorted by target, not time: sortie B's rows first, then A's, both from 0 s.
  p.observations = {At("B", 20, 2), At("B", 0, 3), At("A", 5, 4), At("A", 0, 5), At("B", 10, 6), At("A", 5, 7)};
  const std::vector<std::size_t> order = InFlightOrder(p, {0, 1, 2, 3, 4, 5});
  // B (named first, line 2) in time order, then A; A's tie at 5 s in line order.
  EXPECT_EQ(order, (std::vector<std::size_t>{1, 4, 0, 3, 2, 5}));
  // A subset keeps the same rule.
  EXPECT_EQ(InFlightOrder(p, {5, 2, 3}), (std::vector<std::size_t>{3, 2, 5}));
}

TEST(InFlightOrder, RoutesOfObservationsWithoutLinesAreKeptTogetherByName) {
  CalibrationProblem p;
  p.observations = {At("L2", 1, 0), At("L1", 3, 0), At("L2", 0, 0), At("L1", 2, 0)};
  EXPECT_EQ(InFlightOrder(p, {0, 1, 2, 3}), (std::vector<std::size_t>{3, 1, 2, 0}));
}

}  // namespace
}  // namespace eocal::calib
