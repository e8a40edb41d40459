#include "eocal/geo/trajectory.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "eocal/geo/model.h"
#include "eocal/geo/sensor_model.h"

namespace eocal::geo {
namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

// The tangents at t1 and t2 of values v0..v3 at times t0..t3 (v0, v3
// optional): at each record the derivative of the parabola through it and
// its two neighbours; at an end, of the parabola through the three records
// nearest it; with two records only, the chord's slope.
template <typename V>
void Tangents(const V* v0, double t0, const V& v1, double t1, const V& v2, double t2, const V* v3, double t3,
              V& m1, V& m2) {
  const double h1 = t2 - t1;
  const V d12 = (v2 - v1) / h1;
  if (v0 != nullptr) {
    const double h0 = t1 - t0;
    const V d01 = (v1 - *v0) / h0;
    m1 = (h1 * d01 + h0 * d12) / (h0 + h1);
    if (v3 == nullptr) m2 = d12 + (d12 - d01) / (t2 - t0) * h1;
  }
  if (v3 != nullptr) {
    const double h2 = t3 - t2;
    const V d23 = (*v3 - v2) / h2;
    m2 = (h2 * d12 + h1 * d23) / (h1 + h2);
    if (v0 == nullptr) m1 = d12 - (d23 - d12) / (t3 - t1) * h1;
  }
  if (v0 == nullptr && v3 == nullptr) m1 = m2 = d12;
}

// The cubic Hermite between (t1, v1, m1) and (t2, v2, m2) at fraction s of
// the interval of length h, and its derivative with respect to time.
template <typename V>
void Hermite(const V& v1, const V& m1, const V& v2, const V& m2, double h, double s, V& value, V& derivative) {
  const double s2 = s * s, s3 = s2 * s;
  value = (2 * s3 - 3 * s2 + 1) * v1 + (s3 - 2 * s2 + s) * h * m1 + (-2 * s3 + 3 * s2) * v2 + (s3 - s2) * h * m2;
  derivative = ((6 * s2 - 6 * s) * v1 + (3 * s2 - 4 * s + 1) * h * m1 + (-6 * s2 + 6 * s) * v2 + (3 * s2 - 2 * s) * h * m2) / h;
}

// `angles` moved by whole turns to within half a turn of `reference`, each.
Eigen::Vector3d Unwrapped(const Eigen::Vector3d& angles, const Eigen::Vector3d& reference) {
  Eigen::Vector3d a = angles;
  for (int k = 0; k < 3; ++k) a[k] -= kTwoPi * std::round((a[k] - reference[k]) / kTwoPi);
  return a;
}

Eigen::Vector3d AnglesOf(const PoseRecord& r) { return {r.roll_rad, r.pitch_rad, r.yaw_rad}; }

}  // namespace

Eigen::Vector3d EulerAnglesOf(const Eigen::Matrix3d& ned_from_body) {
  const Eigen::Matrix3d& r = ned_from_body;
  const double pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  const double roll = std::atan2(r(2, 1), r(2, 2));
  double yaw = std::atan2(r(1, 0), r(0, 0));
  if (yaw < 0) yaw += kTwoPi;
  if (yaw >= kTwoPi) yaw -= kTwoPi;  // -0 and rounding
  return {roll, pitch, yaw};
}

InterpolatedPose InterpolatePose(const PoseRecord* r0, const PoseRecord& r1, const PoseRecord& r2,
                                 const PoseRecord* r3, double time_s) {
  const double h = r2.time_s - r1.time_s;
  const double s = std::clamp((time_s - r1.time_s) / h, 0.0, 1.0);
  const double t0 = r0 ? r0->time_s : 0, t3 = r3 ? r3->time_s : 0;

  // Position and velocity, in ECEF.
  const Eigen::Vector3d p1 = EcefFromGeodetic(r1.position), p2 = EcefFromGeodetic(r2.position);
  Eigen::Vector3d p0, p3;
  if (r0) p0 = EcefFromGeodetic(r0->position);
  if (r3) p3 = EcefFromGeodetic(r3->position);
  Eigen::Vector3d m1, m2, p, v;
  Tangents<Eigen::Vector3d>(r0 ? &p0 : nullptr, t0, p1, r1.time_s, p2, r2.time_s, r3 ? &p3 : nullptr, t3, m1, m2);
  Hermite<Eigen::Vector3d>(p1, m1, p2, m2, h, s, p, v);
  InterpolatedPose pose;
  pose.position = GeodeticFromEcef(p);
  pose.vel_ned_mps = EcefFromNed(pose.position.lat_rad, pose.position.lon_rad).transpose() * v;

  // Attitude by slerp between the two records' rotations.
  const Eigen::Quaterniond q1(RotZYX(r1.yaw_rad, r1.pitch_rad, r1.roll_rad));
  const Eigen::Quaterniond q2(RotZYX(r2.yaw_rad, r2.pitch_rad, r2.roll_rad));
  const Eigen::Vector3d euler = EulerAnglesOf(q1.slerp(s, q2).toRotationMatrix());
  pose.roll_rad = euler[0];
  pose.pitch_rad = euler[1];
  pose.yaw_rad = euler[2];

  // The Euler angles' rates: a cubic of the angles, unwrapped across the
  // records (a yaw through north is continuous).
  const Eigen::Vector3d a1 = AnglesOf(r1), a2 = Unwrapped(AnglesOf(r2), a1);
  Eigen::Vector3d a0, a3;
  if (r0) a0 = Unwrapped(AnglesOf(*r0), a1);
  if (r3) a3 = Unwrapped(AnglesOf(*r3), a2);
  Eigen::Vector3d n1, n2, a;
  Tangents<Eigen::Vector3d>(r0 ? &a0 : nullptr, t0, a1, r1.time_s, a2, r2.time_s, r3 ? &a3 : nullptr, t3, n1, n2);
  Hermite<Eigen::Vector3d>(a1, n1, a2, n2, h, s, a, pose.euler_rates_rps);
  return pose;
}

}  // namespace eocal::geo
