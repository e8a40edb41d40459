#include "eocal/io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

#include "eocal/geo/input_error.h"

namespace eocal::io {
namespace {

std::string Folder(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

mode_t DefaultFileMode() {
  const mode_t mask = umask(0);
  umask(mask);
  return 0666 & ~mask;
}

// A named temporary's prefix: ".NAME.eocal-", then the writing process's
// id, '-' and a random part, so that a later run can tell whose it is.
std::string TemporaryPrefix(const std::string& path) {
  std::string prefix(1, '.');  // (not "." + name: GCC 12 warns falsely, -Wrestrict)
  prefix.append(std::filesystem::path(path).filename().string()).append(".eocal-");
  return prefix;
}

// Removes the named temporaries of `path` left by processes that no longer
// exist (killed while writing, where the unnamed file of O_TMPFILE was not
// available, or in the instant between naming and renaming). A live
// process's, or one eocal cannot signal (another user's), is kept.
void RemoveStaleTemporaries(const std::string& path) {
  const std::string prefix = TemporaryPrefix(path);
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(Folder(path), ec)) {
    const std::string file = entry.path().filename().string();
    if (!file.starts_with(prefix)) continue;
    const char* digits = file.data() + prefix.size();
    const char* end = file.data() + file.size();
    long pid = 0;
    const auto [after, error] = std::from_chars(digits, end, pid);
    if (error != std::errc() || after == end || *after != '-' || pid <= 0) continue;
    if (kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      std::filesystem::remove(entry.path(), ignored);
    }
  }
}

// A fresh name for a temporary of `path` in its folder.
std::string TemporaryName(const std::string& path) {
  static thread_local std::mt19937_64 rng(std::random_device{}());
  char suffix[24];
  std::snprintf(suffix, sizeof suffix, "%012llx",
                static_cast<unsigned long long>(rng() & 0xffffffffffffULL));
  return Folder(path) + "/" + TemporaryPrefix(path) + std::to_string(getpid()) + "-" + suffix;
}

// Creates a new named temporary beside `path`, with an ordinary file's
// mode (mkstemp makes 0600); its name in `name`. -1 (and errno) on failure.
int CreateNamedTemporary(const std::string& path, std::string& name) {
  std::string pattern = TemporaryName(path) + "XXXXXX";
  const int fd = mkstemp(pattern.data());
  if (fd < 0) return -1;
  fchmod(fd, DefaultFileMode());
  name = std::move(pattern);
  return fd;
}

// Copies the whole of `fd` into a new named temporary beside `path`,
// flushed to disk; returns its name. Throws std::runtime_error on failure
// (removing the copy).
std::string CopyToNamedTemporary(int fd, const std::string& path) {
  std::string name;
  const int out = CreateNamedTemporary(path, name);
  if (out < 0)
    throw std::runtime_error(path + ": cannot name the finished output: " + std::strerror(errno));
  bool ok = lseek(fd, 0, SEEK_SET) == 0;
  std::vector<char> buffer(1 << 20);
  while (ok) {
    const ssize_t n = read(fd, buffer.data(), buffer.size());
    if (n <= 0) {
      ok = n == 0;
      break;
    }
    for (ssize_t done = 0; ok && done < n;) {
      const ssize_t w = write(out, buffer.data() + done, static_cast<std::size_t>(n - done));
      ok = w > 0;
      done += ok ? w : 0;
    }
  }
  ok = ok && fsync(out) == 0;
  const int error = errno;
  ok = close(out) == 0 && ok;
  if (!ok) {
    unlink(name.c_str());
    throw std::runtime_error(path + ": cannot name the finished output: " + std::strerror(error));
  }
  return name;
}

// What BackgroundSync calls (AtomicOutputFile::SetBackgroundSyncCallForTesting).
std::atomic<AtomicOutputFile::SyncCall> background_sync_call{&fdatasync};

}  // namespace

// fdatasync of one file on a thread of its own, whenever asked, while the
// file is being written. Without it the kernel keeps a large output in
// memory until its own thresholds (seconds, or a tenth of the memory) or
// Commit's fsync, which then waits for all of it: 0.39 s of a 1.05 s
// geolocate of 10^6 rows to ext4 here, the disk idle while eocal computed.
class BackgroundSync {
 public:
  explicit BackgroundSync(int fd) : fd_(fd), thread_([this] { Run(); }) {}
  ~BackgroundSync() { Stop(); }
  BackgroundSync(const BackgroundSync&) = delete;
  BackgroundSync& operator=(const BackgroundSync&) = delete;

  // Asks for a sync of what the file holds now; returns at once. Requests
  // that arrive during a sync become the one next sync.
  void Request() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      requested_ = true;
    }
    wake_.notify_one();
  }

  // Waits for the sync in progress, if any (not for one only requested:
  // Commit's fsync does that work), and stops the thread. Returns the first
  // sync's error (errno), 0 if none failed. It must not be lost: Linux
  // reports a write-back error to one sync call only, which may be this
  // thread's rather than Commit's.
  int Stop() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
    return error_;
  }

 private:
  void Run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || requested_; });
      if (stop_) return;
      requested_ = false;
      lock.unlock();
      const int error = background_sync_call.load()(fd_) == 0 ? 0 : errno;
      lock.lock();
      if (error != 0) {
        error_ = error;
        return;  // Commit reports it
      }
    }
  }

  const int fd_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool requested_ = false, stop_ = false;
  int error_ = 0;       // written by the thread, read after joining it
  std::thread thread_;  // last: starts once the rest is built
};

