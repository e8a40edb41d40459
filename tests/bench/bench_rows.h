// The synthetic measurement rows the geolocate benchmarks read: plausible
// sightings over one point, numbers in shortest form (16-17 significant
// digits for most), as make_bench_measurements writes them to a file and
// bench_geolocate_row keeps them in memory.
#pragma once

#include <random>
#include <string>

#include "eocal/io/number.h"

namespace eocal::bench {

constexpr char kBenchRowsHeader[] =
    "target_id,time_s,route,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,"
    "gimbal_azimuth_deg,gimbal_pitch_deg,range_m";

/// Row `i` (without its line end); `rng` seeded 1 and drawn in row order
/// gives the same rows every time.
inline std::string BenchRow(long i, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::string row = "P3,";
  io::AppendDouble(0.1 * static_cast<double>(i), row);
  row += ",L1";
  for (const double v :
       {44.95 + 0.05 * u(rng), 124.58 + 0.07 * u(rng), 3155 + 500 * u(rng), 2 * u(rng), 2 * u(rng),
        180 + 180 * u(rng), 180 * u(rng), 45 + 30 * u(rng), 5000 + 1000 * u(rng)}) {
    row.push_back(',');
    io::AppendDouble(v, row);
  }
  return row;
}

}  // namespace eocal::bench
