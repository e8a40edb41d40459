// eocal calibrate --measurements M.csv --control-points G.csv -o calibration.yaml
//                 [--method linear|nonlinear|both] [--loss none|huber|cauchy]
//                 [--holdout-routes L4,L5] [--noise noise.yaml]
//                 [--tie-targets [--targets-out T.csv]] [--geojson map.geojson]

#include <cmath>
#include <cstdio>
#include <future>
#include <iostream>
#include <map>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "calibration_inputs.h"
#include "calibration_run.h"
#include "command.h"
#include "progress_line.h"
#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/pipeline/noise_estimation.h"
#include "eocal/calib/pipeline/term_selection.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/calibration_file.h"
#include "eocal/io/file_digest.h"
#include "eocal/io/geojson_writer.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/noise_file.h"
#include "eocal/io/targets_file.h"
#include "model_check_output.h"
#include "solve_options.h"
#include "eocal/io/number.h"
#include "eocal/version.h"
#include "statistics_output.h"
#include "verdict_output.h"

namespace eocal::apps {
namespace {

// The paper's five angles of `values`, in degrees.
YAML::Node AnglesDeg(const geo::SensorVector& values) {
  YAML::Node node;
  for (const geo::Term t : geo::kPaperAngles) {
    node[std::string(geo::KeyOf(t))] = io::FormatDouble(geo::At(values, t) * geo::kDegPerRad);
  }
  return node;
}

YAML::Node EstimateYaml(const calib::EstimateReport& r, bool with_holdout) {
  YAML::Node node;
  node["parameters_deg"] = AnglesDeg(r.values);
  node["std_deg"] = AnglesDeg(r.Std());
  node["fit_after"] = StatisticsYaml(r.fit_after);
  if (with_holdout) node["holdout_after"] = StatisticsYaml(r.holdout_after);
  return node;
}

YAML::Node InputYaml(const std::string& path, std::size_t rows, const InputDigests& digests) {
  YAML::Node node;
  node["path"] = path;
  node["rows"] = rows;
  node["sha256"] = digests.Of(path);
  return node;
}

// A combination with its value and 1-sigma in its lead term's unit:
// value_deg and std_deg for an angle, value_m and std_m for a length, ...
YAML::Node CombinationYaml(const calib::Combination& c) {
  YAML::Node node;
  const geo::TermInfo& lead = geo::InfoOf(c.lead);
  const std::string unit(lead.unit);
  node["combination"] = c.Describe();
  node["value_" + unit] = io::FormatDouble(c.value / lead.internal_per_file_unit);
  node["std_" + unit] = io::FormatDouble(c.std / lead.internal_per_file_unit);
  return node;
}

// The weak directions and what they leave determined, for the file.
YAML::Node ObservabilityYaml(const calib::Observability& o) {
  YAML::Node node;
  node["condition_number"] = io::FormatDouble(o.condition_number);
  node["weak_directions"] = YAML::Node(YAML::NodeType::Sequence);
  for (const calib::WeakDirection& w : o.weak_directions) {
    YAML::Node direction;
    // Components in characteristic sizes (geo::TermInfo::typical): for the
    // paper's five angles, a unit vector in radians.
    for (int i = 0; i < o.layout.size(); ++i) {
      direction["direction"][std::string(geo::KeyOf(o.layout.term(i)))] =
          io::FormatDouble(w.direction[i]);
    }
    direction["std_sizes"] =
        std::isinf(w.std_sizes) ? std::string(".inf") : io::FormatDouble(w.std_sizes);
    direction["determined"] = YAML::Node(YAML::NodeType::Sequence);
    for (const calib::Combination& c : w.determined) direction["determined"].push_back(CombinationYaml(c));
    node["weak_directions"].push_back(direction);
  }
  return node;
}

void PrintSummary(const CalibrationInputs& in, const calib::CalibrationResult& r,
                  const io::CalibrationFile& file, const CalibrateCommandOptions& options) {
  std::cout << "eocal calibrate: " << r.solve_set.size() << " sightings solved";
  if (in.angle_only > 0) std::cout << " (" << in.angle_only << " of the file's without a range: their line of sight)";
  if (!r.holdout_set.empty()) std::cout << ", " << r.holdout_set.size() << " held out";
  const std::size_t control_points = in.problem.targets.size() - in.tie_targets;
  std::cout << " (" << control_points << (control_points == 1 ? " control point" : " control points");
  if (in.tie_targets > 0) {
    std::cout << ", " << r.tie_targets.size() << " of " << in.tie_targets << " tie targets solved for";
  }
  std::cout << ")\n\n";
  std::printf("  %-24s", "term (unit)");
  if (r.linear) std::printf("  %-26s", "      linear +/- 1 sigma");
  if (r.nonlinear) std::printf("  %s", "   nonlinear +/- 1 sigma");
  std::printf("\n");
  const calib::ParameterLayout& layout = r.chosen().layout;
  for (const geo::Term t : layout.terms()) {
    const geo::TermInfo& info = geo::InfoOf(t);
    std::printf("  %-24s", (std::string(info.key) + " (" + std::string(info.unit) + ")").c_str());
    for (const auto* e : {r.linear ? &*r.linear : nullptr, r.nonlinear ? &*r.nonlinear : nullptr}) {
      if (e == nullptr) continue;
      std::printf("  %11.*f +/- %-9.*f", info.decimals, geo::At(e->values, t) / info.internal_per_file_unit,
                  info.decimals, geo::At(e->Std(), t) / info.internal_per_file_unit);
    }
    std::printf("\n");
  }
  std::fflush(stdout);
  if (r.nonlinear) {
    std::printf("\n  variance factor %.3f (%zu degrees of freedom); loss %s, scale %.2f\n",
                r.nonlinear_summary->variance_factor, r.nonlinear_summary->degrees_of_freedom,
                calib::LossName(options.loss), options.loss_scale);
    const Eigen::VectorXd& share = r.nonlinear_summary->prior_share;
    if (share.size() == layout.size() && (share.maxCoeff() > 0.01 || !options.prior_path.empty())) {
      std::printf("  share of each term's information from a prior (%s, else the default prior):\n   ",
                  options.prior_path.empty() ? "no --prior" : ("--prior " + options.prior_path).c_str());
      for (int i = 0; i < layout.size(); ++i) {
        std::printf(" %s %.2f", std::string(geo::KeyOf(layout.term(i))).c_str(), share[i]);
      }
      std::printf("\n");
    }
    const std::size_t adjusted_points = r.nonlinear_summary->adjusted_targets.size() - r.tie_targets.size();
    if (adjusted_points > 0) {
      std::printf("\n  control points adjusted (survey sigma > 0): shift from the survey +/- 1 sigma (m)\n");
      std::printf("  %-12s %22s %22s %22s\n", "id", "east", "north", "up");
      for (const calib::AdjustedTarget& t : r.nonlinear_summary->adjusted_targets) {
        if (in.problem.targets[t.target].is_tie()) continue;
        std::printf("  %-12s", in.problem.targets[t.target].id.c_str());
        for (int k = 0; k < 3; ++k) {
          std::printf("   %8.3f +/- %-8.3f", t.shift_enu_m[k], std::sqrt(t.covariance_enu_m2(k, k)));
        }
        std::printf("\n");
      }
    }
    if (!r.tie_targets.empty()) {
      std::printf("\n  tie targets: position, 1-sigma east, north, up (m), sightings (outliers)%s\n",
                  r.tie_targets.size() > 12 ? "; the first 12, all are in the calibration file" : "");
      for (std::size_t k = 0; k < r.tie_targets.size() && k < 12; ++k) {
        const calib::TieTarget& t = r.tie_targets[k];
        std::printf("  %-12s %13.8f deg %14.8f deg %9.2f m   %7.3f %7.3f %7.3f   %zu (%zu)\n",
                    in.problem.targets[t.target].id.c_str(), t.position.lat_rad * geo::kDegPerRad,
                    t.position.lon_rad * geo::kDegPerRad, t.position.height_m, std::sqrt(t.covariance_enu_m2(0, 0)),
                    std::sqrt(t.covariance_enu_m2(1, 1)), std::sqrt(t.covariance_enu_m2(2, 2)), t.sightings,
                    t.outliers);
      }
    }
    std::fflush(stdout);
  }
  const calib::EstimateReport& chosen = r.chosen();
  if (chosen.fit_after.n == 0) {
    std::cout << "\nfit on the solve set: no ranged sighting of a control point, nothing to compare with (an "
                 "angle-only sighting places no target by itself)\n";
  } else {
    std::cout << "\nfit on the solve set" << (in.tie_targets > 0 ? " (the control points' sightings)" : "") << ", "
              << r.chosen_method() << " estimate:\n"
              << StatisticsTable(r.fit_before, chosen.fit_after);
  }
  if (!r.holdout_set.empty() && chosen.holdout_after.n == 0) {
    std::cout << "\nheld-out routes: no ranged sighting of a control point, nothing to validate against\n";
  } else if (!r.holdout_set.empty()) {
    std::cout << "\nheld-out routes";
    for (const std::string& route : options.holdout_routes) std::cout << " " << route;
    std::cout << ", " << r.chosen_method() << " estimate:\n"
              << StatisticsTable(r.holdout_before, chosen.holdout_after);
  }
  std::cout << "\noutliers: " << file.outliers.size() << "\n";
  for (std::size_t i = 0; i < file.outliers.size() && i < 10; ++i) {
    std::printf("  line %zu, %s, residual %.1f m\n", file.outliers[i].line,
                file.outliers[i].target_id.c_str(), file.outliers[i].residual_m);
  }
  if (file.outliers.size() > 10) std::cout << "  ... (all are in the calibration file)\n";
  std::fflush(stdout);
  if (r.model_check) {
    std::cout << "\n" << ModelCheckTable(r.model_check_all_sightings ? *r.model_check_all_sightings : *r.model_check);
  }
  std::cout << "warnings: " << file.warnings.size() << "\n";
  for (const std::string& w : file.warnings) std::cout << "  - " << w << "\n";
}

// The control points and every sighting's target before and after
// correction, for a map.
void WriteMap(const std::string& path, const CalibrationInputs& in,
              const calib::CalibrationResult& r) {
  io::GeoJsonWriter map(path);
  for (const calib::Target& p : in.problem.targets) {
    if (p.is_tie()) continue;
    map.AddPoint(p.position, {{"kind", "control_point"}, {"id", p.id}, {"sigma_m", p.sigma_m}});
  }
  for (const calib::TieTarget& t : r.tie_targets) {
    map.AddPoint(t.position, {{"kind", "tie_target"},
                              {"id", in.problem.targets[t.target].id},
                              {"std_east_m", std::sqrt(t.covariance_enu_m2(0, 0))},
                              {"std_north_m", std::sqrt(t.covariance_enu_m2(1, 1))},
                              {"std_up_m", std::sqrt(t.covariance_enu_m2(2, 2))},
                              {"sightings", t.sightings}});
  }
  const std::vector<geo::Geodetic> positions = calib::TargetPositions(in.problem, r);
  std::vector<geo::EnuFrame> frames;
  for (const geo::Geodetic& p : positions) frames.emplace_back(p);
  std::vector<bool> held_out(in.problem.observations.size(), false), outlier(held_out), solved(held_out);
  for (const std::size_t i : r.holdout_set) held_out[i] = true;
  for (const std::size_t i : r.solve_set) solved[i] = true;
  for (const calib::Outlier& o : r.nonlinear_summary->outliers) outlier[o.observation] = true;
  const geo::Geolocator before(geo::SensorVector::Zero());
  const geo::Geolocator after(r.chosen().values);
  for (const auto& [kind, geolocator] : {std::pair{"target_before", &before},
                                         std::pair{"target_after", &after}}) {
    for (std::size_t i = 0; i < in.problem.observations.size(); ++i) {
      const calib::Observation& o = in.problem.observations[i];
      const Eigen::Vector3d t = geolocator->LocateInEcef(o.sighting);
      nlohmann::json properties = {
          {"kind", kind},
          {"row", o.line},
          {"target_id", in.problem.targets[o.target].id},
          {"error_m", frames[o.target].EnuFromEcef(t).norm()},
          {"set", held_out[i] ? "holdout" : solved[i] ? "solve" : "left_out"},
          {"outlier", outlier[i]}};
      if (!o.route.empty()) properties["route"] = o.route;
      map.AddPoint(geo::GeodeticFromEcef(t), properties);
    }
  }
  map.Commit();
}

// The contract's part of the calibration file: the estimate, its std and
// correlation, every other term's value, the warnings and the outliers.
io::CalibrationFile CalibrationFileOf(const CalibrationInputs& in, const calib::CalibrationResult& r) {
  io::CalibrationFile file;
  const calib::EstimateReport& chosen = r.chosen();
  file.method = r.chosen_method();
  file.values = chosen.values;
  file.estimated = chosen.layout.terms();
  file.std = chosen.Std();
  file.correlation = calib::CorrelationOf(chosen.covariance);
  file.warnings = r.warnings;
  if (in.rows_without_target > 0) {
    file.warnings.push_back(std::to_string(in.rows_without_target) +
                            " sightings have no target_id and were not used");
  }
  if (in.rows_with_unknown_target > 0) {
    file.warnings.push_back(std::to_string(in.rows_with_unknown_target) +
                            " sightings of targets with no control point were ignored: " +
                            in.unknown_targets);
  }
  for (const std::string& id : in.points_without_sightings) {
    file.warnings.push_back("control point " + id + " has no sightings");
  }
  for (const calib::Outlier& o : r.nonlinear_summary->outliers) {
    const calib::Observation& obs = in.problem.observations[o.observation];
    file.outliers.push_back({obs.line, in.problem.targets[obs.target].id, o.residual_m});
  }
  return file;
}

// The control points the bundle adjusted (survey sigma > 0): the position
// the flight and the survey agree on, its shift from the survey east,
// north and up, and the 1-sigma of each (docs/command_line.md, calibrate).
YAML::Node AdjustedPointsYaml(const CalibrationInputs& in, const calib::NonlinearSummary& s) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const calib::AdjustedTarget& t : s.adjusted_targets) {
    const calib::Target& cp = in.problem.targets[t.target];
    if (cp.is_tie()) continue;
    const geo::Geodetic g = geo::GeodeticFromEcef(geo::EnuFrame(cp.position).EcefFromEnu(t.shift_enu_m));
    YAML::Node node;
    node["id"] = cp.id;
    node["lat_deg"] = io::FormatDouble(g.lat_rad * geo::kDegPerRad);
    node["lon_deg"] = io::FormatDouble(g.lon_rad * geo::kDegPerRad);
    node["height_m"] = io::FormatDouble(g.height_m);
    const char* axes[3] = {"east", "north", "up"};
    for (int k = 0; k < 3; ++k) node[std::string("shift_") + axes[k] + "_m"] = io::FormatDouble(t.shift_enu_m[k]);
    for (int k = 0; k < 3; ++k) {
      node[std::string("std_") + axes[k] + "_m"] = io::FormatDouble(std::sqrt(t.covariance_enu_m2(k, k)));
    }
    node["survey_sigma_m"] = io::FormatDouble(cp.sigma_m);
    list.push_back(node);
  }
  return list;
}

