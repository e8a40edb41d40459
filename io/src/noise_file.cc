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
  Eigen::Matrix<double, 9, 1> sigma;
  for (std::size_t i = 0; i < geo::kNoiseKeys.size(); ++i) {
    const std::string key(geo::kNoiseKeys[i].key);
    const YAML::Node value = file.Require(noise, key);
    const double v = file.Number(value, "key '" + name + "." + key + "'");
    if (v < 0) file.Fail(value, "key '" + name + "." + key + "': a standard deviation must be >= 0");
    sigma[static_cast<int>(i)] = v * geo::kNoiseKeys[i].internal_per_file_unit;
  }
  if (!(sigma.array() > 0).any()) file.Fail(noise, "key '" + name + "': every sigma is zero");
  geo::SightingNoise result;
  result.FromVector(sigma);
  return result;
}

std::string NoiseYamlMap(const geo::SightingNoise& noise) {
  const Eigen::Matrix<double, 9, 1> sigma = noise.AsVector();
  std::string text = "{";
  for (std::size_t i = 0; i < geo::kNoiseKeys.size(); ++i) {
    text += (i ? ", " : "") + std::string(geo::kNoiseKeys[i].key) + ": " +
            FormatDouble(sigma[static_cast<int>(i)] / geo::kNoiseKeys[i].internal_per_file_unit);
  }
  return text + "}";
}

}  // namespace eocal::io
