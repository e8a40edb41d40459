// Writes N synthetic measurement rows (plausible sightings over one point)
// for timing `eocal geolocate` file to file.
//
//   make_bench_measurements N OUT.csv
#include <iostream>
#include <numbers>
#include <random>
#include <string>

#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: make_bench_measurements N OUT.csv\n";
    return 2;
  }
  const long n = std::stol(argv[1]);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  eocal::io::AtomicOutputFile out(argv[2]);
  out.Write(
      "target_id,time_s,route,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,"
      "gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n");
  std::string row;
  for (long i = 0; i < n; ++i) {
    row = "P3,";
    eocal::io::AppendDouble(0.1 * static_cast<double>(i), row);
    row += ",L1";
    for (const double v :
         {44.95 + 0.05 * u(rng), 124.58 + 0.07 * u(rng), 3155 + 500 * u(rng), 2 * u(rng),
          2 * u(rng), 180 + 180 * u(rng), 180 * u(rng), 45 + 30 * u(rng), 5000 + 1000 * u(rng)}) {
      row.push_back(',');
      eocal::io::AppendDouble(v, row);
    }
    row.push_back('\n');
    out.Write(row);
  }
  out.Commit();
  return 0;
}
