// Outputs are written whole or not at all.
//
// Every output goes to a temporary file in the destination's folder, is
// flushed to disk, and is renamed over the destination only when complete:
// a crash, a full disk or an error half-way leaves the previous file (or no
// file) in place, never a truncated one. On Linux the temporary is an
// unnamed file (O_TMPFILE), named by linkat at Commit: a run killed while
// writing leaves nothing behind. Where that is not available it is a named
// ".NAME.eocal-PID-..." file, and the next output to the same path removes
// those of processes that no longer exist.
#pragma once

#include <cstdio>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace eocal::io {

class AtomicOutputFile {
 public:
  /// Creates the temporary file beside `path`. Throws InputError when the
  /// folder does not exist or cannot be written.
  explicit AtomicOutputFile(std::string path);
  /// Removes the temporary file unless Commit() succeeded.
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  /// Appends `text`. Throws std::runtime_error on a write error. Short
  /// texts are buffered; one of 16 KiB or more is written directly, after
  /// what the buffer holds.
  void Write(std::string_view text);

  /// Flushes, syncs and renames the file into place. Throws
  /// std::runtime_error on failure, leaving the destination untouched.
  void Commit();

  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void ThrowWriteFailed(int error) const;  // "PATH: write failed: strerror(error)"

  std::string path_;
  std::string temp_path_;      // the named temporary (none yet with O_TMPFILE)
  std::string proc_fd_path_;   // O_TMPFILE: /proc/self/fd/N, through which it is named
  static constexpr std::size_t kBufferBytes = 1 << 20;
  // Texts this long or longer are written past the buffer: one copy less,
  // for a system call that costs less than copying them. geolocate's
  // chunks of 128 rows are about 30 KiB.
  static constexpr std::size_t kDirectWriteBytes = 16 << 10;
  std::unique_ptr<char[]> buffer_;  // outlives file_: declared before it
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

/// Writes `contents` to `path` atomically.
void WriteFileAtomically(const std::string& path, std::string_view contents);

/// Throws InputError when `output` names the same file as any of `inputs`
/// (through any path, link or symbolic link): an input is never overwritten.
void RefuseOutputOverInput(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace eocal::io
