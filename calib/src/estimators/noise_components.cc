#include "eocal/calib/estimators/noise_components.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "eocal/calib/blocks/sensor_block.h"
#include "eocal/calib/residuals/observation_kinds.h"
#include "parallel.h"
#include "residuals/innovation_filter.h"

namespace eocal::calib {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The index of a noise group in kNoiseGroupOrder, or -1 (the motion columns).
int GroupIndex(geo::QuantityGroup group) {
  for (int g = 0; g < kNoiseGroups; ++g) {
    if (kNoiseGroupOrder[g] == group) return g;
  }
  return -1;
}

int GroupOfQuantity(int q) { return GroupIndex(geo::kQuantities[q].group); }

using Small = internal::SmallMatrix;


// One kept observation as the filter reads it.
struct FilterRow {
  int m = 3;
  double time_s = 0;
  bool new_knot = true;  // the first kept row of its knot
  Eigen::MatrixXd z;     // m x (1 + p): the error less X times b's prior mean, then X
  std::array<Small, kNoiseGroups> a;  // each group's white covariance, m x m
  Eigen::MatrixXd h;     // m x c: E_c diag(sigma_c), the correlated part at unit factors
};

// X's columns: the free terms, and the tie targets' offsets while they fit;
// the prior of b = x^ - x over them: under the solve's priors its mean is x^
// less the prior's mean (the terms), 0 (the tie targets, whose prior is only wide).
struct RestrictedColumns {
  int p = 0;
  std::vector<int> tie_column;  // per adjusted target block: its first column, or -1
  bool ties_restricted = true;
  Eigen::MatrixXd prior_information;
  Eigen::VectorXd prior_mean;
};

RestrictedColumns ColumnsOf(const Bundle& bundle, const PreparedObservations& prepared, const NoiseComponentInputs& in,
                            const NoiseComponentOptions& options) {
  RestrictedColumns c;
  const int k = in.config.free.size();
  const std::vector<int>& blocks = bundle.adjusted_targets();
  c.tie_column.assign(blocks.size(), -1);
  const auto is_tie = [&](std::size_t b) { return prepared.target_block[blocks[b]] == TargetBlockKind::kTie; };
  int ties = 0;
  for (std::size_t b = 0; b < blocks.size(); ++b) ties += is_tie(b) ? 1 : 0;
  c.ties_restricted = k + 3 * ties <= kLargestRestrictedColumns;
  c.p = k;
  for (std::size_t b = 0; c.ties_restricted && b < blocks.size(); ++b) {
    if (!is_tie(b)) continue;
    c.tie_column[b] = c.p;
    c.p += 3;
  }
  const SensorPrior prior = MakeSensorPrior(in.config, in.default_prior_sizes);
  c.prior_information = Eigen::MatrixXd::Zero(c.p, c.p);
  c.prior_mean = Eigen::VectorXd::Zero(c.p);
  if (!prior.empty()) {
    c.prior_information.topLeftCorner(k, k) = prior.information;
    c.prior_mean.head(k) = in.config.free.Gather(in.values) - prior.mean;
  }
  for (int j = k; j < c.p; ++j) c.prior_information(j, j) = 1 / (options.tie_prior_sigma_m * options.tie_prior_sigma_m);
  return c;
}

// Each group's white covariance of observation i: its row's noise with the
// other groups' sigmas zero, propagated by its kind's rule.
std::array<Small, kNoiseGroups> GroupCovariances(const CalibrationProblem& problem, std::size_t i,
                                                 const geo::EnuFrame& frame, const NoiseComponentInputs& in, int m) {
  const Observation& o = problem.observations[i];
  const SightingNoise white = NoiseOfRow(problem, i, in.noise).WhitePart();
  std::array<Small, kNoiseGroups> a;
  for (int g = 0; g < kNoiseGroups; ++g) {
    SightingNoise only = white;
    for (int q = 0; q < geo::kNumNoisy; ++q) {
      if (GroupOfQuantity(q) != g) only.sigma[q] = 0;
    }
    const Eigen::Matrix3d full =
        VisitKind(o.kind, [&]<class Kind>(Kind) { return Kind::Covariance(problem, i, frame, in.at, only); });
    a[g] = full.topLeftCorner(m, m);
  }
  return a;
}

// Observation i as the filter reads it.
FilterRow RowOf(const Bundle::Linearisation& l, const RestrictedColumns& columns, int k,
                const PreparedObservations& prepared, std::size_t i, const CalibrationProblem& problem,
                const geo::EnuFrame& frame, const NoiseComponentInputs& in) {
  const CorrelatedErrors& chain = prepared.correlated;
  const int m = l.rows, c = chain.size();
  FilterRow row;
  row.m = m;
  row.time_s = chain.empty() ? 0.0 : chain.knot_time_s[chain.knot_of[i]];
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(m, columns.p);
  x.leftCols(k) = l.sensor_jacobian.topRows(m);
  if (l.block >= 0 && columns.tie_column[l.block] >= 0) {
    x.middleCols(columns.tie_column[l.block], 3) = l.target_jacobian.topRows(m);
  }
  row.z.resize(m, 1 + columns.p);
  row.z.col(0) = l.error.head(m) - x * columns.prior_mean;
  row.z.rightCols(columns.p) = x;
  row.a = GroupCovariances(problem, i, frame, in, m);
  // The correlated part, E_c diag(sigma_c) = W^-1 M (the chain's effect is whitened).
  row.h = Eigen::MatrixXd::Zero(m, c);
  if (c > 0) {
    const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>> effect(chain.EffectOf(i), 3, c);
    const Eigen::MatrixXd root = prepared.sqrt_information[i].topLeftCorner(m, m);
    row.h = root.triangularView<Eigen::Lower>().solve(effect.topRows(m));
  }
  return row;
}

}  // namespace

