// Reading eocal's YAML files with locations in every error.
//
// yaml-cpp's marks count from 0; these helpers report lines and columns as a
// text editor counts them, from 1, in the form `path:line:column: problem`.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include "eocal/geo/sensor_model.h"

#include <string>
#include <string_view>
#include <vector>

namespace eocal::io {

/// A parsed YAML file and the means to complain about any node in it.
class YamlFile {
 public:
  /// Reads and parses `path`. Throws InputError when it cannot be read, is
  /// not valid YAML, or is not a mapping at the top.
  explicit YamlFile(std::string path);

  const std::string& path() const { return path_; }
  const YAML::Node& root() const { return root_; }

  /// Checks that `root()["format"]` is `expected` (for example
  /// "eocal-calibration/1"). Throws InputError when the key is absent, is not
  /// a string, names another kind of file, or an unknown version of this one.
  void RequireFormat(std::string_view expected) const;

  /// Checks that `root()["format"]` is `kind`/N for a version N from 1 to
  /// `newest` (for example "eocal-calibration", 2) and returns N. Throws
  /// InputError as RequireFormat does, naming the newest version it reads.
  int RequireFormatVersion(std::string_view kind, int newest) const;

  /// `map[key]`; throws InputError at `map` when it is absent.
  YAML::Node Require(const YAML::Node& map, std::string_view key) const;
  /// `node` as a mapping; throws InputError naming `what` otherwise.
  const YAML::Node& RequireMap(const YAML::Node& node, std::string_view what) const;
  /// `node` as a sequence; throws InputError naming `what` otherwise.
  const YAML::Node& RequireSequence(const YAML::Node& node, std::string_view what) const;
  /// `node` as a finite number; throws InputError naming `what` otherwise.
  double Number(const YAML::Node& node, std::string_view what) const;
  /// `node` as a string scalar; throws InputError naming `what` otherwise.
  std::string String(const YAML::Node& node, std::string_view what) const;
  /// `node` as a sequence of exactly `n` finite numbers.
  std::vector<double> Numbers(const YAML::Node& node, std::size_t n, std::string_view what) const;

  /// Reads the mapping `node` of the paper's five angles, keyed as
  /// parameters_deg (all five required, nothing else), in degrees, into
  /// `values` (radians). `key` names it in messages.
  void PaperAnglesDeg(const YAML::Node& node, std::string_view key, geo::SensorVector& values) const;

  /// Reads the mapping `node` of terms keyed as docs/geometry.md, the terms (each
  /// in its file unit) into `values` (internal units) and returns the keys in
  /// the file's order. An unknown key, a key twice or a value that is not a
  /// finite number is refused; so is one of the paper's five angles unless
  /// `paper_angles` (they belong under parameters_deg). `key` names the
  /// mapping in messages.
  std::vector<geo::Term> TermValues(const YAML::Node& node, std::string_view key, bool paper_angles,
                                    geo::SensorVector& values) const;

  /// Reads the list `node` of term keys (each once) in the file's order.
  std::vector<geo::Term> TermKeys(const YAML::Node& node, std::string_view key) const;

  /// Throws InputError "path:line:col: problem" at `node`.
  [[noreturn]] void Fail(const YAML::Node& node, std::string_view problem) const;

  /// "path:line:col" of `node`.
  std::string Where(const YAML::Node& node) const;

 private:
  std::string path_;
  YAML::Node root_;
};

}  // namespace eocal::io
