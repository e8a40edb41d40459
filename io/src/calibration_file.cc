#include "eocal/io/calibration_file.h"

#include <cmath>

#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"
#include "eocal/io/yaml_reader.h"

namespace eocal::io {

using geo::kDegPerRad;
using geo::kRadPerDeg;

namespace {

// Numbers are written in the shortest form that reads back exactly.
YAML::Emitter& EmitNumber(YAML::Emitter& out, double x) { return out << FormatDouble(x); }

void EmitAngles(YAML::Emitter& out, const char* key, const geo::SensorVector& values) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  for (const geo::Term t : geo::kPaperAngles) {
    out << YAML::Key << std::string(geo::KeyOf(t)) << YAML::Value;
    EmitNumber(out, geo::At(values, t) / geo::InfoOf(t).internal_per_file_unit);
  }
  out << YAML::EndMap;
}

}  // namespace

CalibrationFile ReadCalibrationFile(const std::string& path) {
  const YamlFile file(path);
  file.RequireFormat(kCalibrationFormat);
  const YAML::Node& root = file.root();
  CalibrationFile c;

  const YAML::Node method = file.Require(root, "method");
  c.method = file.String(method, "key 'method'");
  if (c.method != "linear" && c.method != "nonlinear") {
    file.Fail(method, "key 'method' value '" + c.method + "': expected 'linear' or 'nonlinear'");
  }
  file.PaperAnglesDeg(file.Require(root, "parameters_deg"), "parameters_deg", c.values);
  c.estimated.assign(geo::kPaperAngles.begin(), geo::kPaperAngles.end());
  if (const YAML::Node std_deg = root["std_deg"]) {
    c.std = geo::SensorVector::Zero();
    file.PaperAnglesDeg(std_deg, "std_deg", *c.std);
    for (const geo::Term t : geo::kPaperAngles) {
      if (geo::At(*c.std, t) < 0) {
        file.Fail(std_deg[std::string(geo::KeyOf(t))], "a standard deviation must be >= 0");
      }
    }
  }
  if (const YAML::Node correlation = root["correlation"]) {
    const std::size_t n = c.estimated.size();
    file.RequireSequence(correlation, "key 'correlation'");
    if (correlation.size() != n) {
      file.Fail(correlation, "key 'correlation': expected " + std::to_string(n) + " rows, found " +
                                 std::to_string(correlation.size()));
    }
    c.correlation = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::vector<double> row = file.Numbers(correlation[i], n, "key 'correlation' row");
      for (std::size_t j = 0; j < n; ++j) (*c.correlation)(i, j) = row[j];
    }
  }
  if (const YAML::Node warnings = root["warnings"]; warnings && !warnings.IsNull()) {
    file.RequireSequence(warnings, "key 'warnings'");
    for (const YAML::Node& w : warnings) c.warnings.push_back(file.String(w, "a warning"));
  }
  if (const YAML::Node outliers = root["outliers"]; outliers && !outliers.IsNull()) {
    file.RequireSequence(outliers, "key 'outliers'");
    for (const YAML::Node& o : outliers) {
      file.RequireMap(o, "an outlier");
      CalibrationOutlier outlier;
      const YAML::Node line = file.Require(o, "line");
      const double line_number = file.Number(line, "key 'line'");
      if (line_number < 1 || line_number != std::floor(line_number)) {
        file.Fail(line, "key 'line': expected a line number (a whole number >= 1)");
      }
      outlier.line = static_cast<std::size_t>(line_number);
      if (const YAML::Node id = o["target_id"]; id && !id.IsNull()) {
        outlier.target_id = file.String(id, "key 'target_id'");
      }
      outlier.residual_m = file.Number(file.Require(o, "residual_m"), "key 'residual_m'");
      c.outliers.push_back(std::move(outlier));
    }
  }
  if (const YAML::Node lever = root["lever_arm_m"]) {
    const std::vector<double> xyz = file.Numbers(lever, 3, "key 'lever_arm_m'");
    c.lever_arm_in_body_m = {xyz[0], xyz[1], xyz[2]};
  }
  return c;
}

std::string CalibrationYaml(const CalibrationFile& c, const YAML::Node& extra) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << std::string(kCalibrationFormat);
  out << YAML::Key << "method" << YAML::Value << c.method;
  EmitAngles(out, "parameters_deg", c.values);
  if (c.std) EmitAngles(out, "std_deg", *c.std);
  if (c.correlation) {
    out << YAML::Key << "correlation" << YAML::Value << YAML::BeginSeq;
    for (Eigen::Index i = 0; i < c.correlation->rows(); ++i) {
      out << YAML::Flow << YAML::BeginSeq;
      for (Eigen::Index j = 0; j < c.correlation->cols(); ++j) EmitNumber(out, (*c.correlation)(i, j));
      out << YAML::EndSeq;
    }
    out << YAML::EndSeq;
  }
  // Empty lists as `[]`, as INTERFACE.md shows them.
  out << YAML::Key << "warnings" << YAML::Value;
  if (c.warnings.empty()) out << YAML::Flow;
  out << YAML::BeginSeq;
  for (const std::string& w : c.warnings) out << YAML::DoubleQuoted << w;
  out << YAML::EndSeq;
  out << YAML::Key << "outliers" << YAML::Value;
  if (c.outliers.empty()) out << YAML::Flow;
  out << YAML::BeginSeq;
  for (const CalibrationOutlier& o : c.outliers) {
    out << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "line" << YAML::Value << o.line;
    out << YAML::Key << "target_id" << YAML::Value << YAML::DoubleQuoted << o.target_id;
    out << YAML::Key << "residual_m" << YAML::Value;
    EmitNumber(out, o.residual_m);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (!c.lever_arm_in_body_m.isZero(0.0)) {
    out << YAML::Key << "lever_arm_m" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < 3; ++i) EmitNumber(out, c.lever_arm_in_body_m[i]);
    out << YAML::EndSeq;
  }
  if (extra && extra.IsMap()) {
    for (const auto& kv : extra) out << YAML::Key << kv.first << YAML::Value << kv.second;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void WriteCalibrationFile(const std::string& path, const CalibrationFile& calibration,
                          const YAML::Node& extra) {
  WriteFileAtomically(path, CalibrationYaml(calibration, extra));
}

}  // namespace eocal::io