// The tie targets solved for: position, 1-sigma east, north, up (marginal
// over the calibration), sightings (docs/command_line.md, calibrate).
std::vector<io::TargetRow> TargetRows(const CalibrationInputs& in, const calib::CalibrationResult& r) {
  std::vector<io::TargetRow> rows;
  for (const calib::TieTarget& t : r.tie_targets) {
    rows.push_back({in.problem.targets[t.target].id, t.position,
                    t.covariance_enu_m2.diagonal().cwiseSqrt(), t.sightings, t.outliers});
  }
  return rows;
}

YAML::Node TieTargetsYaml(const std::vector<io::TargetRow>& rows) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const io::TargetRow& t : rows) {
    YAML::Node node;
    node["id"] = t.id;
    node["lat_deg"] = io::FormatDouble(t.position.lat_rad * geo::kDegPerRad);
    node["lon_deg"] = io::FormatDouble(t.position.lon_rad * geo::kDegPerRad);
    node["height_m"] = io::FormatDouble(t.position.height_m);
    node["std_east_m"] = io::FormatDouble(t.std_enu_m.x());
    node["std_north_m"] = io::FormatDouble(t.std_enu_m.y());
    node["std_up_m"] = io::FormatDouble(t.std_enu_m.z());
    node["sightings"] = t.sightings;
    node["outliers"] = t.outliers;
    list.push_back(node);
  }
  return list;
}

