#include "monte_carlo_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "eocal/version.h"
#include "gnuplot_chart.h"
#include "html_page.h"

namespace eocal::apps {
namespace {

std::string Fixed(double x, int digits) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", digits, x);
  return text;
}

// In the term's file unit.
double InFileUnits(geo::Term t, double internal) { return internal / geo::InfoOf(t).internal_per_file_unit; }

std::string Label(geo::Term t) {
  return std::string(geo::KeyOf(t)) + " (" + std::string(geo::InfoOf(t).unit) + ")";
}

std::string HistogramChart(const calib::MonteCarloSummary& m) {
  const calib::ParameterLayout& layout = m.layout;
  const int k = layout.size();
  std::ostringstream s;
  s << "$e << EOD\n";
  for (const Eigen::VectorXd& e : m.nonlinear_estimates) {
    for (int i = 0; i < k; ++i) s << InFileUnits(layout.term(i), e[i]) << (i + 1 < k ? " " : "\n");
  }
  const int rows = (k + 1) / 2;
  s << "EOD\nset multiplot layout " << rows << ",2 title 'nonlinear estimates over the trials: histogram, "
       "truth (black), normal curve of the Cramer-Rao bound (red)'\nunset key\nset grid\nset style fill solid 0.4\n";
  const double n = static_cast<double>(m.nonlinear_estimates.size());
  for (int i = 0; i < k; ++i) {
    const geo::Term t = layout.term(i);
    const double truth = InFileUnits(t, geo::At(m.truth, t));
    const double crlb = InFileUnits(t, m.crlb_std[i]);
    const double bin = crlb / 2;
    s << "set title '" << Label(t) << "'\n"
      << "set xrange [" << truth - 4.5 * crlb << ":" << truth + 4.5 * crlb << "]\n"
      << "set arrow 1 from " << truth << ", graph 0 to " << truth << ", graph 1 nohead lw 2 lc 'black'\n"
      << "plot $e using (" << bin << " * floor($" << i + 1 << " / " << bin << ") + " << bin / 2
      << "):(1) smooth frequency with boxes lc '#1f77b4', "
      << n * bin << " / (" << crlb << " * sqrt(2 * pi)) * exp(-0.5 * ((x - " << truth << ") / " << crlb
      << ")**2) with lines lw 2 lc '#d62728'\nunset arrow 1\n";
  }
  s << "unset multiplot\n";
  return RenderSvg(s.str(), 760, 275 * rows);
}

std::string ConvergenceChart(const calib::MonteCarloSummary& m) {
  const calib::ParameterLayout& layout = m.layout;
  std::ostringstream s;
  s << "$c << EOD\n";
  for (std::size_t k = 0; k < m.convergence_sightings.size(); ++k) {
    s << m.convergence_sightings[k];
    for (int i = 0; i < layout.size(); ++i) s << " " << InFileUnits(layout.term(i), m.convergence_rmse[k][i]);
    s << "\n";
  }
  s << "EOD\nset logscale y\nset grid\nset key outside right\nset xlabel 'solve sightings, in time order'\n"
    << "set ylabel 'RMSE of the linear estimate (deg)'\nplot ";
  for (int i = 0; i < layout.size(); ++i) {
    s << (i ? ", " : "") << "$c using 1:" << i + 2 << " with linespoints pt 7 ps 0.5 title '"
      << geo::KeyOf(layout.term(i)) << "'";
  }
  s << "\n";
  return RenderSvg(s.str(), 760, 360);
}

}  // namespace

std::string MonteCarloReportHtml(const std::string& scenario_path,
                                 const calib::MonteCarloSummary& m) {
  HtmlPage page("eocal Monte Carlo report");
  page.Paragraph("Scenario <code>" + Escape(scenario_path) + "</code>: " + std::to_string(m.trials) +
                 " trials, " + std::to_string(m.solve_sightings) + " sightings to solve and " +
                 std::to_string(m.validate_sightings) + " to validate per trial" +
                 (m.dropped_by_gimbal_limits ? ", " + std::to_string(m.dropped_by_gimbal_limits) +
                                                   " past the gimbal limits"
                                             : std::string()) +
                 ". Each term in its unit; sqrt(CRLB) is the best standard deviation any unbiased "
                 "estimator can reach with this geometry and noise.");
  page.Chart(HistogramChart(m), "Distribution of the nonlinear estimates: an efficient estimator's "
                                "histogram follows the red curve.");
  page.Heading("Estimators against the truth and the bound");
  std::vector<std::vector<std::string>> rows = {
      {"estimator", "term", "truth", "bias", "std", "RMSE", "sqrt(CRLB)", "RMSE / sqrt(CRLB)"}};
  std::vector<std::pair<const char*, const calib::EstimatorStatistics*>> estimators;
  if (m.linear) estimators.push_back({"linear (the paper's)", &*m.linear});
  estimators.push_back({"nonlinear", &m.nonlinear});
  estimators.push_back({"nonlinear, huber", &m.nonlinear_huber});
  for (const auto& [name, stats] : estimators) {
    for (int i = 0; i < m.layout.size(); ++i) {
      const geo::Term t = m.layout.term(i);
      const int d = geo::InfoOf(t).decimals;
      rows.push_back({i == 0 ? name : "", "<code>" + Label(t) + "</code>",
                      Fixed(InFileUnits(t, geo::At(m.truth, t)), d), Fixed(InFileUnits(t, stats->bias[i]), d),
                      Fixed(InFileUnits(t, stats->std[i]), d), Fixed(InFileUnits(t, stats->rmse[i]), d),
                      Fixed(InFileUnits(t, m.crlb_std[i]), d),
                      Fixed(m.crlb_std[i] > 0 ? stats->rmse[i] / m.crlb_std[i] : 0, 2)});
    }
  }
  page.Table(rows);
  page.Heading("Geo-location on the validation routes, averaged over the trials");
  std::vector<std::vector<std::string>> stats = {{"", "3-D RMS (m)", "3-D |mean| (m)", "alt sigma (m)"}};
  for (const auto& [name, s] : {std::pair{"before correction", &m.before},
                                std::pair{"after, linear", &m.after_linear},
                                std::pair{"after, nonlinear", &m.after_nonlinear},
                                std::pair{"after, nonlinear huber", &m.after_nonlinear_huber}}) {
    stats.push_back({name, Fixed(s->rms_m, 2), Fixed(s->mean_m, 2), Fixed(s->sigma.alt_m, 2)});
  }
  page.Table(stats);
  if (!m.convergence_sightings.empty()) {
    page.Heading("Convergence");
    page.Chart(ConvergenceChart(m), "RMSE of the paper's linear estimate as the solve sightings are added in "
                                    "time order (the paper's figures 7 and 11).");
  }
  page.Paragraph(std::string("eocal ") + kVersion + ", seed and trials as above.");
  return page.Html();
}

}  // namespace eocal::apps
