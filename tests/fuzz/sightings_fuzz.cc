#include <unistd.h>

#include <fstream>

#include "eocal/io/sightings_file.h"
#include "fuzz_reader.h"

namespace {

// A valid 10 Hz trajectory over [0, 10] s, written once per process.
const std::string& TrajectoryPath() {
  static const eocal::fuzz::ScratchFile file("/tmp/eocal-fuzz-trajectory-" + std::to_string(getpid()) + ".csv");
  static const bool written = [] {
    std::ofstream out(file.path());
    out << "time_s,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg\n";
    for (int k = 0; k <= 100; ++k) out << k / 10.0 << ",44.95," << 124.58 + k * 1e-5 << ",3000,1,2," << (355 + k) % 360 << "\n";
    return static_cast<bool>(out);
  }();
  (void)written;
  return file.path();
}

// Where the sightings are written, rewritten for every input.
const std::string& OutputPath() {
  static const eocal::fuzz::ScratchFile file("/tmp/eocal-fuzz-sightings-" + std::to_string(getpid()) + ".csv");
  return file.path();
}

}  // namespace

// The input as the events of `eocal sightings` on a fixed trajectory.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& trajectory = TrajectoryPath();
  return eocal::fuzz::FuzzReader(data, size, [&](const std::string& path) {
    eocal::io::SightingsOptions options;
    options.skip_gaps = size % 2 == 0;
    eocal::io::WriteSightings(trajectory, path, OutputPath(), options);
  });
}
