// Hostile and huge inputs: each is a clear error, or is processed in bounded
// memory and time; never a crash, a hang or a half-written file.
#include <fcntl.h>
#include <pty.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <thread>
#include <vector>

#include "testing/program_matchers.h"
#include "testing/run_program.h"
#include "testing/examples.h"

namespace eocal {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::RunEocal;
using testing::TempDir;

const std::string kExamples = eocal::testing::ExamplePath("");
const std::string kMeasurements = kExamples + "flight/measurements.csv";
const std::string kControlPoints = kExamples + "flight/control_points.csv";
const std::string kHeader =
    "lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n";

// Every reader, given `path` as its input, with the rest of the command valid.
std::vector<std::vector<std::string>> EveryReaderOn(const std::string& path, const TempDir& dir) {
  return {
      {"geolocate", "--measurements", path, "-o", dir / "t.csv"},
      {"geolocate", "--measurements", kMeasurements, "--control-points", path, "-o", dir / "t.csv"},
      {"geolocate", "--measurements", kMeasurements, "--calibration", path, "-o", dir / "t.csv"},
      {"calibrate", "--measurements", kMeasurements, "--control-points", kControlPoints, "--noise", path,
       "-o", dir / "c.yaml"},
      {"plan", path},
  };
}

void ExpectCleanRefusal(const std::vector<std::string>& args, const std::string& what) {
  const auto r = RunEocal(args);
  EXPECT_THAT(r, testing::RefusedAsBadInput("")) << what << ": " << ::testing::PrintToString(args);
}

TEST(Limits, EveryReaderRefusesAZeroByteFile) {
  TempDir dir;
  const std::string empty = dir.Write("empty", "");
  for (const auto& args : EveryReaderOn(empty, dir)) ExpectCleanRefusal(args, "empty file");
}

TEST(Limits, EveryReaderRefusesRandomBytes) {
  TempDir dir;
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 3; ++trial) {
    std::string bytes(64 * 1024, '\0');
    for (char& c : bytes) c = static_cast<char>(rng());
    const std::string path = dir.Write("random" + std::to_string(trial), bytes);
    for (const auto& args : EveryReaderOn(path, dir)) ExpectCleanRefusal(args, "random bytes");
  }
}

TEST(Limits, YamlNestedTenThousandDeepIsAnErrorNotAStackOverflow) {
  TempDir dir;
  const std::string lists = dir.Write("lists.yaml", "format: " + std::string(10000, '[') + "\n");
  std::string maps = "format: eocal-calibration/1\nmethod: ";
  for (int i = 0; i < 10000; ++i) maps += "{a: ";
  const std::string nested_maps = dir.Write("maps.yaml", maps + "\n");
  for (const std::string& path : {lists, nested_maps}) {
    for (const auto& args : EveryReaderOn(path, dir)) {
      if (args[0] == "geolocate" && args[2] == path) continue;  // the CSV reader: tested elsewhere
      ExpectCleanRefusal(args, path);
    }
  }
}

