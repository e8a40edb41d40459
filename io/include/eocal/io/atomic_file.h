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
//
// A large output is synced to disk while it is written: a thread of its own
// calls fdatasync every kSyncBytes, so that the disk works while the caller
// computes the rest and Commit's sync waits only for the tail.
#pragma once

#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace eocal::io {

class BackgroundSync;  // atomic_file.cc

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
  /// what the buffer holds. Each time the file grows past another
  /// kSyncBytes, what it holds is handed to the background sync.
  void Write(std::string_view text);

  /// Flushes, syncs and renames the file into place. Throws
  /// std::runtime_error on failure (the background sync's too), leaving
  /// the destination untouched.
  void Commit();

  const std::string& path() const { return path_; }

  /// Bytes written so far.
  std::uint64_t bytes_written() const { return bytes_written_; }
  /// How many of them were in the kernel when last handed to the background
  /// sync: 0 below kSyncBytes, then more than bytes_written() - kSyncBytes
  /// (0 throughout where no thread could be started).
  std::uint64_t bytes_handed_to_sync() const { return bytes_handed_to_sync_; }

  /// How much more of the file starts another background sync: large
  /// enough that the syncs are few (30 for geolocate's 10^6 rows, 240 MB),
  /// small enough that little is left for Commit's.
  static constexpr std::uint64_t kSyncBytes = 8 << 20;

  /// The call the background sync makes: fdatasync, unless a test puts
  /// one in its place (nullptr puts fdatasync back). It returns 0, or -1
  /// and sets errno, as fdatasync does. For the tests of a failing disk.
  using SyncCall = int (*)(int fd);
  static void SetBackgroundSyncCallForTesting(SyncCall call);

 private:
  [[noreturn]] void ThrowWriteFailed(int error) const;  // "PATH: write failed: strerror(error)"
  // Writes `text` past stdio's buffer, after what the buffer holds.
  void WriteDirectly(std::string_view text);
  // Flushes stdio's buffer and asks the background sync (started on the
  // first call) to sync what the file holds.
  void HandToSync();

  std::string path_;
  std::string temp_path_;     // the named temporary (none yet with O_TMPFILE)
  std::string proc_fd_path_;  // O_TMPFILE: /proc/self/fd/N, through which it is named
  static constexpr std::size_t kBufferBytes = 1 << 20;
  // Texts this long or longer are written past the buffer: one copy less,
  // for a system call that costs less than copying them. geolocate's
  // chunks of 128 rows are about 30 KiB.
  static constexpr std::size_t kDirectWriteBytes = 16 << 10;
  std::unique_ptr<char[]> buffer_;  // outlives file_: declared before it
  std::FILE* file_ = nullptr;
  std::uint64_t bytes_written_ = 0;
  std::uint64_t bytes_handed_to_sync_ = 0;
  std::unique_ptr<BackgroundSync> sync_;  // stopped before file_ is closed
  bool sync_unavailable_ = false;         // no thread could be started: Commit syncs all
  bool committed_ = false;
};

/// Writes `contents` to `path` atomically.
void WriteFileAtomically(const std::string& path, std::string_view contents);

/// Throws InputError when `output` names the same file as any of `inputs`
/// (through any path, link or symbolic link): an input is never overwritten.
void RefuseOutputOverInput(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace eocal::io
