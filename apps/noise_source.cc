#include "noise_source.h"

#include <optional>

#include "eocal/io/noise_file.h"

namespace eocal::apps {

NoiseSource ChooseNoise(const std::string& noise_path, const std::string& calibration_path) {
  if (!noise_path.empty()) return {io::ReadNoiseFile(noise_path), noise_path, noise_path};
  if (!calibration_path.empty()) {
    // A target's uncertainty under other noise than the calibration's
    // would contradict the std the calibration reports.
    if (const std::optional<geo::SightingNoise> solved = io::ReadCalibrationNoise(calibration_path)) {
      return {*solved, "the noise " + calibration_path + " was solved with", calibration_path};
    }
  }
  return {geo::SightingNoise(), "the paper's Table 1", ""};
}

}  // namespace eocal::apps
