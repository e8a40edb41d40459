#include "eocal/calib/targets/locate.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <atomic>
#include <thread>

#include "eocal/calib/checks/chi_square.h"
#include "eocal/geo/geolocator.h"
#include "residuals/innovation_filter.h"

namespace eocal::calib {
namespace {

// Sighting i's Jacobians in `frame`: projected onto the terrain where it
// is placed there (`height_effect` then set), otherwise the ranged ones,
// with the row's own sigmas where it has them.
TargetUncertainty::Jacobians SightingJacobians(const TargetUncertainty& uncertainty, const geo::Sighting& s,
                                               const geo::EnuFrame& frame, const std::optional<TerrainSighting>* placed,
                                               const std::vector<geo::NoiseVector>& row_sigma, std::size_t i,
                                               Eigen::Vector3d& height_effect) {
  height_effect.setZero();
  const geo::NoiseVector own = row_sigma.empty() ? geo::NoiseVector::Constant(NAN) : row_sigma[i];
  if (placed != nullptr && placed->has_value()) {
    return TerrainJacobiansInEnu(uncertainty, **placed, frame, height_effect, own);
  }
  return row_sigma.empty() ? uncertainty.JacobiansInEnu(s, frame) : uncertainty.JacobiansInEnu(s, frame, own);
}

// One target from its sightings `indices` (in file order), their errors
// independent. Each sighting's geo-located point p_i, in the east-north-up
// frame F at the first one's (a Cartesian frame: the weighted mean in it is
// exact), has the noise covariance S_i and the Jacobian J_i with respect to
// the calibration's terms. Then with W_i = S_i^-1 and H = sum W_i:
//   x = H^-1 sum W_i p_i,   noise covariance H^-1,
//   calibration covariance A C A^T, A = H^-1 sum W_i J_i,
//   chi2 = sum (p_i - x)^T W_i (p_i - x).
// A sighting placed on the terrain (`terrain[i]`, locate.h) has the
// projected, rank-2 S_i (its error along the terrain's normal direction is
// the terrain's) and the effect g_i of the terrain's height error, common
// to the target's placed sightings (they meet the terrain at one point):
// W_i = (S_i + g_i g_i^T + floor)^-1, the noise covariance by the sandwich
// H^-1 (sum W_i S_i W_i) H^-1 + a a^T with a = H^-1 sum W_i g_i, and 2
// degrees of freedom per placed sighting.
LocatedTarget Locate(const std::vector<geo::Sighting>& sightings, const std::vector<std::size_t>& indices,
                     const geo::Geolocator& geolocator, const TargetUncertainty& uncertainty,
                     const std::vector<std::optional<TerrainSighting>>& terrain,
                     const std::vector<geo::NoiseVector>& row_sigma) {
  // Keeps a placed sighting's weight finite (m^2): its projected
  // covariance is singular along the line of sight.
  constexpr double kFloorM2 = 1e-6;
  LocatedTarget t;
  t.sightings = indices.size();
  const geo::EnuFrame frame(geo::GeodeticFromEcef(geolocator.LocateInEcef(sightings[indices.front()])));
  const bool with_calibration = uncertainty.has_calibration_covariance();
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero(), sandwich = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero(), wg = Eigen::Vector3d::Zero();
  TargetUncertainty::TermsJacobian wj(3, 0);
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Matrix3d> weights;
  points.reserve(indices.size());
  weights.reserve(indices.size());
  int components = 0, placed = 0;
  for (const std::size_t i : indices) {
    const geo::Sighting& s = sightings[i];
    const Eigen::Vector3d p = frame.EnuFromEcef(geolocator.LocateInEcef(s));
    const bool on_terrain = !terrain.empty() && terrain[i].has_value();
    Eigen::Vector3d g;
    const TargetUncertainty::Jacobians j =
        SightingJacobians(uncertainty, s, frame, terrain.empty() ? nullptr : &terrain[i], row_sigma, i, g);
    const Eigen::Matrix3d noise = j.noise_scaled * j.noise_scaled.transpose();
    Eigen::Matrix3d w;
    if (on_terrain) {
      ++placed;
      components += 2;
      w = (noise + g * g.transpose() + kFloorM2 * Eigen::Matrix3d::Identity()).llt().solve(Eigen::Matrix3d::Identity());
      wg += w * g;
    } else {
      components += 3;
      w = noise.llt().solve(Eigen::Matrix3d::Identity());
    }
    h += w;
    b += w * p;
    sandwich += on_terrain ? Eigen::Matrix3d(w * noise * w) : w;  // W S W = W where W = S^-1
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
  t.dof = components - 3;
  t.p_value = t.dof > 0 ? ChiSquareSurvival(t.chi2, t.dof) : 1.0;
  // The covariances, from frame F into the frame at the solved position
  // (they differ by the target's few metres from its first sighting: a
  // rotation of ~1e-6 rad, applied for exactness).
  t.position = geo::GeodeticFromEcef(frame.EcefFromEnu(x));
  const geo::EnuFrame at(t.position);
  const Eigen::Matrix3d r = at.ecef_from_enu().transpose() * frame.ecef_from_enu();
  const Eigen::Matrix3d h_inverse = llt.solve(Eigen::Matrix3d::Identity());
  Eigen::Matrix3d noise = h_inverse;
  if (placed > 0) {
    const Eigen::Vector3d a_g = h_inverse * wg;
    noise = h_inverse * sandwich * h_inverse + a_g * a_g.transpose();
  }
  t.noise_covariance = r * noise * r.transpose();
  if (with_calibration) {
    const TargetUncertainty::TermsJacobian a = llt.solve(wj);
    t.calibration_covariance = r * uncertainty.CalibrationCovarianceOf(a) * r.transpose();
  }
  return t;
}

// The same by generalised least squares over the target's sightings in
// time order (SightingCorrelation): each sighting's point p_i = x + H_i u(t_i)
// + n_i, H_i the columns of its noise Jacobian of the correlated quantities
// (their states unit Gauss-Markov), n_i the rest. The filter's sums over the
// columns [p | I | J] give x = (I^T V^-1 I)^-1 I^T V^-1 p, its covariance
// (I^T V^-1 I)^-1, chi2 = p^T V^-1 p - x^T (I^T V^-1 I) x and the weights
// A = (I^T V^-1 I)^-1 I^T V^-1 J of the calibration's terms.
//
// A sighting placed on the terrain (`terrain[i]`) has its projected noise
// Jacobian (rank 2 across the line, a 1 mm floor on its covariance) and the
// terrain's height error as one more state, constant in time (tau
// infinite: the target's placed sightings meet the terrain at one point),
// whose effect on it is g_i; 2 degrees of freedom per placed sighting.
LocatedTarget LocateCorrelated(const std::vector<geo::Sighting>& sightings, std::vector<std::size_t> indices,
                               const geo::Geolocator& geolocator, const TargetUncertainty& uncertainty,
                               const SightingCorrelation& correlation,
                               const std::vector<std::optional<TerrainSighting>>& terrain) {
  constexpr double kFloorM2 = 1e-6;  // as Locate's
  LocatedTarget t;
  t.sightings = indices.size();
  const geo::EnuFrame frame(geo::GeodeticFromEcef(geolocator.LocateInEcef(sightings[indices.front()])));
  const bool with_calibration = uncertainty.has_calibration_covariance();
  const bool timed = (correlation.correlation_time_s.array() > 0).any();
  if (timed) {
    std::stable_sort(indices.begin(), indices.end(),
                     [&](std::size_t a, std::size_t b) { return correlation.time_s[a] < correlation.time_s[b]; });
  }
  std::vector<int> correlated;
  for (int q = 0; q < geo::kNumNoisy; ++q) {
    if (correlation.correlation_time_s[q] > 0) correlated.push_back(q);
  }
  const int c = static_cast<int>(correlated.size());
  auto placed = [&](std::size_t i) { return !terrain.empty() && terrain[i].has_value(); };
  const bool on_terrain = std::any_of(indices.begin(), indices.end(), placed);
  const int states = c + (on_terrain ? 1 : 0);
  Eigen::VectorXd tau_s(states);
  for (int k = 0; k < c; ++k) tau_s[k] = correlation.correlation_time_s[correlated[k]];
  if (on_terrain) tau_s[c] = std::numeric_limits<double>::infinity();
  int terms = 0, components = 0;
  const internal::InnovationSums filtered = internal::FilterInnovations(
      indices.size(), states, 4 + static_cast<int>(uncertainty.covariance().rows()),
      tau_s, [&](std::size_t r, internal::FilterRowView& view) {
        const std::size_t i = indices[r];
        const geo::Sighting& s = sightings[i];
        Eigen::Vector3d g;
        const TargetUncertainty::Jacobians j = SightingJacobians(
            uncertainty, s, frame, terrain.empty() ? nullptr : &terrain[i], correlation.row_sigma, i, g);
        terms = static_cast<int>(j.terms.cols());
        components += placed(i) ? 2 : 3;
        view.m = 3;
        view.time_s = timed ? correlation.time_s[i] : 0.0;
        view.new_knot = r == 0 || view.time_s != (timed ? correlation.time_s[indices[r - 1]] : 0.0);
        view.covariance = internal::SmallMatrix::Zero(3, 3);
        if (placed(i)) view.covariance.diagonal().setConstant(kFloorM2);
        view.effect.resize(3, states);
        for (int q = 0, k = 0; q < geo::kNumNoisy; ++q) {
          if (k < c && correlated[k] == q) {
            view.effect.col(k++) = j.noise_scaled.col(q);
          } else {
            view.covariance.noalias() += j.noise_scaled.col(q) * j.noise_scaled.col(q).transpose();
          }
        }
        if (on_terrain) view.effect.col(c) = g;
        view.data.resize(3, 4 + j.terms.cols());
        view.data.col(0) = frame.EnuFromEcef(geolocator.LocateInEcef(s));
        view.data.middleCols<3>(1).setIdentity();
        view.data.rightCols(j.terms.cols()) = j.terms;
      });
  const Eigen::MatrixXd q = filtered.sums.selfadjointView<Eigen::Lower>();
  const Eigen::LLT<Eigen::Matrix3d> llt(q.block<3, 3>(1, 1));
  const Eigen::Vector3d x = llt.solve(q.block<3, 1>(1, 0));
  t.chi2 = q(0, 0) - x.dot(q.block<3, 3>(1, 1) * x);
  t.dof = components - 3;
  t.p_value = t.dof > 0 ? ChiSquareSurvival(t.chi2, t.dof) : 1.0;
  t.position = geo::GeodeticFromEcef(frame.EcefFromEnu(x));
  const geo::EnuFrame at(t.position);
  const Eigen::Matrix3d r = at.ecef_from_enu().transpose() * frame.ecef_from_enu();
  t.noise_covariance = r * llt.solve(Eigen::Matrix3d::Identity()) * r.transpose();
  if (with_calibration && terms > 0) {
    const TargetUncertainty::TermsJacobian a = llt.solve(q.block(1, 4, 3, terms));
    t.calibration_covariance = r * uncertainty.CalibrationCovarianceOf(a) * r.transpose();
  }
  return t;
}

}  // namespace

std::vector<LocatedTarget> LocateTargets(const std::vector<geo::Sighting>& sightings,
                                         const std::vector<int>& target_of, int targets,
                                         const geo::Geolocator& geolocator, const TargetUncertainty& uncertainty,
                                         int threads, const SightingCorrelation& correlation,
                                         const std::vector<std::optional<TerrainSighting>>& terrain) {
  std::vector<std::vector<std::size_t>> of(targets);
  for (std::size_t i = 0; i < sightings.size(); ++i) of[target_of[i]].push_back(i);
  std::vector<char> on_terrain(static_cast<std::size_t>(targets), 0);
  for (std::size_t i = 0; i < terrain.size(); ++i) {
    if (terrain[i]) on_terrain[static_cast<std::size_t>(target_of[i])] = 1;
  }
  std::vector<LocatedTarget> located(targets);
  std::atomic<int> next{0};
  auto work = [&] {
    for (int t; (t = next++) < targets;) {
      if (of[t].empty()) continue;
      const bool timed = (correlation.correlation_time_s.array() > 0).any();
      if (on_terrain[static_cast<std::size_t>(t)] && !timed) {
        located[t] = Locate(sightings, of[t], geolocator, uncertainty, terrain, correlation.row_sigma);
        continue;
      }
      located[t] = correlation.empty() ? Locate(sightings, of[t], geolocator, uncertainty, {}, {})
                                       : LocateCorrelated(sightings, of[t], geolocator, uncertainty, correlation, terrain);
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < std::max(1, threads); ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return located;
}

}  // namespace eocal::calib
