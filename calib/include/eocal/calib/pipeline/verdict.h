// Whether to trust a calibration: one of four statuses, the findings that
// set it (worst first), each with a cause a user can act on and what to do
// next. A finding's advice is structured, not text: the library does not
// know the command line, so the program renders a rerun as the command
// that ran with its options changed, and a fix to an input as a command
// that writes a corrected copy (apps/verdict_output.h).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "eocal/calib/pipeline/calibrate.h"

namespace eocal::calib {

/// In order of how bad: a later status is worse.
enum class CalibrationStatus {
  kCalibrated,              ///< nothing to say: use it
  kCalibratedWithWarnings,  ///< usable; the warnings say what to watch
  kModelFailure,            ///< the model does not describe the data: do not use
  kFailed,                  ///< no calibration: the inputs or the solve are wrong
};

/// "calibrated", "calibrated with warnings", "model failure", "failed".
const char* StatusName(CalibrationStatus status);
/// The status named `name` (StatusName's words), if any.
std::optional<CalibrationStatus> StatusFromName(std::string_view name);

/// What to do next.
struct Advice {
  enum class Kind {
    kNone,
    /// Run calibrate again with `options` set (each replacing the option's
    /// value, or added): e.g. {"--estimate", "auto"}.
    kRerun,
    /// The control points' lat_deg and lon_deg columns hold each other:
    /// swap their names in the header, then run calibrate again.
    kSwapControlPointLatLon,
    /// The same for the measurements' lat_deg and lon_deg.
    kSwapMeasurementLatLon,
    /// The measurements' `columns` (e.g. roll_deg) hold radians: convert
    /// them to degrees, then run calibrate again.
    kColumnsInRadians,
    /// Nothing eocal can run: `action` says what to do (fly, survey, check).
    kAction,
  };
  Kind kind = Kind::kNone;
  std::vector<std::pair<std::string, std::string>> options;  ///< kRerun
  std::vector<std::string> columns;                           ///< kColumnsInRadians
  /// In words: what the advice does and why (for kAction, all of it).
  std::string action;
};

struct Finding {
  CalibrationStatus status = CalibrationStatus::kCalibratedWithWarnings;
  std::string cause;  ///< one sentence, with the figures that show it
  Advice advice;
};

struct Verdict {
  CalibrationStatus status = CalibrationStatus::kCalibrated;
  /// Worst first; the first is the verdict's cause and its advice the one
  /// recommended next step. Empty when calibrated.
  std::vector<Finding> findings;
  /// The first finding's advice (kNone when there is none).
  const Advice& advice() const;
  /// The first finding's cause ("" when calibrated).
  const std::string& cause() const;
};

struct VerdictOptions {
  /// An installation angle estimated beyond this (degrees) is no mounting
  /// error: the inputs are wrong (a unit, a swapped column, another
  /// aircraft's file). Mounts are machined to a fraction of a degree.
  double max_installation_angle_deg = 5;
  /// A lever arm beyond this (m) is not on an aircraft carrying a gimbal.
  double max_lever_arm_m = 10;
  /// A range bias beyond this (m) and a scale beyond this (ppm): a
  /// rangefinder this wrong would not be flown.
  double max_range_bias_m = 100;
  double max_range_scale_ppm = 10000;
  /// A time offset beyond this (s) is no latency but a clock offset.
  double max_time_offset_s = 1;
  /// An estimated term more than this share of whose information is the
  /// solve's default prior (NonlinearSummary::prior_share) is not measured
  /// by the flight: the result fails. A term with a --prior of its own is
  /// exempt (a lab calibration setting the std is the point of it).
  double max_default_prior_share = 0.9;
  /// Sightings that miss their control points by more than this (3-D RMS,
  /// metres) before correction point at the wrong place: a mounting error
  /// of a few degrees at tens of km would be needed.
  double gross_error_m = 1000;
  /// The variance factor above which a term the model check names makes
  /// the result a model failure (the residuals then exceed the noise by
  /// sqrt of it: 1.4x at 2), not a warning.
  double model_failure_variance_factor = 2;
  /// An explanation of a failure (a swapped column, radians, a clock
  /// offset) is offered only when it brings the RMS before correction down
  /// by at least this factor.
  double explanation_gain = 3;
  /// The shortest clock offset between the logs (s) taken for one: below
  /// it, an along-track error of the mounting looks the same.
  double min_clock_offset_s = 2;
  int num_threads = 1;
};

/// Judges `result`, the calibration of `problem` under `options`.
/// `auto_estimate` says whether the terms were chosen by --estimate auto
/// (then its advice is not to choose them that way again). When the result
/// fails or is a model failure, or its sightings miss by gross_error_m
/// before correction, the inputs are examined (DiagnoseInputs) and an
/// explanation found there comes first.
Verdict JudgeCalibration(const CalibrationProblem& problem, const CalibrationResult& result,
                         const CalibrateOptions& options, bool auto_estimate,
                         const VerdictOptions& verdict_options = {});

/// Why the sightings of `problem` might miss their control points by far:
/// swapped latitude and longitude (control points or measurements), angle
/// columns in radians, a clock offset between the POS's log and the
/// sensor's. Each explanation is tested by geo-locating the sightings with
/// it (before correction, the terms at `held`) and kept when it cuts the
/// 3-D RMS by explanation_gain; the best first. Empty when nothing does.
std::vector<Finding> DiagnoseInputs(const CalibrationProblem& problem, const geo::SensorVector& held,
                                    const VerdictOptions& options = {});

/// A finding for a calibration that could not be computed at all
/// (CalibrationError `what`), with the inputs' diagnosis first.
Verdict FailedCalibration(const CalibrationProblem& problem, const geo::SensorVector& held, const std::string& what,
                          const VerdictOptions& options = {});

}  // namespace eocal::calib
