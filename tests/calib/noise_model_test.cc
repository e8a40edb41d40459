#include "eocal/calib/residuals/noise_model.h"

#include <gtest/gtest.h>

#include <random>

#include "calib/synthetic.h"
#include "eocal/geo/geolocator.h"

namespace eocal::calib {
namespace {

// The second moment about the point (ENU, m^2) of `draws` noisy
// geo-locations of sighting `s` of the point at `frame`'s origin.
Eigen::Matrix3d SampleCovariance(const geo::Sighting& s, const geo::EnuFrame& frame, const geo::SensorVector& truth,
                                 const geo::SightingNoise& noise, std::uint64_t seed, int draws) {
  const geo::Geolocator geolocator(truth);
  std::mt19937_64 rng(seed);
  Eigen::Matrix3d sample = Eigen::Matrix3d::Zero();
  for (int i = 0; i < draws; ++i) {
    geo::Sighting noisy = s;
    AddNoise(noise, rng, noisy);
    const Eigen::Vector3d e = frame.EnuFromEcef(geolocator.LocateInEcef(noisy));
    sample += e * e.transpose() / draws;
  }
  return sample;
}

TEST(TargetCovarianceInEnu, MatchesTheSpreadOfNoisySightings) {
  // Propagated to first order vs. 20000 noisy geo-locations of one sighting.
  const Target cp = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(cp.position);
  const geo::SensorVector truth = testing::PaperTable1Errors();
  const geo::Sighting s = SightingOf(testing::PoseAt(frame, 2500, -1500, 3000, 3, 1, 75),
                                     frame.origin_in_ecef_m(), truth);
  const geo::SightingNoise noise;
  const Eigen::Matrix3d predicted =
      TargetCovarianceInEnu(s, frame, truth, noise);
  const Eigen::Matrix3d sample = SampleCovariance(s, frame, truth, noise, 9, 20000);
  // A sample variance from N draws has relative standard error sqrt(2/N) = 1 %.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sample(i, i), predicted(i, i), 0.05 * predicted(i, i)) << "axis " << i;
  }
}

TEST(TargetCovarianceInEnu, EveryElementMatchesTheSpreadWhereNorthAndEastDiffer) {
  // The paper's point is at 33.98 deg, where Table 1's 0.0001 deg of
  // latitude and 0.00012 deg of longitude are nearly the same metres, so
  // the diagonal cannot tell north from east there. At 60 deg N with a POS
  // of 0.0001 deg latitude (11.1 m) and 0.0003 deg longitude (16.7 m), a
  // banked, yawed pose (so the angles' errors fill the off-diagonal too),
  // every element of the propagated 3 x 3 covariance is held to the sample
  // covariance of 40000 draws within 4 of its standard errors,
  // sqrt((S_ii S_jj + S_ij^2) / N).
  const Target cp{"P", {60 * geo::kRadPerDeg, 10 * geo::kRadPerDeg, 200}, 0.0};
  const geo::EnuFrame frame(cp.position);
  const geo::SensorVector truth = testing::PaperTable1Errors();
  const geo::Sighting s = SightingOf(testing::PoseAt(frame, 3000, -1000, 3000, 20, 2, 40),
                                     frame.origin_in_ecef_m(), truth);
  geo::SightingNoise noise;
  noise[geo::Quantity::kLat] = 0.0001 * geo::kRadPerDeg;
  noise[geo::Quantity::kLon] = 0.0003 * geo::kRadPerDeg;
  const Eigen::Matrix3d predicted = TargetCovarianceInEnu(s, frame, truth, noise);
  ASSERT_GT(std::abs(predicted(0, 0) - predicted(1, 1)), 0.2 * predicted(1, 1)) << "east and north must differ";
  constexpr int kDraws = 40000;
  const Eigen::Matrix3d sample = SampleCovariance(s, frame, truth, noise, 19, kDraws);
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      const double standard_error =
          std::sqrt((predicted(i, i) * predicted(j, j) + predicted(i, j) * predicted(i, j)) / kDraws);
      EXPECT_NEAR(sample(i, j), predicted(i, j), 4 * standard_error) << "element " << i << "," << j;
    }
  }
}

}  // namespace
}  // namespace eocal::calib
