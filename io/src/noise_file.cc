#include "eocal/io/noise_file.h"

#include "eocal/io/number.h"
#include "eocal/io/yaml_reader.h"

namespace eocal::io {

namespace {

constexpr std::string_view kCorrelationKey = "correlation_time_s";

int ColumnIndex(const std::string& key) {
  for (int i = 0; i < geo::kNumNoisy; ++i) {
    if (key == geo::kQuantities[i].column) return i;
  }
  return -1;
}

// The correlation times of the map `node` (any of the nine columns, each
// finite and >= 0) into `noise`.
void ReadCorrelationTimes(const YamlFile& file, const YAML::Node& node, const std::string& where,
                          geo::SightingNoise& noise) {
  file.RequireMap(node, "key '" + where + "'");
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    const int i = ColumnIndex(key);
    if (i < 0) file.Fail(entry.first, "key '" + where + "." + key + "': not a measured column with a noise");
    const double tau = file.Number(entry.second, "key '" + where + "." + key + "'");
    if (tau < 0) file.Fail(entry.second, "key '" + where + "." + key + "': a correlation time must be >= 0 (s)");
    noise.correlation_time_s[i] = tau;
  }
}

}  // namespace

namespace {

// The noise of a file's root, or of a calibration file's noise_estimated
// block (`where` its prefix in messages), of format `version`.
geo::SightingNoise ReadNoiseBlock(const YamlFile& file, const YAML::Node& block, int version,
                                  const std::string& where) {
  geo::SightingNoise noise = ReadNoiseMap(file, file.Require(block, "noise"), where + "noise");
  if (const YAML::Node tau = block[std::string(kCorrelationKey)]) {
    if (version < 2) {
      file.Fail(tau, "key '" + where + "correlation_time_s' needs 'format: " + std::string(kCorrelatedNoiseFormat) +
                         "'");
    }
    if (noise.IsCorrelated()) {
      file.Fail(tau, "key '" + where + "correlation_time_s' given twice (here and inside 'noise')");
    }
    ReadCorrelationTimes(file, tau, where + std::string(kCorrelationKey), noise);
  }
  return noise;
}

// A calibration file's noise_estimated block (calibrate --estimate-noise):
// a noise file's keys, with the estimate's account beside them.
geo::SightingNoise ReadEstimatedNoise(const YamlFile& file) {
  const YAML::Node block = file.root()["noise_estimated"];
  if (!block) {
    file.Fail(file.root(), "a calibration file serves as --noise only with the 'noise_estimated' block that "
                           "calibrate --estimate-noise writes");
  }
  file.RequireMap(block, "key 'noise_estimated'");
  const std::string format = file.String(file.Require(block, "format"), "key 'noise_estimated.format'");
  int version = 0;
  if (format == kNoiseFormat) version = 1;
  if (format == kCorrelatedNoiseFormat) version = 2;
  if (version == 0) {
    file.Fail(block["format"], "key 'noise_estimated.format': '" + format + "' is not " + std::string(kNoiseFormat) +
                                   " or " + std::string(kCorrelatedNoiseFormat));
  }
  return ReadNoiseBlock(file, block, version, "noise_estimated.");
}

}  // namespace

geo::SightingNoise ReadNoiseFile(const std::string& path) {
  const YamlFile file(path);
  const YAML::Node format = file.root()["format"];
  if (format && format.IsScalar() && format.as<std::string>().rfind("eocal-calibration/", 0) == 0) {
    return ReadEstimatedNoise(file);
  }
  const int version = file.RequireFormatVersion(kNoiseKind, 2);
  return ReadNoiseBlock(file, file.root(), version, "");
}

geo::SightingNoise ReadNoiseMap(const YamlFile& file, const YAML::Node& noise,
                                std::string_view where) {
  const std::string name(where);
  file.RequireMap(noise, "key '" + name + "'");
  geo::SightingNoise result;
  for (int i = 0; i < geo::kNumNoisy; ++i) {
    const std::string key(geo::kQuantities[i].column);
    const YAML::Node value = file.Require(noise, key);
    const double v = file.Number(value, "key '" + name + "." + key + "'");
    if (v < 0) file.Fail(value, "key '" + name + "." + key + "': a standard deviation must be >= 0");
    result.sigma[i] = v * geo::kQuantities[i].internal_per_file_unit;
  }
  for (const auto& entry : noise) {
    const std::string key = entry.first.as<std::string>();
    if (key == kCorrelationKey) {
      ReadCorrelationTimes(file, entry.second, name + "." + key, result);
    } else if (ColumnIndex(key) < 0) {
      file.Fail(entry.first, "key '" + name + "." + key + "': not a measured column with a noise");
    }
  }
  if (!(result.sigma.array() > 0).any()) file.Fail(noise, "key '" + name + "': every sigma is zero");
  return result;
}

namespace {

std::string CorrelationTimesMap(const geo::SightingNoise& noise) {
  std::string text = "{";
  bool first = true;
  for (int i = 0; i < geo::kNumNoisy; ++i) {
    if (noise.correlation_time_s[i] <= 0) continue;
    text += (first ? "" : ", ") + std::string(geo::kQuantities[i].column) + ": " +
            FormatDouble(noise.correlation_time_s[i]);
    first = false;
  }
  return text + "}";
}

}  // namespace

std::optional<geo::SightingNoise> ReadCalibrationNoise(const std::string& path) {
  const YamlFile file(path);
  const YAML::Node noise = file.root()["noise"];
  if (!noise || !noise.IsMap()) return std::nullopt;
  return ReadNoiseMap(file, noise, "noise");
}

std::string NoiseYamlMap(const geo::SightingNoise& noise) {
  std::string text = "{";
  for (int i = 0; i < geo::kNumNoisy; ++i) {
    text += (i ? ", " : "") + std::string(geo::kQuantities[i].column) + ": " +
            FormatDouble(noise.sigma[i] / geo::kQuantities[i].internal_per_file_unit);
  }
  if (noise.IsCorrelated()) text += ", " + std::string(kCorrelationKey) + ": " + CorrelationTimesMap(noise);
  return text + "}";
}

std::string NoiseFileText(const geo::SightingNoise& noise) {
  geo::SightingNoise sigmas = noise;
  sigmas.correlation_time_s.setZero();
  if (!noise.IsCorrelated()) return "format: " + std::string(kNoiseFormat) + "\nnoise: " + NoiseYamlMap(sigmas) + "\n";
  return "format: " + std::string(kCorrelatedNoiseFormat) + "\nnoise: " + NoiseYamlMap(sigmas) + "\n" +
         std::string(kCorrelationKey) + ": " + CorrelationTimesMap(noise) + "\n";
}

}  // namespace eocal::io
