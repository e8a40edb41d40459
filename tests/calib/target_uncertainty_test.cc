// Per-target uncertainty: a sighting geo-located with a calibration is off
// by its own noise and by the calibration's error, common to every sighting
// it corrects. Over flights whose calibration error is drawn from its
// covariance, 90 % of the targets fall within CE90 and within LE90.
#include "eocal/calib/targets/target_uncertainty.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>
#include <vector>

#include "calib/synthetic.h"
#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/targets/locate.h"
#include "eocal/calib/simulate/simulation.h"
#include "eocal/geo/geolocator.h"

namespace eocal::calib {
namespace {

// A calibration of nine terms (the five angles, range bias, latency, lever
// arm x and z) from a short flight with the paper's Table 1 noise, used on
// sightings at today's noise: its covariance is then a good part of a
// target's error (at today's noise on both, a few percent).
struct Calibration {
  ParameterLayout layout;
  Eigen::MatrixXd covariance;
  geo::SensorVector truth;
};

const Calibration& ShortFlightCalibration() {
  static const Calibration* c = [] {
    const Target point = testing::PaperSimulationPoint();
    geo::SensorVector truth = testing::EveryTermTruth();
    for (const geo::Term t : {geo::Term::kGimbalPitchIndex, geo::Term::kGimbalCollimation,
                              geo::Term::kGimbalAxisTilt, geo::Term::kRangeScale, geo::Term::kLeverArmY}) {
      geo::At(truth, t) = 0;
    }
    const CalibrationProblem problem = testing::MakeProblem(
        point, testing::EveryTermPoses(geo::EnuFrame(point.position), 3, 6), truth, geo::SightingNoise(), 17);
    CalibrateOptions options;
    options.check_model = false;
    options.sensor.free = ParameterLayout({geo::Term::kPosYaw, geo::Term::kPosPitch, geo::Term::kPosRoll,
                                           geo::Term::kGimbalAzimuth, geo::Term::kGimbalPitch, geo::Term::kRangeBias,
                                           geo::Term::kTimeOffset, geo::Term::kLeverArmX, geo::Term::kLeverArmZ});
    const CalibrationResult r = Calibrate(problem, options);
    return new Calibration{r.nonlinear->layout, r.nonlinear->covariance, truth};
  }();
  return *c;
}

TEST(TargetUncertainty, NinetyPercentOfTargetsFallWithinCe90AndLe90WhenTheCalibrationErrorIsDrawnFromItsCovariance) {
  // 3000 flights, each with a calibration error drawn from the covariance
  // and five sightings of a new target 2-6 km away with fresh noise: 15,000
  // targets, the five of a flight sharing its calibration error. The
  // binomial standard error of the fraction is at most sqrt(0.09 / 3000) =
  // 0.55 % (if the five moved as one), so +/- 2 % is 3.6 of them.
  const Calibration& c = ShortFlightCalibration();
  const Eigen::MatrixXd l = c.covariance.llt().matrixL();
  const geo::SightingNoise noise = testing::ModernNoise();
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u(-1, 1);
  constexpr int kFlights = 3000, kPerFlight = 5;
  int within_ce90 = 0, within_le90 = 0, within_noise_only_ce90 = 0;
  double calibration_share = 0;
  const Target origin = testing::PaperSimulationPoint();
  for (int f = 0; f < kFlights; ++f) {
    Eigen::VectorXd z(c.layout.size());
    for (int k = 0; k < z.size(); ++k) z[k] = n01(rng);
    const geo::SensorVector calibrated = c.layout.Scatter(c.layout.Gather(c.truth) + l * z, c.truth);
    const geo::Geolocator geolocator(calibrated);
    const TargetUncertainty uncertainty(calibrated, noise, c.layout, c.covariance);
    for (int k = 0; k < kPerFlight; ++k) {
      Target target = origin;
      target.position = geo::GeodeticFromEcef(geo::EnuFrame(origin.position).EcefFromEnu({5000 * u(rng), 5000 * u(rng), 0}));
      const geo::EnuFrame frame(target.position);
      const double heading = 180 * u(rng), distance = 2000 + 2000 * std::abs(u(rng));
      const geo::Sighting pose = testing::MovingPose(
          frame, distance * std::sin(heading * geo::kRadPerDeg), distance * std::cos(heading * geo::kRadPerDeg),
          2000 + 1500 * std::abs(u(rng)), 2 * u(rng), 1.5, heading + 90, 60, heading + 90, 0, 0);
      geo::Sighting s = SightingOf(pose, geo::EcefFromGeodetic(target.position), c.truth);
      AddNoise(noise, rng, s);
      const Eigen::Vector3d error = frame.EnuFromEcef(geolocator.LocateInEcef(s));
      const TargetUncertainty::Parts parts = uncertainty.CovarianceInEnu(s, frame);
      const TargetErrorFigures figures = ErrorFiguresOf(parts.total());
      within_ce90 += error.head<2>().norm() <= figures.ce90_m;
      within_le90 += std::abs(error.z()) <= figures.le90_m;
      within_noise_only_ce90 += error.head<2>().norm() <= ErrorFiguresOf(parts.noise).ce90_m;
      calibration_share += parts.calibration.trace() / parts.total().trace() / (kFlights * kPerFlight);
    }
  }
  const double n = kFlights * kPerFlight;
  EXPECT_NEAR(within_ce90 / n, 0.90, 0.02);
  EXPECT_NEAR(within_le90 / n, 0.90, 0.02);
  // The calibration's part matters here: without it the CE90 holds far less.
  EXPECT_GT(calibration_share, 0.2);
  EXPECT_LT(within_noise_only_ce90 / n, 0.85);
}

TEST(TargetUncertainty, TheTermsJacobianIsTheModelsDerivative) {
  // Against central differences of the geolocated target, term by term: the
  // short flight's nine terms (latency among them: the attitude recomputed
  // from the measurements) and the five angles alone (the sighting's
  // precomputed attitude).
  const Calibration& c = ShortFlightCalibration();
  const Target origin = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(origin.position);
  const geo::Sighting pose = testing::MovingPose(frame, 2500, -3000, 3000, 3, 1.5, 40, 70, 40, 0, 0);
  const ParameterLayout five = ParameterLayout::PaperAngles();
  const Eigen::MatrixXd five_covariance = five.TypicalSizes().cwiseAbs2().asDiagonal();
  const geo::SensorVector five_truth = geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);
  for (const auto& [layout, covariance, truth] :
       {std::tuple(c.layout, c.covariance, c.truth), std::tuple(five, five_covariance, five_truth)}) {
    const geo::Sighting s = SightingOf(pose, frame.origin_in_ecef_m(), truth);
    const TargetUncertainty uncertainty(truth, testing::ModernNoise(), layout, covariance);
    const Eigen::MatrixXd j = uncertainty.TermsJacobianInEnu(s, frame);
    ASSERT_EQ(j.cols(), layout.size());
    for (int i = 0; i < layout.size(); ++i) {
      // A step of a hundredth of the term's size: rounding in the 6e6 m ECEF
      // coordinates (1e-9 m) over 2h, and the truncation (h^2), are ~1e-8 of
      // the derivative.
      const double h = 1e-2 * geo::InfoOf(layout.term(i)).typical;
      geo::SensorVector plus = truth, minus = truth;
      geo::At(plus, layout.term(i)) += h;
      geo::At(minus, layout.term(i)) -= h;
      const Eigen::Vector3d d = (frame.EnuFromEcef(geo::Geolocator(plus).LocateInEcef(s)) -
                                 frame.EnuFromEcef(geo::Geolocator(minus).LocateInEcef(s))) / (2 * h);
      EXPECT_LT((j.col(i) - d).norm(), 1e-6 * d.norm() + 1e-9) << geo::KeyOf(layout.term(i));
    }
    // The one-pass covariance is the estimator's noise propagation plus
    // A C A^T with this Jacobian.
    const TargetUncertainty::Parts parts = uncertainty.CovarianceInEnu(s, frame);
    const Eigen::Matrix3d noise = TargetCovarianceInEnu(s, frame, truth, testing::ModernNoise());
    EXPECT_LT((parts.noise - noise).norm(), 1e-12 * noise.norm());
    const Eigen::Matrix3d calibration = j * covariance * j.transpose();
    EXPECT_LT((parts.calibration - calibration).norm(), 1e-12 * calibration.norm());
  }
}

TEST(TargetUncertainty, TheMeasurementsJacobianIsTheModelsDerivativeOnEveryBranchOfTheChain) {
  // Against central differences of the geo-located target, measurement by
  // measurement, the platform moving and turning, on both branches of the
  // chain: every term of the catalogue non-zero (latency, axis errors and
  // lever arm: the attitude and the line of sight recomputed from the
  // measurements) and the five angles with a range bias only (the
  // sighting's precomputed attitude and line of sight). Steps: 1e-7 rad of
  // latitude and longitude (0.6 m), 0.01 m of height and range, 1e-6 rad of
  // attitude and gimbal angle; the truncation (h^2 times a third
  // derivative of at most range * 1) is below 1e-9 of each derivative,
  // rounding in the 6e6 m ECEF coordinates (1e-9 m over 2h) below 1e-7 of it.
  const Target origin = testing::PaperSimulationPoint();
  const geo::EnuFrame frame(origin.position);
  geo::SensorVector five_angles = geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);
  geo::At(five_angles, geo::Term::kRangeBias) = 1.5;
  const geo::SightingNoise noise = testing::ModernNoise();
  const geo::NoiseVector sigma = noise.sigma;
  const Eigen::Matrix<double, 9, 1> step = (Eigen::Matrix<double, 9, 1>() << 1e-7, 1e-7, 1e-2, 1e-6, 1e-6, 1e-6,
                                            1e-6, 1e-6, 1e-2).finished();
  for (const geo::SensorVector& truth : {testing::EveryTermTruth(), five_angles}) {
    const geo::Sighting pose = testing::MovingPose(frame, -3200, 2100, 2800, 4, 1.5, 130, 70, 125, 2, 3);
    const geo::Sighting s = SightingOf(pose, frame.origin_in_ecef_m(), truth);
    const geo::Geolocator geolocator(truth);
    // With no calibration covariance and with one of every term: the
    // measurements' part is the same chain.
    const Eigen::MatrixXd covariance = ParameterLayout::AllTerms().TypicalSizes().cwiseAbs2().asDiagonal();
    for (const TargetUncertainty& uncertainty :
         {TargetUncertainty(truth, noise), TargetUncertainty(truth, noise, ParameterLayout::AllTerms(), covariance)}) {
      const TargetUncertainty::Jacobians j = uncertainty.JacobiansInEnu(s, frame);
      for (int i = 0; i < 9; ++i) {
        auto moved = [&](double by) {
          geo::Sighting m = s;
          double* const fields[9] = {&m.lat_rad, &m.lon_rad, &m.height_m, &m.roll_rad, &m.pitch_rad,
                                     &m.yaw_rad, &m.gimbal_azimuth_rad, &m.gimbal_pitch_rad, &m.range_m};
          *fields[i] += by;
          return frame.EnuFromEcef(geolocator.LocateInEcef(m));
        };
        const Eigen::Vector3d d = (moved(step[i]) - moved(-step[i])) / (2 * step[i]);
        EXPECT_LT((j.noise_scaled.col(i) / sigma[i] - d).norm(), 1e-6 * d.norm() + 1e-9)
            << "measurement " << i << (uncertainty.has_calibration_covariance() ? ", with" : ", without")
            << " a covariance, latency " << geo::At(truth, geo::Term::kTimeOffset);
      }
    }
  }
}

