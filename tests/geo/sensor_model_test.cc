// The term catalogue is whole and each row's side rules are what the model
// does with the term.
#include "eocal/geo/sensor_model.h"

#include <gtest/gtest.h>

#include <ceres/jet.h>

#include "eocal/geo/model.h"
#include "eocal/geo/wgs84.h"

namespace eocal::geo {
namespace {

// A catalogue of three terms, whole, and broken in each way a hand-edited
// table breaks: CatalogueIsComplete is what makes kTerms' static_assert
// fail the build.
constexpr std::array<TermInfo, 3> kWhole{{
    {Term::kPosYaw, "a", "deg", 1, "x", "first", 1, true, 1, TermEffect::kPosMisalignment},
    {Term::kPosPitch, "b", "deg", 1, "y", "second", 1, true, 1, TermEffect::kPosMisalignment},
    {Term::kPosRoll, "c", "m", 1, "z", "third", 1, false, 1, TermEffect::kRange},
}};
constexpr std::array<TermInfo, 3> kRowLeftOut{{
    {Term::kPosYaw, "a", "deg", 1, "x", "first", 1, true, 1, TermEffect::kPosMisalignment},
    {Term::kPosPitch, "b", "deg", 1, "y", "second", 1, true, 1, TermEffect::kPosMisalignment},
}};
constexpr std::array<TermInfo, 3> kRowsSwapped{{
    {Term::kPosYaw, "a", "deg", 1, "x", "first", 1, true, 1, TermEffect::kPosMisalignment},
    {Term::kPosRoll, "c", "m", 1, "z", "third", 1, false, 1, TermEffect::kRange},
    {Term::kPosPitch, "b", "deg", 1, "y", "second", 1, true, 1, TermEffect::kPosMisalignment},
}};
constexpr std::array<TermInfo, 3> kKeyTwice{{
    {Term::kPosYaw, "a", "deg", 1, "x", "first", 1, true, 1, TermEffect::kPosMisalignment},
    {Term::kPosPitch, "a", "deg", 1, "y", "second", 1, true, 1, TermEffect::kPosMisalignment},
    {Term::kPosRoll, "c", "m", 1, "z", "third", 1, false, 1, TermEffect::kRange},
}};
static_assert(CatalogueIsComplete(kWhole));
static_assert(!CatalogueIsComplete(kRowLeftOut));
static_assert(!CatalogueIsComplete(kRowsSwapped));
static_assert(!CatalogueIsComplete(kKeyTwice));

TEST(TermCatalogue, HasOneRowPerTermInOrderAndTheCountComesFromTheEnumeration) {
  EXPECT_EQ(kNumTerms, static_cast<int>(Term::kCount));
  ASSERT_EQ(static_cast<int>(kTerms.size()), kNumTerms);
  for (int i = 0; i < kNumTerms; ++i) EXPECT_EQ(IndexOf(kTerms[i].term), i) << kTerms[i].key;
  EXPECT_TRUE(CatalogueIsComplete(kTerms));
  EXPECT_FALSE(CatalogueIsComplete(kRowLeftOut));
}

TEST(TermCatalogue, TheLeverArmTripleAndTheMotionRuleComeFromTheRows) {
  EXPECT_EQ(kLeverArmTerms, (std::array<Term, 3>{Term::kLeverArmX, Term::kLeverArmY, Term::kLeverArmZ}));
  for (const TermInfo& row : kTerms) {
    EXPECT_EQ(NeedsMotion(row.term), row.term == Term::kTimeOffset) << row.key;
    EXPECT_EQ(IsLeverArm(row.term), row.key.starts_with("lever_arm_")) << row.key;
  }
  TermSet free;
  EXPECT_EQ(WhyMotionIsNeeded(free, SensorVector::Zero()), "");
  SensorVector held = SensorVector::Zero();
  At(held, Term::kTimeOffset) = 0.05;
  EXPECT_EQ(WhyMotionIsNeeded(free, held), "time_offset_s is held at 0.05 s");
  EXPECT_EQ(WhyMotionIsNeeded(free, held, "the calibration's"), "the calibration's time_offset_s is 0.05 s");
  free[IndexOf(Term::kTimeOffset)] = true;
  EXPECT_EQ(WhyMotionIsNeeded(free, held), "time_offset_s is estimated");
}

// A sighting well away from every special case: a banked, climbing,
// turning aircraft looking forward and to the right.
SightingGeometry<double> GeneralGeometry() {
  Sighting s;
  s.lat_rad = 44.95 * kRadPerDeg, s.lon_rad = 124.58 * kRadPerDeg, s.height_m = 3000;
  s.roll_rad = 12 * kRadPerDeg, s.pitch_rad = 4 * kRadPerDeg, s.yaw_rad = 70 * kRadPerDeg;
  s.gimbal_azimuth_rad = 35 * kRadPerDeg, s.gimbal_pitch_rad = 50 * kRadPerDeg, s.range_m = 5000;
  s.vel_north_mps = 20, s.vel_east_mps = 55, s.vel_down_mps = -2;
  s.roll_rate_rps = 3 * kRadPerDeg, s.pitch_rate_rps = 1 * kRadPerDeg, s.yaw_rate_rps = 2 * kRadPerDeg;
  return GeometryOf(s, EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m}));
}

// Each term alone, active at ten of its characteristic sizes, moves the
// target, and its derivative there is not zero: a term whose row names the
// wrong effect (a gimbal term the chain does not take through the encoders,
// a latency that does not switch the chain's motion on) is silently
// ignored by the model, and fails here.
TEST(TermCatalogue, EveryTermMovesTheTargetTheWayItsRowSays) {
  const SightingGeometry<double> g = GeneralGeometry();
  const Eigen::Vector3d before = TargetInEcef(g, SensorModel());
  for (const TermInfo& row : kTerms) {
    SensorVector values = SensorVector::Zero();
    At(values, row.term) = 10 * row.typical;
    TermSet active;
    active[IndexOf(row.term)] = true;
    const double moved = (TargetInEcef(g, SensorModel(values, active)) - before).norm();
    EXPECT_GT(moved, 0.05) << row.key << " moves the target " << moved << " m";

    using Jet = ceres::Jet<double, 1>;
    SensorVectorT<Jet> jets = values.cast<Jet>();
    At(jets, row.term).v[0] = 1;
    const Vector3<Jet> target = TargetInEcef(g, SensorModelT<Jet>(jets, active));
    const Eigen::Vector3d derivative(target[0].v[0], target[1].v[0], target[2].v[0]);
    EXPECT_GT(derivative.norm() * row.typical, 0.005) << row.key;
  }
}

}  // namespace
}  // namespace eocal::geo
