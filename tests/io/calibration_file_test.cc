#include "eocal/io/calibration_file.h"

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

constexpr double kRad = std::numbers::pi / 180;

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
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kPosYaw), 0.206 * kRad);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kPosPitch), -0.198 * kRad);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kPosRoll), -0.098 * kRad);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kGimbalAzimuth), 0.061 * kRad);
  EXPECT_DOUBLE_EQ(geo::At(c.values, geo::Term::kGimbalPitch), 0.097 * kRad);
  ASSERT_TRUE(c.std.has_value());
  EXPECT_DOUBLE_EQ(geo::At(*c.std, geo::Term::kGimbalPitch), 0.05 * kRad);
  ASSERT_TRUE(c.correlation.has_value());
  EXPECT_EQ((*c.correlation)(3, 4), -0.9);
  ASSERT_EQ(c.warnings.size(), 1u);
  ASSERT_EQ(c.outliers.size(), 1u);
  EXPECT_EQ(c.outliers[0].line, 57u);
  EXPECT_EQ(c.outliers[0].target_id, "P3");
  EXPECT_EQ(c.outliers[0].residual_m, 412.3);
  EXPECT_TRUE(c.lever_arm_in_body_m.isZero(0.0));
}

TEST(CalibrationFile, WriteThenReadGivesTheSameCalibration) {
  TempDir dir;
  CalibrationFile c;
  c.method = "linear";
  c.values << 0.206 * kRad, -0.198 * kRad, -0.098 * kRad, 0.061 * kRad, 1e-7;
  c.estimated.assign(geo::kPaperAngles.begin(), geo::kPaperAngles.end());
  c.std = geo::SensorVector::Constant(0.01 * kRad);
  c.correlation = Eigen::MatrixXd::Identity(5, 5);
  (*c.correlation)(0, 3) = (*c.correlation)(3, 0) = -0.987654321;
  c.warnings = {"a warning: with a colon", "another \"quoted\" one"};
  c.outliers = {{57, "P3", 412.3}, {60, "", 99.5}};
  c.lever_arm_in_body_m = {0.25, -0.1, 0.4};
  YAML::Node extra;
  extra["eocal_version"] = "0.1.0";
  WriteCalibrationFile(dir / "c.yaml", c, extra);

  const CalibrationFile back = ReadCalibrationFile(dir / "c.yaml");
  EXPECT_EQ(back.method, "linear");
  for (int i = 0; i < geo::kNumTerms; ++i) {
    EXPECT_DOUBLE_EQ(back.values[i], c.values[i]);
    EXPECT_DOUBLE_EQ((*back.std)[i], (*c.std)[i]);
  }
  EXPECT_EQ(*back.correlation, *c.correlation);  // written exactly
  EXPECT_EQ(back.warnings, c.warnings);
  ASSERT_EQ(back.outliers.size(), 2u);
  EXPECT_EQ(back.outliers[1].line, 60u);
  EXPECT_EQ(back.outliers[1].residual_m, 99.5);
  EXPECT_EQ(back.lever_arm_in_body_m, c.lever_arm_in_body_m);
  EXPECT_EQ(YAML::LoadFile(dir / "c.yaml")["eocal_version"].as<std::string>(), "0.1.0");
}

TEST(CalibrationFile, WritesDegreesInTheirShortestForm) {
  CalibrationFile c;
  geo::At(c.values, geo::Term::kPosYaw) = 0.25 * kRad;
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
                       ":1:1: missing key 'format' (expected 'format: eocal-calibration/1')"},
        BadCalibration{"NewerVersion", "# comment\nformat: eocal-calibration/2\n",
                       ":2:9: key 'format' value 'eocal-calibration/2': a newer format than this "
                       "eocal reads ('eocal-calibration/1'); use a newer eocal"},
        BadCalibration{"UnknownVersion", "format: eocal-calibration/x\n",
                       ":1:9: key 'format' value 'eocal-calibration/x': unknown format version; "
                       "this eocal reads 'eocal-calibration/1'"},
        BadCalibration{"AnotherKindOfFile", "format: eocal-truth/1\n",
                       ":1:9: key 'format' value 'eocal-truth/1': not a eocal-calibration file "
                       "(expected 'eocal-calibration/1')"},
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
