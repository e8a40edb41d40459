#include "eocal/io/calibration_file.h"
#include "eocal/geo/units.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <numbers>

#include "testing/input_error.h"
#include "testing/temp_dir.h"

namespace eocal::io {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorOf;
using testing::TempDir;

using geo::kRadPerDeg;

// The contract's example file, verbatim apart from the elisions.
const std::string kContractExample = R"(format: eocal-calibration/1
method: nonlinear            # or linear
parameters_deg:
  pos_yaw: 0.206             # d_psi
  pos_pitch: -0.198          # d_theta
  pos_roll: -0.098           # d_phi
  gimbal_azimuth: 0.061      # d_beta
  gimbal_pitch: 0.097        # d_alpha
std_deg: { pos_yaw: 0.01, pos_pitch: 0.02, pos_roll: 0.03, gimbal_azimuth: 0.04, gimbal_pitch: 0.05 }
correlation: [[1, 0, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0], [0, 0, 0, 1, -0.9], [0, 0, 0, -0.9, 1]]
warnings: [ "pos_yaw and gimbal_azimuth are poorly separated" ]
outliers:
  - { line: 57, target_id: P3, residual_m: 412.3 }   # line as a text editor counts it
fit: { rms_m: 12.6 }         # keys eocal does not know are allowed
)";

TEST(CalibrationFile, ReadsTheContractsExample) {
  TempDir dir;
  const CalibrationFile c = ReadCalibrationFile(dir.Write("c.yaml", kContractExample));
  EXPECT_EQ(c.method, "nonlinear");
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kPosYaw), 0.206 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kPosPitch), -0.198 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kPosRoll), -0.098 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kGimbalAzimuth), 0.061 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kGimbalPitch), 0.097 * kRadPerDeg);
  ASSERT_TRUE(c.std.has_value());
  EXPECT_DOUBLE_EQ(geo::At(*c.std, geo::Term::kGimbalPitch), 0.05 * kRadPerDeg);
  ASSERT_TRUE(c.correlation.has_value());
  EXPECT_EQ((*c.correlation)(3, 4), -0.9);
  ASSERT_EQ(c.warnings.size(), 1u);
  ASSERT_EQ(c.outliers.size(), 1u);
  EXPECT_EQ(c.outliers[0].line, 57u);
  EXPECT_EQ(c.outliers[0].target_id, "P3");
  EXPECT_EQ(c.outliers[0].residual_m, 412.3);
  EXPECT_EQ(c.format, 1);
  EXPECT_EQ(c.estimated, std::vector<geo::Term>(geo::kPaperAngles.begin(), geo::kPaperAngles.end()));
  for (const geo::TermInfo& t : geo::kTerms) {
    if (!t.paper_angle) {
      EXPECT_EQ(geo::At(c.values, t.term), 0.0) << t.key;
    }
  }
}

// docs/formats.md's format 2: the five angles, the other terms, what
// was estimated with its std and correlation.
const std::string kFormat2Example = R"(format: eocal-calibration/2
method: nonlinear
parameters_deg: { pos_yaw: 0.206, pos_pitch: -0.198, pos_roll: -0.098, gimbal_azimuth: 0.061, gimbal_pitch: 0.097 }
std_deg: { pos_yaw: 0.01, pos_pitch: 0.02, pos_roll: 0.03, gimbal_azimuth: 0.04, gimbal_pitch: 0 }
terms: { range_bias_m: 3.2, range_scale_ppm: -12, lever_arm_x_m: 0.4, time_offset_s: 0.05, gimbal_axis_tilt: 0.01 }
estimated: [pos_yaw, pos_pitch, pos_roll, gimbal_azimuth, range_bias_m, time_offset_s]
std: { pos_yaw: 0.01, pos_pitch: 0.02, pos_roll: 0.03, gimbal_azimuth: 0.04, range_bias_m: 0.2, time_offset_s: 0.002 }
correlation: [[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0], [0, 0, 0, 0, 1, 0.5], [0, 0, 0, 0, 0.5, 1]]
warnings: []
outliers: []
)";

TEST(CalibrationFile, ReadsFormatTwoWithEveryTermInItsUnit) {
  TempDir dir;
  const CalibrationFile c = ReadCalibrationFile(dir.Write("c.yaml", kFormat2Example));
  EXPECT_EQ(c.format, 2);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kPosYaw), 0.206 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kRangeBias), 3.2);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kRangeScale), -12e-6);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kLeverArmX), 0.4);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kTimeOffset), 0.05);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kGimbalAxisTilt), 0.01 * kRadPerDeg);
  EXPECT_EQ(geo::At(c.values, geo::Term::kLeverArmY), 0.0);
  ASSERT_EQ(c.estimated.size(), 6u);
  EXPECT_EQ(c.estimated[4], geo::Term::kRangeBias);
  ASSERT_TRUE(c.std && c.correlation);
  EXPECT_DOUBLE_EQ(geo::At(*c.std, geo::Term::kTimeOffset), 0.002);
  EXPECT_DOUBLE_EQ(geo::At(*c.std, geo::Term::kPosRoll), 0.03 * kRadPerDeg);
  const Eigen::MatrixXd covariance = *c.Covariance();
  EXPECT_DOUBLE_EQ(covariance(4, 5), 0.5 * 0.2 * 0.002);
}