const char* NoiseGroupKey(geo::QuantityGroup group) {
  switch (group) {
    case geo::QuantityGroup::kPosPosition: return "pos_position";
    case geo::QuantityGroup::kPosAttitude: return "pos_attitude";
    case geo::QuantityGroup::kGimbal: return "gimbal";
    case geo::QuantityGroup::kLaser: return "laser";
    case geo::QuantityGroup::kMotion: return "motion";
  }
  return "?";
}

// Everything an evaluation reads, in time order.
struct NoiseComponentModel::Data {
  int c = 0;  // correlated quantities
  int p = 0;  // columns of X: the free terms, then 3 per restricted tie target
  std::vector<int> column_group;  // per correlated quantity: its group (kNoiseGroupOrder)
  std::vector<double> tau0_s;     // per correlated quantity, as given
  std::vector<FilterRow> rows;
  Eigen::MatrixXd prior_information;  // p x p, of b
  bool ties_restricted = true;
};

NoiseComponentModel::~NoiseComponentModel() = default;
std::size_t NoiseComponentModel::observations() const { return data_->rows.size(); }
bool NoiseComponentModel::ties_restricted() const { return data_->ties_restricted; }

NoiseComponentModel::NoiseComponentModel(const NoiseComponentInputs& in, const NoiseComponentOptions& options)
    : data_(std::make_unique<Data>()) {
  Data& d = *data_;
  const CalibrationProblem& problem = *in.problem;
  const PreparedObservations& prepared = *in.observations;
  const CorrelatedErrors& chain = prepared.correlated;
  const std::size_t n = prepared.size();

  // The solution's linearisation, from a bundle at it.
  Bundle bundle(in.observations, in.config);
  bundle.SetValues(in.values);
  if (!in.target_offsets.empty()) bundle.SetOffsets(in.target_offsets);
  std::vector<bool> kept = in.kept;
  if (kept.size() != n) kept.assign(n, true);
  const std::vector<Bundle::Linearisation> lin = bundle.Linearise(kept);
  const RestrictedColumns columns = ColumnsOf(bundle, prepared, in, options);
  d.p = columns.p;
  d.ties_restricted = columns.ties_restricted;
  d.prior_information = columns.prior_information;
  d.c = chain.size();
  for (int q = 0; q < d.c; ++q) {
    d.column_group.push_back(GroupOfQuantity(chain.quantities[q]));
    d.tau0_s.push_back(chain.tau_s[q]);
  }

  // The kept observations in time order (the chain's knots; without a
  // chain the file's order, which the likelihood does not depend on).
  std::vector<std::size_t> linearisation_of(n, static_cast<std::size_t>(-1));
  for (std::size_t i = 0, l = 0; i < n; ++i) {
    if (kept[i]) linearisation_of[i] = l++;
  }
  std::vector<std::size_t> rows_of;
  for (std::size_t t = 0; t < n; ++t) {
    const std::size_t i = chain.empty() ? t : chain.by_knot[t];
    if (kept[i]) rows_of.push_back(i);
  }
  std::vector<geo::EnuFrame> frames;
  for (const Target& t : problem.targets) frames.emplace_back(t.position);
  d.rows.resize(rows_of.size());
  internal::ForEachChunk(rows_of.size(), in.num_threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t r = begin; r < end; ++r) {
      const std::size_t i = rows_of[r];
      d.rows[r] = RowOf(lin[linearisation_of[i]], columns, in.config.free.size(), prepared, i, problem,
                        frames[problem.observations[i].target], in);
    }
  });
  for (std::size_t r = 0; r < d.rows.size(); ++r) {
    d.rows[r].new_knot = r == 0 || d.rows[r].time_s != d.rows[r - 1].time_s;
  }

  for (int g = 0; g < kNoiseGroups; ++g) {
    bool any = false;
    for (int q = 0; q < geo::kNumNoisy && !any; ++q) {
      if (GroupOfQuantity(q) != g) continue;
      any = in.noise.sigma[q] > 0;
      for (std::size_t i = 0; i < problem.row_sigma.size() && !any; ++i) any = problem.row_sigma[i][q] > 0;
    }
    estimable_[g] = any;
  }
  // A correlation-time factor for the POS's groups (the encoders' and the
  // laser's, when given one, keep theirs).
  for (int q = 0; q < d.c; ++q) {
    if (d.column_group[q] < 2) estimable_[kNoiseGroups + d.column_group[q]] = options.estimate_correlation_times;
  }
}

