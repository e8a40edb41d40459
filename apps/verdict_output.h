// A calibration's verdict on the console and in its file, its advice as a
// command that works, and the refusal of a failed calibration by the
// commands that would use it.
#pragma once

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "eocal/calib/pipeline/verdict.h"
#include "eocal/io/calibration_file.h"

namespace eocal::apps {

/// The command line eocal runs with (main records it): what advice that
/// reruns the command edits.
void SetCommandLine(int argc, char** argv);
/// The arguments after the program's name.
const std::vector<std::string>& CommandLine();

/// `args` with `option` set to `value`: every earlier `option v`,
/// `option=v` (or, for a flag, `option`) removed, then `option value`
/// appended (`option` alone when value is empty: a flag).
std::vector<std::string> WithOption(std::vector<std::string> args, const std::string& option,
                                    const std::string& value);

/// "eocal " and `args`, each quoted for a POSIX shell where it needs it.
std::string ShellCommand(const std::vector<std::string>& args);

/// The inputs an advice's command fixes and the command it reruns.
struct AdviceContext {
  std::string measurements_path, control_points_path;
  std::vector<std::string> command;  ///< the calibrate command's arguments (CommandLine())
};

/// `advice` as a shell command (empty when it is an action in words).
std::string AdviceCommand(const calib::Advice& advice, const AdviceContext& context);

/// The verdict's lines, first on the console: "verdict: STATUS", the
/// cause, and the next step (a command, or in words).
std::string VerdictText(const calib::Verdict& verdict, const AdviceContext& context);

/// The file's `verdict` block: cause, next (the command or the action),
/// and every finding (status, cause, advice).
YAML::Node VerdictYaml(const calib::Verdict& verdict, const AdviceContext& context);

/// The worst status a command that uses a calibration file accepts:
/// "calibrated with warnings" unless --accept-status says otherwise.
struct StatusGate {
  std::string accept;  ///< --accept-status: "model failure" / "model-failure" or "failed"; empty: neither
};

/// Registers --accept-status on a command that reads a calibration file.
void AddAcceptStatusOption(CLI::App* sub, StatusGate& gate);

/// Throws CalibrationError (exit 1) when the file at `path` says the
/// calibration failed or is a model failure and `gate` does not accept it,
/// naming the file, its status and cause, and the option that accepts it.
/// A file from before verdicts (no status) is accepted.
void RefuseFailedCalibration(const std::string& path, const io::CalibrationFile& file, const StatusGate& gate);

/// The same for a file given as --model or --prior, when it is a
/// calibration file (a prior or truth file has no status).
void RefuseFailedCalibrationFile(const std::string& path, const StatusGate& gate);

}  // namespace eocal::apps
