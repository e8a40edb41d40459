// `eocal report`: what an engineer looks at after a calibration flight.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "../calibration_inputs.h"
#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/pipeline/term_selection.h"
#include "eocal/io/calibration_file.h"

namespace eocal::apps {

struct CalibrationReportInput {
  const CalibrationInputs* inputs = nullptr;
  const calib::CalibrationResult* result = nullptr;  ///< the solve from the data
  /// With --estimate auto: the selection that gave `result` (its path is shown).
  const calib::AutoEstimate* automatic = nullptr;
  /// A calibration file to show instead of the solve's estimate (its values
  /// are then "after"); the solve still gives the convergence and residuals.
  const io::CalibrationFile* calibration = nullptr;
  std::string calibration_path;
  /// name -> value rows for the "options" table.
  std::vector<std::pair<std::string, std::string>> options;
  calib::CalibrateOptions calibrate_options;
  /// The verdict (of the solve, or the file's status and cause); its next
  /// step as the command line renders it ("" when none).
  std::string status, cause, next, command;
};

/// The whole report as one self-contained HTML page.
std::string CalibrationReportHtml(const CalibrationReportInput& in);

}  // namespace eocal::apps
