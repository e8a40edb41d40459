#include "eocal/calib/estimators/linear_estimator.h"

#include <Eigen/Dense>
#include <cmath>

#include "eocal/geo/model.h"
#include "parallel.h"

namespace eocal::calib {

Vector5d PaperAnglesOf(const geo::SensorVector& values) {
  Vector5d angles;
  for (int k = 0; k < 5; ++k) angles[k] = geo::At(values, geo::kPaperAngles[k]);
  return angles;
}

geo::SensorVector WithPaperAngles(geo::SensorVector values, const Vector5d& angles_rad) {
  for (int k = 0; k < 5; ++k) geo::At(values, geo::kPaperAngles[k]) = angles_rad[k];
  return values;
}

geo::SensorVector SeedFromLinear(const SensorConfig& config, const Vector5d& angles_rad) {
  return config.free.Scatter(config.free.Gather(WithPaperAngles(config.values, angles_rad)),
                             config.values);
}

namespace {

// Columns of X, in geo::kPaperAngles order.
constexpr int kYaw = 0, kPitch = 1, kRoll = 2, kAzimuth = 3, kGimbalPitch = 4;

// The held terms, with the five angles (what X is the derivative in) at zero.
geo::SensorModel HeldModel(const geo::SensorVector& held) {
  return geo::SensorModelFrom(WithPaperAngles(held, Vector5d::Zero()));
}

LinearBlock PaperLinearBlockOf(const geo::Sighting& s, const Eigen::Vector3d& platform_in_ecef_m,
                               const Eigen::Vector3d& target_in_ecef_m, const geo::SensorModel& model) {
  const geo::SightingGeometry<double> g = geo::GeometryOf(s, platform_in_ecef_m);
  const Eigen::Matrix3d a = model.latency ? geo::NedFromBodyAfterLatency(s, model.time_offset)
                                          : g.ned_from_body;                               // eq. 17
  const Eigen::Vector3d m = (s.range_m * model.range_scale_factor + model.range_bias) *
                            geo::CorrectedLineOfSightInBody(g, model);                    // eq. 16
  Eigen::Vector3d n = g.ecef_from_ned.transpose() * (target_in_ecef_m - platform_in_ecef_m);  // eq. 15
  if (model.latency) n -= Eigen::Vector3d(s.vel_north_mps, s.vel_east_mps, s.vel_down_mps) * model.time_offset;
  const Eigen::Vector3d v = a * (model.lever_arm_in_body_m + m);

  LinearBlock block;
  block.x.col(kYaw) << -v.y(), v.x(), 0;
  block.x.col(kPitch) << v.z(), 0, -v.x();
  block.x.col(kRoll) << 0, -v.z(), v.y();
  block.x.col(kAzimuth) = a * Eigen::Vector3d(-m.y(), m.x(), 0);
  block.x.col(kGimbalPitch) = a * Eigen::Vector3d(m.z(), 0, -m.x());
  block.y = n - v;  // eq. 21
  return block;
}

// The covariance of the least-squares solution d = G X^T y, propagated
// from the observations' covariances (the paper's estimator is unweighted,
// so its precision is this sandwich, not (X^T W X)^-1).
Matrix5d SandwichCovariance(const CalibrationProblem& problem, const std::vector<Eigen::Matrix3d>& covariances,
                            const Eigen::MatrixXd& x, const Matrix5d& g, const std::vector<geo::EnuFrame>& frames,
                            int threads) {
  constexpr int kP = 5;
  const std::size_t n = problem.observations.size();
  // Sandwich: d = G X^T y with G = (X^T X)^+ = V S^-2 V^T; Cov(d) = G (sum
  // X_i^T S_i X_i) G, S_i the covariance of y_i (the target's, in NED at the
  // platform), from the input noise. A control point's survey error e_p is
  // common to its sightings: it adds G (sum_p A_p sigma_p^2 A_p^T) G, with
  // A_p = sum over p's sightings of X_i^T N_i (N_i: its ENU to NED).
  const std::size_t points = problem.targets.size();
  std::vector<Matrix5d> partial(internal::NumChunks(n), Matrix5d::Zero());
  std::vector<Eigen::Matrix<double, kP, 3>> partial_survey(internal::NumChunks(n) * points,
                                                           Eigen::Matrix<double, kP, 3>::Zero());
  internal::ForEachChunk(n, threads, [&](std::size_t begin, std::size_t end, std::size_t c) {
    for (std::size_t i = begin; i < end; ++i) {
      const Observation& o = problem.observations[i];
      if (o.kind != ObservationKind::kRangedSighting) continue;
      const Eigen::Matrix3d& cov_enu = covariances[i];
      const Eigen::Matrix3d ned_from_enu =
          geo::EcefFromNed(o.sighting.lat_rad, o.sighting.lon_rad).transpose() *
          frames[o.target].ecef_from_enu();
      const Eigen::Matrix<double, 3, kP> xi = x.middleRows<3>(3 * i);
      partial[c].noalias() += xi.transpose() * (ned_from_enu * cov_enu * ned_from_enu.transpose()) * xi;
      if (problem.targets[o.target].sigma_m > 0) {
        partial_survey[c * points + o.target].noalias() += xi.transpose() * ned_from_enu;
      }
    }
  });
  Matrix5d meat = Matrix5d::Zero();
  for (const Matrix5d& m : partial) meat += m;  // in chunk order: the same for any thread count
  for (std::size_t p = 0; p < points; ++p) {
    Eigen::Matrix<double, kP, 3> a = Eigen::Matrix<double, kP, 3>::Zero();
    for (std::size_t c = 0; c < internal::NumChunks(n); ++c) a += partial_survey[c * points + p];
    const double sigma = problem.targets[p].sigma_m;
    meat.noalias() += sigma * sigma * a * a.transpose();
  }
  Matrix5d covariance = g * meat * g;
  return (0.5 * (covariance + covariance.transpose())).eval();
}

// X = Q R; the least-squares solution solves R d = Q^T y, through an SVD
// of R so that a rank-deficient X gives the minimum-norm solution; returns
// G = (X^T X)^+ = V S^-2 V^T.
Matrix5d SolveLeastSquares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, double rank_tolerance,
                           LinearSummary& summary) {
  constexpr int kP = 5;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(x);
  const Matrix5d r = qr.matrixQR().topRows<kP>().triangularView<Eigen::Upper>();
  const Vector5d qty = (qr.householderQ().transpose() * y).head<kP>();
// GCC 12 sees Eigen's JacobiSVD fill its singular values on one path only
// and warns (-Wmaybe-uninitialized) where it reads them; every path fills them.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  const Eigen::JacobiSVD<Matrix5d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  summary.singular_values = svd.singularValues();
  Vector5d inverse_singular = Vector5d::Zero();
  for (int k = 0; k < kP; ++k) {
    if (summary.singular_values[k] > rank_tolerance * summary.singular_values[0]) {
      inverse_singular[k] = 1 / summary.singular_values[k];
      ++summary.rank;
    }
  }
  const Eigen::Matrix<double, kP, kP>& v = svd.matrixV();
  summary.angles_rad = v * inverse_singular.asDiagonal() * svd.matrixU().transpose() * qty;
  summary.rms_residual_m = std::sqrt((y - x * summary.angles_rad).squaredNorm() / static_cast<double>(x.rows()));
  const Matrix5d g = v * inverse_singular.cwiseAbs2().asDiagonal() * v.transpose();
#pragma GCC diagnostic pop
  return g;
}

}  // namespace