TEST(TargetUncertainty, LocatingWithTheUncertaintyPlacesTheTargetToTheBitAsTheGeolocatorDoes) {
  // The row of geolocate --uncertainty computes the sighting's geometry once
  // for the target and its covariance: the target must not move by a bit,
  // whatever terms are estimated (some at exactly zero) or applied.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const geo::EnuFrame frame(testing::PaperSimulationPoint().position);
  const Eigen::MatrixXd covariance = ParameterLayout::AllTerms().TypicalSizes().cwiseAbs2().asDiagonal();
  for (const geo::SensorVector& values : {testing::EveryTermTruth(), geo::SensorVector(geo::SensorVector::Zero())}) {
    const geo::Geolocator geolocator(values);
    const TargetUncertainty uncertainty(values, testing::ModernNoise(), ParameterLayout::AllTerms(), covariance);
    for (int k = 0; k < 2000; ++k) {
      const double heading = 180 * u(rng);
      const geo::Sighting pose = testing::MovingPose(frame, 4000 * u(rng), 4000 * u(rng), 2500 + 1000 * u(rng),
                                                     5 * u(rng), 2 * u(rng), heading, 60, heading, 2 * u(rng), u(rng));
      const geo::Sighting s = SightingOf(pose, frame.EcefFromEnu({500 * u(rng), 500 * u(rng), 0}), values);
      const TargetUncertainty::Located located = uncertainty.LocateWithUncertainty(s, geolocator);
      const Eigen::Vector3d target = geolocator.LocateInEcef(s);
      ASSERT_EQ(located.target_in_ecef_m, target) << "sighting " << k;
      const geo::Geodetic geodetic = geo::GeodeticFromEcef(target);
      ASSERT_EQ(located.target.lat_rad, geodetic.lat_rad);
      ASSERT_EQ(located.target.lon_rad, geodetic.lon_rad);
      ASSERT_EQ(located.target.height_m, geodetic.height_m);
      // Its covariance is the one in the frame at the target.
      const TargetUncertainty::Parts parts = uncertainty.CovarianceInEnu(s, geo::EnuFrame(geodetic));
      ASSERT_LT((located.covariance.total() - parts.total()).norm(), 1e-12 * parts.total().norm());
    }
  }
}

