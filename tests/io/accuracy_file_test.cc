// A trajectory's accuracy file: Applanix's smrmsg (and the CSV beside it),
// read into the per-row sigma columns; every bad record named.
#include "eocal/io/accuracy_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::TempDir;

// Records as POSPac writes them: time; north, east, down position RMS (m);
// velocity RMS (m/s); roll, pitch, heading RMS (arc-minutes).
std::string Smrmsg(const std::vector<std::array<double, 10>>& records) {
  static_assert(std::endian::native == std::endian::little, "the test writes little-endian records as is");
  std::string bytes;
  for (const auto& r : records) bytes.append(reinterpret_cast<const char*>(r.data()), sizeof(double) * 10);
  return bytes;
}

TEST(AccuracyFile, AnSmrmsgIsReadInMetresAndDegreesAndInterpolatedLinearlyInTime) {
  TempDir dir;
  const std::string path = dir.Write("a.smrmsg", Smrmsg({{100, 0.02, 0.03, 0.05, 9, 9, 9, 0.3, 0.3, 0.6},
                                                         {101, 0.04, 0.05, 0.07, 9, 9, 9, 0.6, 0.9, 1.2}}));
  const std::vector<AccuracyRecord> r = ReadAccuracyFile(path);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].time_s, 100);
  EXPECT_EQ(r[0].sigma[0], 0.02);
  EXPECT_EQ(r[0].sigma[2], 0.05);
  EXPECT_DOUBLE_EQ(r[0].sigma[3], 0.3 / 60);  // arc-minutes to degrees
  EXPECT_DOUBLE_EQ(r[1].sigma[5], 1.2 / 60);
  std::array<double, 6> at{};
  ASSERT_TRUE(AccuracyAt(r, 100.25, at));
  EXPECT_DOUBLE_EQ(at[0], 0.025);
  EXPECT_DOUBLE_EQ(at[4], (0.3 + 0.25 * 0.6) / 60);
  ASSERT_TRUE(AccuracyAt(r, 101, at));
  EXPECT_DOUBLE_EQ(at[1], 0.05);
  EXPECT_FALSE(AccuracyAt(r, 99.9, at));
  EXPECT_FALSE(AccuracyAt(r, 101.1, at));
  // What eocal writes reads back the same (simulate --raw's).
  const std::string again = dir / "b.smrmsg";
  WriteSmrmsg(again, r);
  const std::vector<AccuracyRecord> back = ReadAccuracyFile(again);
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(back[1].sigma[k], r[1].sigma[k]) << k;
}

TEST(AccuracyFile, ACsvGivesTheColumnsItHasAndLeavesTheOthersUnknown) {
  TempDir dir;
  const std::string path = dir.Write("a.csv", "time_s,sigma_yaw_deg,sigma_north_m\n0,0.01,0.1\n1,0.02,0.2\n");
  const std::vector<AccuracyRecord> r = ReadAccuracyFile(path);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[1].sigma[5], 0.02);
  EXPECT_EQ(r[1].sigma[0], 0.2);
  EXPECT_TRUE(std::isnan(r[1].sigma[3]));
}

TEST(AccuracyFile, BadRecordsAreNamedByNumberAndByte) {
  TempDir dir;
  const std::string cut = dir.Write("cut.smrmsg", Smrmsg({{0, 1, 1, 1, 0, 0, 0, 1, 1, 1}}) + "abc");
  EXPECT_THAT(InputErrorOf([&] { ReadAccuracyFile(cut); }),
              HasSubstr(cut + ": 83 bytes is not a whole number of 80-byte smrmsg records"));
  const std::string back = dir.Write("back.smrmsg", Smrmsg({{5, 1, 1, 1, 0, 0, 0, 1, 1, 1}, {5, 1, 1, 1, 0, 0, 0, 1, 1, 1}}));
  EXPECT_THAT(InputErrorOf([&] { ReadAccuracyFile(back); }),
              HasSubstr(back + ": record 2 (byte 80): time 5 s is not after the record before's (5 s)"));
  const std::string negative = dir.Write("neg.smrmsg", Smrmsg({{5, 1, -1, 1, 0, 0, 0, 1, 1, 1}}));
  EXPECT_THAT(InputErrorOf([&] { ReadAccuracyFile(negative); }),
              HasSubstr(negative + ": record 1 (byte 0): sigma_east_m RMS -1 is not a finite value >= 0"));
  const std::string csv = dir.Write("bad.csv", "time_s,sigma_roll_deg\n0,0.01\n1,-0.02\n");
  EXPECT_THAT(InputErrorOf([&] { ReadAccuracyFile(csv); }),
              HasSubstr(csv + ":3:3: column 'sigma_roll_deg' value '-0.02': a standard deviation must be >= 0"));
}

}  // namespace
}  // namespace eocal::io
