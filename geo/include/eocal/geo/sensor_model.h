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
#include <bitset>
#include <optional>
#include <string>
#include <string_view>

#include "eocal/geo/rotation.h"
#include "eocal/geo/units.h"

namespace eocal::geo {

/// A term of the sensor model. The order is the catalogue's: the order of
/// a SensorVector, and of `parameters_deg` then `terms` in files. Adding a
/// term: an enumerator before kCount, its row in kTerms (the build fails
/// until row i is term i), its line in SensorModelT and a test
/// (tests/geo/sensor_model_test.cc proves each term moves the target the
/// way its row says).
enum class Term : int {
  kPosYaw = 0,            ///< d_psi: POS installation about the yaw (Z) axis
  kPosPitch = 1,          ///< d_theta: POS installation about the pitch (Y) axis
  kPosRoll = 2,           ///< d_phi: POS installation about the roll (X) axis
  kGimbalAzimuth = 3,     ///< d_beta: payload installation about the azimuth axis
  kGimbalPitch = 4,       ///< d_alpha: payload installation about the pitch axis
  kGimbalPitchIndex = 5,  ///< i: the pitch encoder's zero
  kGimbalCollimation = 6, ///< c: line of sight not perpendicular to the pitch axis
  kGimbalAxisTilt = 7,    ///< t: pitch axis not perpendicular to the azimuth axis
  kRangeBias = 8,         ///< b: laser range offset
  kRangeScale = 9,        ///< s: laser range scale error
  kLeverArmX = 10,        ///< l_x: POS reference point -> gimbal centre, body x (nose)
  kLeverArmY = 11,        ///< l_y: body y (right wing)
  kLeverArmZ = 12,        ///< l_z: body z (down)
  kTimeOffset = 13,       ///< dt: the POS state is taken dt later than logged
  kCount                  ///< not a term: how many there are
};

/// The number of terms, from the enumeration (calib/CMakeLists.txt counts
/// the enumerators above for the residuals' block sizes).
inline constexpr int kNumTerms = static_cast<int>(Term::kCount);

/// Where a term enters the chain (model.h): what SensorModelT does with it,
/// and so what the term needs of the data and of the chain.
enum class TermEffect {
  kPosMisalignment,     ///< turns ned_from_body (the POS installation)
  kGimbalMisalignment,  ///< turns body_from_view (the payload installation)
  kPitchEncoder,        ///< moves the pitch encoder's reading: the line of sight from the encoders
  kGimbalAxis,          ///< bends the gimbal's axes: the general line of sight (LineOfSightInBody)
  kRange,               ///< changes the laser's range
  kLeverArm,            ///< one component of the body-frame offset to the gimbal's centre
  kLatency,             ///< moves the POS state in time: needs the motion columns
};

/// What a term is called, in which unit files carry it, how big it is and
/// where it enters the model.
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
  /// compare (calib/observability.h). Each is about half a metre of
  /// geo-location at the paper's ranges and a 50 m/s aircraft, except the
  /// angles' 0.05 deg (4 m at 5 km), the paper-era threshold eocal keeps.
  double typical;
  /// One of the paper's five angles, the `parameters_deg` of every file.
  bool paper_angle;
  /// Decimals when printed in file units (reports, warnings, summaries).
  int decimals;
  /// Where it enters the chain; the side rules follow from it: a term of
  /// kLatency needs the measurements' motion columns (NeedsMotion), the
  /// kLeverArm terms are the lever-arm triple (kLeverArmTerms), kPitchEncoder
  /// and kGimbalAxis terms take the line of sight from the encoders.
  TermEffect effect;
};