AtomicOutputFile::AtomicOutputFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw InputError("output path is empty");
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec)) {
    throw InputError(path_ + ": is a folder; the output must be a file");
  }
  RemoveStaleTemporaries(path_);
  // Linux: an unnamed file in the destination's folder, named only at
  // Commit. A run killed before then leaves nothing behind.
  // O_RDWR, not O_WRONLY: should naming it fail at Commit, it is copied.
  int fd = open(Folder(path_).c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0666);
  if (fd >= 0) {
    proc_fd_path_ = "/proc/self/fd/" + std::to_string(fd);
    if (access(proc_fd_path_.c_str(), F_OK) != 0) {  // no /proc: it could not be named
      close(fd);
      fd = -1;
      proc_fd_path_.clear();
    }
  }
  if (fd < 0) {
    // Elsewhere a named temporary, which a later run removes if this one
    // is killed (RemoveStaleTemporaries).
    fd = CreateNamedTemporary(path_, temp_path_);
    if (fd < 0) {
      throw InputError(path_ + ": cannot create output in folder '" + Folder(path_) +
                       "': " + std::strerror(errno));
    }
  }
  file_ = fdopen(fd, "wb");
  if (file_ == nullptr) {
    const int error = errno;
    close(fd);
    if (!temp_path_.empty()) unlink(temp_path_.c_str());
    throw std::runtime_error(path_ + ": cannot open output: " + std::strerror(error));
  }
  // glibc ignores the size unless it is given the buffer.
  buffer_ = std::make_unique<char[]>(kBufferBytes);
  std::setvbuf(file_, buffer_.get(), _IOFBF, kBufferBytes);
}

AtomicOutputFile::~AtomicOutputFile() {
  sync_.reset();  // before the file it syncs is closed
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_ && !temp_path_.empty()) unlink(temp_path_.c_str());
}

void AtomicOutputFile::Write(std::string_view text) {
  if (file_ == nullptr) throw std::logic_error("AtomicOutputFile::Write after Commit");
  if (text.size() < kDirectWriteBytes) {
    if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
      ThrowWriteFailed(errno);
    }
  } else {
    WriteDirectly(text);
  }
  bytes_written_ += text.size();
  if (!sync_unavailable_ && bytes_written_ - bytes_handed_to_sync_ >= kSyncBytes) HandToSync();
}

void AtomicOutputFile::WriteDirectly(std::string_view text) {
  // A large text (geolocate's chunks of rows) goes to the file past
  // stdio's buffer: one copy, the kernel's, instead of two. What stdio
  // holds goes first, so the order is kept.
  if (std::fflush(file_) != 0) ThrowWriteFailed(errno);
  const int fd = fileno(file_);
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ThrowWriteFailed(n < 0 ? errno : EIO);
    done += static_cast<std::size_t>(n);
  }
}

void AtomicOutputFile::SetBackgroundSyncCallForTesting(SyncCall call) {
  background_sync_call = call != nullptr ? call : &fdatasync;
}

void AtomicOutputFile::HandToSync() {
  // What stdio holds would not be synced: it goes to the kernel first.
  if (std::fflush(file_) != 0) ThrowWriteFailed(errno);
  if (sync_ == nullptr) {
    try {
      sync_ = std::make_unique<BackgroundSync>(fileno(file_));
    } catch (const std::system_error&) {
      sync_unavailable_ = true;  // no thread to be had: Commit's fsync does it all
      return;
    }
  }
  sync_->Request();
  bytes_handed_to_sync_ = bytes_written_;
}

void AtomicOutputFile::ThrowWriteFailed(int error) const {
  throw std::runtime_error(path_ + ": write failed: " + std::strerror(error));
}

void AtomicOutputFile::Commit() {
  if (file_ == nullptr) throw std::logic_error("AtomicOutputFile::Commit twice");
  std::FILE* f = file_;
  file_ = nullptr;
  const int background_error = sync_ != nullptr ? sync_->Stop() : 0;
  sync_.reset();
  const bool flushed = std::fflush(f) == 0 && fsync(fileno(f)) == 0 && background_error == 0;
  const int error = background_error != 0 ? background_error : errno;
  if (flushed && !proc_fd_path_.empty()) {
    // Name the unnamed file (linkat never replaces a file), then rename
    // that name over the destination, atomically.
    // EOCAL_TEST_NO_LINKAT: the tests' way to take the copy below.
    const bool may_link = std::getenv("EOCAL_TEST_NO_LINKAT") == nullptr;
    for (int attempt = 0; may_link && attempt < 100 && temp_path_.empty(); ++attempt) {
      const std::string name = TemporaryName(path_);
      if (linkat(AT_FDCWD, proc_fd_path_.c_str(), AT_FDCWD, name.c_str(), AT_SYMLINK_FOLLOW) == 0) {
        temp_path_ = name;
      } else if (errno != EEXIST) {
        break;
      }
    }
    // A filesystem or container that opens unnamed files but will not name
    // them: copy the finished file to a named temporary instead, so that the
    // work is never lost for it.
    if (temp_path_.empty()) {
      try {
        temp_path_ = CopyToNamedTemporary(fileno(f), path_);
      } catch (...) {
        std::fclose(f);
        throw;
      }
    }
  }
  const bool closed = std::fclose(f) == 0;
  if (!flushed || !closed) {
    ThrowWriteFailed(flushed ? errno : error);
  }
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error(
        path_ + ": cannot move the finished output into place: " + std::strerror(errno));
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  AtomicOutputFile file(path);
  file.Write(contents);
  file.Commit();
}

void RefuseOutputOverInput(const std::string& output, const std::vector<std::string>& inputs) {
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    std::error_code ec;
    if (std::filesystem::equivalent(output, input, ec) && !ec) {
      throw InputError(output + ": the output would overwrite the input '" + input +
                       "'; choose another output path");
    }
  }
}

}  // namespace eocal::io
