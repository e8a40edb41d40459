#include "eocal/calib/checks/compare.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "eocal/calib/checks/chi_square.h"
#include "eocal/calib/targets/target_uncertainty.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {
namespace {

// The sub-covariance of `terms` from an estimate's covariance.
Eigen::MatrixXd On(const CalibrationEstimate& e, const std::vector<geo::Term>& terms) {
  const int k = static_cast<int>(terms.size());
  Eigen::MatrixXd c(k, k);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) c(i, j) = e.covariance(e.layout.IndexOf(terms[i]), e.layout.IndexOf(terms[j]));
  }
  return c;
}

}  // namespace

Comparison CompareCalibrations(const CalibrationEstimate& a, const CalibrationEstimate& b,
                               const CompareOptions& options) {
  std::vector<geo::Term> common;
  for (const geo::Term t : a.layout.terms()) {
    if (b.layout.Contains(t)) common.push_back(t);
  }
  if (common.empty()) throw std::invalid_argument("the two calibrations share no estimated term");
  const ParameterLayout layout(common);  // catalogue order
  Comparison c;
  const Eigen::MatrixXd ca = On(a, layout.terms()), cb = On(b, layout.terms());
  const Eigen::VectorXd d = layout.Gather(b.values) - layout.Gather(a.values);
  for (int i = 0; i < layout.size(); ++i) {
    TermDifference& t = c.terms.emplace_back();
    t.term = layout.term(i);
    t.a = geo::At(a.values, t.term);
    t.b = geo::At(b.values, t.term);
    t.std_a = std::sqrt(ca(i, i));
    t.std_b = std::sqrt(cb(i, i));
    t.difference = d[i];
    t.std = std::sqrt(ca(i, i) + cb(i, i));
  }
  const Eigen::MatrixXd sum = ca + cb;
  c.dof = layout.size();
  c.chi2 = d.dot(sum.ldlt().solve(d));
  c.p_value = ChiSquareSurvival(c.chi2, c.dof);
  c.significant = c.p_value < options.significance;

  // The reference sighting (target_uncertainty.h), at every heading and
  // gimbal azimuth of the grid.
  const geo::Geolocator with_a(a.values), with_b(b.values);
  for (double heading = 0; heading < 360 - 1e-9; heading += options.grid_deg) {
    for (double azimuth = -180; azimuth < 180 - 1e-9; azimuth += options.grid_deg) {
      const geo::Sighting s = ReferenceSighting(options.range_m, options.gimbal_pitch_deg, heading, azimuth);
      const double shift = (with_b.LocateInEcef(s) - with_a.LocateInEcef(s)).norm();
      if (shift > c.target_shift_m) {
        c.target_shift_m = shift;
        c.at_heading_deg = heading;
        c.at_gimbal_azimuth_deg = azimuth;
      }
    }
  }
  return c;
}

}  // namespace eocal::calib
