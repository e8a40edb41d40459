// `eocal montecarlo --report`: the distributions of a Monte Carlo study.
#pragma once

#include <string>

#include "eocal/calib/simulate/monte_carlo.h"

namespace eocal::apps {

/// One self-contained HTML page: for each angle the histogram of the
/// nonlinear estimates against the truth and the Cramer-Rao bound's normal
/// curve; the estimators' table; the validation statistics; the convergence.
std::string MonteCarloReportHtml(const std::string& scenario_path,
                                 const calib::MonteCarloSummary& m);

}  // namespace eocal::apps
