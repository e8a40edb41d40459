#include "eocal/io/calibration_file.h"

#include <algorithm>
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

std::optional<Eigen::MatrixXd> CalibrationFile::Covariance() const {
  const Eigen::Index n = static_cast<Eigen::Index>(estimated.size());
  if (!std || n == 0) return std::nullopt;
  Eigen::VectorXd sigma(n);
  for (Eigen::Index i = 0; i < n; ++i) sigma[i] = geo::At(*std, estimated[i]);
  const Eigen::MatrixXd r = correlation && correlation->rows() == n ? *correlation : Eigen::MatrixXd::Identity(n, n);
  return Eigen::MatrixXd(sigma.asDiagonal() * r * sigma.asDiagonal());
}

CalibrationFile ReadCalibrationFile(const std::string& path) {
  const YamlFile file(path);
  CalibrationFile c;
  c.format = file.RequireFormatVersion(kCalibrationKind, kCalibrationVersion);
  const YAML::Node& root = file.root();

  const YAML::Node method = file.Require(root, "method");
  c.method = file.String(method, "key 'method'");
  if (c.method != "linear" && c.method != "nonlinear") {
    file.Fail(method, "key 'method' value '" + c.method + "': expected 'linear' or 'nonlinear'");
  }
  if (const YAML::Node status = root["status"]) {
    c.status = file.String(status, "key 'status'");
    if (std::find(std::begin(kCalibrationStatuses), std::end(kCalibrationStatuses), c.status) ==
        std::end(kCalibrationStatuses)) {
      file.Fail(status, "key 'status' value '" + c.status +
                            "': expected 'calibrated', 'calibrated with warnings', 'model failure' or 'failed'");
    }
    if (const YAML::Node verdict = root["verdict"]; verdict && verdict.IsMap()) {
      if (const YAML::Node cause = verdict["cause"]; cause && cause.IsScalar()) c.status_cause = cause.Scalar();
    }
  }
  file.PaperAnglesDeg(file.Require(root, "parameters_deg"), "parameters_deg", c.values);
  std::vector<geo::Term> terms_read;
  if (const YAML::Node terms = root["terms"]) terms_read = file.TermValues(terms, "terms", false, c.values);
  if (const YAML::Node lever = root["lever_arm_m"]) {
    for (const geo::Term t : terms_read) {
      if (geo::IsLeverArm(t)) {
        file.Fail(lever, "key 'lever_arm_m' and key 'terms." + std::string(geo::KeyOf(t)) +
                             "' both give the lever arm; keep one");
      }
    }
    const std::vector<double> xyz = file.Numbers(lever, 3, "key 'lever_arm_m'");
    for (int k = 0; k < 3; ++k) geo::At(c.values, geo::kLeverArmTerms[k]) = xyz[k];
  }

  // What was estimated: format 1 always the five angles; format 2 says.
  if (c.format == 1) {
    c.estimated.assign(geo::kPaperAngles.begin(), geo::kPaperAngles.end());
  } else if (const YAML::Node estimated = root["estimated"]) {
    c.estimated = file.TermKeys(estimated, "estimated");
  }
  if (const YAML::Node std_deg = root["std_deg"]) {
    c.std = geo::SensorVector::Zero();
    file.PaperAnglesDeg(std_deg, "std_deg", *c.std);
    for (const geo::Term t : geo::kPaperAngles) {
      if (geo::At(*c.std, t) < 0) {
        file.Fail(std_deg[std::string(geo::KeyOf(t))], "a standard deviation must be >= 0");
      }
    }
  }
  if (const YAML::Node std = root["std"]; std && c.format >= 2) {
    if (!c.std) c.std = geo::SensorVector::Zero();
    for (const geo::Term t : file.TermValues(std, "std", true, *c.std)) {
      const YAML::Node value = std[std::string(geo::KeyOf(t))];
      if (std::find(c.estimated.begin(), c.estimated.end(), t) == c.estimated.end()) {
        file.Fail(value, "key 'std." + std::string(geo::KeyOf(t)) + "': not an estimated term (see 'estimated')");
      }
      if (geo::At(*c.std, t) < 0) file.Fail(value, "a standard deviation must be >= 0");
    }
  }
  if (const YAML::Node correlation = root["correlation"]) {
    const std::size_t n = c.estimated.size();
    if (n == 0) file.Fail(correlation, "key 'correlation' needs key 'estimated', which names its rows");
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
  return c;
}

std::string CalibrationYaml(const CalibrationFile& c, const YAML::Node& extra) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value
      << std::string(kCalibrationKind) + "/" + std::to_string(kCalibrationVersion);
  out << YAML::Key << "method" << YAML::Value << c.method;
  if (!c.status.empty()) out << YAML::Key << "status" << YAML::Value << c.status;
  EmitAngles(out, "parameters_deg", c.values);
  if (c.std) EmitAngles(out, "std_deg", *c.std);
  out << YAML::Key << "terms" << YAML::Value << YAML::BeginMap;
  for (const geo::TermInfo& t : geo::kTerms) {
    if (t.paper_angle) continue;
    out << YAML::Key << std::string(t.key) << YAML::Value;
    EmitNumber(out, geo::At(c.values, t.term) / t.internal_per_file_unit);
  }
  out << YAML::EndMap;
  out << YAML::Key << "estimated" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const geo::Term t : c.estimated) out << std::string(geo::KeyOf(t));
  out << YAML::EndSeq;
  if (c.std) {
    out << YAML::Key << "std" << YAML::Value << YAML::BeginMap;
    for (const geo::Term t : c.estimated) {
      out << YAML::Key << std::string(geo::KeyOf(t)) << YAML::Value;
      EmitNumber(out, geo::At(*c.std, t) / geo::InfoOf(t).internal_per_file_unit);
    }
    out << YAML::EndMap;
  }
  if (c.correlation) {
    out << YAML::Key << "correlation" << YAML::Value << YAML::BeginSeq;
    for (Eigen::Index i = 0; i < c.correlation->rows(); ++i) {
      out << YAML::Flow << YAML::BeginSeq;
      for (Eigen::Index j = 0; j < c.correlation->cols(); ++j) EmitNumber(out, (*c.correlation)(i, j));
      out << YAML::EndSeq;
    }
    out << YAML::EndSeq;
  }
  // Empty lists as `[]`, as docs/formats.md shows them.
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
