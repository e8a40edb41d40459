// Random sightings over the paper's test area for the model's benchmarks:
// 2-8 km slant range, any heading and gimbal azimuth.
#pragma once

#include <numbers>
#include <random>
#include <vector>

#include "eocal/geo/sighting.h"

namespace eocal::bench {

/// `n` sightings; `moving`: with attitude rates and a velocity (what a
/// latency term acts on), else all of them zero.
inline std::vector<geo::Sighting> MakeSightings(std::size_t n, bool moving = false) {
  constexpr double kRad = std::numbers::pi / 180;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<geo::Sighting> s(n);
  for (geo::Sighting& x : s) {
    x = {(44.95 + 0.05 * u(rng)) * kRad,
         (124.58 + 0.07 * u(rng)) * kRad,
         3155 + 500 * u(rng),
         2 * kRad * u(rng),
         2 * kRad * u(rng),
         180 * kRad * u(rng),
         180 * kRad * u(rng),
         (45 + 30 * u(rng)) * kRad,
         5000 + 1000 * u(rng)};
    if (moving) {
      x.roll_rate_rps = 0.01 * u(rng);
      x.pitch_rate_rps = 0.01 * u(rng);
      x.yaw_rate_rps = 0.02 * u(rng);
      x.vel_north_mps = 50 * u(rng);
      x.vel_east_mps = 50 * u(rng);
    }
  }
  return s;
}

}  // namespace eocal::bench
