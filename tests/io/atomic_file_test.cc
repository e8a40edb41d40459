#include "eocal/io/atomic_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::ReadFile;
using testing::TempDir;

std::size_t FilesIn(const std::string& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicOutputFile, NothingAppearsUntilCommitAndNothingIsLeftIfNeverCommitted) {
  TempDir dir;
  const std::string p = dir / "out.csv";
  {
    AtomicOutputFile out(p);
    out.Write("half a file");
    EXPECT_FALSE(std::filesystem::exists(p));
  }  // abandoned: e.g. an error half-way
  EXPECT_FALSE(std::filesystem::exists(p));
  EXPECT_EQ(FilesIn(dir.path()), 0u);
}

TEST(AtomicOutputFile, AbandonedRewriteLeavesThePreviousFileIntact) {
  TempDir dir;
  const std::string p = dir.Write("out.csv", "previous\n");
  {
    AtomicOutputFile out(p);
    out.Write("new but unfinished");
  }
  EXPECT_EQ(ReadFile(p), "previous\n");
  EXPECT_EQ(FilesIn(dir.path()), 1u);
}

TEST(AtomicOutputFile, CommitReplacesTheFileWithAnOrdinaryReadableOne) {
  TempDir dir;
  const std::string p = dir.Write("out.csv", "previous\n");
  WriteFileAtomically(p, "new\n");
  EXPECT_EQ(ReadFile(p), "new\n");
  EXPECT_EQ(FilesIn(dir.path()), 1u);
  struct stat st;
  ASSERT_EQ(stat(p.c_str(), &st), 0);
  EXPECT_TRUE(st.st_mode & S_IRGRP) << "mkstemp's 0600 must not leak into outputs";
}

TEST(AtomicOutputFile,
     AStaleTemporaryOfAProcessThatIsGoneIsRemovedByTheNextWriteAndALiveOnesIsKept) {
  // What a run killed while writing leaves where O_TMPFILE is not
  // available: ".NAME.eocal-PID-RANDOM". PID 999999999 is past Linux's
  // largest (4194304); this process is alive.
  TempDir dir;
  const std::string stale = dir.Write(".out.csv.eocal-999999999-0123456789ab", "half");
  const std::string live =
      dir.Write(".out.csv.eocal-" + std::to_string(getpid()) + "-0123456789ab", "half");
  const std::string other = dir.Write(".other.csv.eocal-999999999-0123456789ab", "half");
  WriteFileAtomically(dir / "out.csv", "new\n");
  EXPECT_FALSE(std::filesystem::exists(stale));
  EXPECT_TRUE(std::filesystem::exists(live)) << "a live process may still be writing it";
  EXPECT_TRUE(std::filesystem::exists(other)) << "another output's";
  EXPECT_EQ(ReadFile(dir / "out.csv"), "new\n");
}

TEST(AtomicOutputFile, WhereAnUnnamedFileCannotBeNamedItIsCopiedAndNothingIsLost) {
  // A filesystem that opens O_TMPFILE files but refuses to link them: the
  // finished output is copied to a named temporary and renamed into place.
  TempDir dir;
  std::string big(3 << 20, 'x');  // several of the copy's 1 MiB reads
  big.back() = '\n';
  setenv("EOCAL_TEST_NO_LINKAT", "1", 1);
  WriteFileAtomically(dir / "out.csv", big);
  unsetenv("EOCAL_TEST_NO_LINKAT");
  EXPECT_EQ(ReadFile(dir / "out.csv"), big);
  EXPECT_EQ(FilesIn(dir.path()), 1u);
  struct stat st;
  ASSERT_EQ(stat((dir / "out.csv").c_str(), &st), 0);
  EXPECT_TRUE(st.st_mode & S_IRGRP) << "an ordinary file, not mkstemp's 0600";
}

// Short texts go through stdio's buffer, long ones (16 KiB or more) past it
// to the file: interleaved, every byte arrives once and in order, whether
// the unnamed file is linked or copied into place.
TEST(AtomicOutputFile, ShortAndLongTextsInterleavedArriveWholeAndInOrder) {
  for (const bool copied : {false, true}) {
    TempDir dir;
    std::vector<std::string> texts;
    std::string expected;
    for (int k = 0; k < 12; ++k) {
      const std::size_t size = (k % 3 == 0) ? 7 : (k % 3 == 1) ? (16 << 10) : (300 << 10) + 5;
      std::string text(size, static_cast<char>('a' + k));
      text.front() = '<';
      text.back() = '>';
      expected += text;
      texts.push_back(std::move(text));
    }
    if (copied) setenv("EOCAL_TEST_NO_LINKAT", "1", 1);
    {
      AtomicOutputFile out(dir / "out.csv");
      for (const std::string& text : texts) out.Write(text);
      out.Commit();
    }
    unsetenv("EOCAL_TEST_NO_LINKAT");
    EXPECT_EQ(ReadFile(dir / "out.csv"), expected) << (copied ? "copied" : "linked");
    EXPECT_EQ(FilesIn(dir.path()), 1u);
  }
}

