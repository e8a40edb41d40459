// What the end-to-end tests assert of a finished program: its exit status
// with what it said on standard error when that is not the one expected,
// and the contract's shape of a refusal (exit 2, one line naming where and
// what).
#pragma once

#include <gmock/gmock.h>

#include <algorithm>
#include <string>

#include "testing/run_program.h"

namespace eocal::testing {

/// The program exited normally with `status`. On a mismatch the message
/// shows the status and standard error, so a failing run says why.
MATCHER_P(ExitedWith, status, "exited with status " + ::testing::PrintToString(status)) {
  if (arg.exit_status == status) return true;
  *result_listener << "it exited with " << arg.exit_status << "; standard error:\n" << arg.err;
  return false;
}

/// Exit status 0 (the work was done).
inline auto Succeeded() { return ExitedWith(0); }

/// Refused as bad input, as docs/command_line.md says: exit status 2 and exactly
/// one line on standard error, "eocal: error: ...", holding `text`.
MATCHER_P(RefusedAsBadInput, text, "exit status 2 and one 'eocal: error:' line holding " +
                                       ::testing::PrintToString(std::string(text))) {
  const auto lines = std::count(arg.err.begin(), arg.err.end(), '\n');
  if (arg.exit_status == 2 && lines == 1 && arg.err.rfind("eocal: error: ", 0) == 0 &&
      arg.err.find(text) != std::string::npos) {
    return true;
  }
  *result_listener << "it exited with " << arg.exit_status << " and wrote " << lines
                   << " line(s) to standard error:\n"
                   << arg.err;
  return false;
}

}  // namespace eocal::testing
