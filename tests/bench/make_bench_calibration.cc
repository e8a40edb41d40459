// Writes a synthetic calibration flight of N sightings (bench_flight.h) as
// DIR/measurements.csv (with the motion columns) and DIR/control_points.csv,
// for timing the whole `eocal calibrate` process (calibrate_process.sh).
// Table 1 noise and the paper's angles, or with --every-term today's noise
// and every term non-zero.
//
//   make_bench_calibration N DIR [--every-term]
#include <iostream>
#include <string>

#include "bench_flight.h"
#include "eocal/io/control_points.h"
#include "eocal/io/measurements.h"

int main(int argc, char** argv) {
  if (argc < 3 || argc > 4 || (argc == 4 && std::string(argv[3]) != "--every-term")) {
    std::cerr << "usage: make_bench_calibration N DIR [--every-term]\n";
    return 2;
  }
  const std::size_t n = std::stoul(argv[1]);
  const std::string dir = argv[2];
  const bool every_term = argc == 4;
  try {
    const eocal::calib::CalibrationProblem p = eocal::bench::BenchFlight(
        n, every_term ? eocal::bench::EveryTermTruth() : eocal::geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097),
        every_term ? eocal::bench::ModernNoise() : eocal::geo::SightingNoise());
    std::vector<eocal::io::Measurement> rows(p.observations.size());
    const std::string solve_route = "S", validate_route = "V";  // (a const char* here trips GCC 12's -Wrestrict)
    for (std::size_t i = 0; i < rows.size(); ++i) {
      rows[i].sighting = p.observations[i].sighting;
      rows[i].target_id = "P3";
      rows[i].time_s = 0.1 * static_cast<double>(i);
      rows[i].route = i % 10 == 9 ? validate_route : solve_route;
    }
    eocal::io::WriteMeasurements(dir + "/measurements.csv", rows, /*with_motion=*/true);
    eocal::io::WriteControlPoints(dir + "/control_points.csv",
                                  {{"P3", p.control_points[0].position, p.control_points[0].sigma_m, 0}});
  } catch (const std::exception& e) {
    std::cerr << "make_bench_calibration: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