// A file past kSyncBytes is handed to the background sync as it grows, at
// most kSyncBytes behind what was written, and still arrives whole and in
// order, linked or copied; abandoned, it leaves nothing (the sync thread is
// stopped before the file is closed).
TEST(AtomicOutputFile, ALargeOutputIsSyncedAsItGrowsAndArrivesWholeOrNotAtAll) {
  constexpr std::uint64_t kSync = AtomicOutputFile::kSyncBytes;
  for (const bool copied : {false, true}) {
    TempDir dir;
    std::string expected;
    if (copied) setenv("EOCAL_TEST_NO_LINKAT", "1", 1);
    {
      AtomicOutputFile out(dir / "out.csv");
      std::uint64_t handed_before = 0;
      for (int k = 0; expected.size() < 5 * kSync / 2; ++k) {
        // Short (buffered) and long (direct) texts, so that the buffer has
        // something in it whenever a sync is handed over.
        std::string text((k % 2 == 0) ? 1000 + k : (300 << 10) + k,
                         static_cast<char>('a' + k % 26));
        text.back() = '\n';
        out.Write(text);
        expected += text;
        const std::uint64_t handed = out.bytes_handed_to_sync();
        ASSERT_EQ(out.bytes_written(), expected.size());
        ASSERT_LE(handed, out.bytes_written());
        ASSERT_LT(out.bytes_written() - handed, kSync)
            << "write " << k << ": more than kSyncBytes not handed over";
        ASSERT_GE(handed, handed_before);
        handed_before = handed;
      }
      EXPECT_GE(out.bytes_handed_to_sync(), 2 * kSync);
      out.Commit();
    }
    unsetenv("EOCAL_TEST_NO_LINKAT");
    EXPECT_EQ(ReadFile(dir / "out.csv"), expected) << (copied ? "copied" : "linked");
    EXPECT_EQ(FilesIn(dir.path()), 1u);
  }
  TempDir dir;
  {
    AtomicOutputFile abandoned(dir / "out.csv");
    abandoned.Write(std::string(kSync + 1, 'x'));
    EXPECT_GT(abandoned.bytes_handed_to_sync(), 0u);
  }
  EXPECT_EQ(FilesIn(dir.path()), 0u);
}

// A disk that fails while the file is synced in the background: Linux tells
// one sync call of a write-back error, here the background thread's, so
// Commit must fail with it and leave the previous file in place.
std::atomic<int> failing_sync_calls{0};
int FailingSync(int /*fd*/) {
  ++failing_sync_calls;
  errno = EIO;
  return -1;
}

// Puts a sync call in place for a scope, and fdatasync back at its end
// however the scope ends, so that the tests after it sync for real.
struct SyncCallInPlace {
  explicit SyncCallInPlace(AtomicOutputFile::SyncCall call) {
    AtomicOutputFile::SetBackgroundSyncCallForTesting(call);
  }
  ~SyncCallInPlace() { AtomicOutputFile::SetBackgroundSyncCallForTesting(nullptr); }
  SyncCallInPlace(const SyncCallInPlace&) = delete;
  SyncCallInPlace& operator=(const SyncCallInPlace&) = delete;
};

TEST(AtomicOutputFile, ABackgroundSyncThatFailsFailsCommitAndThePreviousFileStays) {
  TempDir dir;
  const std::string p = dir.Write("out.csv", "previous\n");
  std::string error;
  failing_sync_calls = 0;  // counted per run of the test (--gtest_repeat)
  {
    const SyncCallInPlace failing(&FailingSync);
    AtomicOutputFile out(p);
    out.Write(std::string(AtomicOutputFile::kSyncBytes, 'x'));
    // The sync runs on its own thread: wait for it (up to 10 s).
    for (int ms = 0; ms < 10000 && failing_sync_calls == 0; ++ms) usleep(1000);
    try {
      out.Commit();
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  }
  ASSERT_GT(failing_sync_calls, 0) << "the background sync never ran";
  EXPECT_THAT(error, HasSubstr("out.csv: write failed: " + std::string(std::strerror(EIO))));
  EXPECT_EQ(ReadFile(p), "previous\n");
  EXPECT_EQ(FilesIn(dir.path()), 1u);
}

TEST(AtomicOutputFile, MissingFolderIsAnInputError) {
  EXPECT_THAT(InputErrorOf([] { AtomicOutputFile f("/nonexistent-folder/out.csv"); }),
              HasSubstr("/nonexistent-folder/out.csv: cannot create output in folder"));
}

TEST(RefuseOutputOverInput, RefusesTheSameFileThroughAnyPath) {
  TempDir dir;
  const std::string input = dir.Write("m.csv", "x\n");
  std::filesystem::create_symlink(input, dir / "link.csv");
  for (const std::string& output :
       {input, dir.path() + "/./m.csv",
        dir.path() + "/../" + std::filesystem::path(dir.path()).filename().string() + "/m.csv",
        dir / "link.csv"}) {
    EXPECT_THAT(InputErrorOf([&] { RefuseOutputOverInput(output, {input}); }),
                HasSubstr("would overwrite the input"))
        << output;
  }
  EXPECT_EQ(InputErrorOf([&] { RefuseOutputOverInput(dir / "other.csv", {input}); }), "");
}

}  // namespace
}  // namespace eocal::io