// The tie targets left out, each with why: nothing is dropped unsaid.
YAML::Node LeftOutYaml(const CalibrationInputs& in, const calib::CalibrationResult& r) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const calib::TiePlacement& t : r.tie_placements) {
    if (t.left_out.empty()) continue;
    YAML::Node node;
    node["id"] = in.problem.targets[t.target].id;
    node["sightings"] = t.sightings;
    node["spread_deg"] = io::FormatDouble(t.spread_deg);
    node["reason"] = t.left_out;
    list.push_back(node);
  }
  return list;
}

// The priors of the nonlinear solve, per estimated term: which (the user's
// from --prior, or the default), its mean and std, the posterior, and the
// share of the term's information that came from the prior (docs/formats.md,
// calibration: priors).
YAML::Node PriorsYaml(const calib::NonlinearSummary& s, const calib::CalibrateOptions& calibrate) {
  YAML::Node node;
  const calib::ParameterLayout& layout = s.layout;
  const calib::TermPrior user = calibrate.sensor.prior.On(layout);
  node["default"] = io::FormatDouble(calibrate.nonlinear.default_prior_sizes) +
                    " characteristic sizes, zero mean, on every estimated term without a prior of its own";
  if (!calibrate.sensor.prior.empty()) node["source"] = calibrate.sensor.prior.source;
  for (int i = 0; i < layout.size(); ++i) {
    const geo::Term t = layout.term(i);
    const geo::TermInfo& info = geo::InfoOf(t);
    const double unit = info.internal_per_file_unit;
    YAML::Node term;
    const auto it = std::find(user.terms.begin(), user.terms.end(), t);
    if (it != user.terms.end()) {
      const auto a = it - user.terms.begin();
      term["prior"] = "file";
      term["prior_mean"] = io::FormatDouble(user.mean[a] / unit);
      term["prior_std"] = io::FormatDouble(std::sqrt(user.covariance(a, a)) / unit);
    } else {
      term["prior"] = "default";
      term["prior_mean"] = 0;
      term["prior_std"] = io::FormatDouble(calibrate.nonlinear.default_prior_sizes * info.typical / unit);
    }
    term["posterior"] = io::FormatDouble(geo::At(s.values, t) / unit);
    term["posterior_std"] = io::FormatDouble(std::sqrt(s.covariance(i, i)) / unit);
    if (s.prior_share.size() == layout.size()) term["prior_share"] = io::FormatDouble(s.prior_share[i]);
    term["unit"] = std::string(info.unit);
    node["terms"][std::string(info.key)] = term;
  }
  return node;
}

