// eocal compare A.yaml B.yaml [--json out.json] [--at-range-m 5000]
//
// Calibration drift (docs/command_line.md): per term both files estimate,
// B - A and its 1-sigma (the flights independent), the chi-square over all
// of them with the full covariances, and what the difference does to a
// target at a reference sighting.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "command.h"
#include "eocal/calib/checks/compare.h"
#include "eocal/calib/checks/model_check.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/calibration_file.h"
#include "verdict_output.h"

namespace eocal::apps {
namespace {

struct CompareOptions {
  std::string a_path, b_path, json_path;
  double at_range_m = 5000;
  StatusGate gate;
};

// A calibration file's estimate with its covariance (from std and
// correlation); a file without std cannot be compared.
calib::CalibrationEstimate EstimateOf(const std::string& path, const StatusGate& gate) {
  const io::CalibrationFile file = io::ReadCalibrationFile(path);
  RefuseFailedCalibration(path, file, gate);
  if (!file.std || file.estimated.empty()) {
    throw InputError(path + ": has no std of its estimate (a format 1 file without one): nothing to compare with");
  }
  const calib::TermCovariance covariance = calib::InLayoutOrder(file.estimated, file.Covariance().value_or(Eigen::MatrixXd()));
  calib::CalibrationEstimate e;
  e.values = file.values;
  e.layout = covariance.layout;
  e.covariance = covariance.covariance;
  return e;
}

double InUnit(geo::Term t, double internal) { return internal / geo::InfoOf(t).internal_per_file_unit; }

// The terms `x` estimates that `y` does not, with x's values.
std::string OnlyIn(const calib::CalibrationEstimate& x, const calib::CalibrationEstimate& y) {
  std::string text;
  for (const geo::Term t : x.layout.terms()) {
    if (y.layout.Contains(t)) continue;
    const geo::TermInfo& info = geo::InfoOf(t);
    char value[64];
    std::snprintf(value, sizeof value, " %.*f %s", info.decimals, InUnit(t, geo::At(x.values, t)),
                  std::string(info.unit).c_str());
    text += (text.empty() ? "" : ", ") + std::string(info.key) + value;
  }
  return text;
}

int RunCompare(const CompareOptions& options) {
  if (!options.json_path.empty()) io::RefuseOutputOverInput(options.json_path, {options.a_path, options.b_path});
  if (!(options.at_range_m > 0)) throw InputError("--at-range-m must be > 0 metres");
  const calib::CalibrationEstimate a = EstimateOf(options.a_path, options.gate),
                                   b = EstimateOf(options.b_path, options.gate);
  calib::CompareOptions compare;
  compare.range_m = options.at_range_m;
  calib::Comparison c;
  try {
    c = calib::CompareCalibrations(a, b, compare);
  } catch (const std::invalid_argument&) {
    throw InputError(options.a_path + " estimates " + a.layout.Keys() + " and " + options.b_path + " estimates " +
                     b.layout.Keys() + ": they share no estimated key, so there is nothing to compare");
  }
  std::printf("eocal compare: B = %s against A = %s, over the %d terms both estimate\n\n", options.b_path.c_str(),
              options.a_path.c_str(), c.dof);
  std::printf("  %-24s %22s %22s %22s %7s\n", "term (unit)", "A +/- 1 sigma", "B +/- 1 sigma", "B - A +/- 1 sigma", "z");
  nlohmann::json json;
  for (const calib::TermDifference& t : c.terms) {
    const geo::TermInfo& info = geo::InfoOf(t.term);
    const std::string key(info.key);
    std::printf("  %-24s %11.*f +/- %-7.*f %11.*f +/- %-7.*f %11.*f +/- %-7.*f %7.2f\n",
                (key + " (" + std::string(info.unit) + ")").c_str(), info.decimals, InUnit(t.term, t.a),
                info.decimals, InUnit(t.term, t.std_a), info.decimals, InUnit(t.term, t.b), info.decimals,
                InUnit(t.term, t.std_b), info.decimals, InUnit(t.term, t.difference), info.decimals,
                InUnit(t.term, t.std), t.difference / t.std);
    json["keys"].push_back(key);
    json["difference"][key] = InUnit(t.term, t.difference);
    json["std"][key] = InUnit(t.term, t.std);
    json["a"][key] = InUnit(t.term, t.a);
    json["b"][key] = InUnit(t.term, t.b);
    json["unit"][key] = std::string(info.unit);
  }
  std::printf("\n  chi-square %.2f with %d degrees of freedom, %s: %s (threshold p < %.2f)\n", c.chi2, c.dof,
              calib::DescribeP(c.p_value).c_str(),
              c.significant ? "the calibrations differ by more than their uncertainty"
                            : "no difference beyond their uncertainty",
              compare.significance);
  std::printf("  target shift at %.0f m slant range, gimbal pitch %.0f deg, level: up to %.3f m (heading %.0f deg, "
              "gimbal azimuth %.0f deg)\n",
              compare.range_m, compare.gimbal_pitch_deg, c.target_shift_m, c.at_heading_deg, c.at_gimbal_azimuth_deg);
  // What one estimates and the other holds: not in the chi-square (no
  // covariance on one side), but in the target shift (every term applied).
  const std::string only_a = OnlyIn(a, b), only_b = OnlyIn(b, a);
  if (!only_a.empty() || !only_b.empty()) {
    std::printf("  estimated in one only, so not in the chi-square (the target shift applies them, the other "
                "calibration's held values beside them):%s%s%s%s\n",
                only_a.empty() ? "" : " A: ", only_a.c_str(), only_b.empty() ? "" : (only_a.empty() ? " B: " : "; B: "),
                only_b.c_str());
    json["only_in_a"] = only_a;
    json["only_in_b"] = only_b;
  }
  if (!options.json_path.empty()) {
    json["chi2"] = c.chi2;
    json["dof"] = c.dof;
    json["p_value"] = c.p_value;
    json["significant"] = c.significant;
    json["target_shift_m"] = c.target_shift_m;
    json["reference"] = {{"range_m", compare.range_m},
                         {"gimbal_pitch_deg", compare.gimbal_pitch_deg},
                         {"at_heading_deg", c.at_heading_deg},
                         {"at_gimbal_azimuth_deg", c.at_gimbal_azimuth_deg}};
    json["a_path"] = options.a_path;
    json["b_path"] = options.b_path;
    io::WriteFileAtomically(options.json_path, json.dump(2) + "\n");
    std::printf("\ncomparison written to %s\n", options.json_path.c_str());
  }
  return 0;
}

}  // namespace

Command AddCompareCommand(CLI::App& app) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* sub = app.add_subcommand(
      "compare",
      "Test whether two calibrations of one platform (independent flights) differ by more than their\n"
      "uncertainty: per common estimated term B - A and its 1-sigma, the chi-square over all of them\n"
      "(significant at p < 0.01), and the shift of a target at a reference sighting. Exit 0 whatever\n"
      "the verdict; 2 for files that share no estimated term.");
  sub->add_option("a", options->a_path, "the earlier calibration YAML")->required();
  sub->add_option("b", options->b_path, "the later calibration YAML")->required();
  sub->add_option("--json", options->json_path,
                  "also write keys, difference, std, chi2, dof, p_value, significant, target_shift_m (atomically)");
  sub->add_option("--at-range-m", options->at_range_m,
                  "slant range of the reference sighting for the target shift (default 5000 m; gimbal pitch "
                  "45 deg, level, every heading and gimbal azimuth)");
  AddAcceptStatusOption(sub, options->gate);
  return {sub, [options] { return RunCompare(*options); }};
}

}  // namespace eocal::apps