// n sightings of `target` from random poses 2-4 km away, 2-3.5 km up, with
// the terms `truth` and fresh noise; the target moving by `drift_m` east
// over them (0: stationary).
std::vector<geo::Sighting> SightingsOf(const geo::Geodetic& target, const geo::SensorVector& truth, int n,
                                       std::mt19937_64& rng, double drift_m = 0) {
  std::uniform_real_distribution<double> u(-1, 1);
  const geo::EnuFrame frame(target);
  std::vector<geo::Sighting> out;
  for (int k = 0; k < n; ++k) {
    const double heading = 180 * u(rng), distance = 2000 + 2000 * std::abs(u(rng));
    const geo::Sighting pose = testing::MovingPose(
        frame, distance * std::sin(heading * geo::kRadPerDeg), distance * std::cos(heading * geo::kRadPerDeg),
        2000 + 1500 * std::abs(u(rng)), 2 * u(rng), 1.5, heading + 90, 60, heading + 90, 0, 0);
    const Eigen::Vector3d at = frame.EcefFromEnu({drift_m * k / std::max(1, n - 1), 0, 0});
    geo::Sighting s = SightingOf(pose, at, truth);
    AddNoise(testing::ModernNoise(), rng, s);
    out.push_back(s);
  }
  return out;
}

