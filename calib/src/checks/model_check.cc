#include "eocal/calib/checks/model_check.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "eocal/calib/blocks/bundle.h"
#include "eocal/calib/blocks/scaled_inverse.h"
#include "eocal/calib/checks/chi_square.h"
#include "eocal/calib/checks/observability.h"

namespace eocal::calib {

std::vector<const TermCheck*> ModelCheck::Flagged() const {
  std::vector<const TermCheck*> flagged;
  for (const TermCheck& t : terms) {
    if (t.flagged) flagged.push_back(&t);
  }
  std::sort(flagged.begin(), flagged.end(), [](const TermCheck* a, const TermCheck* b) { return a->score > b->score; });
  return flagged;
}

const TermCheck* ModelCheck::Of(geo::Term t) const {
  for (const TermCheck& c : terms) {
    if (c.term == t) return &c;
  }
  return nullptr;
}

std::string DescribeP(double p) {
  char text[32];
  if (p < 1e-12) return "p < 1e-12";
  std::snprintf(text, sizeof text, p < 1e-3 ? "p = %.1e" : "p = %.3f", p);
  return text;
}

std::string DescribeFlag(const TermCheck& check, const ParameterLayout& estimated) {
  char score[32];
  std::snprintf(score, sizeof score, "%.1f", check.score);
  std::vector<geo::Term> with = estimated.terms();
  with.push_back(check.term);
  return std::string(geo::KeyOf(check.term)) + ": score " + score + ", " + DescribeP(check.p_value) +
         "; the data call for it (about " + FormatTermValue(check.term, check.one_step_estimate) +
         "): rerun with --estimate " + ParameterLayout(with).Keys();
}

ModelCheck CheckModel(const CalibrationProblem& problem, const std::vector<Eigen::Matrix3d>& covariances,
                      const geo::SensorVector& values, const ParameterLayout& estimated,
                      const std::vector<bool>& use, double variance_factor, const ModelCheckOptions& options,
                      const std::vector<double>& target_offsets) {
  return CheckModel(PrepareObservations(problem, covariances, options.num_threads), values, estimated, use,
                    variance_factor, options, target_offsets);
}

namespace {

// The normal equations of every term at the solution, the estimated ones'
// block and its pseudo-inverse: what each term's score is made of.
struct ScoreSystem {
  Eigen::MatrixXd s;             // over every term (ParameterLayout::AllTerms)
  Eigen::VectorXd g;
  std::vector<int> e;            // the estimated terms' positions in s
  Eigen::MatrixXd s_ee, s_ee_inverse;
  Eigen::VectorXd g_e;
};

// The most correlated estimated term of the term whose column of S is s_ek
// (its own information `own`), from the covariance of the estimated terms
// and it together.
void MostCorrelated(const ScoreSystem& system, const ParameterLayout& estimated, const Eigen::VectorXd& s_ek,
                    double own, TermCheck& c) {
  const int m = static_cast<int>(system.e.size());
  Eigen::MatrixXd joint(m + 1, m + 1);
  joint.topLeftCorner(m, m) = system.s_ee;
  joint.topRightCorner(m, 1) = s_ek;
  joint.bottomLeftCorner(1, m) = s_ek.transpose();
  joint(m, m) = own;
  const Eigen::MatrixXd cov = joint.completeOrthogonalDecomposition().pseudoInverse();
  int best = 0;
  double best_r = -1;
  for (int a = 0; a < m; ++a) {
    const double r = std::abs(cov(a, m)) / std::sqrt(std::max(cov(a, a) * cov(m, m), 1e-300));
    if (r > best_r) best_r = r, best = a;
  }
  c.most_correlated_with = estimated.term(best);
  c.pairwise_correlation = best_r;
}

// The score test of term `term` (column k of the system), or why it cannot
// be tested.
TermCheck TestTerm(const ScoreSystem& system, const ParameterLayout& estimated, geo::Term term, int k,
                   bool has_motion, double variance_factor, const ModelCheckOptions& options) {
  TermCheck c;
  c.term = term;
  if (geo::NeedsMotion(term) && !has_motion) {
    c.status = TermCheck::Status::kNeedsMotion;
    c.why_not_tested = "the measurements have no velocity and rate columns (vel_*_mps, *_rate_dps)";
    return c;
  }
  const int m = static_cast<int>(system.e.size());
  Eigen::VectorXd s_ek(m);
  for (int a = 0; a < m; ++a) s_ek[a] = system.s(system.e[a], k);
  const double own = system.s(k, k);
  const Eigen::VectorXd projection = system.s_ee_inverse * s_ek;
  const double v = own - s_ek.dot(projection);
  if (!(own > 0)) {
    c.status = TermCheck::Status::kNoEffect;
    c.why_not_tested = "it moves none of these sightings";
    return c;
  }
  c.correlation = std::sqrt(std::clamp(1 - v / own, 0.0, 1.0));
  if (m > 0) MostCorrelated(system, estimated, s_ek, own, c);
  if (v <= options.min_efficient_share * own) {
    c.status = TermCheck::Status::kConfounded;
    char r[32];
    std::snprintf(r, sizeof r, "%.6f", c.correlation);
    c.why_not_tested = std::string("confounded with the estimated terms (multiple correlation ") + r +
                       (m > 0 ? ", most with " + std::string(geo::KeyOf(c.most_correlated_with)) : std::string()) +
                       "): these sightings cannot tell it from them";
    return c;
  }
  const double score = system.g[k] - projection.dot(system.g_e);
  c.score = score * score / (variance_factor * v);
  c.p_value = ChiSquareSurvival(c.score, 1);
  c.one_step_estimate = -score / v;
  c.one_step_std = std::sqrt(variance_factor / v);
  return c;
}

}  // namespace

ModelCheck CheckModel(const std::shared_ptr<const PreparedObservations>& sightings, const geo::SensorVector& values,
                      const ParameterLayout& estimated, const std::vector<bool>& use, double variance_factor,
                      const ModelCheckOptions& options, const std::vector<double>& target_offsets) {
  ModelCheck check;
  check.variance_factor = variance_factor > 0 ? variance_factor : 1.0;
  // Every term's column at the solution: the normal equations over all of them.
  const ParameterLayout all = ParameterLayout::AllTerms();
  BundleOptions plain;
  plain.loss = Loss::kNone;
  plain.default_prior_sizes = 0;
  plain.num_threads = options.num_threads;
  Bundle bundle(sightings, SensorConfig{all, values, {}}, plain);
  if (!bundle.failure().empty()) throw std::runtime_error(bundle.failure());
  if (target_offsets.size() == bundle.offsets().size()) bundle.SetOffsets(target_offsets);
  ScoreSystem system;
  bundle.NormalEquations(use, system.s, system.g);
  for (const geo::Term t : estimated.terms()) system.e.push_back(all.IndexOf(t));
  const int m = static_cast<int>(system.e.size());
  system.s_ee.resize(m, m);
  system.g_e.resize(m);
  for (int a = 0; a < m; ++a) {
    system.g_e[a] = system.g[system.e[a]];
    for (int b = 0; b < m; ++b) system.s_ee(a, b) = system.s(system.e[a], system.e[b]);
  }
  // S_EE's pseudo-inverse, scaled so that units do not decide its null space.
  system.s_ee_inverse = InvertScaled(system.s_ee, estimated.TypicalSizes(), 1e-12).inverse;
  for (const geo::TermInfo& info : geo::kTerms) {
    if (estimated.Contains(info.term)) continue;
    check.terms.push_back(TestTerm(system, estimated, info.term, all.IndexOf(info.term), sightings->has_motion,
                                   check.variance_factor, options));
    if (check.terms.back().status == TermCheck::Status::kTested) ++check.tested;
  }
  check.threshold_p = check.tested > 0 ? options.family_p / check.tested : 0;
  for (TermCheck& c : check.terms) {
    c.flagged = c.status == TermCheck::Status::kTested && c.p_value < check.threshold_p;
  }
  return check;
}

}  // namespace eocal::calib
