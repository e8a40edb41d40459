#include "eocal/io/prior_file.h"
#include "eocal/geo/units.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "eocal/io/calibration_file.h"
#include "eocal/io/truth_file.h"
#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::TempDir;

using geo::kRadPerDeg;

// A lab calibration of the laser and the lever arm (docs/command_line.md, calibrate).
const std::string kLab = R"(format: eocal-prior/1
mean: { range_bias_m: 1.2, lever_arm_x_m: 0.35, gimbal_pitch_index: 0.02 }
std: { range_bias_m: 0.1, lever_arm_x_m: 0.05, gimbal_pitch_index: 0.005 }
correlation: [[1, 0.3, 0], [0.3, 1, 0], [0, 0, 1]]
)";

TEST(PriorFile, ReadsMeansStdsAndCorrelationInTheFilesOrderAndUnits) {
  TempDir dir;
  const PriorFile p = ReadPriorFile(dir.Write("lab.yaml", kLab));
  ASSERT_EQ(p.keys.size(), 3u);
  EXPECT_EQ(p.keys[0], geo::Term::kRangeBias);
  EXPECT_EQ(p.keys[2], geo::Term::kGimbalPitchIndex);
  EXPECT_EQ(geo::At(p.mean, geo::Term::kLeverArmX), 0.35);
  EXPECT_DOUBLE_EQ(geo::At(p.mean, geo::Term::kGimbalPitchIndex), 0.02 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(geo::At(p.std, geo::Term::kGimbalPitchIndex), 0.005 * kRadPerDeg);
  EXPECT_EQ(geo::At(p.mean, geo::Term::kPosYaw), 0.0);
  ASSERT_TRUE(p.correlation.has_value());
  EXPECT_EQ((*p.correlation)(0, 1), 0.3);
}

TEST(PriorFile, RefusesAMeanWithoutAStdANonPositiveStdAndABadCorrelation) {
  TempDir dir;
  const std::string no_std = dir.Write("a.yaml", "format: eocal-prior/1\nmean: { range_bias_m: 1, time_offset_s: 0 }\n"
                                                 "std: { range_bias_m: 0.1 }\n");
  EXPECT_EQ(InputErrorOf([&] { ReadPriorFile(no_std); }),
            no_std + ":3:6: key 'std': missing key 'time_offset_s' (every mean needs a std)");
  const std::string zero = dir.Write("b.yaml", "format: eocal-prior/1\nmean: { range_bias_m: 1 }\n"
                                               "std: { range_bias_m: 0 }\n");
  EXPECT_EQ(InputErrorOf([&] { ReadPriorFile(zero); }), zero + ":3:22: a prior's standard deviation must be > 0");
  const std::string bad = dir.Write("c.yaml", "format: eocal-prior/1\nmean: { range_bias_m: 1, time_offset_s: 0 }\n"
                                              "std: { range_bias_m: 0.1, time_offset_s: 0.01 }\n"
                                              "correlation: [[1, 1.2], [1.2, 1]]\n");
  EXPECT_THAT(InputErrorOf([&] { ReadPriorFile(bad); }), HasSubstr("not a correlation matrix"));
  const std::string unknown = dir.Write("d.yaml", "format: eocal-prior/1\nmean: { range_bias: 1 }\nstd: {}\n");
  EXPECT_THAT(InputErrorOf([&] { ReadPriorFile(unknown); }),
              HasSubstr(unknown + ":2:9: key 'mean.range_bias': not a term of the sensor model"));
}

TEST(ModelValues, ComeFromACalibrationAPriorOrATruthFileAndNothingElse) {
  TempDir dir;
  EXPECT_EQ(geo::At(ReadModelValues(dir.Write("lab.yaml", kLab)), geo::Term::kRangeBias), 1.2);
  geo::SensorVector truth = geo::PaperAnglesDeg(0.1, 0.2, 0.3, 0.4, 0.5);
  geo::At(truth, geo::Term::kTimeOffset) = 0.04;
  WriteTruthFile(dir / "truth.yaml", truth, geo::SightingNoise(), YAML::Node());
  EXPECT_EQ(ReadModelValues(dir / "truth.yaml"), ReadTruthFile(dir / "truth.yaml"));
  EXPECT_NEAR(geo::At(ReadTruthFile(dir / "truth.yaml"), geo::Term::kTimeOffset), 0.04, 1e-17);
  EXPECT_NEAR(geo::At(ReadTruthFile(dir / "truth.yaml"), geo::Term::kPosRoll), 0.3 * kRadPerDeg, 1e-17);
  CalibrationFile c;
  c.values = truth;
  WriteCalibrationFile(dir / "c.yaml", c);
  EXPECT_EQ(ReadModelValues(dir / "c.yaml"), ReadCalibrationFile(dir / "c.yaml").values);
  const std::string noise = dir.Write("n.yaml", "format: eocal-noise/1\nnoise: {}\n");
  EXPECT_THAT(InputErrorOf([&] { ReadModelValues(noise); }),
              HasSubstr(noise + ":1:9: key 'format' value 'eocal-noise/1': --model takes a calibration, prior or "
                                "truth file"));
}

}  // namespace
}  // namespace eocal::io
