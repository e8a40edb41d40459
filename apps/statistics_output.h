// The statistics of the paper's tables 2 and 6, as text, JSON and YAML.
#pragma once

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <string>

#include "eocal/calib/checks/validation.h"

namespace eocal::apps {

/// The paper's table: sigma and mean of the longitude, latitude and altitude
/// errors and the 3-D error (RMS and length of the mean), before and after.
std::string StatisticsTable(const calib::ValidationStatistics& before,
                            const calib::ValidationStatistics& after);

/// {rms_m, mean_m, sigma: {lon_deg, lat_deg, alt_m}, mean: {...}, n}
nlohmann::json StatisticsJson(const calib::ValidationStatistics& stats);
YAML::Node StatisticsYaml(const calib::ValidationStatistics& stats);

}  // namespace eocal::apps
