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

std::string HistogramChart(const geo::Scenario& scenario, const calib::MonteCarloSummary& m) {
  std::ostringstream s;
  s << "$e << EOD\n";
  for (std::size_t t = 0; t < m.nonlinear_estimates.size(); ++t) {
    for (int i = 0; i < 5; ++i) s << m.nonlinear_estimates[t][i] * geo::kDegPerRad << (i < 4 ? " " : "\n");
  }
  s << "EOD\nset multiplot layout 3,2 title 'nonlinear estimates over the trials (deg): histogram, truth (black), "
       "normal curve of the Cramer-Rao bound (red)'\nunset key\nset grid\nset style fill solid 0.4\n";
  const double n = static_cast<double>(m.nonlinear_estimates.size());
  for (int i = 0; i < 5; ++i) {
    const double truth = scenario.truth_rad[i] * geo::kDegPerRad;
    const double crlb = m.crlb_std_rad[i] * geo::kDegPerRad;
    const double bin = crlb / 2;
    s << "set title '" << geo::kParameters[i].key << "'\n"
      << "set xrange [" << truth - 4.5 * crlb << ":" << truth + 4.5 * crlb << "]\n"
      << "set arrow 1 from " << truth << ", graph 0 to " << truth << ", graph 1 nohead lw 2 lc 'black'\n"
      << "plot $e using (" << bin << " * floor($" << i + 1 << " / " << bin << ") + " << bin / 2
      << "):(1) smooth frequency with boxes lc '#1f77b4', "
      << n * bin << " / (" << crlb << " * sqrt(2 * pi)) * exp(-0.5 * ((x - " << truth << ") / " << crlb
      << ")**2) with lines lw 2 lc '#d62728'\nunset arrow 1\n";
  }
  s << "unset multiplot\n";
  return RenderSvg(s.str(), 760, 820);
}

std::string ConvergenceChart(const calib::MonteCarloSummary& m) {
  std::ostringstream s;
  s << "$c << EOD\n";
  for (std::size_t k = 0; k < m.convergence_sightings.size(); ++k) {
    s << m.convergence_sightings[k];
    for (int i = 0; i < 5; ++i) s << " " << m.convergence_rmse_rad[k][i] * geo::kDegPerRad;
    s << "\n";
  }
  s << "EOD\nset logscale y\nset grid\nset key outside right\nset xlabel 'solve sightings, in time order'\n"
    << "set ylabel 'RMSE of the linear estimate (deg)'\nplot ";
  for (int i = 0; i < 5; ++i) {
    s << (i ? ", " : "") << "$c using 1:" << i + 2 << " with linespoints pt 7 ps 0.5 title '"
      << geo::kParameters[i].key << "'";
  }
  s << "\n";
  return RenderSvg(s.str(), 760, 360);
}

}  // namespace

std::string MonteCarloReportHtml(const std::string& scenario_path, const geo::Scenario& scenario,
                                 const calib::MonteCarloSummary& m) {
  HtmlPage page("eocal Monte Carlo report");
  page.Paragraph("Scenario <code>" + Escape(scenario_path) + "</code>: " + std::to_string(m.trials) +
                 " trials, " + std::to_string(m.solve_sightings) + " sightings to solve and " +
                 std::to_string(m.validate_sightings) + " to validate per trial" +
                 (m.dropped_by_gimbal_limits ? ", " + std::to_string(m.dropped_by_gimbal_limits) +
                                                   " past the gimbal limits"
                                             : std::string()) +
                 ". Angles in degrees; sqrt(CRLB) is the best standard deviation any unbiased estimator "
                 "can reach with this geometry and noise.");
  page.Chart(HistogramChart(scenario, m), "Distribution of the nonlinear estimates: an efficient estimator's "
                                          "histogram follows the red curve.");
  page.Heading("Estimators against the truth and the bound (degrees)");
  std::vector<std::vector<std::string>> rows = {
      {"estimator", "parameter", "truth", "bias", "std", "RMSE", "sqrt(CRLB)", "RMSE / sqrt(CRLB)"}};
  for (const auto& [name, stats] : {std::pair{"linear (the paper's)", &m.linear},
                                    std::pair{"nonlinear", &m.nonlinear},
                                    std::pair{"nonlinear, huber", &m.nonlinear_huber}}) {
    for (int i = 0; i < 5; ++i) {
      rows.push_back({i == 0 ? name : "", "<code>" + std::string(geo::kParameters[i].key) + "</code>",
                      Fixed(scenario.truth_rad[i] * geo::kDegPerRad, 4), Fixed(stats->bias_rad[i] * geo::kDegPerRad, 4),
                      Fixed(stats->std_rad[i] * geo::kDegPerRad, 4), Fixed(stats->rmse_rad[i] * geo::kDegPerRad, 4),
                      Fixed(m.crlb_std_rad[i] * geo::kDegPerRad, 4),
                      Fixed(m.crlb_std_rad[i] > 0 ? stats->rmse_rad[i] / m.crlb_std_rad[i] : 0, 2)});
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
  page.Heading("Convergence");
  page.Chart(ConvergenceChart(m), "RMSE of the paper's linear estimate as the solve sightings are added in "
                                  "time order (the paper's figures 7 and 11).");
  page.Paragraph(std::string("eocal ") + kVersion + ", seed and trials as above.");
  return page.Html();
}

}  // namespace eocal::apps
