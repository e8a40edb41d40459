#include "eocal/io/measurements.h"
#include "fuzz_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return eocal::fuzz::FuzzReader(data, size, [](const std::string& path) {
    eocal::io::ReadMeasurements(path, {.require_target_id = false});
  });
}