TEST(LocateTargets, NinetyPercentOfTargetsLocatedFromFiftySightingsFallWithinTheirCe90AndLe90) {
  // 1000 flights, each with a calibration error drawn from the covariance
  // and one target sighted 50 times: the binomial standard error is 0.95 %,
  // and +/- 3 % is 3.2 of it. With the calibration's share left out (the
  // noise averaged over 50 sightings alone), far fewer would be.
  const Calibration& c = ShortFlightCalibration();
  const Eigen::MatrixXd l = c.covariance.llt().matrixL();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01;
  const geo::Geodetic target = testing::PaperSimulationPoint().position;
  int within_ce90 = 0, within_le90 = 0, within_noise_only = 0;
  constexpr int kFlights = 1000;
  for (int f = 0; f < kFlights; ++f) {
    Eigen::VectorXd z(c.layout.size());
    for (int k = 0; k < z.size(); ++k) z[k] = n01(rng);
    const geo::SensorVector calibrated = c.layout.Scatter(c.layout.Gather(c.truth) + l * z, c.truth);
    const std::vector<geo::Sighting> sightings = SightingsOf(target, c.truth, 50, rng);
    const std::vector<LocatedTarget> located =
        LocateTargets(sightings, std::vector<int>(50, 0), 1, geo::Geolocator(calibrated),
                      TargetUncertainty(calibrated, testing::ModernNoise(), c.layout, c.covariance));
    const LocatedTarget& t = located[0];
    ASSERT_EQ(t.sightings, 50u);
    const Eigen::Vector3d error = geo::EnuFrame(t.position).EnuFromEcef(geo::EcefFromGeodetic(target));
    const TargetErrorFigures figures = ErrorFiguresOf(t.covariance());
    within_ce90 += error.head<2>().norm() <= figures.ce90_m;
    within_le90 += std::abs(error.z()) <= figures.le90_m;
    within_noise_only += error.head<2>().norm() <= ErrorFiguresOf(t.noise_covariance).ce90_m;
  }
  EXPECT_NEAR(within_ce90 / static_cast<double>(kFlights), 0.90, 0.03);
  EXPECT_NEAR(within_le90 / static_cast<double>(kFlights), 0.90, 0.03);
  EXPECT_LT(within_noise_only / static_cast<double>(kFlights), 0.5);
}