inline constexpr double kDegree = kRadPerDeg;
inline constexpr std::array<TermInfo, kNumTerms> kTerms{{
    {Term::kPosYaw, "pos_yaw", "deg", kDegree, "d_psi", "POS installation yaw", 0.05 * kDegree, true, 4,
     TermEffect::kPosMisalignment},
    {Term::kPosPitch, "pos_pitch", "deg", kDegree, "d_theta", "POS installation pitch", 0.05 * kDegree,
     true, 4, TermEffect::kPosMisalignment},
    {Term::kPosRoll, "pos_roll", "deg", kDegree, "d_phi", "POS installation roll", 0.05 * kDegree, true, 4,
     TermEffect::kPosMisalignment},
    {Term::kGimbalAzimuth, "gimbal_azimuth", "deg", kDegree, "d_beta", "gimbal azimuth installation",
     0.05 * kDegree, true, 4, TermEffect::kGimbalMisalignment},
    {Term::kGimbalPitch, "gimbal_pitch", "deg", kDegree, "d_alpha", "gimbal pitch installation",
     0.05 * kDegree, true, 4, TermEffect::kGimbalMisalignment},
    {Term::kGimbalPitchIndex, "gimbal_pitch_index", "deg", kDegree, "i", "pitch-encoder zero",
     0.05 * kDegree, false, 4, TermEffect::kPitchEncoder},
    {Term::kGimbalCollimation, "gimbal_collimation", "deg", kDegree, "c",
     "line of sight not perpendicular to the pitch axis", 0.05 * kDegree, false, 4, TermEffect::kGimbalAxis},
    {Term::kGimbalAxisTilt, "gimbal_axis_tilt", "deg", kDegree, "t",
     "pitch axis not perpendicular to the azimuth axis", 0.05 * kDegree, false, 4, TermEffect::kGimbalAxis},
    {Term::kRangeBias, "range_bias_m", "m", 1.0, "b", "laser range offset", 0.5, false, 3, TermEffect::kRange},
    {Term::kRangeScale, "range_scale_ppm", "ppm", 1e-6, "s", "laser range scale error", 100e-6, false, 1,
     TermEffect::kRange},
    {Term::kLeverArmX, "lever_arm_x_m", "m", 1.0, "l_x", "lever arm, body x (nose)", 0.25, false, 3,
     TermEffect::kLeverArm},
    {Term::kLeverArmY, "lever_arm_y_m", "m", 1.0, "l_y", "lever arm, body y (right wing)", 0.25, false, 3,
     TermEffect::kLeverArm},
    {Term::kLeverArmZ, "lever_arm_z_m", "m", 1.0, "l_z", "lever arm, body z (down)", 0.25, false, 3,
     TermEffect::kLeverArm},
    {Term::kTimeOffset, "time_offset_s", "s", 1.0, "dt", "POS-to-sensor latency", 0.005, false, 4,
     TermEffect::kLatency},
}};

/// Whether `catalogue` is whole: row i is term i with a key, a unit, a
/// positive scale and size, and no key twice. A row left out leaves a
/// value-initialised one behind (term 0, no key), which this finds: the
/// static_assert below turns that into a build error.
template <std::size_t N>
constexpr bool CatalogueIsComplete(const std::array<TermInfo, N>& catalogue) {
  for (std::size_t i = 0; i < N; ++i) {
    const TermInfo& row = catalogue[i];
    if (static_cast<std::size_t>(row.term) != i || row.key.empty() || row.unit.empty() ||
        !(row.internal_per_file_unit > 0) || !(row.typical > 0) || row.symbol.empty() || row.meaning.empty()) {
      return false;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (catalogue[j].key == row.key) return false;
    }
  }
  return true;
}
static_assert(CatalogueIsComplete(kTerms), "kTerms must have one row per Term, in order (row i is term i)");

/// The paper's five angles, in catalogue order.
inline constexpr std::array<Term, 5> kPaperAngles{Term::kPosYaw, Term::kPosPitch, Term::kPosRoll,
                                                  Term::kGimbalAzimuth, Term::kGimbalPitch};

constexpr int IndexOf(Term t) { return static_cast<int>(t); }
constexpr const TermInfo& InfoOf(Term t) { return kTerms[IndexOf(t)]; }
constexpr std::string_view KeyOf(Term t) { return InfoOf(t).key; }

static_assert(
    [] {
      int angles = 0;
      for (const TermInfo& row : kTerms) angles += row.paper_angle ? 1 : 0;
      for (const Term t : kPaperAngles) {
        if (!InfoOf(t).paper_angle) return false;
      }
      return angles == static_cast<int>(kPaperAngles.size());
    }(),
    "kPaperAngles must be the terms whose rows say paper_angle");

/// The terms whose rows have `effect`, in catalogue order (N of them).
template <TermEffect kEffect, std::size_t N>
constexpr std::array<Term, N> TermsWithEffect() {
  std::array<Term, N> terms{};
  std::size_t n = 0;
  for (const TermInfo& row : kTerms) {
    if (row.effect == kEffect) {
      if (n == N) throw "more terms with this effect than asked for";  // not constant: a build error
      terms[n++] = row.term;
    }
  }
  if (n != N) throw "fewer terms with this effect than asked for";
  return terms;
}

/// The lever arm's body x, y and z components: the triple that format 1's
/// `lever_arm_m: [x, y, z]` and `--lever-arm-m X,Y,Z` give together.
inline constexpr std::array<Term, 3> kLeverArmTerms = TermsWithEffect<TermEffect::kLeverArm, 3>();

/// The term needs the measurements' motion columns (velocity and the Euler
/// angles' rates) wherever it is estimated or held non-zero.
constexpr bool NeedsMotion(Term t) { return InfoOf(t).effect == TermEffect::kLatency; }
/// One of the lever arm's components.
constexpr bool IsLeverArm(Term t) { return InfoOf(t).effect == TermEffect::kLeverArm; }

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

/// Which terms of a model may be non-zero: the chain skips the arithmetic of
/// the others (a structural choice, never a test of a Jet's value).
using TermSet = std::bitset<kNumTerms>;

/// The terms of `values` that are not exactly zero.
inline TermSet NonzeroTerms(const SensorVector& values) {
  TermSet set;
  for (int k = 0; k < kNumTerms; ++k) set[k] = values[k] != 0.0;
  return set;
}

