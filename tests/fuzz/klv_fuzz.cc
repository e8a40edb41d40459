#include <unistd.h>

#include <fstream>
#include <stdexcept>

#include "eocal/io/klv.h"
#include "eocal/io/klv_sightings.h"
#include "fuzz_reader.h"

namespace {

// One control point under the corpus' flights, written once per process.
const std::string& ControlPointsPath() {
  static const eocal::fuzz::ScratchFile file("/tmp/eocal-fuzz-klv-cp-" + std::to_string(getpid()) + ".csv");
  static const bool written = [] {
    std::ofstream out(file.path());
    out << "id,lat_deg,lon_deg,height_m\nCP,45,10,300\n";
    return static_cast<bool>(out);
  }();
  (void)written;
  return file.path();
}

const std::string& OutputPath() {
  static const eocal::fuzz::ScratchFile file("/tmp/eocal-fuzz-klv-out-" + std::to_string(getpid()) + ".csv");
  return file.path();
}

}  // namespace

// The input as raw KLV: the scan must frame within the bytes and in order,
// and `sightings --klv` on it must end in sightings or an InputError.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  eocal::io::KlvScan scan;
  eocal::io::ScanKlv({data, size}, scan);
  std::uint64_t previous = 0;
  for (const eocal::io::KlvPacket& p : scan.packets) {
    if (p.offset >= size || p.offset < previous) throw std::logic_error("a packet framed outside the input or out of order");
    previous = p.offset;
  }
  const std::string& points = ControlPointsPath();
  return eocal::fuzz::FuzzReader(data, size, [&](const std::string& path) {
    eocal::io::KlvSightingsOptions options;
    options.format = eocal::io::KlvFormat::kRaw;
    options.control_points_path = points;
    eocal::io::WriteKlvSightings(path, OutputPath(), options);
  });
}