TEST(LocateTargets, TheCalibrationsShareDoesNotShrinkWithTheNumberOfSightings) {
  // 200 sightings average the noise 20 times further down than 10 do; the
  // calibration's part stays (it changes only with the geometry drawn).
  const Calibration& c = ShortFlightCalibration();
  const TargetUncertainty uncertainty(c.truth, testing::ModernNoise(), c.layout, c.covariance);
  const geo::Geodetic target = testing::PaperSimulationPoint().position;
  std::mt19937_64 rng(12);
  const std::vector<geo::Sighting> few = SightingsOf(target, c.truth, 10, rng), many = SightingsOf(target, c.truth, 200, rng);
  const LocatedTarget a = LocateTargets(few, std::vector<int>(10, 0), 1, geo::Geolocator(c.truth), uncertainty)[0];
  const LocatedTarget b = LocateTargets(many, std::vector<int>(200, 0), 1, geo::Geolocator(c.truth), uncertainty)[0];
  EXPECT_NEAR(b.noise_covariance.trace() / a.noise_covariance.trace(), 10.0 / 200, 0.5 * 10.0 / 200);
  EXPECT_GT(b.calibration_covariance.trace(), 0.5 * a.calibration_covariance.trace());
  EXPECT_GT(b.calibration_covariance.trace(), 10 * b.noise_covariance.trace());  // 200 sightings: the calibration sets it
}

