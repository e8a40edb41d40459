// A target placed where an angle-only line of sight meets the terrain
// claims a covariance (terrain_uncertainty.h): the noise and the
// calibration projected onto the terrain, plus its height error. Checked by
// Monte Carlo against the spread it claims.
#include "eocal/calib/targets/terrain_uncertainty.h"
#include "eocal/calib/targets/locate.h"

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "eocal/calib/simulate/simulation.h"
#include "eocal/geo/units.h"
#include "synthetic.h"

namespace eocal::calib {
namespace {

using geo::kRadPerDeg;

// A plane through `origin`, rising `slope_east` and `slope_north` (m/m)
// east and north, raised by `offset_m`, known to `sigma_m`. Its "grid" is
// latitude and longitude themselves.
class PlaneTerrain final : public geo::Terrain {
 public:
  PlaneTerrain(const geo::Geodetic& origin, double slope_east, double slope_north, double offset_m, double sigma_m)
      : origin_(origin), frame_(origin), se_(slope_east), sn_(slope_north), offset_(offset_m), sigma_(sigma_m) {}
  class Reader final : public geo::TerrainReader {
   public:
    explicit Reader(const PlaneTerrain& t) : t_(t) {}
    Eigen::Vector2d GridOf(double lat_deg, double lon_deg) override { return {lat_deg, lon_deg}; }
    double HeightAt(const Eigen::Vector2d& g) override { return t_.HeightAt(g.x() * kRadPerDeg, g.y() * kRadPerDeg); }

   private:
    const PlaneTerrain& t_;
  };
  double HeightAt(double lat_rad, double lon_rad) const {
    const Eigen::Vector3d enu = frame_.EnuFromEcef(geo::EcefFromGeodetic({lat_rad, lon_rad, origin_.height_m}));
    return origin_.height_m + offset_ + se_ * enu.x() + sn_ * enu.y();
  }
  std::unique_ptr<geo::TerrainReader> NewReader() const override { return std::make_unique<Reader>(*this); }
  double min_height_m() const override { return origin_.height_m + offset_ - 5000; }
  double max_height_m() const override { return origin_.height_m + offset_ + 5000; }
  double cell_size_m() const override { return 10; }
  double height_sigma_m() const override { return sigma_; }

