// Ceres logs through glog; a command-line tool must not print stray lines.
#pragma once

namespace eocal::calib {

/// Initialises glog (which Ceres logs through) once per process, so that
/// nothing below WARNING is printed and nothing is written to log files.
/// Safe to call more than once; `program_name` is argv[0].
void InitSolverLogging(const char* program_name);

}  // namespace eocal::calib