double NoiseComponentModel::MinusTwoLogLikelihood(const Parameters& log_factors) const {
  const Data& d = *data_;
  std::array<double, kNoiseGroups> s;
  for (int g = 0; g < kNoiseGroups; ++g) s[g] = std::exp(log_factors[g]);
  Eigen::VectorXd column_scale(d.c), tau_s(d.c);
  for (int q = 0; q < d.c; ++q) {
    const int g = d.column_group[q];
    column_scale[q] = std::sqrt(s[g]);
    tau_s[q] = d.tau0_s[q] * (g < 2 ? std::exp(log_factors[kNoiseGroups + g]) : 1.0);
  }
  const internal::InnovationSums filtered = internal::FilterInnovations(
      d.rows.size(), d.c, 1 + d.p, tau_s, [&](std::size_t r, internal::FilterRowView& view) {
        const FilterRow& row = d.rows[r];
        view.m = row.m;
        view.time_s = row.time_s;
        view.new_knot = row.new_knot;
        view.covariance = internal::SmallMatrix::Zero(row.m, row.m);
        for (int g = 0; g < kNoiseGroups; ++g) view.covariance += s[g] * row.a[g];
        view.effect = row.h * column_scale.asDiagonal();
        view.data = row.z;
      });
  if (!filtered.ok) return kInfinity;
  const Eigen::MatrixXd& sums = filtered.sums;
  const double log_det = filtered.log_det;
  // b integrated out: V^-1 by the matrix inversion lemma, det V by the
  // determinant lemma (the prior's own log det is a constant and left out).
  const Eigen::MatrixXd information =
      d.prior_information + Eigen::MatrixXd(sums.bottomRightCorner(d.p, d.p).selfadjointView<Eigen::Lower>());
  const Eigen::LLT<Eigen::MatrixXd> llt(information);
  if (llt.info() != Eigen::Success) return kInfinity;
  const Eigen::VectorXd cross = sums.col(0).tail(d.p);
  const double quadratic = sums(0, 0) - cross.dot(llt.solve(cross));
  const double value = log_det + quadratic + 2 * llt.matrixLLT().diagonal().array().log().sum();
  return std::isfinite(value) ? value : kInfinity;
}

