// The shape of every fuzz target: write the input to a file, read it with
// one of eocal's readers, accept eocal::InputError (bad input is expected),
// let anything else (a crash, another exception, a sanitizer report) fail.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

#include "eocal/geo/input_error.h"

namespace eocal::fuzz {

// A file this process removes when it exits, so that fuzzing leaves no litter
// in /tmp (libFuzzer ends a bounded run with exit(), which runs this).
class ScratchFile {
 public:
  explicit ScratchFile(std::string path) : path_(std::move(path)) {}
  ~ScratchFile() { std::remove(path_.c_str()); }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A file of this process's own, rewritten for every input.
inline const std::string& InputPath() {
  static const ScratchFile file("/tmp/eocal-fuzz-" + std::to_string(getpid()));
  return file.path();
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
