// Runs a program as a user would, capturing its exit status and output.
#pragma once

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>
#include <vector>

#include "testing/temp_dir.h"

namespace eocal::testing {

struct ProgramResult {
  int exit_status = -1;  ///< the program's exit status; -1 if it did not exit normally
  std::string out;       ///< what it wrote to standard output
  std::string err;       ///< what it wrote to standard error
  long max_rss_kib = 0;  ///< its peak resident memory
};

/// Runs `program` with `args` (no shell), standard input closed.
inline ProgramResult RunProgram(const std::string& program, const std::vector<std::string>& args) {
  const TempDir capture;
  const std::string out_path = capture / "out", err_path = capture / "err";
  const pid_t pid = fork();
  if (pid == 0) {
    const int in = open("/dev/null", O_RDONLY);
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    dup2(in, 0);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  ProgramResult r;
  r.max_rss_kib = usage.ru_maxrss;
  r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(out_path);
  r.err = ReadFile(err_path);
  return r;
}

/// Runs the eocal program built with these tests.
inline ProgramResult RunEocal(const std::vector<std::string>& args) {
  return RunProgram(EOCAL_BINARY, args);
}

/// Runs `command`, a line of advice eocal printed ("eocal calibrate ...",
/// perhaps after "awk ... &&"), in bash with the eocal built with these
/// tests first on PATH, from the directory `cwd`.
inline ProgramResult RunAdvice(const std::string& command, const std::string& cwd = ".") {
  const std::string bin = std::string(EOCAL_BINARY).substr(0, std::string(EOCAL_BINARY).rfind('/'));
  return RunProgram("/bin/bash", {"-c", "cd '" + cwd + "' && PATH='" + bin + "':\"$PATH\" && " + command});
}

/// The command after "next: ...:" in eocal's verdict lines ("" if none).
inline std::string AdviceCommandIn(const std::string& out) {
  const std::size_t next = out.find("\n  next: ");
  if (next == std::string::npos) return "";
  const std::size_t command = out.find(":\n    ", next);
  const std::size_t line_end = out.find('\n', next + 1);
  if (command == std::string::npos || command > line_end) return "";
  const std::size_t start = command + 6;
  return out.substr(start, out.find('\n', start) - start);
}

}  // namespace eocal::testing
