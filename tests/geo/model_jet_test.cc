// The model compiles for ceres::Jet, its values agree with double, and its
// automatic derivatives agree with finite differences.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <numbers>

#include "eocal/geo/model.h"
#include "eocal/geo/pointing.h"
#include "eocal/geo/wgs84.h"

namespace eocal::geo {

using Jet5 = ceres::Jet<double, kNumTerms>;

// Explicit instantiation: every templated path of the model must compile for Jets.
template struct SightingT<Jet5>;
template struct SensorModelT<Jet5>;
template SensorModelT<Jet5> SensorModelFrom<Jet5>(const SensorVectorT<Jet5>&);
template Matrix3<Jet5> RotX<Jet5>(const Jet5&);
template Matrix3<Jet5> RotY<Jet5>(const Jet5&);
template Matrix3<Jet5> RotZ<Jet5>(const Jet5&);
template Matrix3<Jet5> RotZYX<Jet5>(const Jet5&, const Jet5&, const Jet5&);
template Matrix3<Jet5> RotZY<Jet5>(const Jet5&, const Jet5&);
template Matrix3<Jet5> BodyFromView<Jet5>(const Jet5&, const Jet5&);
template Vector3<Jet5> ViewAxisInBody<Jet5>(const Jet5&, const Jet5&);
template Matrix3<Jet5> NedFromBody<Jet5>(const Jet5&, const Jet5&, const Jet5&);
template Matrix3<Jet5> EcefFromNed<Jet5>(const Jet5&, const Jet5&);
template Matrix3<Jet5> CorrectedNedFromBody<Jet5>(const SightingT<Jet5>&,
                                                  const SensorModelT<Jet5>&);
template struct SightingGeometry<Jet5>;
template SightingGeometry<Jet5> GeometryOf<Jet5>(const SightingT<Jet5>&, const Vector3<Jet5>&);
template Vector3<Jet5> TargetOffsetInNed<Jet5, Jet5>(const SightingGeometry<Jet5>&,
                                                     const SensorModelT<Jet5>&,
                                                     const Vector3<Jet5>&);
// Mixed: double measurements, Jet terms (what the Ceres residual uses).
template Vector3<Jet5> TargetOffsetInNed<Jet5, double>(const SightingGeometry<double>&,
                                                       const SensorModelT<Jet5>&,
                                                       const Vector3<double>&);
template Vector3<Jet5> TargetInEcef<Jet5, double>(const SightingGeometry<double>&,
                                                  const SensorModelT<Jet5>&,
                                                  const Vector3<double>&);
template Vector3<Jet5> TargetInEcef<Jet5>(const SightingT<Jet5>&, const Vector3<Jet5>&,
                                          const SensorModelT<Jet5>&, const Vector3<Jet5>&);
template GimbalReading<Jet5> PointAt<Jet5>(const SightingT<Jet5>&, const Vector3<Jet5>&,
                                           const Vector3<Jet5>&, const SensorModelT<Jet5>&,
                                           const Vector3<Jet5>&);

namespace {

constexpr double kRad = std::numbers::pi / 180;

Sighting ObliqueSighting() {
  Sighting s;
  s.lat_rad = 44.96 * kRad;
  s.lon_rad = 124.52 * kRad;
  s.height_m = 3155;
  s.roll_rad = 4 * kRad;
  s.pitch_rad = 1.5 * kRad;
  s.yaw_rad = 93 * kRad;
  s.gimbal_azimuth_rad = 131 * kRad;
  s.gimbal_pitch_rad = 48 * kRad;
  s.range_m = 4321;
  return s;
}

TEST(ModelJet, ValuesAgreeWithDoubleTo1e12) {
  const Sighting s = ObliqueSighting();
  const Eigen::Vector3d p = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const Eigen::Vector3d lever(0.3, -0.2, 0.1);
  SensorVector e = PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);

  SensorVectorT<Jet5> e_jet;
  for (int k = 0; k < kNumTerms; ++k) e_jet[k] = Jet5(e[k], k);
  const Vector3<Jet5> t_jet = TargetInEcef(s.Cast<Jet5>(), p.cast<Jet5>().eval(), SensorModelFrom(e_jet),
                                           lever.cast<Jet5>().eval());
  const Eigen::Vector3d t = TargetInEcef(s, p, SensorModelFrom(e), lever);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(t_jet[i].a, t[i], 1e-12 * t.norm());
}

TEST(ModelJet, DerivativesWithRespectToTheErrorsMatchCentralDifferences) {
  const Sighting s = ObliqueSighting();
  const Eigen::Vector3d p = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const Eigen::Vector3d lever = Eigen::Vector3d::Zero();
  SensorVector e = PaperAnglesDeg(0.3, -0.05, 0.2, -0.2, 0.1);
  SensorVectorT<Jet5> e_jet;
  for (int k = 0; k < kNumTerms; ++k) e_jet[k] = Jet5(e[k], k);
  const Vector3<Jet5> t_jet = TargetInEcef(s.Cast<Jet5>(), p.cast<Jet5>().eval(), SensorModelFrom(e_jet),
                                           lever.cast<Jet5>().eval());

  // Step h: truncation ~ range h^2 ~ 4e-11 m, rounding ~ 1e-9 m / h ~ 0.01 m/rad.
  constexpr double kStep = 1e-7, kTolerance_m_per_rad = 0.05;
  for (int k = 0; k < kNumTerms; ++k) {
    SensorVector plus = e, minus = e;
    plus[k] += kStep;
    minus[k] -= kStep;
    const Eigen::Vector3d numeric = (TargetInEcef(s, p, SensorModelFrom(plus), lever) -
                                     TargetInEcef(s, p, SensorModelFrom(minus), lever)) /
                                    (2 * kStep);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(t_jet[i].v[k], numeric[i], kTolerance_m_per_rad) << "d/d " << kTerms[k].key;
    }
  }
}

TEST(ModelJet, MixedDoubleGeometryAndJetErrorsGiveTheSameDerivatives) {
  const Sighting s = ObliqueSighting();
  const Eigen::Vector3d p = EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m});
  const Eigen::Vector3d lever(0.3, -0.2, 0.1);
  SensorVectorT<Jet5> e_jet;
  for (int k = 0; k < kNumTerms; ++k) e_jet[k] = Jet5(0.1 * kRad * (k - 2), k);
  const Vector3<Jet5> all_jet = TargetInEcef(s.Cast<Jet5>(), p.cast<Jet5>().eval(),
                                             SensorModelFrom(e_jet), lever.cast<Jet5>().eval());
  const Vector3<Jet5> mixed = TargetInEcef(GeometryOf(s, p), SensorModelFrom(e_jet), lever);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mixed[i].a, all_jet[i].a, 1e-12 * p.norm());
    for (int k = 0; k < kNumTerms; ++k) EXPECT_NEAR(mixed[i].v[k], all_jet[i].v[k], 1e-6);
  }
}

}  // namespace
}  // namespace eocal::geo
