// Which noise a command that propagates it uses: --noise when given, else
// the noise the calibration was solved with (its file records it), else
// the paper's Table 1, and the words that say which.
#pragma once

#include <string>

#include "eocal/geo/sighting_noise.h"

namespace eocal::apps {

struct NoiseSource {
  geo::SightingNoise noise;
  std::string description;  ///< "noise.yaml", "the noise cal.yaml was solved with", "the paper's Table 1"
  std::string path;         ///< the file it came from (empty: the default)
};

/// The noise of --noise `noise_path`, or of the calibration file at
/// `calibration_path` (empty: none), or the default.
NoiseSource ChooseNoise(const std::string& noise_path, const std::string& calibration_path);

}  // namespace eocal::apps
