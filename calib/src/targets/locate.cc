#include "eocal/calib/targets/locate.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <thread>

#include "eocal/calib/checks/chi_square.h"
#include "eocal/geo/geolocator.h"

namespace eocal::calib {
namespace {

// One target from its sightings `indices` (in file order). Each sighting's
// geo-located point p_i, in the east-north-up frame F at the first one's
// (a Cartesian frame: the weighted mean in it is exact), has the noise
// covariance S_i and the Jacobian J_i with respect to the calibration's
// terms. Then with W_i = S_i^-1 and H = sum W_i:
//   x = H^-1 sum W_i p_i,   noise covariance H^-1,
//   calibration covariance A C A^T, A = H^-1 sum W_i J_i,
//   chi2 = sum (p_i - x)^T W_i (p_i - x).
LocatedTarget Locate(const std::vector<geo::Sighting>& sightings, const std::vector<std::size_t>& indices,
                     const geo::Geolocator& geolocator, const TargetUncertainty& uncertainty) {
  LocatedTarget t;
  t.sightings = indices.size();
  const geo::EnuFrame frame(geo::GeodeticFromEcef(geolocator.LocateInEcef(sightings[indices.front()])));
  const bool with_calibration = uncertainty.has_calibration_covariance();
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  TargetUncertainty::TermsJacobian wj(3, 0);
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Matrix3d> weights;
  points.reserve(indices.size());
  weights.reserve(indices.size());
  for (const std::size_t i : indices) {
    const geo::Sighting& s = sightings[i];
    const Eigen::Vector3d p = frame.EnuFromEcef(geolocator.LocateInEcef(s));
    const TargetUncertainty::Jacobians j = uncertainty.JacobiansInEnu(s, frame);
    const Eigen::Matrix3d noise = j.noise_scaled * j.noise_scaled.transpose();
    const Eigen::Matrix3d w = noise.llt().solve(Eigen::Matrix3d::Identity());
    h += w;
    b += w * p;
    if (with_calibration) {
      if (wj.cols() == 0) wj = TargetUncertainty::TermsJacobian::Zero(3, j.terms.cols());
      wj += w * j.terms;
    }
    points.push_back(p);
    weights.push_back(w);
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(h);
  const Eigen::Vector3d x = llt.solve(b);
  for (std::size_t k = 0; k < points.size(); ++k) t.chi2 += (points[k] - x).dot(weights[k] * (points[k] - x));
  t.dof = 3 * (static_cast<int>(indices.size()) - 1);
  t.p_value = t.dof > 0 ? ChiSquareSurvival(t.chi2, t.dof) : 1.0;
  // The covariances, from frame F into the frame at the solved position
  // (they differ by the target's few metres from its first sighting: a
  // rotation of ~1e-6 rad, applied for exactness).
  t.position = geo::GeodeticFromEcef(frame.EcefFromEnu(x));
  const geo::EnuFrame at(t.position);
  const Eigen::Matrix3d r = at.ecef_from_enu().transpose() * frame.ecef_from_enu();
  const Eigen::Matrix3d noise = llt.solve(Eigen::Matrix3d::Identity());
  t.noise_covariance = r * noise * r.transpose();
  if (with_calibration) {
    const TargetUncertainty::TermsJacobian a = llt.solve(wj);
    t.calibration_covariance = r * uncertainty.CalibrationCovarianceOf(a) * r.transpose();
  }
  return t;
}

}  // namespace

std::vector<LocatedTarget> LocateTargets(const std::vector<geo::Sighting>& sightings,
                                         const std::vector<int>& target_of, int targets,
                                         const geo::Geolocator& geolocator, const TargetUncertainty& uncertainty,
                                         int threads) {
  std::vector<std::vector<std::size_t>> of(targets);
  for (std::size_t i = 0; i < sightings.size(); ++i) of[target_of[i]].push_back(i);
  std::vector<LocatedTarget> located(targets);
  std::atomic<int> next{0};
  auto work = [&] {
    for (int t; (t = next++) < targets;) {
      if (!of[t].empty()) located[t] = Locate(sightings, of[t], geolocator, uncertainty);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < std::max(1, threads); ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return located;
}

}  // namespace eocal::calib