TEST(Limits, AMegabyteLineIsReadAndPassedThrough) {
  TempDir dir;
  const std::string note(1 << 20, 'x');
  const std::string m = dir.Write("m.csv", "note," + kHeader + note + ",44.95,124.58,3155,0,0,0,0,0,3000\n");
  const auto r = RunEocal({"geolocate", "--measurements", m, "-o", dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(ReadFile(dir / "t.csv"), HasSubstr(note + ",44.95,124.58,3155"));
}

// Writes `rows` short measurement rows.
std::string WriteRows(const TempDir& dir, const std::string& name, long rows) {
  const std::string path = dir / name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  std::fputs(kHeader.c_str(), f);
  for (long i = 0; i < rows; ++i) {
    std::fprintf(f, "44.95,124.58,3155,%ld,0,%ld,0,30,3000\n", i % 7, i % 360);
  }
  std::fclose(f);
  return path;
}

TEST(Limits, TenMillionRowsStreamInBoundedMemory) {
  TempDir dir;
  constexpr long kRows = 10'000'000;
  const std::string m = WriteRows(dir, "m.csv", kRows);
  const auto r = RunEocal({"geolocate", "--measurements", m, "-o", dir / "t.csv"});
  ASSERT_THAT(r, testing::Succeeded());
  EXPECT_THAT(r.out, HasSubstr("geolocated 10000000 sightings"));
  // Two 8192-row batches and fixed buffers: tens of MiB, whatever the size
  // (the input alone is 390 MB). Under AddressSanitizer freed memory is held
  // in its quarantine (256 MiB by default, quarantine_size_mb) before reuse,
  // so there the bound is that much higher: still independent of the rows.
#if defined(__SANITIZE_ADDRESS__)
  constexpr long kBoundKib = (128 + 256) * 1024;
#else
  constexpr long kBoundKib = 128 * 1024;
#endif
  EXPECT_LT(r.max_rss_kib, kBoundKib);
  EXPECT_GT(std::filesystem::file_size(dir / "t.csv"), std::filesystem::file_size(m));
}

// The size of the largest file `pid` has open for writing in `folder`,
// named or not (an O_TMPFILE file shows in /proc as "folder/#inode
// (deleted)"; stat through the fd link reaches it either way).
std::uintmax_t LargestOutputOf(pid_t pid, const std::string& folder, const std::string& input) {
  std::uintmax_t largest = 0;
  std::error_code ec;
  for (const auto& fd : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::error_code link_error;
    const std::string target = std::filesystem::read_symlink(fd.path(), link_error).string();
    if (link_error || !target.starts_with(folder + "/") || target == input) continue;
    struct stat st;
    if (stat(fd.path().c_str(), &st) == 0) largest = std::max<std::uintmax_t>(largest, st.st_size);
  }
  return largest;
}

TEST(Limits, AKilledRunLeavesTheOldOutputOrTheNewOneNeverAPartialOneAndNoLitter) {
  TempDir dir;
  const std::string m = WriteRows(dir, "m.csv", 3'000'000);
  const std::string out = dir.Write("t.csv", "yesterday's targets\n");
  const std::string folder = std::filesystem::canonical(dir.path()).string();
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(EOCAL_BINARY, EOCAL_BINARY, "geolocate", "--measurements", m.c_str(), "-o", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the run has written a megabyte of its output, then SIGKILL it.
  bool writing = false;
  for (int i = 0; i < 3000 && !writing; ++i) {
    writing = LargestOutputOf(pid, folder, folder + "/m.csv") > 1'000'000;
    if (!writing) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(writing) << "the run never started writing";
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  EXPECT_EQ(ReadFile(out), "yesterday's targets\n");
  // Nothing beside the input and the old output: the temporary was unnamed.
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) files.push_back(e.path().filename());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"m.csv", "t.csv"}));
  // The next run replaces it whole.
  const auto r = RunEocal({"geolocate", "--measurements", m, "-o", out});
  ASSERT_THAT(r, testing::Succeeded());
  const std::string text = ReadFile(out);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3'000'001);
  // And leaves nothing either (where a killed run's temporary is named, the
  // next write to the output removes it).
  files.clear();
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) files.push_back(e.path().filename());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"m.csv", "t.csv"}));
}

}  // namespace
}  // namespace eocal

