#include "eocal/calib/checks/validation.h"

#include <gtest/gtest.h>

#include "calib/synthetic.h"

namespace eocal::calib {
namespace {

TEST(Validate, StatisticsOfKnownOffsetsAreTheTablesDefinitions) {
  // Two noise-free sightings whose targets land 3 m east and 5 m west of
  // the point (the point moved instead): mean error (-1, 0, 0), 3-D RMS
  // sqrt((9 + 25) / 2), population sigma of the longitude 4 m in degrees.
  const Target cp = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(cp.position);
  CalibrationProblem p;
  for (const double east : {-3.0, 5.0}) {
    Target moved = cp;
    moved.position = geo::GeodeticFromEcef(frame.EcefFromEnu({east, 0, 0}));
    p.targets.push_back(moved);
  }
  geo::SightingNoise none;
  none.sigma.setZero();
  for (int i = 0; i < 2; ++i) {
    Observation o;
    o.sighting = SightingOf(testing::PoseAt(frame, 2000, 1000 * i, 3000, 0, 0, 0),
                            frame.origin_in_ecef_m(), geo::SensorVector::Zero());
    o.target = i;
    p.observations.push_back(o);
  }
  const ValidationStatistics s = Validate(p, {0, 1}, geo::SensorVector::Zero());
  EXPECT_EQ(s.n, 2u);
  EXPECT_NEAR(s.rms_m, std::sqrt(17.0), 1e-6);
  EXPECT_NEAR(s.mean_m, 1.0, 1e-6);
  const double metres_per_lon_deg = 111319.49 * std::cos(cp.position.lat_rad);
  EXPECT_NEAR(s.sigma.lon_deg * metres_per_lon_deg, 4.0, 0.01);
  EXPECT_NEAR(s.mean.lon_deg * metres_per_lon_deg, -1.0, 0.01);
  EXPECT_NEAR(s.sigma.lat_deg, 0.0, 1e-10);
  EXPECT_NEAR(s.mean.alt_m, 0.0, 1e-3);
}

}  // namespace
}  // namespace eocal::calib
