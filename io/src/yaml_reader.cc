#include "eocal/io/yaml_reader.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "eocal/geo/input_error.h"
#include "eocal/io/text.h"
#include "eocal/geo/units.h"
#include "eocal/io/number.h"

namespace eocal::io {
namespace {

std::string Location(const std::string& path, const YAML::Mark& mark) {
  if (mark.is_null()) return path;
  return path + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string ShortValue(const YAML::Node& node) {
  if (!node.IsScalar()) {
    return node.IsMap() ? "a mapping" : node.IsSequence() ? "a list" : "nothing";
  }
  return QuotedForMessage(node.Scalar());
}

}  // namespace

YamlFile::YamlFile(std::string path) : path_(std::move(path)) {
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec)) {
    throw InputError(path_ + ": is a folder, not a file");
  }
  std::ifstream in(path_, std::ios::binary);  // read-only, never opened for writing
  if (!in) throw InputError(path_ + ": cannot open for reading: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  try {
    root_ = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw InputError(Location(path_, e.mark) + ": not valid YAML: " + e.msg);
  }
  if (!root_.IsDefined() || root_.IsNull()) {
    throw InputError(path_ + ":1:1: empty file: expected a YAML mapping with a 'format' key");
  }
  if (!root_.IsMap()) Fail(root_, "expected a YAML mapping with a 'format' key at the top");
}

void YamlFile::RequireFormat(std::string_view expected) const {
  const YAML::Node format = root_["format"];
  if (!format) {
    Fail(root_, "missing key 'format' (expected 'format: " + std::string(expected) + "')");
  }
  if (!format.IsScalar()) Fail(format, "key 'format' must be a string");
  const std::string value = format.Scalar();
  if (value == expected) return;
  const std::string_view kind = expected.substr(0, expected.find('/'));
  if (value.starts_with(std::string(kind) + "/")) {
    const std::optional<double> theirs = ParseFiniteDouble(std::string_view(value).substr(kind.size() + 1));
    const std::optional<double> ours = ParseFiniteDouble(expected.substr(kind.size() + 1));
    if (theirs && ours && *theirs > *ours) {
      Fail(format, "key 'format' value " + QuotedForMessage(value) + ": a newer format than this eocal reads ('" +
                       std::string(expected) + "'); use a newer eocal");
    }
    Fail(format, "key 'format' value " + QuotedForMessage(value) + ": unknown format version; this eocal reads '" +
                     std::string(expected) + "'");
  }
  Fail(format, "key 'format' value " + QuotedForMessage(value) + ": not a " + std::string(kind) +
                   " file (expected '" + std::string(expected) + "')");
}

int YamlFile::RequireFormatVersion(std::string_view kind, int newest) const {
  const std::string newest_format = std::string(kind) + "/" + std::to_string(newest);
  const YAML::Node format = root_["format"];
  if (!format) Fail(root_, "missing key 'format' (expected 'format: " + newest_format + "')");
  if (!format.IsScalar()) Fail(format, "key 'format' must be a string");
  const std::string value = format.Scalar();
  const std::string prefix = std::string(kind) + "/";
  if (value.starts_with(prefix)) {
    const std::string_view version = std::string_view(value).substr(prefix.size());
    for (int v = 1; v <= newest; ++v) {
      if (version == std::to_string(v)) return v;
    }
    const std::optional<double> theirs = ParseFiniteDouble(version);
    if (theirs && *theirs > newest) {
      Fail(format, "key 'format' value " + QuotedForMessage(value) + ": a newer format than this eocal reads ('" +
                       newest_format + "'); use a newer eocal");
    }
    Fail(format, "key 'format' value " + QuotedForMessage(value) + ": unknown format version; this eocal reads '" +
                     std::string(kind) + "/1' to '" + newest_format + "'");
  }
  Fail(format, "key 'format' value " + QuotedForMessage(value) + ": not a " + std::string(kind) + " file (expected '" +
                   newest_format + "')");
}

YAML::Node YamlFile::Require(const YAML::Node& map, std::string_view key) const {
  YAML::Node value = map[std::string(key)];
  if (!value) Fail(map, "missing key '" + std::string(key) + "'");
  return value;
}

const YAML::Node& YamlFile::RequireMap(const YAML::Node& node, std::string_view what) const {
  if (!node.IsMap())
    Fail(node, std::string(what) + ": expected a mapping, found " + ShortValue(node));
  return node;
}

