#include "solve_options.h"

#include <map>

#include "eocal/io/noise_file.h"

namespace eocal::apps {

void AddSolveOptions(CLI::App* sub, SolveOptions& options) {
  const std::map<std::string, calib::Method> methods = {
      {"linear", calib::Method::kLinear},
      {"nonlinear", calib::Method::kNonlinear},
      {"both", calib::Method::kBoth}};
  sub->add_option("--method", options.method,
                  "linear (the paper's), nonlinear (Ceres, exact rotations) or both; with both "
                  "the file carries the nonlinear estimate and the linear one under 'linear'")
      ->transform(CLI::CheckedTransformer(methods))
      ->default_str("both");
  const std::map<std::string, calib::Loss> losses = {
      {"none", calib::Loss::kNone}, {"huber", calib::Loss::kHuber}, {"cauchy", calib::Loss::kCauchy}};
  sub->add_option("--loss", options.loss, "robust loss of the nonlinear solve: none, huber or cauchy")
      ->transform(CLI::CheckedTransformer(losses))
      ->default_str("huber");
  sub->add_option("--loss-scale", options.loss_scale,
                  "robust loss scale, on the whitened residual's norm (standard deviations)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--holdout-routes", options.holdout_routes,
                  "routes (the route column) to leave out of the solve and validate on, e.g. L4,L5")
      ->delimiter(',');
  sub->add_option("--noise", options.noise_path,
                  "noise YAML (format eocal-noise/1): the input sigmas; default the paper's Table 1");
}

calib::CalibrateOptions CalibrateOptionsFrom(const SolveOptions& options) {
  calib::CalibrateOptions calibrate;
  calibrate.method = options.method;
  calibrate.holdout_routes = options.holdout_routes;
  calibrate.nonlinear.loss = options.loss;
  calibrate.nonlinear.loss_scale = options.loss_scale;
  if (!options.noise_path.empty()) calibrate.noise = io::ReadNoiseFile(options.noise_path);
  return calibrate;
}

}  // namespace eocal::apps
