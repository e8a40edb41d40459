// The options `calibrate` and `report` share: what is estimated and how.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "eocal/calib/pipeline/calibrate.h"
#include "verdict_output.h"

namespace eocal::apps {

struct SolveOptions {
  calib::Method method = calib::Method::kBoth;
  calib::Loss loss = calib::Loss::kHuber;
  double loss_scale = calib::NonlinearOptions().loss_scale;
  std::vector<std::string> holdout_routes;
  std::string noise_path;              // empty: the paper's Table 1
  std::vector<std::string> estimate;   // term keys, or {"auto"}; empty: the five angles
  std::string model_path;              // the held terms' values; empty: zero
  std::string prior_path;              // a Gaussian prior on estimated terms; empty: none
  std::vector<double> lever_arm_m;     // x, y, z: overrides the model's lever arm
  int threads = 0;                     // 0: one per core
  StatusGate gate;                     // --accept-status: for a calibration given as --model or --prior
};

/// Registers --method, --loss, --loss-scale, --holdout-routes, --noise,
/// --estimate, --model, --lever-arm-m, --threads and --accept-status.
void AddSolveOptions(CLI::App* sub, SolveOptions& options);

/// `--estimate auto`: the terms are chosen by the model check.
bool EstimateAuto(const SolveOptions& options);

/// The library's options for `options`: reads the noise and model files, if
/// any; the free terms of --estimate (the five angles for auto), every
/// other term held at --model's value (--lever-arm-m's for the lever arm)
/// or zero. Throws InputError for an unknown term or a bad file.
calib::CalibrateOptions CalibrateOptionsFrom(const SolveOptions& options);

/// The input files `options` names (for refusing an output over one of them).
std::vector<std::string> InputPathsOf(const SolveOptions& options);

}  // namespace eocal::apps
