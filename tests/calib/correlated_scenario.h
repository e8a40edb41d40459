// The example's 10 Hz flight with the POS correlated in time
// (examples/correlated_flight.yaml), at another sighting rate and one
// correlation time for every POS column: the flights the tests of errors
// correlated in time fly.
#pragma once

#include <string>

#include "eocal/geo/scenario.h"
#include "eocal/io/scenario_file.h"
#include "testing/examples.h"

namespace eocal::testing {

inline geo::Scenario CorrelatedFlight(double every_s, double tau_s) {
  geo::Scenario s = io::ReadScenarioFile(ExamplePath("correlated_flight.yaml"));
  for (geo::Segment& segment : s.segments) segment.spacing.every_s = every_s;
  for (const geo::QuantityInfo& q : geo::kQuantities) {
    if (q.noisy && (q.group == geo::QuantityGroup::kPosPosition || q.group == geo::QuantityGroup::kPosAttitude)) {
      s.noise.correlation_time_s[geo::IndexOf(q.quantity)] = tau_s;
    }
  }
  return s;
}

}  // namespace eocal::testing
