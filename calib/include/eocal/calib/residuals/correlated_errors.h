// The part of the observations' error that is correlated in time (a POS's
// position and attitude wander over minutes; docs/formats.md, the noise
// file's correlation_time_s): for each quantity q with a correlation time
// tau_q > 0, a unit first-order Gauss-Markov state u_q(t) at each distinct
// sighting time (a knot), and its whitened effect on each observation:
//
//   e_i(terms) = E_i,c diag(sigma_c) u(t_i) + n_i,    W_i n_i ~ N(0, I)
//   r_i = W_i e_i(terms) - M_i u(t_i),    M_i = W_i E_i,c diag(sigma_c)
//
// E_i the kind's derivative of its error with respect to the measurements
// (MeasurementJacobian), its columns c those of the correlated quantities;
// W_i the square-root information of the white part of the noise alone.
// Between knots k-1 and k, u_q(t_k) = a u_q(t_{k-1}) + sqrt(1 - a^2) w with
// a = exp(-(t_k - t_{k-1}) / tau_q): the exact discrete form of the process,
// so that the chain of states with its priors (blocks/pos_error_chain.h) is
// exactly the covariance sigma^2 exp(-|dt| / tau) between any two sightings.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "eocal/geo/sighting_noise.h"

namespace eocal::calib {

struct CorrelatedErrors {
  /// The correlated quantities (indices into geo::kQuantities) and their
  /// correlation times (s), c of them.
  std::vector<int> quantities;
  std::vector<double> tau_s;
  /// The distinct sighting times, ascending (s), and each observation's.
  std::vector<double> knot_time_s;
  std::vector<int> knot_of;
  /// The observations at knot k: by_knot[knot_start[k] .. knot_start[k + 1]).
  std::vector<std::size_t> knot_start, by_knot;
  /// Per observation, M_i = W_i E_i,c diag(sigma_c): 3 x c row-major (rows
  /// past the kind's zero). Its residual is r_i(terms) - M_i u(t_i).
  std::vector<double> effect;

  int size() const { return static_cast<int>(quantities.size()); }
  bool empty() const { return quantities.empty(); }
  std::size_t num_knots() const { return knot_time_s.size(); }
  const double* EffectOf(std::size_t i) const { return effect.data() + 3 * quantities.size() * i; }
  /// a_q = exp(-(t_k - t_{k-1}) / tau_q) between knot k-1 and k (k >= 1):
  /// from `decay` when tabulated (every pass over the chain reads each one
  /// several times), computed otherwise.
  double Decay(std::size_t k, int q) const {
    return decay.empty() ? ComputeDecay(k, q) : decay[k * quantities.size() + static_cast<std::size_t>(q)];
  }
  double ComputeDecay(std::size_t k, int q) const;
  /// Each knot's decays, c per knot (knot 0's 0), once the knots are made.
  std::vector<double> decay;
  void TabulateDecays();
  /// 1 / (1 - a_q^2): the information of the step's prior, (u_k - a u_{k-1})
  /// over its standard deviation sqrt(1 - a^2), squared (k >= 1).
  double StepInformation(std::size_t k, int q) const;
};

/// Times closer than this (s) are one knot: a sighting logged twice in the
/// same instant shares its POS error, and a prior between two states a
/// microsecond apart would only be ill-conditioned.
inline constexpr double kSameKnotS = 1e-6;

}  // namespace eocal::calib
