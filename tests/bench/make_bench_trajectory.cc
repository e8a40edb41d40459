// Writes a synthetic 200 Hz SBET of N records (a racetrack at 70 m/s, 30
// degree banked turns, a wander angle) and an events CSV of M events
// spread over it in time order, for timing `eocal sightings`.
//
//   make_bench_trajectory N_RECORDS M_EVENTS OUT.sbet OUT_EVENTS.csv
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <string>

#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"
#include "eocal/io/trajectory_writer.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: make_bench_trajectory N_RECORDS M_EVENTS OUT.sbet OUT_EVENTS.csv\n";
    return 2;
  }
  const long records = std::stol(argv[1]), events = std::stol(argv[2]);
  constexpr double kHz = 200, kSpeed = 70, kRadius = 865, kLat0 = 44.95 * eocal::geo::kRadPerDeg,
                   kLon0 = 124.58 * eocal::geo::kRadPerDeg;
  // One lap: two 10 km legs and two half circles.
  constexpr double kLeg = 10000, kLap = 2 * kLeg + 2 * std::numbers::pi * kRadius;
  eocal::io::TrajectoryWriter sbet(argv[3], eocal::io::TrajectoryFormat::kSbet, {.sbet_wander_rad = 0.2});
  for (long k = 0; k < records; ++k) {
    const double t = static_cast<double>(k) / kHz, s = std::fmod(kSpeed * t, kLap);
    double north, east, heading, roll = 0;
    if (s < kLeg) {
      north = s, east = 0, heading = 0;
    } else if (s < kLeg + std::numbers::pi * kRadius) {
      const double a = (s - kLeg) / kRadius;
      north = kLeg + kRadius * std::sin(a), east = kRadius * (1 - std::cos(a)), heading = a, roll = 0.5236;
    } else if (s < 2 * kLeg + std::numbers::pi * kRadius) {
      north = kLeg - (s - kLeg - std::numbers::pi * kRadius), east = 2 * kRadius, heading = std::numbers::pi;
    } else {
      const double a = (s - 2 * kLeg - std::numbers::pi * kRadius) / kRadius;
      north = -kRadius * std::sin(a), east = kRadius * (1 + std::cos(a)), heading = std::numbers::pi + a, roll = 0.5236;
    }
    sbet.Append({t, {kLat0 + north / 6367000, kLon0 + east / (6388000 * std::cos(kLat0)), 3000}, roll, 0.02,
                 std::fmod(heading, 2 * std::numbers::pi)});
  }
  sbet.Commit();

  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  eocal::io::AtomicOutputFile out(argv[4]);
  out.Write("time_s,gimbal_azimuth_deg,gimbal_pitch_deg,range_m,target_id\n");
  const double duration = static_cast<double>(records - 1) / kHz;
  std::string row;
  for (long i = 0; i < events; ++i) {
    row.clear();
    eocal::io::AppendDouble(duration * (static_cast<double>(i) + 0.5) / static_cast<double>(events), row);
    for (const double v : {90 + 30 * u(rng), 45 + 20 * u(rng), 5000 + 1000 * u(rng)}) {
      row.push_back(',');
      eocal::io::AppendDouble(v, row);
    }
    row += ",P1\n";
    out.Write(row);
  }
  out.Commit();
  return 0;
}
