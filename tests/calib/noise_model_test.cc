#include "eocal/calib/noise_model.h"

#include <gtest/gtest.h>

#include <random>

#include "calib/synthetic.h"
#include "eocal/geo/geolocator.h"

namespace eocal::calib {
namespace {

TEST(TargetCovarianceInEnu, MatchesTheSpreadOfNoisySightings) {
  // Propagated to first order vs. 20000 noisy geo-locations of one sighting.
  const ControlPoint cp = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(cp.position);
  const geo::SensorVector truth = testing::PaperTable1Errors();
  const geo::Sighting s = SightingOf(testing::PoseAt(frame, 2500, -1500, 3000, 3, 1, 75),
                                     frame.origin_in_ecef_m(), truth);
  const geo::SightingNoise noise;
  const Eigen::Matrix3d predicted =
      TargetCovarianceInEnu(s, frame, truth, noise);
  const geo::Geolocator geolocator(truth);
  std::mt19937_64 rng(9);
  constexpr int kDraws = 20000;
  Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
  for (int i = 0; i < kDraws; ++i) {
    geo::Sighting noisy = s;
    AddNoise(noise, rng, noisy);
    const Eigen::Vector3d e = frame.EnuFromEcef(geolocator.LocateInEcef(noisy));
    sample += e * e.transpose() / kDraws;
  }
  // A sample variance from N draws has relative standard error sqrt(2/N) = 1 %.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sample(i, i), predicted(i, i), 0.05 * predicted(i, i)) << "axis " << i;
  }
}

}  // namespace
}  // namespace eocal::calib