// eocal's additions: both estimates, fit and held-out statistics,
// observability, inputs, options, version.
YAML::Node ExtraKeys(const CalibrationInputs& in, const calib::CalibrationResult& r,
                     const CalibrateCommandOptions& options, const calib::CalibrateOptions& calibrate,
                     const InputDigests& digests) {
  const calib::EstimateReport& chosen = r.chosen();
  YAML::Node extra;
  extra["method_requested"] = calib::MethodName(options.method);
  if (r.linear && r.nonlinear) extra["linear"] = EstimateYaml(*r.linear, !r.holdout_set.empty());
  if (r.nonlinear) {
    extra["variance_factor"] = io::FormatDouble(r.nonlinear_summary->variance_factor);
    extra["degrees_of_freedom"] = r.nonlinear_summary->degrees_of_freedom;
    extra["solver"] = r.nonlinear_summary->solver_report;
    extra["rejection_rounds"] = r.nonlinear_summary->rejection_rounds;
  }
  if (r.nonlinear && r.nonlinear_summary->adjusted_targets.size() > r.tie_targets.size()) {
    extra["control_points_adjusted"] = AdjustedPointsYaml(in, *r.nonlinear_summary);
  }
  if (in.tie_targets > 0) {
    extra["tie_targets"] = TieTargetsYaml(TargetRows(in, r));
    const YAML::Node left_out = LeftOutYaml(in, r);
    if (left_out.size() > 0) extra["tie_targets_left_out"] = left_out;
  }
  if (r.nonlinear) extra["priors"] = PriorsYaml(*r.nonlinear_summary, calibrate);
  if (r.model_check) extra["model_check"] = ModelCheckYaml(*r.model_check);
  if (r.model_check_all_sightings) extra["model_check_all_sightings"] = ModelCheckYaml(*r.model_check_all_sightings);
  extra["condition_number"] = io::FormatDouble(r.observability.condition_number);
  extra["observability"] = ObservabilityYaml(r.observability);
  // Fit and held-out statistics: before, after with the chosen estimate, and
  // after with each estimate computed, side by side.
  extra["fit"]["n"] = r.solve_set.size();
  extra["fit"]["before"] = StatisticsYaml(r.fit_before);
  extra["fit"]["after"] = StatisticsYaml(chosen.fit_after);
  if (r.linear) extra["fit"]["linear"] = StatisticsYaml(r.linear->fit_after);
  if (r.nonlinear) extra["fit"]["nonlinear"] = StatisticsYaml(r.nonlinear->fit_after);
  if (!r.holdout_set.empty()) {
    for (const std::string& route : options.holdout_routes) extra["holdout"]["routes"].push_back(route);
    extra["holdout"]["n"] = r.holdout_set.size();
    extra["holdout"]["before"] = StatisticsYaml(r.holdout_before);
    extra["holdout"]["after"] = StatisticsYaml(chosen.holdout_after);
    if (r.linear) extra["holdout"]["linear"] = StatisticsYaml(r.linear->holdout_after);
    if (r.nonlinear) extra["holdout"]["nonlinear"] = StatisticsYaml(r.nonlinear->holdout_after);
  }
  extra["inputs"]["measurements"] = InputYaml(in.measurements_path, in.measurement_rows, digests);
  if (!in.control_points_path.empty()) {
    extra["inputs"]["control_points"] = InputYaml(in.control_points_path, in.control_point_rows, digests);
  }
  if (!options.noise_path.empty()) extra["inputs"]["noise"] = InputYaml(options.noise_path, 0, digests);
  if (!options.model_path.empty()) extra["inputs"]["model"] = InputYaml(options.model_path, 0, digests);
  if (!options.prior_path.empty()) extra["inputs"]["prior"] = InputYaml(options.prior_path, 0, digests);
  extra["noise"] = YAML::Load(io::NoiseYamlMap(calibrate.noise));
  extra["options"]["method"] = calib::MethodName(options.method);
  extra["options"]["loss"] = calib::LossName(options.loss);
  extra["options"]["loss_scale"] = io::FormatDouble(options.loss_scale);
  extra["options"]["holdout_routes"] = YAML::Node(YAML::NodeType::Sequence);
  for (const std::string& route : options.holdout_routes) extra["options"]["holdout_routes"].push_back(route);
  extra["options"]["tie_targets"] = options.tie_targets;
  extra["options"]["estimate"] = EstimateAuto(options) ? std::string("auto") : calibrate.sensor.free.Keys();
  extra["options"]["default_prior"] =
      io::FormatDouble(calibrate.nonlinear.default_prior_sizes) +
      " characteristic sizes on each estimated term, zero mean (10 deg for an angle)";
  extra["eocal_version"] = std::string(kVersion);
  return extra;
}