namespace eocal {
namespace {

// Runs eocal with standard error on a pseudo-terminal (standard output to
// /dev/null) and returns what the terminal showed and the exit status, or
// why there is no terminal and kNoTerminal (a container without /dev/pts).
constexpr int kNoTerminal = -1000;
std::pair<std::string, int> RunOnATerminal(const std::vector<std::string>& args) {
  int terminal = -1;
  const pid_t pid = forkpty(&terminal, nullptr, nullptr, nullptr);
  if (pid < 0) return {std::strerror(errno), kNoTerminal};
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    setenv("EOCAL_PROGRESS_DELAY_S", "0", 1);
    setenv("EOCAL_PROGRESS_INTERVAL_S", "0", 1);  // every update drawn, however fast
    std::vector<char*> argv{const_cast<char*>(EOCAL_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(EOCAL_BINARY, argv.data());
    _exit(127);
  }
  std::string shown;
  char buffer[4096];
  for (ssize_t n; (n = read(terminal, buffer, sizeof buffer)) > 0;) shown.append(buffer, n);  // EIO at the end
  close(terminal);
  int status = 0;
  waitpid(pid, &status, 0);
  return {shown, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

TEST(Progress, ALongRunDrawsALineOnATerminalErasesItAndDrawsNothingIntoAPipeOrUnderQuiet) {
  TempDir dir;
  const std::string m = WriteRows(dir, "m.csv", 200'000);
  const auto [shown, status] = RunOnATerminal({"geolocate", "--measurements", m, "-o", dir / "t.csv"});
  if (status == kNoTerminal) GTEST_SKIP() << "no pseudo-terminal here: " << shown;
  EXPECT_EQ(status, 0) << shown;
  EXPECT_THAT(shown, HasSubstr("geolocate " + m + ": "));
  EXPECT_THAT(shown, HasSubstr(" MB ("));
  EXPECT_TRUE(shown.ends_with("\r\033[K")) << "the line is erased when the work ends";
  // Into a pipe (RunEocal's standard error): nothing but what is said.
  const auto piped = testing::RunEocal({"geolocate", "--measurements", m, "-o", dir / "t.csv"});
  EXPECT_THAT(piped, testing::Succeeded());
  EXPECT_EQ(piped.err, "");
  // --quiet, before or after the sub-command: no line, no summary.
  const auto [quiet_shown, quiet_status] =
      RunOnATerminal({"geolocate", "--measurements", m, "-o", dir / "q.csv", "--quiet"});
  EXPECT_EQ(quiet_status, 0);
  EXPECT_EQ(quiet_shown, "");
  const auto quiet = testing::RunEocal({"-q", "geolocate", "--measurements", m, "-o", dir / "q2.csv"});
  EXPECT_THAT(quiet, testing::Succeeded());
  EXPECT_EQ(quiet.out, "");
  EXPECT_EQ(testing::ReadFile(dir / "q2.csv"), testing::ReadFile(dir / "t.csv")) << "the output is the same";
}

TEST(Progress, CalibrateShowsEachLevenbergMarquardtIterationOnATerminal) {
  TempDir dir;
  const auto [shown, status] = RunOnATerminal(
      {"calibrate", "--measurements", eocal::testing::ExamplePath("flight/measurements.csv"), "--control-points",
       eocal::testing::ExamplePath("flight/control_points.csv"), "-o", dir / "c.yaml"});
  if (status == kNoTerminal) GTEST_SKIP() << "no pseudo-terminal here: " << shown;
  EXPECT_EQ(status, 0) << shown;
  // Each stage named as it begins, each iteration within it (issue 25: a
  // line that restarted "iteration 0" dozens of times named nothing).
  EXPECT_THAT(shown, HasSubstr("solve, iteration "));
  EXPECT_THAT(shown, HasSubstr(", 160 sightings"));
  EXPECT_THAT(shown, HasSubstr("covariance"));
  EXPECT_THAT(shown, HasSubstr("model check"));
  EXPECT_TRUE(shown.ends_with("\r\033[K"));
}

TEST(Progress, CalibrateEstimateAutoNamesEachStepAndTheTermItTries) {
  TempDir dir;
  ASSERT_THAT(testing::RunEocal({"simulate", eocal::testing::ExamplePath("modern_flight.yaml"), "-o", dir / "f"}),
              testing::Succeeded());
  const auto [shown, status] = RunOnATerminal(
      {"calibrate", "--measurements", dir / "f/measurements.csv", "--control-points", dir / "f/control_points.csv",
       "--noise", eocal::testing::ExamplePath("noise_modern.yaml"), "--estimate", "auto", "-o", dir / "c.yaml"});
  if (status == kNoTerminal) GTEST_SKIP() << "no pseudo-terminal here: " << shown;
  EXPECT_EQ(status, 0) << shown;
  EXPECT_THAT(shown, HasSubstr("auto step 1 (+ time_offset_s): solve, iteration "));
  EXPECT_THAT(shown, HasSubstr("outlier rejection round 1"));
}

}  // namespace
}  // namespace eocal
