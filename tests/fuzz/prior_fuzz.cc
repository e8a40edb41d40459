#include "eocal/io/prior_file.h"
#include "fuzz_reader.h"

// The prior reader; ReadPriorOrCalibration (what `calibrate --prior` reads:
// a prior or a calibration's estimate); and ReadModelValues, which
// dispatches on `format` to the prior, calibration and truth readers (what
// `calibrate --model` reads).
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return eocal::fuzz::FuzzReader(data, size, [](const std::string& path) {
    try {
      eocal::io::ReadPriorFile(path);
    } catch (const eocal::InputError&) {
    }
    try {
      eocal::io::ReadPriorOrCalibration(path);
    } catch (const eocal::InputError&) {
    }
    eocal::io::ReadModelValues(path);
  });
}
