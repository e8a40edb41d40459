#include "eocal/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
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

}  // namespace

AtomicOutputFile::AtomicOutputFile(std::string path) : path_(std::move(path)) {
  if (path_.empty()) throw InputError("output path is empty");
  std::error_code ec;
  if (std::filesystem::is_directory(path_, ec)) {
    throw InputError(path_ + ": is a folder; the output must be a file");
  }
  const std::string name = std::filesystem::path(path_).filename().string();
  std::string pattern = Folder(path_) + "/." + name + ".tmp.XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  const int fd = mkstemp(buffer.data());
  if (fd < 0) {
    throw InputError(path_ + ": cannot create output in folder '" + Folder(path_) +
                     "': " + std::strerror(errno));
  }
  temp_path_ = buffer.data();
  fchmod(fd, DefaultFileMode());  // mkstemp makes 0600; an output is an ordinary file
  file_ = fdopen(fd, "wb");
  if (file_ == nullptr) {
    const int error = errno;
    close(fd);
    unlink(temp_path_.c_str());
    throw std::runtime_error(path_ + ": cannot open output: " + std::strerror(error));
  }
  // glibc ignores the size unless it is given the buffer.
  buffer_ = std::make_unique<char[]>(kBufferBytes);
  std::setvbuf(file_, buffer_.get(), _IOFBF, kBufferBytes);
}

AtomicOutputFile::~AtomicOutputFile() {
  if (file_ != nullptr) std::fclose(file_);
  if (!committed_ && !temp_path_.empty()) unlink(temp_path_.c_str());
}

void AtomicOutputFile::Write(std::string_view text) {
  if (file_ == nullptr) throw std::logic_error("AtomicOutputFile::Write after Commit");
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) {
    throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
  }
}

void AtomicOutputFile::Commit() {
  if (file_ == nullptr) throw std::logic_error("AtomicOutputFile::Commit twice");
  std::FILE* f = file_;
  file_ = nullptr;
  const bool flushed = std::fflush(f) == 0 && fsync(fileno(f)) == 0;
  const int error = errno;
  const bool closed = std::fclose(f) == 0;
  if (!flushed || !closed) {
    throw std::runtime_error(path_ + ": write failed: " + std::strerror(flushed ? errno : error));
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
