// A progress line on standard error for work that takes more than a few
// seconds, drawn only when standard error is a terminal (never into a file
// or a pipe) and not under --quiet; erased when the work ends.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace eocal::apps {

/// --quiet: no summary on standard output, no progress line.
void SetQuiet(bool quiet);
bool Quiet();

class ProgressLine {
 public:
  /// `what` names the work ("geolocate measurements.csv").
  explicit ProgressLine(std::string what);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// `done` of `total` (in `unit`s, e.g. "MB"); redrawn at most 5 times a
  /// second and only after the work has run for a second
  /// (EOCAL_PROGRESS_DELAY_S overrides that second, for tests).
  void Update(double done, double total, const char* unit);

  /// A stage of work whose size is not known ("Levenberg-Marquardt
  /// iteration 7"), drawn by the same rules.
  void Status(const std::string& text);

 private:
  bool Due();                          // whether to draw now
  void Draw(const std::string& state);  // "what: state, N s"

  std::string what_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace eocal::apps
