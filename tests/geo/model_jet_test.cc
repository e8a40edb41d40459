// The model compiles for ceres::Jet, its values agree with double, and its
// automatic derivatives agree with finite differences, for every term.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <numbers>

#include "eocal/geo/model.h"
#include "eocal/geo/units.h"
#include "eocal/geo/pointing.h"
#include "eocal/geo/wgs84.h"

namespace eocal::geo {

using Jet = ceres::Jet<double, kNumTerms>;

// Explicit instantiation: every templated path of the model must compile for Jets.
template struct SightingT<Jet>;
template struct SensorModelT<Jet>;
template Matrix3<Jet> RotX<Jet>(const Jet&);
template Matrix3<Jet> RotY<Jet>(const Jet&);
template Matrix3<Jet> RotZ<Jet>(const Jet&);
template Matrix3<Jet> RotZYX<Jet>(const Jet&, const Jet&, const Jet&);
template Matrix3<Jet> RotZY<Jet>(const Jet&, const Jet&);
template Matrix3<Jet> BodyFromView<Jet>(const Jet&, const Jet&);
template Vector3<Jet> ViewAxisInBody<Jet>(const Jet&, const Jet&);
template Vector3<Jet> LineOfSightInBody<Jet>(const Jet&, const Jet&, const Jet&, const Jet&);
template Matrix3<Jet> NedFromBody<Jet>(const Jet&, const Jet&, const Jet&);
template Matrix3<Jet> EcefFromNed<Jet>(const Jet&, const Jet&);
template Matrix3<Jet> NedFromBodyAfterLatency<Jet, double>(const SightingT<double>&, const Jet&);
template Matrix3<Jet> CorrectedNedFromBody<Jet>(const SightingT<Jet>&, const SensorModelT<Jet>&);
template struct SightingGeometry<Jet>;
template SightingGeometry<Jet> GeometryOf<Jet>(const SightingT<Jet>&, const Vector3<Jet>&);
template Vector3<Jet> CorrectedLineOfSightInBody<Jet, double>(const SightingGeometry<double>&,
                                                               const SensorModelT<Jet>&);
template Vector3<Jet> TargetOffsetInNed<Jet, Jet>(const SightingGeometry<Jet>&, const SensorModelT<Jet>&);
// Mixed: double measurements, Jet terms (what the Ceres residual uses).
template Vector3<Jet> TargetOffsetInNed<Jet, double>(const SightingGeometry<double>&,
                                                     const SensorModelT<Jet>&);
template Vector3<Jet> TargetInEcef<Jet, double>(const SightingGeometry<double>&, const SensorModelT<Jet>&);
template Vector3<Jet> TargetInEcef<Jet>(const SightingT<Jet>&, const Vector3<Jet>&, const SensorModelT<Jet>&);
template GimbalReading<Jet> PointAt<Jet>(const SightingT<Jet>&, const Vector3<Jet>&, const Vector3<Jet>&,
                                         const SensorModelT<Jet>&);

namespace {

const TermSet kAll = TermSet().set();

Sighting ObliqueSighting() {
  Sighting s;
  s.lat_rad = 44.96 * kRadPerDeg;
  s.lon_rad = 124.52 * kRadPerDeg;
  s.height_m = 3155;
  s.roll_rad = 4 * kRadPerDeg;
  s.pitch_rad = 1.5 * kRadPerDeg;
  s.yaw_rad = 93 * kRadPerDeg;
  s.gimbal_azimuth_rad = 131 * kRadPerDeg;
  s.gimbal_pitch_rad = 48 * kRadPerDeg;
  s.range_m = 4321;
  s.vel_north_mps = -3;
  s.vel_east_mps = 51;
  s.vel_down_mps = 0.7;
  s.roll_rate_rps = 2.5 * kRadPerDeg;
  s.pitch_rate_rps = -0.4 * kRadPerDeg;
  s.yaw_rate_rps = 1.8 * kRadPerDeg;
  return s;
}

// Every term non-zero, at plausible sizes.
SensorVector AllTerms() {
  SensorVector e = PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);
  At(e, Term::kGimbalPitchIndex) = 0.03 * kRadPerDeg;
  At(e, Term::kGimbalCollimation) = -0.02 * kRadPerDeg;
  At(e, Term::kGimbalAxisTilt) = 0.04 * kRadPerDeg;
  At(e, Term::kRangeBias) = 1.7;
  At(e, Term::kRangeScale) = 35e-6;
  At(e, Term::kLeverArmX) = 0.3;
  At(e, Term::kLeverArmY) = -0.2;
  At(e, Term::kLeverArmZ) = 0.1;
  At(e, Term::kTimeOffset) = 0.045;
  return e;
}

SensorVectorT<Jet> Seeded(const SensorVector& e) {
  SensorVectorT<Jet> j;
  for (int k = 0; k < kNumTerms; ++k) j[k] = Jet(e[k], k);
  return j;
}

TEST(ModelJet, ValuesAgreeWithDoubleTo1e12) {
  const Sighting s = ObliqueSighting();
  const Eigen::Vector3d p = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const SensorVector e = AllTerms();
  const Vector3<Jet> t_jet =
      TargetInEcef(s.Cast<Jet>(), p.cast<Jet>().eval(), SensorModelT<Jet>(Seeded(e), kAll));
  const Eigen::Vector3d t = TargetInEcef(s, p, SensorModelFrom(e));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(t_jet[i].a, t[i], 1e-12 * t.norm());
}

TEST(ModelJet, DerivativesWithRespectToEveryTermMatchCentralDifferences) {
  const Sighting s = ObliqueSighting();
  const Eigen::Vector3d p = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const SensorVector e = AllTerms();
  const Vector3<Jet> t_jet = TargetInEcef(GeometryOf(s, p), SensorModelT<Jet>(Seeded(e), kAll));
  for (const TermInfo& term : kTerms) {
    // Steps of a thousandth of each term's characteristic size: truncation
    // ~ (range h^2 ~ 1e-12 relative), rounding ~ 1e-9 m / h.
    const double h = 1e-3 * term.typical;
    const int k = IndexOf(term.term);
    SensorVector plus = e, minus = e;
    plus[k] += h;
    minus[k] -= h;
    const Eigen::Vector3d numeric =
        (TargetInEcef(s, p, SensorModel(plus, kAll)) - TargetInEcef(s, p, SensorModel(minus, kAll))) / (2 * h);
    // 1e-6 of the derivative's size, or rounding (1e-9 m over h) when it is small.
    const double tolerance = 1e-6 * numeric.norm() + 1e-8 / h;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(t_jet[i].v[k], numeric[i], tolerance) << "d/d " << term.key;
  }
}

TEST(ModelJet, MixedDoubleGeometryAndJetTermsGiveTheSameDerivatives) {
  const Sighting s = ObliqueSighting();
  const Eigen::Vector3d p = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const SensorModelT<Jet> model(Seeded(AllTerms()), kAll);
  const Vector3<Jet> all_jet = TargetInEcef(s.Cast<Jet>(), p.cast<Jet>().eval(), model);
  const Vector3<Jet> mixed = TargetInEcef(GeometryOf(s, p), model);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mixed[i].a, all_jet[i].a, 1e-12 * p.norm());
    for (int k = 0; k < kNumTerms; ++k) EXPECT_NEAR(mixed[i].v[k], all_jet[i].v[k], 1e-6);
  }
}

TEST(ModelJet, AFreeTermAtZeroStillHasItsDerivative) {
  // The chain skips the arithmetic of inactive terms; a free term that
  // happens to be exactly zero (where a solve starts) must not be one.
  const Sighting s = ObliqueSighting();
  const Eigen::Vector3d p = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const Vector3<Jet> t = TargetInEcef(GeometryOf(s, p), SensorModelT<Jet>(Seeded(SensorVector::Zero()), kAll));
  for (const TermInfo& term : kTerms) {
    Eigen::Vector3d d;
    for (int i = 0; i < 3; ++i) d[i] = t[i].v[IndexOf(term.term)];
    EXPECT_GT(d.norm(), 0.0) << term.key;
  }
}

}  // namespace
}  // namespace eocal::geo