namespace {

constexpr int kP = NoiseComponentModel::kParameters;
// The factors are searched within e^+-8 of the noise given (a sigma 55
// times larger or smaller): beyond that the noise file is not a noise model.
constexpr double kLargestLogFactor = 8;

struct Maximum {
  NoiseComponentModel::Parameters x{};
  double value = kInfinity;
  Eigen::MatrixXd covariance;  // of the log parameters, kP x kP (infinite on an active one without curvature)
  // The differenced Hessian there, over the active parameters `on`.
  Eigen::MatrixXd hessian;
  std::vector<int> on;
  int iterations = 0;
  std::string failure;
};

// -2 log L near `x` over the active parameters `on`: its value, gradient
// and Hessian by central differences (a step of 1e-3 in a log: the
// likelihood is smooth on that scale, and the rounding of -2 log L, ~1e-16
// of it, is far below the second differences, ~1e-6 of the curvature).
struct LocalQuadratic {
  double value = kInfinity;
  Eigen::VectorXd gradient;
  Eigen::MatrixXd hessian;
};

LocalQuadratic Differentiate(const NoiseComponentModel& model, const NoiseComponentModel::Parameters& x,
                             const std::vector<int>& on, int threads) {
  constexpr double kStep = 1e-3;
  const int n = static_cast<int>(on.size());
  // Every point first (they are independent passes over the flight: over
  // the threads), then the differences.
  std::vector<NoiseComponentModel::Parameters> points(1 + 2 * n + 2 * n * (n - 1), x);
  std::size_t next = 1;
  for (int a = 0; a < n; ++a) {
    points[next++][on[a]] += kStep;
    points[next++][on[a]] -= kStep;
    for (int b = 0; b < a; ++b) {
      for (const double sa : {kStep, -kStep}) {
        for (const double sb : {kStep, -kStep}) {
          points[next][on[a]] += sa;
          points[next++][on[b]] += sb;
        }
      }
    }
  }
  std::vector<double> f(points.size());
  internal::ForEachItem(points.size(), threads, [&](std::size_t i) { f[i] = model.MinusTwoLogLikelihood(points[i]); });
  LocalQuadratic q;
  q.value = f[0];
  q.gradient.resize(n);
  q.hessian.resize(n, n);
  next = 1;
  for (int a = 0; a < n; ++a) {
    const double up = f[next++], down = f[next++];
    q.gradient[a] = (up - down) / (2 * kStep);
    q.hessian(a, a) = (up - 2 * q.value + down) / (kStep * kStep);
    for (int b = 0; b < a; ++b) {
      const double pp = f[next++], pm = f[next++], mp = f[next++], mm = f[next++];
      q.hessian(a, b) = q.hessian(b, a) = (pp - pm - mp + mm) / (4 * kStep * kStep);
    }
  }
  return q;
}

// The minimum of -2 log L over the active parameters from `start`, by
// Newton's method on the differenced Hessian (its eigenvalues taken by
// magnitude where one is not positive, so that every step descends) with
// a backtracking line search. Not Ceres' GradientProblemSolver: its L-BFGS
// took three times the evaluations on these few parameters (each a pass
// over the flight) and leaves the curvature the std needs to be
// differenced again at the end. The Hessian H there is twice the observed
// information: the logs' covariance is 2 H^-1.
Maximum Maximise(const NoiseComponentModel& model, const std::array<bool, kP>& active,
                 const NoiseComponentModel::Parameters& start, double flat_std, int threads) {
  Maximum best;
  std::vector<int> on;
  for (int j = 0; j < kP; ++j) {
    if (active[j]) on.push_back(j);
  }
  const int n = static_cast<int>(on.size());
  best.x = start;
  for (int j = 0; j < kP; ++j) {
    if (!active[j]) best.x[j] = 0;
  }
  LocalQuadratic q = Differentiate(model, best.x, on, threads);
  if (!std::isfinite(q.value) || !q.gradient.allFinite() || !q.hessian.allFinite()) {
    best.failure = "the likelihood cannot be evaluated at the start";
    return best;
  }
  for (int iteration = 0; iteration < 40; ++iteration) {
    best.iterations = iteration + 1;
    // A direction whose curvature leaves its std above `flat_std` is not
    // stepped along: the flight does not determine it (it will be held),
    // and Newton's step there would only wander.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(q.hessian);
    Eigen::VectorXd inverse = eigen.eigenvalues().cwiseAbs();
    const double flat = 2 / (flat_std * flat_std);  // std = sqrt(2 / curvature)
    for (int a = 0; a < n; ++a) inverse[a] = inverse[a] < flat ? 0.0 : 1 / inverse[a];
    Eigen::VectorXd step =
        -(eigen.eigenvectors() * inverse.asDiagonal() * eigen.eigenvectors().transpose()) * q.gradient;
    // What Newton's step would still gain, g^T H^-1 g / 2 in -2 log L:
    // below 1e-3 the factors are within ~0.03 of their std of the maximum.
    if (iteration > 0 && -0.5 * q.gradient.dot(step) < 1e-3) break;
    // At most a factor e in a variance per step: far from the minimum the
    // quadratic is only a direction.
    const double longest = step.cwiseAbs().maxCoeff();
    if (longest > 1) step /= longest;
    bool stepped = false;
    for (double t = 1; t > 1e-4 && !stepped; t *= 0.5) {
      NoiseComponentModel::Parameters y = best.x;
      bool inside = true;
      for (int a = 0; a < n; ++a) {
        y[on[a]] += t * step[a];
        inside = inside && std::abs(y[on[a]]) <= kLargestLogFactor;
      }
      if (!inside) continue;
      const double value = model.MinusTwoLogLikelihood(y);
      if (std::isfinite(value) && value <= q.value) {
        best.x = y;
        stepped = true;
      }
    }
    if (!stepped) break;  // no descent along Newton's direction: the minimum to rounding
    q = Differentiate(model, best.x, on, threads);
    if (!std::isfinite(q.value) || !q.hessian.allFinite()) {
      best.failure = "the likelihood cannot be evaluated near its maximum";
      return best;
    }
    if (step.cwiseAbs().maxCoeff() < 1e-4) break;  // 0.01 % of a variance
  }
  best.value = q.value;
  best.hessian = q.hessian;
  best.on = on;
  best.covariance = Eigen::MatrixXd::Constant(kP, kP, 0.0);
  for (int a : on) {
    for (int b : on) best.covariance(a, b) = kInfinity;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(q.hessian);
  const bool positive = n > 0 && eigen.info() == Eigen::Success &&
                        eigen.eigenvalues().minCoeff() > 1e-9 * std::max(1.0, eigen.eigenvalues().maxCoeff());
  if (positive) {
    const Eigen::MatrixXd c = 2 * eigen.eigenvectors() * eigen.eigenvalues().cwiseInverse().asDiagonal() *
                              eigen.eigenvectors().transpose();
    for (int a = 0; a < n; ++a) {
      for (int b = 0; b < n; ++b) best.covariance(on[a], on[b]) = c(a, b);
    }
  }
  return best;
}

// The std of a parameter's log as the threshold sees it: a sigma factor is
// exp(x / 2), a tau factor exp(x).
double LogStd(const Maximum& m, int j) {
  const double v = m.covariance(j, j);
  if (!(v >= 0) || !std::isfinite(v)) return kInfinity;
  return (j < kNoiseGroups ? 0.5 : 1.0) * std::sqrt(v);
}

// The active parameter to hold next, or -1: where the curvature is not
// positive (every std then infinite), the one that leans most on its
// flattest direction; otherwise the one whose log's std is largest, if
// above `threshold`.
int LeastDetermined(const Maximum& best, const std::array<bool, kP>& active, double threshold) {
  if (best.on.empty()) return -1;
  if (!std::isfinite(LogStd(best, best.on.front()))) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(best.hessian);
    int lean = 0;
    if (eigen.info() == Eigen::Success) eigen.eigenvectors().col(0).cwiseAbs().maxCoeff(&lean);
    return best.on[lean];
  }
  int worst = -1;
  for (int j = 0; j < kP; ++j) {
    if (active[j] && LogStd(best, j) > threshold && (worst < 0 || LogStd(best, j) > LogStd(best, worst))) worst = j;
  }
  return worst;
}

}  // namespace