// The selection's path: the start, each term added with its score and p,
// and the 3-D RMS after each step (held out when routes are, else the fit).
YAML::Node AutoEstimateYaml(const calib::AutoEstimate& a) {
  YAML::Node node;
  node["path"] = YAML::Node(YAML::NodeType::Sequence);
  for (const calib::AutoStep& step : a.path) {
    YAML::Node s;
    s["term"] = step.start ? std::string("start: the five angles") : std::string(geo::KeyOf(step.term));
    if (!step.start) {
      s["score"] = io::FormatDouble(step.score);
      s["p_value"] = io::FormatDouble(step.p_value);
    }
    s["fit_rms_m"] = io::FormatDouble(step.fit_after.rms_m);
    if (step.holdout_n > 0) s["holdout_rms_m"] = io::FormatDouble(step.holdout_after.rms_m);
    node["path"].push_back(s);
  }
  node["refused"] = YAML::Node(YAML::NodeType::Sequence);
  for (const std::string& r : a.refused) node["refused"].push_back(r);
  return node;
}

std::string AutoEstimateTable(const calib::AutoEstimate& a) {
  std::string text = "--estimate auto (3-D RMS after each step, " +
                     std::string(a.path.front().holdout_n > 0 ? "held-out routes" : "solve set") + "):\n";
  char line[200];
  for (const calib::AutoStep& step : a.path) {
    const double rms = step.holdout_n > 0 ? step.holdout_after.rms_m : step.fit_after.rms_m;
    if (step.start) {
      std::snprintf(line, sizeof line, "  %-40s %9.3f m\n", "the five angles", rms);
    } else {
      std::snprintf(line, sizeof line, "  + %-20s score %9.1f %-12s %9.3f m\n", std::string(geo::KeyOf(step.term)).c_str(),
                    step.score, calib::DescribeP(step.p_value).c_str(), rms);
    }
    text += line;
  }
  for (const std::string& r : a.refused) text += "  left out " + r + "\n";
  return text;
}