// The generalised least-squares path (the filter over the sightings in
// time) with nothing correlated is the weighted mean: the same position,
// covariances, calibration part and chi-square to rounding; each row's own
// sigmas, all twice the noise's, give four times the noise covariance and a
// quarter of the chi-square.
TEST(LocateTargets, TheFilterWithNothingCorrelatedIsTheWeightedMeanAndRowSigmasReplaceTheNoises) {
  const Calibration& c = ShortFlightCalibration();
  const geo::SightingNoise noise = testing::ModernNoise();
  const TargetUncertainty uncertainty(c.truth, noise, c.layout, c.covariance);
  std::mt19937_64 rng(31);
  std::vector<geo::Sighting> sightings = SightingsOf(testing::PaperSimulationPoint().position, c.truth, 40, rng);
  for (geo::Sighting& s : sightings) AddNoise(noise, rng, s);
  const geo::Geolocator geolocator(c.truth);
  const std::vector<int> one(40, 0);
  const LocatedTarget mean = LocateTargets(sightings, one, 1, geolocator, uncertainty)[0];
  SightingCorrelation same;
  same.row_sigma.assign(40, geo::NoiseVector::Constant(std::numeric_limits<double>::quiet_NaN()));
  const LocatedTarget filtered = LocateTargets(sightings, one, 1, geolocator, uncertainty, 1, same)[0];
  const geo::EnuFrame frame(mean.position);
  EXPECT_LT(frame.EnuFromEcef(geo::EcefFromGeodetic(filtered.position)).norm(), 1e-6);
  EXPECT_LT((filtered.noise_covariance - mean.noise_covariance).norm(), 1e-9 * mean.noise_covariance.norm());
  EXPECT_LT((filtered.calibration_covariance - mean.calibration_covariance).norm(),
            1e-9 * mean.calibration_covariance.norm());
  EXPECT_NEAR(filtered.chi2, mean.chi2, 1e-7 * mean.chi2);
  EXPECT_EQ(filtered.dof, mean.dof);
  SightingCorrelation doubled;
  doubled.row_sigma.assign(40, 2 * noise.sigma);
  const LocatedTarget worse = LocateTargets(sightings, one, 1, geolocator, uncertainty, 1, doubled)[0];
  EXPECT_NEAR(worse.noise_covariance.trace() / mean.noise_covariance.trace(), 4.0, 1e-6);
  EXPECT_NEAR(worse.chi2 / mean.chi2, 0.25, 1e-6);
}

TEST(LocateTargets, AMovingTargetFailsTheConsistencyTestAndAStationaryOneRarelyDoes) {
  // 300 stationary targets of 20 sightings: p < 0.001 in 0.1 % of them
  // (0.3 expected; more than 3 has probability 4e-4). One drifting 20 m
  // over its sightings (the noise is ~0.5 m) fails it.
  const Calibration& c = ShortFlightCalibration();
  const TargetUncertainty uncertainty(c.truth, testing::ModernNoise());
  const geo::Geolocator geolocator(c.truth);
  std::mt19937_64 rng(13);
  const geo::Geodetic target = testing::PaperSimulationPoint().position;
  std::vector<geo::Sighting> all;
  std::vector<int> target_of;
  for (int t = 0; t < 300; ++t) {
    for (const geo::Sighting& s : SightingsOf(target, c.truth, 20, rng)) all.push_back(s), target_of.push_back(t);
  }
  for (const geo::Sighting& s : SightingsOf(target, c.truth, 20, rng, 20.0)) all.push_back(s), target_of.push_back(300);
  const std::vector<LocatedTarget> located = LocateTargets(all, target_of, 301, geolocator, uncertainty, 2);
  int failing = 0;
  double mean_chi2_per_dof = 0;
  for (int t = 0; t < 300; ++t) {
    failing += located[t].p_value < 0.001;
    mean_chi2_per_dof += located[t].chi2 / located[t].dof / 300;
  }
  EXPECT_LE(failing, 3);
  EXPECT_NEAR(mean_chi2_per_dof, 1.0, 4 * std::sqrt(2.0 / (57 * 300)));
  EXPECT_LT(located[300].p_value, 1e-6);
  // Threads do not change the answer.
  const std::vector<LocatedTarget> one = LocateTargets(all, target_of, 301, geolocator, uncertainty, 1);
  EXPECT_EQ(one[17].chi2, located[17].chi2);
  EXPECT_EQ(one[17].position.lat_rad, located[17].position.lat_rad);
}