NoiseComponents EstimateNoiseComponents(const NoiseComponentInputs& inputs, const NoiseComponentOptions& options) {
  const NoiseComponentModel model(inputs, options);
  NoiseComponents out;
  out.observations = model.observations();
  out.ties_restricted = model.ties_restricted();
  out.minus_two_log_likelihood_given = model.MinusTwoLogLikelihood({});
  for (int g = 0; g < kNoiseGroups; ++g) {
    out.groups[g].group = kNoiseGroupOrder[g];
    out.groups[g].present = model.estimable()[g];
    for (int q = 0; q < geo::kNumNoisy; ++q) {
      if (GroupOfQuantity(q) == g && inputs.noise.correlation_time_s[q] > 0) out.groups[g].correlated = true;
    }
  }
  if (!std::isfinite(out.minus_two_log_likelihood_given)) {
    out.failure = "the likelihood cannot be evaluated at the noise given (a covariance that is not positive definite)";
    return out;
  }
  // Everything the data can speak of; what they leave undetermined is held
  // and the rest estimated again without it (a flat direction's wander
  // would otherwise move the others along their correlation with it).
  std::array<bool, kP> active = model.estimable();
  for (int j = 0; j < kP; ++j) active[j] = active[j] && !inputs.held[j];
  Maximum best;
  // The sigmas first with the correlation times as given, then everything
  // from there: from the noise given at once, Newton can walk into the
  // basin where a POS group's correlation time shrinks to nothing and its
  // now white error takes the gimbal's (the two are confounded when both
  // are white), which fits worse but is a local maximum.
  if (std::any_of(active.begin() + kNoiseGroups, active.end(), [](bool a) { return a; })) {
    std::array<bool, kP> sigmas = active;
    std::fill(sigmas.begin() + kNoiseGroups, sigmas.end(), false);
    best = Maximise(model, sigmas, best.x, 4 * options.undetermined_log_std, inputs.num_threads);
    if (!best.failure.empty()) {
      out.failure = best.failure;
      return out;
    }
    out.iterations += best.iterations;
  }
  for (int pass = 0; pass < kP + 1; ++pass) {
    if (std::none_of(active.begin(), active.end(), [](bool a) { return a; })) break;
    // Twice the threshold on the std of a log (in the parameters' own
    // logs: a sigma factor's is half its variance's).
    best = Maximise(model, active, best.x, 4 * options.undetermined_log_std, inputs.num_threads);
    if (!best.failure.empty()) {
      out.failure = best.failure;
      return out;
    }
    out.iterations += best.iterations;
    const int worst = LeastDetermined(best, active, options.undetermined_log_std);
    if (worst < 0) break;
    active[worst] = false;
  }
  out.minus_two_log_likelihood = std::isfinite(best.value) ? best.value : out.minus_two_log_likelihood_given;
  for (int g = 0; g < kNoiseGroups; ++g) {
    NoiseComponent& c = out.groups[g];
    if (active[g] && std::isfinite(best.value)) {
      c.determined = true;
      c.sigma_factor = std::exp(0.5 * best.x[g]);
      c.sigma_factor_std = c.sigma_factor * LogStd(best, g);
    }
    if (g < 2 && active[kNoiseGroups + g] && std::isfinite(best.value)) {
      c.tau_determined = true;
      c.tau_factor = std::exp(best.x[kNoiseGroups + g]);
      c.tau_factor_std = c.tau_factor * LogStd(best, kNoiseGroups + g);
    }
  }
  return out;
}

SightingNoise ScaledNoise(const SightingNoise& noise, const NoiseComponents& components) {
  SightingNoise scaled = noise;
  for (int q = 0; q < geo::kNumNoisy; ++q) {
    const int g = GroupOfQuantity(q);
    if (g < 0) continue;
    scaled.sigma[q] *= components.groups[g].sigma_factor;
    scaled.correlation_time_s[q] *= components.groups[g].tau_factor;
  }
  return scaled;
}

void ScaleRowSigmas(CalibrationProblem& problem, const NoiseComponents& components) {
  for (geo::NoiseVector& row : problem.row_sigma) {
    for (int q = 0; q < geo::kNumNoisy; ++q) {
      const int g = GroupOfQuantity(q);
      if (g >= 0) row[q] *= components.groups[g].sigma_factor;  // NaN stays NaN: the file's applies
    }
  }
}

}  // namespace eocal::calib
