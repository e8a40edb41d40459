#include "eocal/io/truth_file.h"

#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/noise_file.h"
#include "eocal/io/number.h"
#include "eocal/io/yaml_reader.h"

namespace eocal::io {

void WriteTruthFile(const std::string& path, const geo::InstallationErrors& truth_rad,
                    const geo::SightingNoise& noise, const YAML::Node& extra) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << std::string(kTruthFormat);
  out << YAML::Key << "parameters_deg" << YAML::Value << YAML::BeginMap;
  for (const geo::ParameterInfo& p : geo::kParameters) {
    out << YAML::Key << std::string(p.key) << YAML::Value
        << FormatDouble(truth_rad[p.index] * geo::kDegPerRad);
  }
  out << YAML::EndMap;
  out << YAML::Key << "noise" << YAML::Value << YAML::Load(NoiseYamlMap(noise));
  if (extra && extra.IsMap()) {
    for (const auto& kv : extra) out << YAML::Key << kv.first << YAML::Value << kv.second;
  }
  out << YAML::EndMap;
  WriteFileAtomically(path, std::string(out.c_str()) + "\n");
}

geo::InstallationErrors ReadTruthFile(const std::string& path) {
  const YamlFile file(path);
  file.RequireFormat(kTruthFormat);
  return file.InstallationErrorsDeg(file.Require(file.root(), "parameters_deg"), "parameters_deg");
}

}  // namespace eocal::io
