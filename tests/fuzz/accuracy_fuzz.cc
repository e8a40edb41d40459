#include "eocal/io/accuracy_file.h"
#include "fuzz_reader.h"

// The input as a trajectory accuracy file (smrmsg or CSV, detected), every
// record read and interpolated at its first time.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return eocal::fuzz::FuzzReader(data, size, [](const std::string& path) {
    const std::vector<eocal::io::AccuracyRecord> records = eocal::io::ReadAccuracyFile(path);
    std::array<double, 6> sigma{};
    eocal::io::AccuracyAt(records, records.front().time_s, sigma);
  });
}