// The noise estimate: each group's factors with their std, what the flight
// did not determine, and the noise given (the file's `noise` is the one
// solved with: the estimate).
// The noise estimate as a noise file's keys (so that the calibration file
// serves as --noise: docs/formats.md), with the estimate's account beside
// them: each group's factors with their std, what the flight did not
// determine, and the noise given.
YAML::Node NoiseEstimatedYaml(const calib::NoiseEstimation& e, const geo::SightingNoise& given) {
  YAML::Node node = YAML::Load(io::NoiseFileText(e.noise));
  YAML::Node account;
  account["method"] = std::string("restricted maximum likelihood (Kalman filter over the sightings in time)");
  account["sightings"] = e.components.observations;
  account["rounds"] = e.rounds;
  account["converged"] = e.converged;
  if (!e.failure.empty()) account["failure"] = e.failure;
  account["tie_targets_restricted"] = e.components.ties_restricted;
  account["minus_two_log_likelihood_given"] = io::FormatDouble(e.components.minus_two_log_likelihood_given);
  for (const calib::NoiseComponent& g : e.components.groups) {
    if (!g.present) continue;
    YAML::Node group;
    group["determined"] = g.determined;
    group["variance_factor"] = io::FormatDouble(g.sigma_factor * g.sigma_factor);
    group["variance_factor_std"] = io::FormatDouble(2 * g.sigma_factor * g.sigma_factor_std);
    group["sigma_factor"] = io::FormatDouble(g.sigma_factor);
    group["sigma_factor_std"] = io::FormatDouble(g.sigma_factor_std);
    if (g.correlated) {
      group["correlation_time_determined"] = g.tau_determined;
      group["correlation_time_factor"] = io::FormatDouble(g.tau_factor);
      group["correlation_time_factor_std"] = io::FormatDouble(g.tau_factor_std);
    }
    account["groups"][calib::NoiseGroupKey(g.group)] = group;
  }
  account["noise_given"] = YAML::Load(io::NoiseYamlMap(given));
  node["estimate"] = account;
  return node;
}

std::string NoiseEstimatedTable(const calib::NoiseEstimation& e) {
  std::string text = "--estimate-noise (restricted maximum likelihood over " +
                     std::to_string(e.components.observations) + " sightings, " + std::to_string(e.rounds) +
                     (e.converged ? " rounds, converged" : " rounds, NOT converged") +
                     "): each group's factor on the noise file's\n";
  char line[200];
  for (const calib::NoiseComponent& g : e.components.groups) {
    if (!g.present) continue;
    if (g.determined) {
      std::snprintf(line, sizeof line, "  %-14s sigma x %6.3f +/- %.3f", calib::NoiseGroupKey(g.group), g.sigma_factor,
                    g.sigma_factor_std);
    } else {
      std::snprintf(line, sizeof line, "  %-14s sigma held (the flight does not determine it)",
                    calib::NoiseGroupKey(g.group));
    }
    text += line;
    if (g.correlated) {
      if (g.tau_determined) {
        std::snprintf(line, sizeof line, "; correlation time x %5.2f +/- %.2f", g.tau_factor, g.tau_factor_std);
      } else {
        std::snprintf(line, sizeof line, "; correlation time held");
      }
      text += line;
    }
    text += "\n";
  }
  return text;
}

}  // namespace

void CheckCalibrateOptions(const CalibrateCommandOptions& options) {
  if (options.control_points_path.empty() && !options.tie_targets) {
    throw InputError("--control-points is required (or --tie-targets, for a flight of tie targets alone)");
  }
  if (!options.targets_path.empty() && !options.tie_targets) {
    throw InputError("--targets-out writes the tie targets: it needs --tie-targets");
  }
}

CalibrationInputOptions InputOptionsFor(const CalibrateCommandOptions& options, const calib::CalibrateOptions& calibrate) {
  return {.ignore_unknown_targets = options.ignore_unknown_targets,
          .tie_targets = options.tie_targets,
          .motion_required_by =
              geo::WhyMotionIsNeeded(geo::TermSetOf(calibrate.sensor.free.terms()), calibrate.sensor.values),
          .time_required_by = calibrate.noise.IsCorrelated()
                                  ? options.noise_path + " gives errors a correlation time (correlation_time_s)"
                                  : std::string()};
}