TEST(CalibrationFile, FormatOneLeverArmIsReadAsTheLeverArmTerms) {
  TempDir dir;
  const CalibrationFile c = ReadCalibrationFile(
      dir.Write("c.yaml", kContractExample + "lever_arm_m: [0.25, -0.1, 0.4]\n"));
  EXPECT_EQ(geo::At(c.values, geo::Term::kLeverArmX), 0.25);
  EXPECT_EQ(geo::At(c.values, geo::Term::kLeverArmY), -0.1);
  EXPECT_EQ(geo::At(c.values, geo::Term::kLeverArmZ), 0.4);
}

TEST(CalibrationFile, WriteThenReadGivesTheSameCalibration) {
  TempDir dir;
  CalibrationFile c;
  c.method = "linear";
  for (int k = 0; k < geo::kNumTerms; ++k) c.values[k] = 1e-3 * (k + 1) - 0.004 + 1e-7 / 3;
  c.estimated = {geo::Term::kPosYaw, geo::Term::kGimbalPitch, geo::Term::kRangeBias, geo::Term::kRangeScale,
                 geo::Term::kTimeOffset};
  c.std = geo::SensorVector::Zero();
  for (const geo::Term t : c.estimated) geo::At(*c.std, t) = 0.01 * geo::InfoOf(t).typical;
  c.correlation = Eigen::MatrixXd::Identity(5, 5);
  (*c.correlation)(0, 3) = (*c.correlation)(3, 0) = -0.987654321;
  c.warnings = {"a warning: with a colon", "another \"quoted\" one"};
  c.outliers = {{57, "P3", 412.3}, {60, "", 99.5}};
  YAML::Node extra;
  extra["eocal_version"] = "0.1.0";
  WriteCalibrationFile(dir / "c.yaml", c, extra);

  const CalibrationFile back = ReadCalibrationFile(dir / "c.yaml");
  EXPECT_EQ(back.method, "linear");
  EXPECT_EQ(back.format, 2);
  EXPECT_EQ(back.estimated, c.estimated);
  for (int i = 0; i < geo::kNumTerms; ++i) {
    // Written in file units (degrees, ppm) in shortest form: back to within
    // a unit in the last place of the conversion.
    EXPECT_NEAR(back.values[i], c.values[i], 1e-15 * std::abs(c.values[i])) << geo::kTerms[i].key;
    EXPECT_NEAR((*back.std)[i], (*c.std)[i], 1e-15 * std::abs((*c.std)[i])) << geo::kTerms[i].key;
  }
  EXPECT_EQ(*back.correlation, *c.correlation);  // written exactly
  EXPECT_EQ(back.warnings, c.warnings);
  ASSERT_EQ(back.outliers.size(), 2u);
  EXPECT_EQ(back.outliers[1].line, 60u);
  EXPECT_EQ(back.outliers[1].residual_m, 99.5);
  EXPECT_EQ(YAML::LoadFile(dir / "c.yaml")["eocal_version"].as<std::string>(), "0.1.0");
}

TEST(CalibrationFile, WritesDegreesInTheirShortestForm) {
  CalibrationFile c;
  geo::At(c.values, geo::Term::kPosYaw) = 0.25 * kRadPerDeg;
  EXPECT_THAT(CalibrationYaml(c), HasSubstr("pos_yaw: 0.25\n"));
  EXPECT_THAT(CalibrationYaml(c), HasSubstr("warnings: []\n"));
}

struct BadCalibration {
  const char* name;
  std::string text;
  std::string expected;  // after the path
};

class CalibrationFileBad : public ::testing::TestWithParam<BadCalibration> {};

TEST_P(CalibrationFileBad, IsRefusedNamingLineAndColumn) {
  TempDir dir;
  const std::string p = dir.Write("c.yaml", GetParam().text);
  EXPECT_EQ(InputErrorOf([&] { ReadCalibrationFile(p); }), p + GetParam().expected);
}

const std::string kParams =
    "parameters_deg:\n  pos_yaw: 0.2\n  pos_pitch: 0\n  pos_roll: 0\n  gimbal_azimuth: 0\n"
    "  gimbal_pitch: 0\n";

