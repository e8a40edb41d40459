// Writes a synthetic calibration flight of N sightings (bench_flight.h) as
// DIR/measurements.csv (with the motion columns) and DIR/control_points.csv,
// for timing the whole `eocal calibrate` process (calibrate_process.sh).
// Table 1 noise and the paper's angles, or with --every-term today's noise
// and every term non-zero, or with --tie-targets today's noise and the
// paper's angles over N/100 tie targets and three control points
// (bench_flight.h: TieTargetBenchFlight). --tie-targets-in-time-order writes
// the same sightings as a flight's log is ordered, by time, with the
// tracker moving from target to target: the rows of the targets taken in
// turn, one from each (round robin), where --tie-targets writes each
// target's rows together.
//
//   make_bench_calibration N DIR [--every-term | --tie-targets | --tie-targets-in-time-order]
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>
#include <string>

#include "bench_flight.h"
#include "eocal/io/control_points.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/measurements.h"
#include "eocal/io/noise_file.h"

int main(int argc, char** argv) {
  const std::string mode = argc == 4 ? argv[3] : "";
  if (argc < 3 || argc > 4 ||
      (argc == 4 && mode != "--every-term" && mode != "--tie-targets" && mode != "--tie-targets-in-time-order" &&
       mode != "--correlated")) {
    std::cerr << "usage: make_bench_calibration N DIR [--every-term | --tie-targets | --tie-targets-in-time-order | "
                 "--correlated]\n";
    return 2;
  }
  const std::size_t n = std::stoul(argv[1]);
  const std::string dir = argv[2];
  const bool every_term = mode == "--every-term", in_time_order = mode == "--tie-targets-in-time-order";
  const bool tie_targets = in_time_order || mode == "--tie-targets";
  try {
    const eocal::geo::SensorVector angles = eocal::geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);
    eocal::calib::CalibrationProblem p =
        tie_targets ? eocal::bench::TieTargetBenchFlight(n, angles, eocal::bench::ModernNoise())
                    : eocal::bench::BenchFlight(n, every_term ? eocal::bench::EveryTermTruth() : angles,
                                                every_term ? eocal::bench::ModernNoise() : eocal::geo::SightingNoise());
    if (in_time_order) p.observations = eocal::bench::InTurnByTarget(p);
    if (mode == "--correlated") {
      // Today's noise, the POS's six columns Gauss-Markov in time (300 s
      // position, 100 s attitude) at 10 Hz; the noise file that says so
      // (noise.yaml) and the one that calls them independent (noise_white.yaml).
      eocal::geo::SightingNoise noise = eocal::bench::ModernNoise();
      for (int q = 0; q < 6; ++q) noise.correlation_time_s[q] = q < 3 ? 300 : 100;
      p = eocal::bench::BenchFlight(n, angles, noise.WhitePart());
      std::vector<double> times(p.observations.size());
      for (std::size_t i = 0; i < times.size(); ++i) times[i] = 0.1 * static_cast<double>(i);
      std::mt19937_64 rng(11);
      const std::vector<eocal::geo::NoiseVector> errors = eocal::calib::DrawCorrelatedErrors(times, noise, rng);
      for (std::size_t i = 0; i < times.size(); ++i) {
        for (int q = 0; q < eocal::geo::kNumNoisy; ++q) {
          p.observations[i].sighting[eocal::geo::kQuantities[q].quantity] += errors[i][q];
        }
        // As a POS logs it: yaw in [0, 360) deg, whatever its error.
        double& yaw = p.observations[i].sighting.yaw_rad;
        yaw = std::fmod(yaw + 4 * std::numbers::pi, 2 * std::numbers::pi);
      }
      eocal::io::WriteFileAtomically(dir + "/noise.yaml", eocal::io::NoiseFileText(noise));
      noise.correlation_time_s.setZero();
      eocal::io::WriteFileAtomically(dir + "/noise_white.yaml", eocal::io::NoiseFileText(noise));
    }
    std::vector<eocal::io::Measurement> rows(p.observations.size());
    const std::string solve_route = "S", validate_route = "V";  // (a const char* here trips GCC 12's -Wrestrict)
    for (std::size_t i = 0; i < rows.size(); ++i) {
      rows[i].sighting = p.observations[i].sighting;
      rows[i].target_id = p.targets[p.observations[i].target].id;
      rows[i].time_s = 0.1 * static_cast<double>(i);
      // Every tenth of the control points' sightings is held out; the tie
      // targets' are all solved from.
      const bool tie = p.targets[p.observations[i].target].is_tie();
      rows[i].route = i % 10 == 9 && !tie ? validate_route : solve_route;
    }
    eocal::io::WriteMeasurements(dir + "/measurements.csv", rows, /*with_motion=*/true);
    std::vector<eocal::io::ControlPoint> points;
    for (const eocal::calib::Target& c : p.targets) {
      if (!c.is_tie()) points.push_back({c.id, c.position, c.sigma_m, 0});
    }
    eocal::io::WriteControlPoints(dir + "/control_points.csv", points);
  } catch (const std::exception& e) {
    std::cerr << "make_bench_calibration: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
