// The options `calibrate` and `report` share: how the calibration is solved.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "eocal/calib/calibrate.h"

namespace eocal::apps {

struct SolveOptions {
  calib::Method method = calib::Method::kBoth;
  calib::Loss loss = calib::Loss::kHuber;
  double loss_scale = calib::NonlinearOptions().loss_scale;
  std::vector<std::string> holdout_routes;
  std::string noise_path;  // empty: the paper's Table 1
};

/// Registers --method, --loss, --loss-scale, --holdout-routes and --noise.
void AddSolveOptions(CLI::App* sub, SolveOptions& options);

/// The library's options for `options` (reads the noise file, if any).
calib::CalibrateOptions CalibrateOptionsFrom(const SolveOptions& options);

}  // namespace eocal::apps
