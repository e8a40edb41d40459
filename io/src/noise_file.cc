#include "eocal/io/noise_file.h"

#include "eocal/io/number.h"
#include "eocal/io/yaml_reader.h"

namespace eocal::io {

geo::SightingNoise ReadNoiseFile(const std::string& path) {
  const YamlFile file(path);
  file.RequireFormat(kNoiseFormat);
  return ReadNoiseMap(file, file.Require(file.root(), "noise"), "noise");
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
  if (!(result.sigma.array() > 0).any()) file.Fail(noise, "key '" + name + "': every sigma is zero");
  return result;
}

std::string NoiseYamlMap(const geo::SightingNoise& noise) {
  std::string text = "{";
  for (int i = 0; i < geo::kNumNoisy; ++i) {
    text += (i ? ", " : "") + std::string(geo::kQuantities[i].column) + ": " +
            FormatDouble(noise.sigma[i] / geo::kQuantities[i].internal_per_file_unit);
  }
  return text + "}";
}

}  // namespace eocal::io