INSTANTIATE_TEST_SUITE_P(
    EveryRule, CalibrationFileBad,
    ::testing::Values(
        BadCalibration{"Empty", "",
                       ":1:1: empty file: expected a YAML mapping with a 'format' key"},
        BadCalibration{"NoFormatKey", "method: linear\n" + kParams,
                       ":1:1: missing key 'format' (expected 'format: eocal-calibration/2')"},
        BadCalibration{"NewerVersion", "# comment\nformat: eocal-calibration/3\n",
                       ":2:9: key 'format' value 'eocal-calibration/3': a newer format than this "
                       "eocal reads ('eocal-calibration/2'); use a newer eocal"},
        BadCalibration{"UnknownVersion", "format: eocal-calibration/x\n",
                       ":1:9: key 'format' value 'eocal-calibration/x': unknown format version; "
                       "this eocal reads 'eocal-calibration/1' to 'eocal-calibration/2'"},
        BadCalibration{"AnotherKindOfFile", "format: eocal-truth/1\n",
                       ":1:9: key 'format' value 'eocal-truth/1': not a eocal-calibration file "
                       "(expected 'eocal-calibration/2')"},
        BadCalibration{"UnknownTerm",
                       "format: eocal-calibration/2\nmethod: linear\n" + kParams + "terms: { range_bias: 3 }\n",
                       ":9:10: key 'terms.range_bias': not a term of the sensor model (gimbal_pitch_index, "
                       "gimbal_collimation, gimbal_axis_tilt, range_bias_m, range_scale_ppm, lever_arm_x_m, "
                       "lever_arm_y_m, lever_arm_z_m, time_offset_s)"},
        BadCalibration{"AngleUnderTerms",
                       "format: eocal-calibration/2\nmethod: linear\n" + kParams + "terms: { pos_yaw: 3 }\n",
                       ":9:10: key 'terms.pos_yaw': one of the five angles, which belong under 'parameters_deg'"},
        BadCalibration{"TermUnderParameters",
                       "format: eocal-calibration/2\nmethod: linear\n" + kParams + "  range_bias_m: 2\n",
                       ":9:3: key 'parameters_deg.range_bias_m': not one of the five angles (pos_yaw, pos_pitch, "
                       "pos_roll, gimbal_azimuth, gimbal_pitch); it belongs under 'terms'"},
        BadCalibration{"LeverArmTwice",
                       "format: eocal-calibration/2\nmethod: linear\n" + kParams +
                           "terms: { lever_arm_z_m: 0.1 }\nlever_arm_m: [0, 0, 0.1]\n",
                       ":10:14: key 'lever_arm_m' and key 'terms.lever_arm_z_m' both give the lever arm; keep one"},
        BadCalibration{"StdOfATermNotEstimated",
                       "format: eocal-calibration/2\nmethod: linear\n" + kParams +
                           "estimated: [pos_yaw]\nstd: { pos_yaw: 0.1, range_bias_m: 0.2 }\n",
                       ":10:36: key 'std.range_bias_m': not an estimated term (see 'estimated')"},
        BadCalibration{"EstimatedTwice",
                       "format: eocal-calibration/2\nmethod: linear\n" + kParams +
                           "estimated: [pos_yaw, time_offset_s, pos_yaw]\n",
                       ":9:37: key 'estimated' entry 'pos_yaw' appears twice"},
        BadCalibration{"CorrelationWithoutEstimated",
                       "format: eocal-calibration/2\nmethod: linear\n" + kParams + "correlation: [[1]]\n",
                       ":9:14: key 'correlation' needs key 'estimated', which names its rows"},
        BadCalibration{"ParameterOfWrongType",
                       "format: eocal-calibration/1\nmethod: linear\nparameters_deg:\n"
                       "  pos_yaw: [1, 2]\n",
                       ":4:12: key 'parameters_deg.pos_yaw': expected a finite number, found a "
                       "list"},
        BadCalibration{"ParameterNotANumber",
                       "format: eocal-calibration/1\nmethod: linear\n" + kParams.substr(0, 16) +
                           "  pos_yaw: 0.2deg\n",
                       ":4:12: key 'parameters_deg.pos_yaw': expected a finite number, found "
                       "'0.2deg'"},
        BadCalibration{"ParameterNaN",
                       "format: eocal-calibration/1\nmethod: linear\n" + kParams.substr(0, 16) +
                           "  pos_yaw: .nan\n",
                       ":4:12: key 'parameters_deg.pos_yaw': expected a finite number, found "
                       "'.nan'"},
        BadCalibration{"MissingParameter",
                       "format: eocal-calibration/1\nmethod: linear\nparameters_deg:\n"
                       "  pos_yaw: 0.2\n",
                       ":4:3: missing key 'pos_pitch'"},
        BadCalibration{"ParametersNotAMap",
                       "format: eocal-calibration/1\nmethod: linear\nparameters_deg: 0.2\n",
                       ":3:17: key 'parameters_deg': expected a mapping, found '0.2'"},
        BadCalibration{"UnknownMethod", "format: eocal-calibration/1\nmethod: magic\n" + kParams,
                       ":2:9: key 'method' value 'magic': expected 'linear' or 'nonlinear'"},
        BadCalibration{"NotYaml", "format: eocal-calibration/1\nmethod: [linear\n",
                       ":3:1: not valid YAML: end of sequence flow not found"},
        BadCalibration{"CorrelationTooSmall",
                       "format: eocal-calibration/1\nmethod: linear\n" + kParams +
                           "correlation: [[1, 0], [0, 1]]\n",
                       ":9:14: key 'correlation': expected 5 rows, found 2"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace eocal::io