// The figures geolocate and locate print come from ErrorFiguresOf: its CE90
// is the elliptical one, not the circular 2.146 sqrt(trace / 2), which on an
// ellipse of axes 10 m and 2 m (a long-range oblique sighting) is 7 % short.
// Against the 90th percentile of 400,000 draws (its sampling error 0.1 %).
// Found by the mutation audit of issue 25: the tests' ellipses were too
// round to tell.
TEST(TargetUncertainty, TheCe90OfAnElongatedEllipseIsItsNinetiethPercentileNotTheCircularFormulas) {
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  const double c = std::cos(0.6), s = std::sin(0.6);
  Eigen::Matrix2d rotation;
  rotation << c, -s, s, c;
  covariance.topLeftCorner<2, 2>() = rotation * Eigen::Vector2d(100, 4).asDiagonal() * rotation.transpose();
  covariance(2, 2) = 9;
  const TargetErrorFigures f = ErrorFiguresOf(covariance);
  const Eigen::Matrix2d l = covariance.topLeftCorner<2, 2>().llt().matrixL();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  std::vector<double> radius(400000);
  for (double& r : radius) r = (l * Eigen::Vector2d(n01(rng), n01(rng))).norm();
  std::nth_element(radius.begin(), radius.begin() + radius.size() * 9 / 10, radius.end());
  const double percentile = radius[radius.size() * 9 / 10];
  EXPECT_NEAR(f.ce90_m, percentile, 0.005 * percentile);
  EXPECT_GT(std::abs(2.146 * std::sqrt(104 / 2.0) - percentile), 0.05 * percentile) << "too round to tell";
  EXPECT_NEAR(f.le90_m, 1.6449 * 3, 1e-3);
}

// Two sightings a target: the consistency chi-square has 3 (n - 1) = 3
// degrees of freedom, not 3 n - 1 = 5; over 1000 stationary targets its
// mean per degree of freedom is 1 +/- 0.026 (0.6 with 5) and the p-values
// are uniform, mean 0.5 +/- 0.009. Found by the mutation audit of issue 25:
// at 20 sightings a target the two differ by less than the test's band.
TEST(LocateTargets, WithTwoSightingsATargetTheConsistencyTestHasThreeDegreesOfFreedom) {
  const Calibration& c = ShortFlightCalibration();
  const geo::SightingNoise noise = testing::ModernNoise();
  const TargetUncertainty uncertainty(c.truth, noise);
  const geo::Geolocator geolocator(c.truth);
  std::mt19937_64 rng(29);
  const geo::Geodetic target = testing::PaperSimulationPoint().position;
  constexpr int kTargets = 1000;
  std::vector<geo::Sighting> all;
  std::vector<int> target_of;
  for (int t = 0; t < kTargets; ++t) {
    for (const geo::Sighting& s : SightingsOf(target, c.truth, 2, rng)) {  // noisy
      all.push_back(s);
      target_of.push_back(t);
    }
  }
  const std::vector<LocatedTarget> located = LocateTargets(all, target_of, kTargets, geolocator, uncertainty, 2);
  double chi2_per_dof = 0, p = 0;
  for (const LocatedTarget& t : located) {
    ASSERT_EQ(t.dof, 3);
    chi2_per_dof += t.chi2 / t.dof / kTargets;
    p += t.p_value / kTargets;
  }
  EXPECT_NEAR(chi2_per_dof, 1.0, 4 * std::sqrt(2.0 / (3 * kTargets)));
  EXPECT_NEAR(p, 0.5, 4 * std::sqrt(1.0 / 12 / kTargets));
}

}  // namespace
}  // namespace eocal::calib
