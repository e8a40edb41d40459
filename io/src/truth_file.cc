#include "eocal/io/truth_file.h"

#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/noise_file.h"
#include "eocal/io/number.h"
#include "eocal/io/yaml_reader.h"

namespace eocal::io {

void WriteTruthFile(const std::string& path, const geo::SensorVector& truth,
                    const geo::SightingNoise& noise, const YAML::Node& extra) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value
      << std::string(kTruthKind) + "/" + std::to_string(kTruthVersion);
  for (const bool angles : {true, false}) {
    out << YAML::Key << (angles ? "parameters_deg" : "terms") << YAML::Value << YAML::BeginMap;
    for (const geo::TermInfo& t : geo::kTerms) {
      if (t.paper_angle != angles) continue;
      out << YAML::Key << std::string(t.key) << YAML::Value
          << FormatDouble(geo::At(truth, t.term) / t.internal_per_file_unit);
    }
    out << YAML::EndMap;
  }
  out << YAML::Key << "noise" << YAML::Value << YAML::Load(NoiseYamlMap(noise));
  if (extra && extra.IsMap()) {
    for (const auto& kv : extra) out << YAML::Key << kv.first << YAML::Value << kv.second;
  }
  out << YAML::EndMap;
  WriteFileAtomically(path, std::string(out.c_str()) + "\n");
}

geo::SensorVector ReadTruthFile(const std::string& path) {
  const YamlFile file(path);
  const int version = file.RequireFormatVersion(kTruthKind, kTruthVersion);
  geo::SensorVector truth = geo::SensorVector::Zero();
  file.PaperAnglesDeg(file.Require(file.root(), "parameters_deg"), "parameters_deg", truth);
  if (version >= 2) {
    if (const YAML::Node terms = file.root()["terms"]) file.TermValues(terms, "terms", false, truth);
  }
  return truth;
}

}  // namespace eocal::io