InputDigests::InputDigests(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) {
    if (!path.empty() && !digests_.count(path)) {
      digests_.emplace(path, std::async(std::launch::async, [path] { return io::Sha256OfFile(path); }));
    }
  }
}

void InputDigests::Set(const std::string& name, const std::string& digest) {
  std::promise<std::string> known;
  known.set_value(digest);
  digests_[name] = known.get_future().share();
}

CalibrationRun SolveCalibration(const CalibrateCommandOptions& options, calib::CalibrateOptions calibrate,
                                CalibrationInputs in_read, bool show_progress) {
  CalibrationRun run;
  run.options = options;
  run.in = std::move(in_read);
  run.given_noise = calibrate.noise;
  const CalibrationInputs& in = run.in;
  try {
    // A big bundle takes seconds: each Levenberg-Marquardt iteration on a
    // terminal's progress line (the file keeps the options without it).
    std::optional<ProgressLine> progress;
    if (show_progress) progress.emplace("calibrate " + options.measurements_path);
    calib::CalibrateOptions shown = calibrate;
    // Each stage named as it begins (auto's step, a rejection round, the
    // covariance, the model check), each iteration within it.
    auto stage = std::make_shared<std::string>("solve");
    if (progress) {
      shown.nonlinear.on_stage = [&progress, stage](const std::string& s) {
        *stage = s;
        progress->Status(s);
      };
      shown.nonlinear.on_iteration = [&progress, &in, stage](int iteration, double cost) {
        char text[96];
        std::snprintf(text, sizeof text, ", iteration %d (cost %.4g), %zu sightings", iteration, cost,
                      in.problem.observations.size());
        progress->Status(*stage + text);
      };
    }
    if (EstimateAuto(options)) {
      run.automatic = calib::EstimateAutomatically(in.problem, shown);
      calibrate = run.automatic->options;
      calibrate.nonlinear.on_iteration = nullptr;
      calibrate.nonlinear.on_stage = nullptr;
      // The terms chosen with the noise given, then the noise estimated
      // with them (a term left out would be taken for noise).
      if (options.estimate_noise) {
        calib::CalibrateOptions chosen = calibrate;
        chosen.nonlinear.on_iteration = shown.nonlinear.on_iteration;
        chosen.nonlinear.on_stage = shown.nonlinear.on_stage;
        calib::CalibrationWithEstimatedNoise with = calib::CalibrateEstimatingNoise(in.problem, chosen);
        run.automatic->result = std::move(with.result);
        run.estimated = std::move(with.estimate);
        calibrate.noise = with.options.noise;
      }
    } else if (options.estimate_noise) {
      calib::CalibrationWithEstimatedNoise with = calib::CalibrateEstimatingNoise(in.problem, shown);
      run.solved = std::move(with.result);
      run.estimated = std::move(with.estimate);
      calibrate.noise = with.options.noise;
    } else {
      run.solved = calib::Calibrate(in.problem, shown);
    }
  } catch (const calib::CalibrationError& e) {
    // No estimate at all: what in the inputs explains it comes first.
    run.solve_error = e.what();
    run.verdict = calib::FailedCalibration(in.problem, calibrate.sensor.values, e.what(),
                                           {.num_threads = calibrate.nonlinear.num_threads});
    run.calibrate = calibrate;
    return run;
  }
  run.calibrate = calibrate;
  run.verdict = calib::JudgeCalibration(in.problem, *run.result(), calibrate, run.automatic.has_value(),
                                        {.num_threads = calibrate.nonlinear.num_threads});
  return run;
}

CalibrationDocument DocumentOf(const CalibrationRun& run, const AdviceContext& advice, const InputDigests& digests) {
  const calib::CalibrationResult& r = *run.result();
  CalibrationDocument doc;
  doc.file = CalibrationFileOf(run.in, r);
  doc.file.status = calib::StatusName(run.verdict.status);
  doc.extra["verdict"] = VerdictYaml(run.verdict, advice);
  for (const auto& kv : ExtraKeys(run.in, r, run.options, run.calibrate, digests)) doc.extra[kv.first] = kv.second;
  if (run.automatic) doc.extra["auto_estimate"] = AutoEstimateYaml(*run.automatic);
  if (run.estimated) doc.extra["noise_estimated"] = NoiseEstimatedYaml(*run.estimated, run.given_noise);
  return doc;
}

