// The measured-quantity catalogue is whole, and a Sighting's fields are its
// rows, in order.
#include "eocal/geo/measured_quantity.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "eocal/geo/sighting.h"
#include "eocal/geo/sighting_noise.h"

namespace eocal::geo {
namespace {

constexpr Accepted kAny{};
constexpr std::array<QuantityInfo, 3> kWhole{{
    {Quantity::kLat, "a", "deg", kRadPerDeg, kDegPerRad, QuantityGroup::kPosPosition, true, 1, kAny},
    {Quantity::kLon, "b", "m", 1, 1, QuantityGroup::kLaser, true, 2, kAny},
    {Quantity::kHeight, "c", "m/s", 1, 1, QuantityGroup::kMotion, false, 0, kAny},
}};
constexpr std::array<QuantityInfo, 3> kRowLeftOut{{
    {Quantity::kLat, "a", "deg", kRadPerDeg, kDegPerRad, QuantityGroup::kPosPosition, true, 1, kAny},
    {Quantity::kLon, "b", "m", 1, 1, QuantityGroup::kLaser, true, 2, kAny},
}};
constexpr std::array<QuantityInfo, 3> kNoisyAfterExact{{
    {Quantity::kLat, "a", "deg", kRadPerDeg, kDegPerRad, QuantityGroup::kPosPosition, true, 1, kAny},
    {Quantity::kLon, "b", "m/s", 1, 1, QuantityGroup::kMotion, false, 0, kAny},
    {Quantity::kHeight, "c", "m", 1, 1, QuantityGroup::kLaser, true, 2, kAny},
}};
constexpr std::array<QuantityInfo, 3> kScalesDisagree{{
    {Quantity::kLat, "a", "deg", kRadPerDeg, 1, QuantityGroup::kPosPosition, true, 1, kAny},
    {Quantity::kLon, "b", "m", 1, 1, QuantityGroup::kLaser, true, 2, kAny},
    {Quantity::kHeight, "c", "m/s", 1, 1, QuantityGroup::kMotion, false, 0, kAny},
}};
static_assert(QuantityCatalogueIsComplete(kWhole));
static_assert(!QuantityCatalogueIsComplete(kRowLeftOut));
static_assert(!QuantityCatalogueIsComplete(kNoisyAfterExact));
static_assert(!QuantityCatalogueIsComplete(kScalesDisagree));

TEST(QuantityCatalogue, HasOneRowPerQuantityTheNoisyOnesFirstAndTheMotionGroupLast) {
  EXPECT_TRUE(QuantityCatalogueIsComplete(kQuantities));
  EXPECT_EQ(kNumNoisy, 9);
  EXPECT_EQ(kNumMotion, 6);
  std::set<std::string> columns;
  for (int i = 0; i < kNumQuantities; ++i) {
    EXPECT_EQ(IndexOf(kQuantities[i].quantity), i);
    EXPECT_EQ(kQuantities[i].noisy, i < kNumNoisy);
    EXPECT_EQ(kQuantities[i].group == QuantityGroup::kMotion, i >= kFirstMotion);
    columns.insert(std::string(kQuantities[i].column));
  }
  EXPECT_EQ(static_cast<int>(columns.size()), kNumQuantities);
}

// Sighting[q] is the field named for q: the table of fields and the
// catalogue agree (a swapped pair of fields would read roll as pitch).
TEST(QuantityCatalogue, EachQuantityIsTheSightingFieldOfItsName) {
  Sighting s;
  for (int i = 0; i < kNumQuantities; ++i) s[kQuantities[i].quantity] = i + 1;
  const double named[kNumQuantities] = {s.lat_rad,          s.lon_rad,          s.height_m,       s.roll_rad,
                                        s.pitch_rad,        s.yaw_rad,          s.gimbal_azimuth_rad,
                                        s.gimbal_pitch_rad, s.range_m,          s.vel_north_mps,
                                        s.vel_east_mps,     s.vel_down_mps,     s.roll_rate_rps,
                                        s.pitch_rate_rps,   s.yaw_rate_rps};
  for (int i = 0; i < kNumQuantities; ++i) EXPECT_EQ(named[i], i + 1) << kQuantities[i].column;
}

TEST(QuantityCatalogue, TheDefaultNoiseIsThePapersTableOne) {
  const SightingNoise noise;
  EXPECT_DOUBLE_EQ(noise[Quantity::kLat], 0.0001 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(noise[Quantity::kLon], 0.00012 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(noise[Quantity::kHeight], 10);
  EXPECT_DOUBLE_EQ(noise[Quantity::kYaw], 0.05 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(noise[Quantity::kGimbalPitch], 0.027 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(noise[Quantity::kRange], 5);
}

}  // namespace
}  // namespace eocal::geo
