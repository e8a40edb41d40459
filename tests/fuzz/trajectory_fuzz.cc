#include "eocal/io/trajectory_file.h"
#include "fuzz_reader.h"

// The input as a trajectory (CSV or SBET, detected), every record read.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return eocal::fuzz::FuzzReader(data, size, [](const std::string& path) {
    eocal::io::TrajectoryReader reader(path);
    eocal::geo::PoseRecord record;
    while (reader.Next(record)) {
    }
  });
}