const YAML::Node& YamlFile::RequireSequence(const YAML::Node& node, std::string_view what) const {
  if (!node.IsSequence())
    Fail(node, std::string(what) + ": expected a list, found " + ShortValue(node));
  return node;
}

double YamlFile::Number(const YAML::Node& node, std::string_view what) const {
  if (node.IsScalar()) {
    if (const auto value = ParseFiniteDouble(node.Scalar())) return *value;
  }
  Fail(node, std::string(what) + ": expected a finite number, found " + ShortValue(node));
}

std::string YamlFile::String(const YAML::Node& node, std::string_view what) const {
  if (!node.IsScalar())
    Fail(node, std::string(what) + ": expected a string, found " + ShortValue(node));
  return node.Scalar();
}

std::vector<double> YamlFile::Numbers(const YAML::Node& node, std::size_t n,
                                      std::string_view what) const {
  RequireSequence(node, what);
  if (node.size() != n) {
    Fail(node, std::string(what) + ": expected " + std::to_string(n) + " numbers, found " +
                   std::to_string(node.size()));
  }
  std::vector<double> values;
  for (const YAML::Node& item : node) values.push_back(Number(item, what));
  return values;
}

void YamlFile::PaperAnglesDeg(const YAML::Node& node, std::string_view key,
                              geo::SensorVector& values) const {
  const std::string name(key);
  RequireMap(node, "key '" + name + "'");
  for (const auto& kv : node) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    const std::optional<geo::Term> term = geo::TermFromKey(k);
    if (!term || !geo::InfoOf(*term).paper_angle) {
      Fail(kv.first, "key '" + name + "." + k + "': not one of the five angles (pos_yaw, pos_pitch, " +
                         "pos_roll, gimbal_azimuth, gimbal_pitch)" +
                         (term ? "; it belongs under 'terms'" : std::string()));
    }
  }
  for (const geo::Term t : geo::kPaperAngles) {
    const geo::TermInfo& info = geo::InfoOf(t);
    geo::At(values, t) =
        Number(Require(node, info.key), "key '" + name + "." + std::string(info.key) + "'") *
        info.internal_per_file_unit;
  }
}

std::vector<geo::Term> YamlFile::TermValues(const YAML::Node& node, std::string_view key,
                                            bool paper_angles, geo::SensorVector& values) const {
  const std::string name(key);
  RequireMap(node, "key '" + name + "'");
  std::vector<geo::Term> read;
  for (const auto& kv : node) {
    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    const std::optional<geo::Term> term = geo::TermFromKey(k);
    if (!term) {
      std::string known;
      for (const geo::TermInfo& t : geo::kTerms) {
        if (paper_angles || !t.paper_angle) known += (known.empty() ? "" : ", ") + std::string(t.key);
      }
      Fail(kv.first, "key '" + name + "." + k + "': not a term of the sensor model (" + known + ")");
    }
    if (!paper_angles && geo::InfoOf(*term).paper_angle) {
      Fail(kv.first, "key '" + name + "." + k + "': one of the five angles, which belong under 'parameters_deg'");
    }
    if (std::find(read.begin(), read.end(), *term) != read.end()) {
      Fail(kv.first, "key '" + name + "." + k + "' appears twice");
    }
    read.push_back(*term);
    geo::At(values, *term) =
        Number(kv.second, "key '" + name + "." + k + "'") * geo::InfoOf(*term).internal_per_file_unit;
  }
  return read;
}

std::vector<geo::Term> YamlFile::TermKeys(const YAML::Node& node, std::string_view key) const {
  const std::string name(key);
  RequireSequence(node, "key '" + name + "'");
  std::vector<geo::Term> read;
  for (const YAML::Node& item : node) {
    const std::string k = String(item, "key '" + name + "' entry");
    const std::optional<geo::Term> term = geo::TermFromKey(k);
    if (!term) Fail(item, "key '" + name + "' entry '" + k + "': not a term of the sensor model");
    if (std::find(read.begin(), read.end(), *term) != read.end()) {
      Fail(item, "key '" + name + "' entry '" + k + "' appears twice");
    }
    read.push_back(*term);
  }
  return read;
}

void YamlFile::Fail(const YAML::Node& node, std::string_view problem) const {
  throw InputError(Where(node) + ": " + std::string(problem));
}

std::string YamlFile::Where(const YAML::Node& node) const { return Location(path_, node.Mark()); }

}  // namespace eocal::io
