// A calibration as `eocal calibrate` runs it, in steps the program and the
// Python module share: the options (registered on a CLI11 parser, so both
// read them the same way), the solve with its verdict, and the file's
// document. The program prints and writes it; the module hands it to
// Python, whose to_yaml writes exactly the program's file.
#pragma once

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <future>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "calibration_inputs.h"
#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/pipeline/noise_estimation.h"
#include "eocal/calib/pipeline/term_selection.h"
#include "eocal/calib/pipeline/verdict.h"
#include "eocal/io/calibration_file.h"
#include "solve_options.h"
#include "verdict_output.h"

namespace eocal::apps {

struct CalibrateCommandOptions : SolveOptions {
  std::string measurements_path, control_points_path, output_path, geojson_path, targets_path;
  bool ignore_unknown_targets = false;
  bool tie_targets = false;
  bool estimate_noise = false;
  bool write_failed = false;
};

/// Registers every option of `eocal calibrate` on `sub`, bound to `options`.
void AddCalibrateOptions(CLI::App* sub, CalibrateCommandOptions& options);

/// What the options refuse before anything is read (InputError): no
/// control points without --tie-targets, --targets-out without it.
void CheckCalibrateOptions(const CalibrateCommandOptions& options);

/// How the inputs are read for `options` (what needs motion columns or
/// times), given the library's options they give.
CalibrationInputOptions InputOptionsFor(const CalibrateCommandOptions& options, const calib::CalibrateOptions& calibrate);

/// The SHA-256 of each input file, computed on a thread of its own while
/// the measurements are parsed (reading 10^6 rows is one thread's work;
/// hashing the 250 MB file after it cost 0.35 s more). A digest given for
/// a name (inputs that are not files: arrays) is kept as given.
class InputDigests {
 public:
  explicit InputDigests(const std::vector<std::string>& paths);
  void Set(const std::string& name, const std::string& digest);
  std::string Of(const std::string& path) const { return digests_.at(path).get(); }

 private:
  std::map<std::string, std::shared_future<std::string>> digests_;
};

/// A calibration solved, with its verdict.
struct CalibrationRun {
  CalibrateCommandOptions options;
  CalibrationInputs in;
  calib::CalibrateOptions calibrate;  ///< what it was solved with (auto: the terms chosen)
  geo::SightingNoise given_noise;     ///< the noise given (calibrate.noise: the one solved with)
  std::optional<calib::AutoEstimate> automatic;
  std::optional<calib::CalibrationResult> solved;
  std::optional<calib::NoiseEstimation> estimated;
  /// Not empty: the solve failed and nothing was estimated (why); the
  /// verdict says what in the inputs explains it.
  std::string solve_error;
  calib::Verdict verdict;

  /// The result (nullptr when the solve failed).
  const calib::CalibrationResult* result() const {
    return automatic ? &automatic->result : solved ? &*solved : nullptr;
  }
  /// Whether commands that apply a calibration use it without being told
  /// --accept-status: its status is better than "model failure".
  bool usable() const { return verdict.status < calib::CalibrationStatus::kModelFailure; }
};

/// Solves `in` as `options` say (`calibrate`: CalibrateOptionsFrom(options)),
/// each stage and iteration on the terminal's progress line if
/// `show_progress`, and judges the result.
CalibrationRun SolveCalibration(const CalibrateCommandOptions& options, calib::CalibrateOptions calibrate,
                                CalibrationInputs in, bool show_progress);

/// The calibration file of a run: its contract part and eocal's keys
/// (docs/formats.md, calibration), the advice's commands rerunning
/// `advice.command`. Not for a run whose solve failed.
struct CalibrationDocument {
  io::CalibrationFile file;
  YAML::Node extra;
};
CalibrationDocument DocumentOf(const CalibrationRun& run, const AdviceContext& advice, const InputDigests& digests);

}  // namespace eocal::apps
