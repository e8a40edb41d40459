// Geo-locates one sighting with a calibration file, through the installed
// eocal libraries.   geolocate_one CALIBRATION.yaml
#include <cstdio>
#include <eocal/geo/geolocator.h>
#include <eocal/geo/input_error.h>
#include <eocal/geo/units.h>
#include <eocal/io/calibration_file.h>

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: geolocate_one CALIBRATION.yaml\n"), 2;
  try {
    const eocal::io::CalibrationFile c = eocal::io::ReadCalibrationFile(argv[1]);
    const eocal::geo::Geolocator geolocator(c.values);  // every term of the file
    using eocal::geo::kRadPerDeg;
    // lat, lon (rad), height (m); roll, pitch, yaw; gimbal azimuth, pitch (rad); range (m)
    const eocal::geo::Sighting s{44.975 * kRadPerDeg, 124.58 * kRadPerDeg, 3155, 0, 1.5 * kRadPerDeg,
                                 92 * kRadPerDeg, 98 * kRadPerDeg, 44 * kRadPerDeg, 4200};
    const eocal::geo::Geodetic t = geolocator.Locate(s);
    std::printf("target %.7f deg N, %.7f deg E, %.2f m\n", t.lat_rad / kRadPerDeg,
                t.lon_rad / kRadPerDeg, t.height_m);
  } catch (const eocal::InputError& e) {
    return std::fprintf(stderr, "%s\n", e.what()), 2;
  }
}
