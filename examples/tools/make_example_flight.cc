// Makes the bundled example flight log (examples/flight/) with the one model.
//
// A platform at 3000 m above two control points flies four straight lines
// (two east-west lines north and south of the points, two north-south lines
// east and west of them) with the paper's flight-estimated installation
// errors. For each sighting the gimbal angles and range come from running
// the model backwards (geo::PointAt) with the true errors; then the paper's
// Table 1 noise is added to all nine measured quantities. Deterministic for a
// given seed (std::mt19937_64 with libstdc++'s normal distribution).
//
//   make_example_flight OUT_DIR [SEED]
// writes OUT_DIR/measurements.csv, OUT_DIR/control_points.csv and
// OUT_DIR/calibration_truth.yaml (the errors the flight was made with).

#include <cstdint>
#include <exception>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "eocal/geo/sensor_model.h"
#include "eocal/geo/model.h"
#include "eocal/geo/pointing.h"
#include "eocal/geo/wgs84.h"
#include "eocal/io/calibration_file.h"
#include "eocal/io/control_points.h"
#include "eocal/io/measurements.h"

namespace {

using eocal::geo::Geodetic;
constexpr double kRad = std::numbers::pi / 180.0;

// The paper's Table 1 random errors (1 sigma): degrees and metres.
struct Noise {
  double lat_deg = 0.0001, lon_deg = 0.00012, height_m = 10;
  double roll_deg = 0.02, pitch_deg = 0.02, yaw_deg = 0.05;
  double gimbal_azimuth_deg = 0.027, gimbal_pitch_deg = 0.027;
  double range_m = 5;
};

struct Line {
  const char* route;
  const char* target_id;
  Geodetic start, end;  // heights are ellipsoidal (m)
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: make_example_flight OUT_DIR [SEED]\n";
    return 2;
  }
  const std::string dir = argv[1];
  const std::uint64_t seed = argc == 3 ? std::stoull(argv[2]) : 20201;
  try {
    // Two of the paper's Table 3 control points (P1, P3).
    const std::vector<eocal::io::ControlPoint> points = {
        {"P1", {44.9517639 * kRad, 124.5797389 * kRad, 155.0}, 0.2, 0},
        {"P3", {44.9523944 * kRad, 124.5809611 * kRad, 155.0}, 0.2, 0},
    };
    // The paper's flight estimate (section 3.2.2).
    const eocal::geo::SensorVector truth = eocal::geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);

    const double h = 3155.0;
    const std::vector<Line> lines = {
        {"L1", "P3", {44.975 * kRad, 124.53 * kRad, h}, {44.975 * kRad, 124.63 * kRad, h}},
        {"L2", "P1", {44.930 * kRad, 124.63 * kRad, h}, {44.930 * kRad, 124.53 * kRad, h}},
        {"L3", "P3", {44.91 * kRad, 124.61 * kRad, h}, {44.99 * kRad, 124.61 * kRad, h}},
        {"L4", "P1", {44.99 * kRad, 124.55 * kRad, h}, {44.91 * kRad, 124.55 * kRad, h}},
    };
    constexpr int kSightingsPerLine = 40;
    constexpr double kSpeed_mps = 50;

    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const Noise noise;
    const eocal::geo::SensorModel misalignment = eocal::geo::SensorModelFrom(truth);

    std::vector<eocal::io::Measurement> rows;
    double time_s = 0;
    for (const Line& line : lines) {
      const Eigen::Vector3d a = eocal::geo::EcefFromGeodetic(line.start);
      const Eigen::Vector3d b = eocal::geo::EcefFromGeodetic(line.end);
      const double length_m = (b - a).norm();
      const eocal::io::ControlPoint& cp = line.target_id[1] == '1' ? points[0] : points[1];
      const Eigen::Vector3d target = eocal::geo::EcefFromGeodetic(cp.position);
      const eocal::geo::EnuFrame frame(line.start);
      const Eigen::Vector3d along = frame.ecef_from_enu().transpose() * (b - a);
      const double heading = std::atan2(along.x(), along.y());  // from north, to the east
      for (int k = 0; k < kSightingsPerLine; ++k) {
        const double f = (k + 0.5) / kSightingsPerLine;
        const Geodetic where = eocal::geo::GeodeticFromEcef(a + f * (b - a));
        eocal::io::Measurement m;
        m.target_id = line.target_id;
        m.route = line.route;
        m.time_s = time_s + f * length_m / kSpeed_mps;
        eocal::geo::Sighting& s = m.sighting;
        s.lat_rad = where.lat_rad;
        s.lon_rad = where.lon_rad;
        s.height_m = line.start.height_m;
        // The attitude the POS reports: a 2 degree crab, slight nose-up, wings
        // rocking by a degree.
        s.yaw_rad = heading + 2.0 * kRad;
        s.pitch_rad = 1.5 * kRad;
        s.roll_rad = std::sin(6.0 * f) * kRad;
        const Eigen::Vector3d platform = eocal::geo::EcefFromGeodetic(where);
        const auto reading =
            eocal::geo::PointAt(s, platform, target, misalignment);
        s.gimbal_azimuth_rad = reading.gimbal_azimuth_rad;
        s.gimbal_pitch_rad = reading.gimbal_pitch_rad;
        s.range_m = reading.range_m;
        // What the sensors report: truth plus Table 1 noise.
        s.lat_rad += noise.lat_deg * kRad * gauss(rng);
        s.lon_rad += noise.lon_deg * kRad * gauss(rng);
        s.height_m += noise.height_m * gauss(rng);
        s.roll_rad += noise.roll_deg * kRad * gauss(rng);
        s.pitch_rad += noise.pitch_deg * kRad * gauss(rng);
        s.yaw_rad += noise.yaw_deg * kRad * gauss(rng);
        s.gimbal_azimuth_rad += noise.gimbal_azimuth_deg * kRad * gauss(rng);
        s.gimbal_pitch_rad += noise.gimbal_pitch_deg * kRad * gauss(rng);
        s.range_m += noise.range_m * gauss(rng);
        // Angles as the instruments print them: yaw in [0, 360), azimuth in (-180, 180].
        s.yaw_rad =
            std::remainder(s.yaw_rad - std::numbers::pi, 2 * std::numbers::pi) + std::numbers::pi;
        rows.push_back(m);
      }
      time_s += length_m / kSpeed_mps + 120.0;  // two minutes to turn onto the next line
    }
    eocal::io::WriteMeasurements(dir + "/measurements.csv", rows);
    eocal::io::WriteControlPoints(dir + "/control_points.csv", points);
    eocal::io::CalibrationFile calibration;
    calibration.method = "nonlinear";
    calibration.values = truth;
    calibration.warnings.push_back(
        "not estimated: these are the errors examples/flight was simulated with");
    eocal::io::WriteCalibrationFile(dir + "/calibration_truth.yaml", calibration);
  } catch (const std::exception& e) {
    std::cerr << "make_example_flight: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
