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

}  // namespace eocal::testing
