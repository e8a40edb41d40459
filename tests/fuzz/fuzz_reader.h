// The shape of every fuzz target: write the input to a file, read it with
// one of eocal's readers, accept eocal::InputError (bad input is expected),
// let anything else (a crash, another exception, a sanitizer report) fail.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "eocal/geo/input_error.h"

namespace eocal::fuzz {

// A file of this process's own, rewritten for every input.
inline const std::string& InputPath() {
  static const std::string path = "/tmp/eocal-fuzz-" + std::to_string(getpid());
  return path;
}

template <typename Read>
int FuzzReader(const std::uint8_t* data, std::size_t size, Read read) {
  std::FILE* f = std::fopen(InputPath().c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    read(InputPath());
  } catch (const InputError&) {
    // A clear refusal is the right answer to bad input.
  }
  return 0;
}

}  // namespace eocal::fuzz
