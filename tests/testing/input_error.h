// Catching eocal::InputError in tests.
#pragma once

#include <string>

#include "eocal/geo/input_error.h"

namespace eocal::testing {

/// The message of the InputError that `f` throws, or "" if it throws none.
template <typename F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace eocal::testing
