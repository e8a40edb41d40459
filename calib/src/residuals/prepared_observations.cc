#include "eocal/calib/residuals/prepared_observations.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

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

namespace {

std::shared_ptr<PreparedObservations> Prepare(const CalibrationProblem& problem,
                                              const std::vector<Eigen::Matrix3d>& covariances, int threads) {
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

// The knots: the distinct times, ascending (closer than kSameKnotS: one),
// each observation's, and the observations at each.
void MakeKnots(const CalibrationProblem& problem, CorrelatedErrors& c) {
  const std::size_t n = problem.observations.size();
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return problem.observations[a].time_s < problem.observations[b].time_s;
  });
  c.knot_of.assign(n, -1);
  c.by_knot = order;
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t i = order[s];
    const double t = problem.observations[i].time_s;
    if (c.knot_time_s.empty() || t - c.knot_time_s.back() > kSameKnotS) {
      c.knot_time_s.push_back(t);
      c.knot_start.push_back(s);
    }
    c.knot_of[i] = static_cast<int>(c.knot_time_s.size()) - 1;
  }
  c.knot_start.push_back(n);
  c.TabulateDecays();
}

// M_i = W_i E_i,c diag(sigma_c) for every observation.
void MakeEffects(const CalibrationProblem& problem, const SightingNoise& noise, const geo::SensorVector& at,
                 int threads, PreparedObservations& w) {
  CorrelatedErrors& c = w.correlated;
  const std::size_t n = problem.observations.size();
  const int size = c.size();
  c.effect.assign(3 * static_cast<std::size_t>(size) * n, 0.0);
  std::vector<geo::EnuFrame> frames;
  for (const Target& p : problem.targets) frames.emplace_back(p.position);
  internal::ForEachChunk(n, threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      const Observation& o = problem.observations[i];
      const geo::MeasurementsJacobian e = VisitKind(o.kind, [&]<class Kind>(Kind) {
        return Kind::MeasurementJacobian(problem, i, frames[o.target], at);
      });
      const geo::MeasurementsJacobian we = w.sqrt_information[i] * e;
      // sigma(t) u(t): the row's own sigma where it gives one.
      const SightingNoise row = NoiseOfRow(problem, i, noise);
      double* out = c.effect.data() + 3 * static_cast<std::size_t>(size) * i;
      for (int r = 0; r < 3; ++r) {
        for (int q = 0; q < size; ++q) out[r * size + q] = we(r, c.quantities[q]) * row.sigma[c.quantities[q]];
      }
    }
  });
}

}  // namespace

double CorrelatedErrors::ComputeDecay(std::size_t k, int q) const {
  return std::exp(-(knot_time_s[k] - knot_time_s[k - 1]) / tau_s[q]);
}

void CorrelatedErrors::TabulateDecays() {
  const int c = size();
  decay.assign(num_knots() * static_cast<std::size_t>(c), 0.0);
  for (std::size_t k = 1; k < num_knots(); ++k) {
    for (int q = 0; q < c; ++q) decay[k * c + q] = ComputeDecay(k, q);
  }
}

double CorrelatedErrors::StepInformation(std::size_t k, int q) const {
  const double a = Decay(k, q);
  return 1.0 / std::max(1 - a * a, 1e-300);  // knots closer than kSameKnotS are one
}

std::shared_ptr<const PreparedObservations> PrepareObservations(const CalibrationProblem& problem,
                                                                const std::vector<Eigen::Matrix3d>& covariances,
                                                                int threads) {
  return Prepare(problem, covariances, threads);
}

std::shared_ptr<const PreparedObservations> PrepareObservations(const CalibrationProblem& problem,
                                                                const SightingNoise& noise,
                                                                const geo::SensorVector& at, int threads) {
  if (!noise.IsCorrelated()) return Prepare(problem, ObservationCovariances(problem, noise, at, threads), threads);
  std::shared_ptr<PreparedObservations> w =
      Prepare(problem, ObservationCovariances(problem, noise, at, threads, /*white_part=*/true), threads);
  if (!w->failure.empty()) {
    w->failure += "; the noise correlated in time is not part of what can be whitened";
    return w;
  }
  CorrelatedErrors& c = w->correlated;
  for (int q = 0; q < geo::kNumNoisy; ++q) {
    if (noise.correlation_time_s[q] > 0 && noise.sigma[q] > 0) {
      c.quantities.push_back(q);
      c.tau_s.push_back(noise.correlation_time_s[q]);
    }
  }
  if (c.empty()) return w;
  MakeKnots(problem, c);
  MakeEffects(problem, noise, at, threads, *w);
  return w;
}

}  // namespace eocal::calib