LinearBlock PaperLinearBlock(const geo::Sighting& s, const Eigen::Vector3d& platform_in_ecef_m,
                             const Eigen::Vector3d& target_in_ecef_m, const geo::SensorVector& held) {
  return PaperLinearBlockOf(s, platform_in_ecef_m, target_in_ecef_m, HeldModel(held));
}

LinearSummary EstimateLinear(const CalibrationProblem& problem, const SightingNoise& noise,
                             const LinearOptions& options, const geo::SensorVector& held) {
  return EstimateLinear(problem, ObservationCovariances(problem, noise, held), options, held);
}

LinearSummary EstimateLinear(const CalibrationProblem& problem,
                             const std::vector<Eigen::Matrix3d>& covariances,
                             const LinearOptions& options, const geo::SensorVector& held) {
  constexpr int kP = 5;
  const std::size_t n = problem.observations.size();
  Eigen::MatrixXd x(3 * n, kP);
  Eigen::VectorXd y(3 * n);
  std::vector<geo::EnuFrame> frames;
  for (const Target& p : problem.targets) frames.emplace_back(p.position);
  const geo::SensorModel model = HeldModel(held);
  internal::ForEachChunk(n, options.num_threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      const Observation& o = problem.observations[i];
      // The paper's model is of ranged sightings: another kind's rows are
      // zero (it tells this estimate nothing).
      if (o.kind != ObservationKind::kRangedSighting) {
        x.middleRows<3>(3 * i).setZero();
        y.segment<3>(3 * i).setZero();
        continue;
      }
      const Eigen::Vector3d platform =
          geo::EcefFromGeodetic({o.sighting.lat_rad, o.sighting.lon_rad, o.sighting.height_m});
      const LinearBlock block =
          PaperLinearBlockOf(o.sighting, platform, frames[o.target].origin_in_ecef_m(), model);
      x.middleRows<3>(3 * i) = block.x;
      y.segment<3>(3 * i) = block.y;
    }
  });

  LinearSummary summary;
  if (n == 0) return summary;
  const Matrix5d g = SolveLeastSquares(x, y, options.rank_tolerance, summary);
  if (covariances.empty()) return summary;  // the estimate only
  summary.covariance_rad2 = SandwichCovariance(problem, covariances, x, g, frames, options.num_threads);
  return summary;
}

}  // namespace eocal::calib
