#include "eocal/calib/residuals/prepared_observations.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "eocal/calib/residuals/observation_kinds.h"
#include "eocal/geo/wgs84.h"
#include "parallel.h"

namespace eocal::calib {

int RowsOf(ObservationKind kind) {
  return VisitKind(kind, []<class Kind>(Kind) { return Kind::kRows; });
}

namespace {

// W = L^-1 of the top-left rows x rows of `covariance` (L L^T = S), in the
// top-left of a 3 x 3; false when S is not positive definite or finite.
template <int kRows>
bool SqrtInformation(const Eigen::Matrix3d& covariance, Eigen::Matrix3d& w) {
  using Square = Eigen::Matrix<double, kRows, kRows>;
  const Square s = covariance.topLeftCorner<kRows, kRows>();
  const Eigen::LLT<Square> llt(s);
  if (llt.info() != Eigen::Success || !s.allFinite() ||
      !(llt.matrixL().toDenseMatrix().diagonal().array() > 0).all()) {
    return false;
  }
  // W = L^-1: then W^T W = (L L^T)^-1 = S^-1.
  w.setZero();
  w.topLeftCorner<kRows, kRows>() = llt.matrixL().solve(Square::Identity());
  return true;
}

}  // namespace

std::shared_ptr<const PreparedObservations> PrepareObservations(const CalibrationProblem& problem,
                                                                const std::vector<Eigen::Matrix3d>& covariances,
                                                                int threads) {
  auto w = std::make_shared<PreparedObservations>();
  w->has_motion = problem.has_motion;
  for (const Target& p : problem.targets) {
    const geo::EnuFrame frame(p.position);
    w->frames.push_back({frame.ecef_from_enu().transpose(), frame.origin_in_ecef_m()});
    const TargetBlockKind block = p.is_tie()      ? TargetBlockKind::kTie
                                  : p.sigma_m > 0 ? TargetBlockKind::kSurveyed
                                                  : TargetBlockKind::kFixed;
    w->target_block.push_back(block);
    w->target_sigma_m.push_back(block == TargetBlockKind::kSurveyed ? p.sigma_m : 0.0);
  }
  const std::size_t n = problem.observations.size();
  w->kind.resize(n);
  w->geometry.resize(n);
  w->sqrt_information.resize(n);
  w->target.resize(n);
  // The extras, for the kinds that need them (every kind but a ranged sighting).
  const bool extras = std::any_of(problem.observations.begin(), problem.observations.end(),
                                  [](const Observation& o) { return o.kind != ObservationKind::kRangedSighting; });
  if (extras) w->extras.resize(n);
  std::vector<geo::EnuFrame> enu;
  if (extras) {
    for (const Target& p : problem.targets) enu.emplace_back(p.position);
  }
  std::vector<std::size_t> singular(internal::NumChunks(n), n);  // per chunk: the first singular one
  internal::ForEachChunk(n, threads, [&](std::size_t begin, std::size_t end, std::size_t t) {
    for (std::size_t i = begin; i < end; ++i) {
      const Observation& o = problem.observations[i];
      const bool whitened = VisitKind(o.kind, [&]<class Kind>(Kind) {
        return SqrtInformation<Kind::kRows>(covariances[i], w->sqrt_information[i]);
      });
      if (!whitened) {
        singular[t] = std::min(singular[t], i);
        continue;
      }
      const Eigen::Vector3d platform =
          geo::EcefFromGeodetic({o.sighting.lat_rad, o.sighting.lon_rad, o.sighting.height_m});
      if (extras) {
        VisitKind(o.kind, [&]<class Kind>(Kind) {
          if constexpr (requires { Kind::Prepare(problem, i, enu[o.target], w->extras[i]); }) {
            Kind::Prepare(problem, i, enu[o.target], w->extras[i]);
          }
        });
      }
      w->kind[i] = o.kind;
      w->geometry[i] = geo::GeometryOf(o.sighting, platform);
      w->target[i] = o.target;
    }
  });
  const std::size_t first = *std::min_element(singular.begin(), singular.end());
  if (first < n) {
    w->failure = "the noise model leaves the error covariance of the sighting on line " +
                 std::to_string(problem.observations[first].line) +
                 " singular, so it cannot be whitened (give every measurement a sigma > 0)";
  }
  return w;
}

}  // namespace eocal::calib
