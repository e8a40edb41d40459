// The five installation (systematic) errors: the one place that names them.
//
// Every file format, report and test takes the keys, the order and the
// meaning of the parameters from kParameters. Adding a sixth parameter means
// this list, the model (model.h) and a test.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>

namespace eocal::geo {

/// Index of each installation error in a parameter vector. The order is the
/// order of `parameters_deg` in the calibration file.
enum Parameter : int {
  kPosYaw = 0,         ///< d_psi: POS installation about the yaw (Z) axis
  kPosPitch = 1,       ///< d_theta: POS installation about the pitch (Y) axis
  kPosRoll = 2,        ///< d_phi: POS installation about the roll (X) axis
  kGimbalAzimuth = 3,  ///< d_beta: payload installation about the azimuth axis
  kGimbalPitch = 4,    ///< d_alpha: payload installation about the pitch axis
};

inline constexpr int kNumParameters = 5;

/// What a parameter is called in files and reports.
struct ParameterInfo {
  Parameter index;
  std::string_view key;      ///< key in calibration and truth files
  std::string_view symbol;   ///< the paper's symbol
  std::string_view meaning;  ///< one phrase for reports and warnings
};

inline constexpr std::array<ParameterInfo, kNumParameters> kParameters{{
    {kPosYaw, "pos_yaw", "d_psi", "POS installation yaw"},
    {kPosPitch, "pos_pitch", "d_theta", "POS installation pitch"},
    {kPosRoll, "pos_roll", "d_phi", "POS installation roll"},
    {kGimbalAzimuth, "gimbal_azimuth", "d_beta", "gimbal azimuth installation"},
    {kGimbalPitch, "gimbal_pitch", "d_alpha", "gimbal pitch installation"},
}};

/// The five installation errors in radians, indexed by Parameter.
template <typename T>
using InstallationErrorsT = Eigen::Matrix<T, kNumParameters, 1>;
using InstallationErrors = InstallationErrorsT<double>;

/// The parameter whose key is `key`, if there is one.
constexpr std::optional<Parameter> ParameterFromKey(std::string_view key) {
  for (const ParameterInfo& p : kParameters) {
    if (p.key == key) return p.index;
  }
  return std::nullopt;
}

}  // namespace eocal::geo
