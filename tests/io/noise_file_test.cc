#include "eocal/io/noise_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eocal/geo/units.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::TempDir;

const std::string kSigmas =
    "noise: { lat_deg: 2.7e-7, lon_deg: 3.8e-7, height_m: 0.05, roll_deg: 0.005, pitch_deg: 0.005,\n"
    "         yaw_deg: 0.008, gimbal_azimuth_deg: 0.003, gimbal_pitch_deg: 0.003, range_m: 0.5 }\n";

TEST(NoiseFile, FormatTwoReadsEachColumnsCorrelationTimeAndLeavesTheOthersIndependent) {
  TempDir dir;
  const geo::SightingNoise n = ReadNoiseFile(
      dir.Write("n.yaml", "format: eocal-noise/2\n" + kSigmas + "correlation_time_s: { lat_deg: 300, yaw_deg: 100 }\n"));
  EXPECT_EQ(n.correlation_time_s[geo::IndexOf(geo::Quantity::kLat)], 300);
  EXPECT_EQ(n.correlation_time_s[geo::IndexOf(geo::Quantity::kYaw)], 100);
  EXPECT_EQ(n.correlation_time_s[geo::IndexOf(geo::Quantity::kRoll)], 0);
  EXPECT_TRUE(n.IsCorrelated());
  EXPECT_DOUBLE_EQ(n[geo::Quantity::kYaw], 0.008 * geo::kRadPerDeg);
  // The white part keeps the independent columns' sigmas alone.
  const geo::SightingNoise white = n.WhitePart();
  EXPECT_EQ(white[geo::Quantity::kYaw], 0);
  EXPECT_EQ(white[geo::Quantity::kRoll], n[geo::Quantity::kRoll]);
  EXPECT_FALSE(white.IsCorrelated());
}

TEST(NoiseFile, FormatOneIsStillReadAndWrittenByteForByteAsBefore) {
  TempDir dir;
  const geo::SightingNoise n = ReadNoiseFile(dir.Write("n.yaml", "format: eocal-noise/1\n" + kSigmas));
  EXPECT_FALSE(n.IsCorrelated());
  EXPECT_THAT(NoiseFileText(n), ::testing::StartsWith("format: eocal-noise/1\nnoise: {lat_deg: "));
  EXPECT_THAT(NoiseFileText(n), ::testing::Not(HasSubstr("correlation")));
}

TEST(NoiseFile, WhatItWritesWithCorrelationTimesReadsBackTheSame) {
  TempDir dir;
  geo::SightingNoise n;
  n.correlation_time_s[geo::IndexOf(geo::Quantity::kHeight)] = 250;
  n.correlation_time_s[geo::IndexOf(geo::Quantity::kPitch)] = 42.5;
  const geo::SightingNoise back = ReadNoiseFile(dir.Write("n.yaml", NoiseFileText(n)));
  EXPECT_EQ(back.correlation_time_s, n.correlation_time_s);
  for (int i = 0; i < geo::kNumNoisy; ++i) EXPECT_NEAR(back.sigma[i], n.sigma[i], 1e-15 * n.sigma[i]) << i;
  // The echo in a calibration file and a scenario's block: inside the map.
  const std::string map = "format: eocal-noise/1\nnoise: " + NoiseYamlMap(n) + "\n";
  const YamlFile file(dir.Write("m.yaml", map));
  EXPECT_EQ(ReadNoiseMap(file, file.root()["noise"], "noise").correlation_time_s, n.correlation_time_s);
}

TEST(NoiseFile, BadCorrelationTimesNameTheirLineColumnAndValue) {
  TempDir dir;
  const std::string v1 = dir.Write("v1.yaml", "format: eocal-noise/1\n" + kSigmas + "correlation_time_s: {lat_deg: 3}\n");
  EXPECT_THAT(InputErrorOf([&] { ReadNoiseFile(v1); }),
              HasSubstr(v1 + ":4:21: key 'correlation_time_s' needs 'format: eocal-noise/2'"));
  const std::string negative =
      dir.Write("neg.yaml", "format: eocal-noise/2\n" + kSigmas + "correlation_time_s: {yaw_deg: -5}\n");
  EXPECT_THAT(InputErrorOf([&] { ReadNoiseFile(negative); }),
              HasSubstr(negative + ":4:31: key 'correlation_time_s.yaw_deg': a correlation time must be >= 0 (s)"));
  const std::string unknown =
      dir.Write("unk.yaml", "format: eocal-noise/2\n" + kSigmas + "correlation_time_s: {yaw: 5}\n");
  EXPECT_THAT(InputErrorOf([&] { ReadNoiseFile(unknown); }),
              HasSubstr(unknown + ":4:22: key 'correlation_time_s.yaw': not a measured column with a noise"));
  const std::string stray = dir.Write("stray.yaml", "format: eocal-noise/1\nnoise: {lat_deg: 1, lon_deg: 1, "
                                                    "height_m: 1, roll_deg: 1, pitch_deg: 1, yaw_deg: 1, "
                                                    "gimbal_azimuth_deg: 1, gimbal_pitch_deg: 1, range_m: 1, "
                                                    "rnage_m: 2}\n");
  EXPECT_THAT(InputErrorOf([&] { ReadNoiseFile(stray); }),
              HasSubstr("key 'noise.rnage_m': not a measured column with a noise"));
  const std::string v3 = dir.Write("v3.yaml", "format: eocal-noise/3\n" + kSigmas);
  EXPECT_THAT(InputErrorOf([&] { ReadNoiseFile(v3); }), HasSubstr("a newer format than this eocal reads"));
}

// calibrate --estimate-noise writes its estimate as a noise file's keys
// inside the calibration file, which then serves as --noise.
TEST(NoiseFile, ACalibrationFilesEstimatedNoiseIsReadAsANoiseFile) {
  TempDir dir;
  const std::string estimated =
      "format: eocal-calibration/2\nmethod: nonlinear\nnoise_estimated:\n  format: eocal-noise/2\n  " +
      std::string("noise: { lat_deg: 2.7e-7, lon_deg: 3.8e-7, height_m: 0.05, roll_deg: 0.005, pitch_deg: 0.005,\n"
                  "         yaw_deg: 0.008, gimbal_azimuth_deg: 0.006, gimbal_pitch_deg: 0.006, range_m: 0.5 }\n") +
      "  correlation_time_s: { yaw_deg: 100 }\n  estimate: { rounds: 2 }\n";
  const geo::SightingNoise n = ReadNoiseFile(dir.Write("c.yaml", estimated));
  EXPECT_DOUBLE_EQ(n[geo::Quantity::kGimbalAzimuth], 0.006 * geo::kRadPerDeg);
  EXPECT_EQ(n.correlation_time_s[geo::IndexOf(geo::Quantity::kYaw)], 100);
  // Without the block a calibration file is no noise file: said with where.
  const std::string plain = dir.Write("p.yaml", "format: eocal-calibration/2\nmethod: nonlinear\n");
  EXPECT_THAT(InputErrorOf([&] { ReadNoiseFile(plain); }),
              HasSubstr(plain + ":1:1: a calibration file serves as --noise only with the 'noise_estimated'"));
  const std::string wrong = dir.Write("w.yaml", "format: eocal-calibration/2\nnoise_estimated:\n  format: eocal-noise/7\n");
  EXPECT_THAT(InputErrorOf([&] { ReadNoiseFile(wrong); }),
              HasSubstr(wrong + ":3:11: key 'noise_estimated.format': 'eocal-noise/7' is not"));
}

}  // namespace
}  // namespace eocal::io
