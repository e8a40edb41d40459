// The terms of the sensor model: the one place that names them.
//
// Every file format, report, estimator and test takes the keys, the order,
// the units and the meaning of the terms from kTerms. Adding a term means
// this catalogue, the model (model.h, SensorModelT below) and a test.
//
// A term's value is held in a SensorVector, indexed by Term, in eocal's
// internal units (radians, metres, seconds, dimensionless); files carry the
// unit that the catalogue names (degrees, metres, ppm, seconds), and io
// converts with `internal_per_file_unit`, once.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>

#include "eocal/geo/rotation.h"
#include "eocal/geo/units.h"

namespace eocal::geo {

/// A term of the sensor model. The order is the catalogue's: the order of
/// `parameters_deg` in files and of a SensorVector.
enum class Term : int {
  kPosYaw = 0,         ///< d_psi: POS installation about the yaw (Z) axis
  kPosPitch = 1,       ///< d_theta: POS installation about the pitch (Y) axis
  kPosRoll = 2,        ///< d_phi: POS installation about the roll (X) axis
  kGimbalAzimuth = 3,  ///< d_beta: payload installation about the azimuth axis
  kGimbalPitch = 4,    ///< d_alpha: payload installation about the pitch axis
};

inline constexpr int kNumTerms = 5;

/// What a term is called, in which unit files carry it, and how big it is.
struct TermInfo {
  Term term;
  std::string_view key;          ///< key in calibration, truth and prior files
  std::string_view unit;         ///< the unit in files: "deg", "m", "ppm", "s"
  double internal_per_file_unit; ///< internal value = file value * this
  std::string_view symbol;       ///< the symbol of the model's equations
  std::string_view meaning;      ///< one phrase for reports and warnings
  /// A characteristic size of the term (internal units): about the size of
  /// the error being estimated, so that a 1-sigma larger than this means
  /// the data do not usefully determine it. Observability works on the
  /// information scaled by these sizes, so that terms of different units
  /// compare (calib/observability.h).
  double typical;
  /// One of the paper's five angles, the `parameters_deg` of every file.
  bool paper_angle;
  /// Decimals when printed in file units (reports, warnings, summaries).
  int decimals;
};

inline constexpr std::array<TermInfo, kNumTerms> kTerms{{
    {Term::kPosYaw, "pos_yaw", "deg", kRadPerDeg, "d_psi", "POS installation yaw",
     0.05 * kRadPerDeg, true, 4},
    {Term::kPosPitch, "pos_pitch", "deg", kRadPerDeg, "d_theta", "POS installation pitch",
     0.05 * kRadPerDeg, true, 4},
    {Term::kPosRoll, "pos_roll", "deg", kRadPerDeg, "d_phi", "POS installation roll",
     0.05 * kRadPerDeg, true, 4},
    {Term::kGimbalAzimuth, "gimbal_azimuth", "deg", kRadPerDeg, "d_beta",
     "gimbal azimuth installation", 0.05 * kRadPerDeg, true, 4},
    {Term::kGimbalPitch, "gimbal_pitch", "deg", kRadPerDeg, "d_alpha",
     "gimbal pitch installation", 0.05 * kRadPerDeg, true, 4},
}};

/// The paper's five angles, in catalogue order.
inline constexpr std::array<Term, 5> kPaperAngles{Term::kPosYaw, Term::kPosPitch, Term::kPosRoll,
                                                  Term::kGimbalAzimuth, Term::kGimbalPitch};

constexpr int IndexOf(Term t) { return static_cast<int>(t); }
constexpr const TermInfo& InfoOf(Term t) { return kTerms[IndexOf(t)]; }
constexpr std::string_view KeyOf(Term t) { return InfoOf(t).key; }

/// The term whose key is `key`, if there is one.
constexpr std::optional<Term> TermFromKey(std::string_view key) {
  for (const TermInfo& t : kTerms) {
    if (t.key == key) return t.term;
  }
  return std::nullopt;
}

/// The value of every term, indexed by Term, in internal units.
template <typename T>
using SensorVectorT = Eigen::Matrix<T, kNumTerms, 1>;
using SensorVector = SensorVectorT<double>;

template <typename T>
const T& At(const SensorVectorT<T>& v, Term t) {
  return v[IndexOf(t)];
}
template <typename T>
T& At(SensorVectorT<T>& v, Term t) {
  return v[IndexOf(t)];
}

/// The paper's five angles (degrees, kPaperAngles order), every other term 0.
inline SensorVector PaperAnglesDeg(double pos_yaw, double pos_pitch, double pos_roll,
                                   double gimbal_azimuth, double gimbal_pitch) {
  SensorVector v = SensorVector::Zero();
  const double deg[5] = {pos_yaw, pos_pitch, pos_roll, gimbal_azimuth, gimbal_pitch};
  for (int k = 0; k < 5; ++k) v[IndexOf(kPaperAngles[k])] = deg[k] * kRadPerDeg;
  return v;
}

/// Rz(z) * Ry(y) * Rx(x), multiplied out (the product of three RotX/RotY/RotZ
/// costs four times the arithmetic, which matters for Jets):
///   [cz cy, cz sy sx - sz cx, cz sy cx + sz sx]
///   [sz cy, sz sy sx + cz cx, sz sy cx - cz sx]
///   [-sy,   cy sx,            cy cx           ]
template <typename T>
Matrix3<T> RotZYX(const T& z, const T& y, const T& x) {
  using std::cos;
  using std::sin;
  const T cz = cos(z), sz = sin(z), cy = cos(y), sy = sin(y), cx = cos(x), sx = sin(x);
  const T sy_sx = sy * sx, sy_cx = sy * cx;
  Matrix3<T> r;
  r << cz * cy, cz * sy_sx - sz * cx, cz * sy_cx + sz * sx,  //
      sz * cy, sz * sy_sx + cz * cx, sz * sy_cx - cz * sx,   //
      -sy, cy * sx, cy * cx;
  return r;
}

/// Rz(z) * Ry(y), multiplied out:
///   [cz cy, -sz, cz sy]
///   [sz cy,  cz, sz sy]
///   [-sy,    0,  cy   ]
template <typename T>
Matrix3<T> RotZY(const T& z, const T& y) {
  using std::cos;
  using std::sin;
  const T cz = cos(z), sz = sin(z), cy = cos(y), sy = sin(y);
  Matrix3<T> r;
  r << cz * cy, -sz, cz * sy,  //
      sz * cy, cz, sz * sy,    //
      -sy, T(0), cy;
  return r;
}

/// The sensor model's terms in the form the chain (model.h) applies them:
/// built once per calibration (double) or per residual evaluation (Jets)
/// from a SensorVector. This, SensorModelFrom and kTerms are the only code
/// that knows where a term sits in the vector.
template <typename T>
struct SensorModelT {
  /// Rz(d_psi) * Ry(d_theta) * Rx(d_phi): multiplies ned_from_body on the left.
  Matrix3<T> pos_misalignment;
  /// Rz(d_beta) * Ry(d_alpha): multiplies body_from_view on the left.
  Matrix3<T> gimbal_misalignment;

  /// Every term zero: the model "before correction".
  SensorModelT() : pos_misalignment(Matrix3<T>::Identity()), gimbal_misalignment(Matrix3<T>::Identity()) {}
  /// The model of the terms `values` (internal units, indexed by Term). Each
  /// member is built once (a Jet residual builds one per evaluation).
  explicit SensorModelT(const SensorVectorT<T>& values)
      : pos_misalignment(RotZYX(At(values, Term::kPosYaw), At(values, Term::kPosPitch),
                                At(values, Term::kPosRoll))),
        gimbal_misalignment(RotZY(At(values, Term::kGimbalAzimuth), At(values, Term::kGimbalPitch))) {}
};
using SensorModel = SensorModelT<double>;

/// The model of the terms `values` (internal units, indexed by Term).
template <typename T>
SensorModelT<T> SensorModelFrom(const SensorVectorT<T>& values) {
  return SensorModelT<T>(values);
}

}  // namespace eocal::geo