/// The set of the terms `terms`.
template <typename Terms>
TermSet TermSetOf(const Terms& terms) {
  TermSet set;
  for (const Term t : terms) set[IndexOf(t)] = true;
  return set;
}

/// Some term of `active` has `effect`.
inline bool AnyWithEffect(const TermSet& active, TermEffect effect) {
  for (const TermInfo& row : kTerms) {
    if (active[IndexOf(row.term)] && row.effect == effect) return true;
  }
  return false;
}

/// Why the terms `free` (estimated) and the held `values` need the
/// measurements' motion columns: "time_offset_s is estimated", "time_offset_s
/// is held at 0.05 s" or, with an `owner` ("the calibration's"), "the
/// calibration's time_offset_s is 0.05 s"; empty when no term that needs
/// them (NeedsMotion) is free or non-zero. The one wording of the rule for
/// every command and reader.
std::string WhyMotionIsNeeded(const TermSet& free, const SensorVector& values, std::string_view owner = {});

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

/// The sensor model's terms in the form the chain (model.h) applies them,
/// docs/geometry.md, the terms:
///
///   rho'  = rho * (1 + s) + b                                (s dimensionless here, ppm in files)
///   phi'  = phi + phi_dot * dt, theta' = ..., psi' = ...      (the POS state dt later)
///   P'    = P_ecef(B, L, H) + M_gp(B, L) * v_ned * dt
///   M_pb' = Rz(d_psi) Ry(d_theta) Rx(d_phi) * Rz(psi') Ry(theta') Rx(phi')
///   M_bv' = Rz(d_beta) Ry(d_alpha) * Rz(beta) Rx(t) Ry(alpha + i)
///   u_v   = Rx(c) [0, 0, 1]^T
///   T     = P' + M_gp(B, L) * M_pb' * (l + M_bv' * u_v * rho')
///
/// Built once per calibration (double) or per residual evaluation (Jets)
/// from a SensorVector. This, kTerms and NonzeroTerms are the only code
/// that knows where a term sits in the vector.
template <typename T>
struct SensorModelT {
  /// Rz(d_psi) * Ry(d_theta) * Rx(d_phi): multiplies ned_from_body on the left.
  Matrix3<T> pos_misalignment;
  /// Rz(d_beta) * Ry(d_alpha): multiplies body_from_view on the left.
  Matrix3<T> gimbal_misalignment;
  T pitch_index{0};        ///< i (rad), added to the pitch encoder
  T collimation{0};        ///< c (rad)
  T axis_tilt{0};          ///< t (rad)
  T range_scale_factor{1}; ///< 1 + s
  T range_bias{0};         ///< b (m)
  Vector3<T> lever_arm_in_body_m = Vector3<T>::Zero();  ///< l (m)
  T time_offset{0};        ///< dt (s)
  /// i, c or t may be non-zero: the line of sight comes from the encoders
  /// through them, not from the sighting's precomputed view axis.
  bool encoder_terms = false;
  /// c or t may be non-zero: the general line of sight, not Rz(beta) Ry(alpha + i) e_z.
  bool axis_errors = false;
  /// dt may be non-zero: the attitude and position move by their rates.
  bool latency = false;

  /// Every term zero: the model "before correction".
  SensorModelT() : pos_misalignment(Matrix3<T>::Identity()), gimbal_misalignment(Matrix3<T>::Identity()) {}
  /// The model of the terms `values` (internal units, indexed by Term), of
  /// which only those in `active` may be non-zero (the others' arithmetic is
  /// skipped; a Jet's derivative is kept only for an active term).
  SensorModelT(const SensorVectorT<T>& values, const TermSet& active)
      : pos_misalignment(RotZYX(At(values, Term::kPosYaw), At(values, Term::kPosPitch),
                                At(values, Term::kPosRoll))),
        gimbal_misalignment(RotZY(At(values, Term::kGimbalAzimuth), At(values, Term::kGimbalPitch))),
        pitch_index(At(values, Term::kGimbalPitchIndex)),
        collimation(At(values, Term::kGimbalCollimation)),
        axis_tilt(At(values, Term::kGimbalAxisTilt)),
        range_scale_factor(T(1) + At(values, Term::kRangeScale)),
        range_bias(At(values, Term::kRangeBias)),
        lever_arm_in_body_m(At(values, kLeverArmTerms[0]), At(values, kLeverArmTerms[1]),
                            At(values, kLeverArmTerms[2])),
        time_offset(At(values, Term::kTimeOffset)),
        encoder_terms(AnyWithEffect(active, TermEffect::kPitchEncoder) || AnyWithEffect(active, TermEffect::kGimbalAxis)),
        axis_errors(AnyWithEffect(active, TermEffect::kGimbalAxis)),
        latency(AnyWithEffect(active, TermEffect::kLatency)) {}
};
using SensorModel = SensorModelT<double>;

/// The model of the terms `values`; every non-zero term is applied.
inline SensorModel SensorModelFrom(const SensorVector& values) {
  return SensorModel(values, NonzeroTerms(values));
}

}  // namespace eocal::geo
