#include "eocal/io/prior_file.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

#include "eocal/io/calibration_file.h"
#include "eocal/io/truth_file.h"
#include "eocal/io/yaml_reader.h"

namespace eocal::io {

PriorFile ReadPriorFile(const std::string& path) {
  const YamlFile file(path);
  file.RequireFormat(kPriorFormat);
  const YAML::Node& root = file.root();
  PriorFile prior;
  const YAML::Node mean = file.Require(root, "mean");
  prior.keys = file.TermValues(mean, "mean", true, prior.mean);
  if (prior.keys.empty()) file.Fail(mean, "key 'mean': a prior needs at least one term");
  const YAML::Node std = file.Require(root, "std");
  for (const geo::Term t : file.TermValues(std, "std", true, prior.std)) {
    const YAML::Node value = std[std::string(geo::KeyOf(t))];
    if (std::find(prior.keys.begin(), prior.keys.end(), t) == prior.keys.end()) {
      file.Fail(value, "key 'std." + std::string(geo::KeyOf(t)) + "': has no mean (add it under 'mean')");
    }
    if (!(geo::At(prior.std, t) > 0)) file.Fail(value, "a prior's standard deviation must be > 0");
  }
  for (const geo::Term t : prior.keys) {
    if (!(geo::At(prior.std, t) > 0)) {
      file.Fail(std, "key 'std': missing key '" + std::string(geo::KeyOf(t)) + "' (every mean needs a std)");
    }
  }
  if (const YAML::Node correlation = root["correlation"]) {
    const std::size_t n = prior.keys.size();
    file.RequireSequence(correlation, "key 'correlation'");
    if (correlation.size() != n) {
      file.Fail(correlation, "key 'correlation': expected " + std::to_string(n) + " rows (one per key of "
                             "'mean', in its order), found " + std::to_string(correlation.size()));
    }
    Eigen::MatrixXd r(n, n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::vector<double> row = file.Numbers(correlation[i], n, "key 'correlation' row");
      for (std::size_t j = 0; j < n; ++j) r(i, j) = row[j];
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const bool bad = i == j ? std::abs(r(i, j) - 1) > 1e-12
                                : std::abs(r(i, j)) > 1 || std::abs(r(i, j) - r(j, i)) > 1e-12;
        if (bad) {
          file.Fail(correlation[i][j], "key 'correlation' row " + std::to_string(i + 1) + ": not a "
                                       "correlation matrix (a unit diagonal, symmetric, |r| <= 1)");
        }
      }
    }
    if (Eigen::LLT<Eigen::MatrixXd>(r).info() != Eigen::Success) {
      file.Fail(correlation, "key 'correlation': not positive definite, so no Gaussian has it (the rows "
                             "contradict each other)");
    }
    prior.correlation = r;
  }
  return prior;
}

PriorFile ReadPriorOrCalibration(const std::string& path) {
  const YamlFile file(path);
  const YAML::Node format = file.root()["format"];
  const std::string kind = format && format.IsScalar() ? format.Scalar().substr(0, format.Scalar().find('/')) : "";
  if (kind == "eocal-prior") return ReadPriorFile(path);
  if (kind != kCalibrationKind) {
    if (!format) file.Fail(file.root(), "missing key 'format': --prior takes a prior or calibration file");
    file.Fail(format, "key 'format' value '" + format.Scalar() +
                          "': --prior takes a prior or calibration file (eocal-prior or eocal-calibration)");
  }
  const CalibrationFile c = ReadCalibrationFile(path);
  if (!c.std || c.estimated.empty()) {
    file.Fail(file.root(), "the calibration has no std of its estimate, so it cannot be a prior");
  }
  PriorFile prior;
  prior.keys = c.estimated;
  for (const geo::Term t : c.estimated) {
    geo::At(prior.mean, t) = geo::At(c.values, t);
    geo::At(prior.std, t) = geo::At(*c.std, t);
    if (!(geo::At(prior.std, t) > 0)) {
      file.Fail(file.root()["std"] ? file.root()["std"] : file.root(),
                "the std of " + std::string(geo::KeyOf(t)) + " is not > 0, so the calibration cannot be a prior");
    }
  }
  if (c.correlation) prior.correlation = *c.correlation;
  return prior;
}

geo::SensorVector ReadModelValues(const std::string& path) {
  const YamlFile file(path);
  const YAML::Node format = file.root()["format"];
  const std::string kind = format && format.IsScalar() ? format.Scalar().substr(0, format.Scalar().find('/')) : "";
  if (kind == kCalibrationKind) return ReadCalibrationFile(path).values;
  if (kind == kTruthKind) return ReadTruthFile(path);
  if (kind == "eocal-prior") return ReadPriorFile(path).mean;
  if (!format) file.Fail(file.root(), "missing key 'format': --model takes a calibration, prior or truth file");
  file.Fail(format, "key 'format' value '" + format.Scalar() +
                        "': --model takes a calibration, prior or truth file (eocal-calibration, "
                        "eocal-prior or eocal-truth)");
}

}  // namespace eocal::io
