#include "progress_line.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace eocal::apps {
namespace {

bool quiet = false;

// How long work runs before its line appears: 1 s, or EOCAL_PROGRESS_DELAY_S
// (for the tests, which cannot wait for a slow file).
std::chrono::duration<double> Delay() {
  const char* text = std::getenv("EOCAL_PROGRESS_DELAY_S");
  return std::chrono::duration<double>(text != nullptr ? std::atof(text) : 1.0);
}

// How often the line is redrawn at most: 0.2 s, or EOCAL_PROGRESS_INTERVAL_S
// (the tests draw every update, to see each stage of a fast run).
std::chrono::duration<double> Interval() {
  const char* text = std::getenv("EOCAL_PROGRESS_INTERVAL_S");
  return std::chrono::duration<double>(text != nullptr ? std::atof(text) : 0.2);
}

}  // namespace

void SetQuiet(bool q) { quiet = q; }
bool Quiet() { return quiet; }

ProgressLine::ProgressLine(std::string what)
    : what_(std::move(what)),
      enabled_(!quiet && isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressLine::~ProgressLine() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");  // erase the line: the summary follows
}

bool ProgressLine::Due() {
  if (!enabled_) return false;
  const auto now = std::chrono::steady_clock::now();
  static const std::chrono::duration<double> delay = Delay(), interval = Interval();
  if (now - start_ < delay || (drawn_ && now - last_ < interval)) return false;
  last_ = now;
  return true;
}

void ProgressLine::Draw(const std::string& state) {
  const double seconds = std::chrono::duration<double>(last_ - start_).count();
  std::fprintf(stderr, "\r\033[K%s: %s, %.0f s", what_.c_str(), state.c_str(), seconds);
  drawn_ = true;
}

void ProgressLine::Status(const std::string& text) {
  if (!Due()) return;
  Draw(text);
  std::fflush(stderr);
}

void ProgressLine::Update(double done, double total, const char* unit) {
  if (!Due()) return;
  char state[96];
  std::snprintf(state, sizeof state, "%.0f of %.0f %s (%.0f %%)", done, total, unit, total > 0 ? 100 * done / total : 0);
  Draw(state);
  if (done > 0 && done < total) {
    const double seconds = std::chrono::duration<double>(last_ - start_).count();
    std::fprintf(stderr, ", about %.0f s left", seconds * (total - done) / done);
  }
  std::fflush(stderr);
}

}  // namespace eocal::apps
