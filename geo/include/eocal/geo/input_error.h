// The one error type eocal throws for bad input.
#pragma once

#include <stdexcept>
#include <string>

namespace eocal {

/// Thrown by every eocal library for input that cannot be used: a missing or
/// unreadable file, a malformed number, a value out of its range, an unknown
/// format. The message is one line that names the file, the line and column
/// (as a text editor counts them, from 1) and the offending value, in the
/// form `file:line:column: what is wrong`. The program maps it to exit status 2.
/// Anything else that escapes a library is a failure of the work (exit 1).
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace eocal