 private:
  geo::Geodetic origin_;
  geo::EnuFrame frame_;
  double se_, sn_, offset_, sigma_;
};

// Each trial: a random geometry and terrain slope; a true calibration drawn
// from the one claimed and its covariance, the terrain's true height drawn
// from its sigma, today's instrument noise on the sighting. The error of
// the target eocal places must be as large as its covariance says: mean
// Mahalanobis^2 3 (sampling sd sqrt(6 / N) = 0.055 at N = 2000) and the
// horizontal error inside CE90 in 90 % of trials (sd 0.0067). Three
// mixes, so that no part hides another: the noise alone (a centimetre of
// terrain error), with the calibration's covariance, and with a metre of
// terrain error.
struct TerrainCase {
  double dem_sigma_m;
  double calibration_sigma_deg;  // 0: no calibration covariance
};
class TerrainUncertaintyCoverage : public ::testing::TestWithParam<TerrainCase> {};

TEST_P(TerrainUncertaintyCoverage, CoversTheErrorOfTargetsOnSlopedTerrain) {
  const geo::Geodetic origin{45 * kRadPerDeg, 10 * kRadPerDeg, 300};
  const geo::SightingNoise noise = testing::ModernNoise();
  const ParameterLayout angles = ParameterLayout::PaperAngles();
  geo::SensorVector claimed = geo::SensorVector::Zero();
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(5, 5);
  const double calibration_sigma = GetParam().calibration_sigma_deg * kRadPerDeg;
  for (int k = 0; k < 5; ++k) {
    geo::At(claimed, angles.term(k)) = (0.1 + 0.05 * k) * kRadPerDeg;
    covariance(k, k) = calibration_sigma * calibration_sigma;
  }
  const TargetUncertainty uncertainty = calibration_sigma > 0 ? TargetUncertainty(claimed, noise, angles, covariance)
                                                              : TargetUncertainty(claimed, noise);
  const geo::Geolocator geolocator(claimed);
  const Eigen::MatrixXd calibration_spread = covariance.diagonal().cwiseSqrt().asDiagonal();
  const double kDemSigmaM = GetParam().dem_sigma_m;
  constexpr int kTrials = 2000;
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> normal;
  double mahalanobis = 0;
  int inside_ce90 = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double slope_east = 0.6 * u(rng) - 0.3, slope_north = 0.6 * u(rng) - 0.3, dz = kDemSigmaM * normal(rng);
    const PlaneTerrain truth_terrain(origin, slope_east, slope_north, dz, 0);
    const PlaneTerrain claimed_terrain(origin, slope_east, slope_north, 0, kDemSigmaM);
    const geo::EnuFrame frame(origin);
    const double e = 2000 * u(rng) - 1000, n = 2000 * u(rng) - 1000;
    const Eigen::Vector3d guess = frame.EcefFromEnu({e, n, 0});
    const geo::Geodetic g = geo::GeodeticFromEcef(guess);
    const Eigen::Vector3d target = geo::EcefFromGeodetic({g.lat_rad, g.lon_rad, truth_terrain.HeightAt(g.lat_rad, g.lon_rad)});
    const double bearing = 2 * M_PI * u(rng), distance = 2000 + 3000 * u(rng);
    // 1.5-3.5 km above the ground below it.
    const double pe = e + distance * std::sin(bearing), pn = n + distance * std::cos(bearing);
    geo::Sighting pose = testing::PoseAt(frame, pe, pn, slope_east * pe + slope_north * pn + 1500 + 2000 * u(rng),
                                         4 * u(rng) - 2, 4 * u(rng) - 2, 360 * u(rng));
    Eigen::VectorXd draw(5);
    for (int k = 0; k < 5; ++k) draw[k] = normal(rng);
    const geo::SensorVector truth = angles.Scatter(angles.Gather(claimed) + calibration_spread * draw, claimed);
    geo::Sighting s = SightingOf(pose, target, truth);
    AddNoise(noise, rng, s);
    const std::unique_ptr<geo::TerrainReader> reader = claimed_terrain.NewReader();
    const auto located = LocateOnTerrainWithUncertainty(uncertainty, s, geolocator, claimed_terrain, *reader,
                                                        geo::NoiseVector::Constant(NAN));
    ASSERT_TRUE(located) << "trial " << trial;
    const geo::EnuFrame at(located->target);
    const Eigen::Vector3d error = at.EnuFromEcef(target);
    const Eigen::Matrix3d c = located->covariance.total();
    mahalanobis += error.dot(c.ldlt().solve(error));
    if (error.head<2>().norm() <= ErrorFiguresOf(c).ce90_m) ++inside_ce90;
  }
  EXPECT_NEAR(mahalanobis / kTrials, 3, 4 * std::sqrt(6.0 / kTrials));
  EXPECT_NEAR(inside_ce90 / double(kTrials), 0.90, 0.03);
}

INSTANTIATE_TEST_SUITE_P(NoiseCalibrationAndTerrain, TerrainUncertaintyCoverage,
                         ::testing::Values(TerrainCase{0.01, 0}, TerrainCase{0.01, 0.01}, TerrainCase{1.0, 0.01}));

// locate with terrain: each target seen 6 times without a range from all
// around and twice with one, the terrain sloped and 1 m off in its height
// (the same error for every sighting of the target: they meet it at one
// point), a calibration with a covariance. The fused target's error must
// be as large as its covariance says: mean Mahalanobis^2 3 (sd of the mean
// of 1000: 0.077; band 4 sd) and CE90 coverage 0.90 +/- 0.03 (sd 0.0095).
// 1000 targets, each from 8 sightings of it (2 ranged, 6 placed on a
// sloped terrain whose height is a metre off), a calibration covariance;
// with `tau_s` > 0 the POS's errors are first-order Gauss-Markov with that
// correlation time over sightings `every_s` apart (the solve told so). The
// target's error against the covariance locate claims: mean Mahalanobis^2
// 3 (sampling sd sqrt(6 / N), band 4 sd) and CE90 coverage 0.90 +/- 0.03.
struct LocateOnTerrainStudy {
  double mean_mahalanobis2 = 0, inside_ce90 = 0;
};
LocateOnTerrainStudy StudyLocateOnTerrain(double every_s, double tau_s, std::uint64_t seed) {
  const geo::Geodetic origin{45 * kRadPerDeg, 10 * kRadPerDeg, 300};
  geo::SightingNoise noise = testing::ModernNoise();
  SightingCorrelation correlation;
  for (const geo::QuantityInfo& q : geo::kQuantities) {
    if (q.noisy && (q.group == geo::QuantityGroup::kPosPosition || q.group == geo::QuantityGroup::kPosAttitude)) {
      noise.correlation_time_s[geo::IndexOf(q.quantity)] = tau_s;
    }
  }
  correlation.correlation_time_s = noise.correlation_time_s;
  const ParameterLayout angles = ParameterLayout::PaperAngles();
  geo::SensorVector claimed = geo::SensorVector::Zero();
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(5, 5);
  for (int k = 0; k < 5; ++k) {
    geo::At(claimed, angles.term(k)) = (0.1 + 0.05 * k) * kRadPerDeg;
    covariance(k, k) = std::pow(0.005 * kRadPerDeg, 2);
  }
  const TargetUncertainty uncertainty(claimed, noise, angles, covariance);
  const geo::Geolocator geolocator(claimed);
  constexpr double kDemSigmaM = 1.0;
  constexpr int kTrials = 1000, kSightings = 8;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> normal;
  LocateOnTerrainStudy study;
  const geo::EnuFrame frame(origin);
  std::vector<double> times;
  for (int k = 0; k < kSightings; ++k) times.push_back(k * every_s);
  for (int trial = 0; trial < kTrials; ++trial) {
    const double slope_east = 0.4 * u(rng) - 0.2, slope_north = 0.4 * u(rng) - 0.2, dz = kDemSigmaM * normal(rng);
    const PlaneTerrain truth_terrain(origin, slope_east, slope_north, dz, 0);
    const PlaneTerrain claimed_terrain(origin, slope_east, slope_north, 0, kDemSigmaM);
    const std::unique_ptr<geo::TerrainReader> reader = claimed_terrain.NewReader();
    const double e = 1000 * u(rng) - 500, n = 1000 * u(rng) - 500;
    const geo::Geodetic g = geo::GeodeticFromEcef(frame.EcefFromEnu({e, n, 0}));
    const Eigen::Vector3d target = geo::EcefFromGeodetic({g.lat_rad, g.lon_rad, truth_terrain.HeightAt(g.lat_rad, g.lon_rad)});
    Eigen::VectorXd draw(5);
    for (int k = 0; k < 5; ++k) draw[k] = normal(rng);
    const geo::SensorVector truth =
        angles.Scatter(angles.Gather(claimed) + covariance.diagonal().cwiseSqrt().cwiseProduct(draw), claimed);
    const std::vector<geo::NoiseVector> correlated =
        tau_s > 0 ? DrawCorrelatedErrors(times, noise, rng) : std::vector<geo::NoiseVector>();
    std::vector<geo::Sighting> sightings;
    std::vector<std::optional<TerrainSighting>> placed;
    // Without a time (white errors) the sightings are from all around;
    // with one, from an orbit flown at 60 m/s: at 10 Hz they are nearly one
    // geometry, so their shared POS error does not average out.
    const double orbit_bearing = 2 * M_PI * u(rng), orbit_distance = 2500 + 2500 * u(rng), orbit_up = 2000 + 1500 * u(rng);
    for (int k = 0; k < kSightings; ++k) {
      const bool orbit = every_s > 0;
      const double distance = orbit ? orbit_distance : 2500 + 2500 * u(rng);
      const double bearing = orbit ? orbit_bearing + 60 * times[k] / distance : 2 * M_PI * (k + u(rng)) / kSightings;
      const double pe = e + distance * std::sin(bearing), pn = n + distance * std::cos(bearing);
      const double up = orbit ? orbit_up : 2000 + 1500 * u(rng);
      const geo::Sighting pose = testing::PoseAt(frame, pe, pn, slope_east * pe + slope_north * pn + up,
                                                 4 * u(rng) - 2, 4 * u(rng) - 2, 360 * u(rng));
      geo::Sighting s = SightingOf(pose, target, truth);
      AddNoise(noise.WhitePart(), rng, s);
      if (!correlated.empty()) {
        for (int q = 0; q < geo::kNumNoisy; ++q) s[geo::kQuantities[q].quantity] += correlated[k][q];
      }
      if (k < 2) {  // ranged
        sightings.push_back(s);
        placed.emplace_back();
        continue;
      }
      const std::optional<TerrainSighting> on = PlaceOnTerrain(uncertainty, s, geolocator, claimed_terrain, *reader);
      EXPECT_TRUE(on) << "trial " << trial;
      if (!on) return study;
      sightings.push_back(on->at_crossing);
      placed.push_back(on);
    }
    correlation.time_s = tau_s > 0 ? times : std::vector<double>();
    const std::vector<LocatedTarget> located = LocateTargets(sightings, std::vector<int>(sightings.size(), 0), 1,
                                                             geolocator, uncertainty, 1, correlation, placed);
    const geo::EnuFrame at(located[0].position);
    const Eigen::Vector3d error = at.EnuFromEcef(target);
    const Eigen::Matrix3d c = located[0].covariance();
    study.mean_mahalanobis2 += error.dot(c.ldlt().solve(error)) / kTrials;
    if (error.head<2>().norm() <= ErrorFiguresOf(c).ce90_m) study.inside_ce90 += 1.0 / kTrials;
  }
  return study;
}

void ExpectHonest(const LocateOnTerrainStudy& study) {
  std::printf("mean Mahalanobis^2 %.3f, CE90 coverage %.3f\n", study.mean_mahalanobis2, study.inside_ce90);
  EXPECT_NEAR(study.mean_mahalanobis2, 3, 4 * std::sqrt(6.0 / 1000));
  EXPECT_NEAR(study.inside_ce90, 0.90, 0.03);
}

TEST(TerrainUncertainty, ATargetLocatedFromSightingsOnTheTerrainClaimsItsSpread) {
  ExpectHonest(StudyLocateOnTerrain(0, 0, 1402));
}

// The POS's errors correlated in time, sightings from an orbit: at 10 Hz
// the eight share nearly all of theirs, at 0.1 Hz (10 s apart, tau 100 s)
// most.
TEST(TerrainUncertainty, WithThePosCorrelatedInTimeATargetOnTheTerrainClaimsItsSpreadAtTenHertz) {
  ExpectHonest(StudyLocateOnTerrain(0.1, 100, 1403));
}

TEST(TerrainUncertainty, WithThePosCorrelatedInTimeATargetOnTheTerrainClaimsItsSpreadAtATenthOfAHertz) {
  ExpectHonest(StudyLocateOnTerrain(10, 100, 1404));
}

TEST(TerrainUncertainty, TheProjectionRemovesTheLineAndStretchesByTheGrazingAngle) {
  // A line 30 deg below the horizontal onto level ground: an error across
  // the line in the vertical plane lands 1 / sin(30 deg) = 2x longer on the
  // ground; one along the line vanishes; a metre of terrain height moves
  // the target 1 / tan(30 deg) along the ground.
  const double a = 30 * kRadPerDeg;
  const Eigen::Vector3d d(0, std::cos(a), -std::sin(a));
  const TerrainProjection p = ProjectionOntoTerrain(d, Eigen::Vector3d::UnitZ());
  EXPECT_LT((p.line_onto_plane * d).norm(), 1e-12);
  const Eigen::Vector3d across(0, std::sin(a), std::cos(a));
  EXPECT_NEAR((p.line_onto_plane * across).norm(), 1 / std::sin(a), 1e-12);
  EXPECT_NEAR((p.line_onto_plane * across).z(), 0, 1e-12);
  EXPECT_NEAR(std::hypot(p.height_effect.x(), p.height_effect.y()), 1 / std::tan(a), 1e-12);
  EXPECT_NEAR(p.height_effect.z(), 1, 1e-12);
}

}  // namespace
}  // namespace eocal::calib