namespace {

int RunCalibrate(const CalibrateCommandOptions& options) {
  CheckCalibrateOptions(options);
  std::vector<std::string> inputs = {options.measurements_path};
  if (!options.control_points_path.empty()) inputs.push_back(options.control_points_path);
  for (const std::string& path : InputPathsOf(options)) inputs.push_back(path);
  for (const std::string& output : {options.output_path, options.geojson_path, options.targets_path}) {
    if (!output.empty()) io::RefuseOutputOverInput(output, inputs);
  }
  calib::CalibrateOptions calibrate = CalibrateOptionsFrom(options);
  const InputDigests digests({options.measurements_path, options.control_points_path, options.noise_path,
                              options.model_path, options.prior_path});
  CalibrationInputs read = ReadCalibrationInputs(options.measurements_path, options.control_points_path,
                                                 InputOptionsFor(options, calibrate));
  const CalibrationRun run = SolveCalibration(options, std::move(calibrate), std::move(read), true);
  const AdviceContext advice{options.measurements_path, options.control_points_path, CommandLine()};
  if (!run.solve_error.empty()) {
    std::cout << VerdictText(run.verdict, advice);
    std::cout.flush();
    throw calib::CalibrationError(run.solve_error);
  }
  const calib::CalibrationResult& r = *run.result();
  const CalibrationInputs& in = run.in;
  const CalibrationDocument doc = DocumentOf(run, advice, digests);
  const io::CalibrationFile& file = doc.file;
  // A failed calibration or a model failure is written only when asked:
  // a file on disk is a file someone applies.
  const bool usable = run.usable();
  const bool write = usable || options.write_failed;
  if (write) io::WriteCalibrationFile(options.output_path, file, doc.extra);
  if (write && !options.geojson_path.empty()) WriteMap(options.geojson_path, in, r);
  if (write && !options.targets_path.empty()) io::WriteTargets(options.targets_path, TargetRows(in, r));
  std::cout << VerdictText(run.verdict, advice) << "\n";
  if (run.automatic) std::cout << AutoEstimateTable(*run.automatic) << "\n";
  if (run.estimated) std::cout << NoiseEstimatedTable(*run.estimated) << "\n";
  PrintSummary(in, r, file, options);
  if (!write) {
    std::cout << "\ncalibration NOT written (status " << file.status << "); --write-failed writes it, and geolocate, "
              << "locate, validate and compare refuse it unless told --accept-status\n";
  } else {
    std::cout << "\ncalibration written to " << options.output_path
              << (usable ? "" : " (status " + file.status + ": geolocate, locate, validate and compare refuse it "
                                "unless told --accept-status)")
              << "\n";
    if (!options.geojson_path.empty()) {
      std::cout << "map of the control points and targets written to " << options.geojson_path << " (GeoJSON)\n";
    }
    if (!options.targets_path.empty()) {
      std::cout << r.tie_targets.size() << " tie targets written to " << options.targets_path << "\n";
    }
  }
  if (!usable) {
    std::cout.flush();
    std::cerr << "eocal: " << (run.verdict.status == calib::CalibrationStatus::kFailed ? "calibration failed: "
                                                                                        : "model failure: ")
              << run.verdict.cause() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void AddCalibrateOptions(CLI::App* sub, CalibrateCommandOptions& options_ref) {
  CalibrateCommandOptions* options = &options_ref;
  sub->add_option("--measurements", options->measurements_path,
                  "measurements CSV; target_id names the control point of each sighting")
      ->required();
  sub->add_option("--control-points", options->control_points_path,
                  "control-points CSV (required unless --tie-targets)");
  sub->add_option("-o,--output", options->output_path, "calibration YAML to write (atomically)")
      ->required();
  AddSolveOptions(sub, *options);
  CLI::Option* ignore = sub->add_flag("--ignore-unknown-targets", options->ignore_unknown_targets,
               "skip sightings whose target_id names no control point (counted in the warnings) "
               "instead of refusing the file");
  sub->add_flag("--tie-targets", options->tie_targets,
                "a target_id that names no control point is a tie target: an unsurveyed feature whose "
                "position is solved for with the calibration (it needs 2 or more sightings from lines of "
                "sight 20 deg apart; one that has not is left out with a warning)")
      ->excludes(ignore);
  sub->add_flag("--estimate-noise", options->estimate_noise,
                "estimate the noise from the flight: a factor on the noise file's sigmas of the POS's "
                "position, its attitude, the gimbal and the laser, and on the POS's correlation times "
                "where the flight determines them (restricted maximum likelihood, each with its std); "
                "the final solve and every std use it, and the file records it under noise_estimated "
                "(docs/formats.md)");
  sub->add_flag("--write-failed", options->write_failed,
                "write the calibration file even when its status is 'model failure' or 'failed' (exit 1 all "
                "the same); geolocate, locate, validate and compare refuse such a file unless told "
                "--accept-status");
  sub->add_option("--targets-out", options->targets_path,
                  "also write the tie targets solved for as CSV (id, lat_deg, lon_deg, height_m, std_east_m, "
                  "std_north_m, std_up_m, sightings, outliers; atomically)");
  sub->add_option("--geojson", options->geojson_path,
                  "also write a GeoJSON map: the control points and every sighting's target "
                  "before and after correction (kind, row, target_id, route, error_m, set, "
                  "outlier)");
}

Command AddCalibrateCommand(CLI::App& app) {
  auto options = std::make_shared<CalibrateCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "calibrate",
      "Estimate the terms of the sensor model (default: the five installation angles, POS yaw,\n"
      "pitch, roll and gimbal azimuth, pitch) from sightings of surveyed control points: the\n"
      "paper's linear estimate and a Ceres nonlinear refinement, with std, correlations,\n"
      "observability warnings, outliers and a check of what the model is missing.");
  AddCalibrateOptions(sub, *options);
  return {sub, [options] { return RunCalibrate(*options); }};
}

}  // namespace eocal::apps
