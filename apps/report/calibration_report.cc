#include "calibration_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "eocal/calib/pipeline/convergence.h"
#include "eocal/calib/pipeline/flight_order.h"
#include "eocal/calib/residuals/noise_model.h"
#include "eocal/calib/targets/target_uncertainty.h"
#include "eocal/calib/targets/track_residual.h"
#include "eocal/geo/geolocator.h"
#include "eocal/io/file_digest.h"
#include "eocal/version.h"
#include "../model_check_output.h"
#include "eocal/calib/checks/model_check.h"
#include "gnuplot_chart.h"
#include "html_page.h"

namespace eocal::apps {
namespace {

constexpr int kWidth = 760;

// The most points one series of a chart draws. A flight of 10^5 sightings
// drawn whole made a 113 MB page that a browser could not render; beyond
// this a chart draws an even subsample (every k-th, in the data's order)
// and says so, while what it computes (medians, percentiles, boxes' means)
// uses every sighting.
constexpr std::size_t kMaxDrawn = 1000;

// The signed residuals' chart has 18 panels: fewer points each.
constexpr std::size_t kMaxDrawnPerPanel = 500;

// Whether the k-th of n points is drawn: every ceil(n / most)-th.
bool Drawn(std::size_t k, std::size_t n, std::size_t most = kMaxDrawn) {
  const std::size_t step = (n + most - 1) / most;
  return step <= 1 || k % step == 0;
}

// The caption's note when a series of n points is subsampled ("" if not).
std::string SubsampleNote(std::size_t n, std::size_t most = kMaxDrawn) {
  if (n <= most) return "";
  const std::size_t step = (n + most - 1) / most;
  return " Every " + std::to_string(step) + "th of the " + std::to_string(n) +
         " sightings is drawn (a page that draws them all is too large to open); the statistics use all.";
}

std::string Fixed(double x, int digits) {
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", digits, x);
  return text;
}

double InFileUnits(geo::Term t, double internal) { return internal / geo::InfoOf(t).internal_per_file_unit; }

std::string Label(geo::Term t) {
  return std::string(geo::KeyOf(t)) + " (" + std::string(geo::InfoOf(t).unit) + ")";
}

std::string CorrelationChart(const Eigen::MatrixXd& c, const std::vector<geo::Term>& terms) {
  const int n = static_cast<int>(terms.size());
  std::ostringstream s;
  s << "$corr << EOD\n";
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) s << c(i, j) << (j + 1 < n ? " " : "\n");
  }
  s << "EOD\nset view map\nset size ratio -1\nunset key\nset cbrange [-1:1]\n"
    << "set palette defined (-1 '#2166ac', 0 '#f7f7f7', 1 '#b2182b')\n"
    << "set xrange [-0.5:" << n - 0.5 << "]\nset yrange [" << n - 0.5 << ":-0.5]\nset xtics (";
  for (int i = 0; i < n; ++i) s << (i ? ", " : "") << "'" << geo::KeyOf(terms[i]) << "' " << i;
  s << ") rotate by 25 right\nset ytics (";
  for (int i = 0; i < n; ++i) s << (i ? ", " : "") << "'" << geo::KeyOf(terms[i]) << "' " << i;
  s << ")\nset title 'correlation of the estimate'\n"
    << "plot $corr matrix with image pixels, $corr matrix using 1:2:(sprintf('%.2f', $3)) with labels\n";
  return RenderSvg(s.str(), 520 + 20 * std::max(0, n - 5), 440 + 20 * std::max(0, n - 5));
}

// Each free term's estimate as sightings are added; the linear (five-angle)
// one beside it when it estimates the same terms.
// Where each route begins in the solve set's flight order (its count of
// sightings before it), with its name: the convergence chart's marks.
std::vector<std::pair<std::size_t, std::string>> RouteStarts(const calib::CalibrationProblem& p,
                                                             const std::vector<std::size_t>& solve) {
  std::vector<std::pair<std::size_t, std::string>> starts;
  const std::vector<std::size_t> ordered = calib::InFlightOrder(p, solve);
  for (std::size_t k = 0; k < ordered.size(); ++k) {
    const std::string& route = p.observations[ordered[k]].route;
    if (k == 0 || route != p.observations[ordered[k - 1]].route) starts.emplace_back(k, route);
  }
  return starts;
}

std::string ConvergenceChart(const calib::Convergence& c, const calib::ParameterLayout& layout, bool with_linear,
                             const std::vector<std::pair<std::size_t, std::string>>& route_starts) {
  const int k = layout.size();
  std::ostringstream s;
  // Each route's start, a dotted line named at the top (only the first
  // twelve named: more would run into each other).
  for (std::size_t r = 1; r < route_starts.size(); ++r) {
    s << "set arrow " << r << " from " << route_starts[r].first << ", graph 0 to " << route_starts[r].first
      << ", graph 1 nohead dt 3 lc '#777777'\n";
  }
  for (std::size_t r = 0; r < route_starts.size() && r < 12 && route_starts.size() > 1; ++r) {
    if (route_starts[r].second.empty()) continue;
    s << "set label " << r + 1 << " '" << route_starts[r].second << "' at " << route_starts[r].first
      << ", graph 1.04 font ',8' tc '#555555'\n";
  }
  s << "$c << EOD\n";
  for (std::size_t n = 0; n < c.sightings.size(); ++n) {
    s << c.sightings[n];
    for (const geo::Term t : layout.terms()) s << " " << InFileUnits(t, geo::At(c.linear[n], t));
    for (const geo::Term t : layout.terms()) s << " " << InFileUnits(t, geo::At(c.nonlinear[n], t));
    for (int i = 0; i < k; ++i) s << " " << InFileUnits(layout.term(i), c.nonlinear_std[n][i]);
    s << "\n";
  }
  const int rows = (k + 1) / 2;
  // No key in the panels (it hid the curves): the title says what is what.
  s << "EOD\nset multiplot layout " << rows << ",2 title 'estimates as sightings are added (time order within each "
    << "route): nonlinear in blue with its 1-sigma band" << (with_linear ? ", linear in grey" : "") << "'\n"
    << "unset key\nset grid\n";
  for (int i = 0; i < k; ++i) {
    // The y axis from the last third of the points: the first, from a few
    // sightings, can be degrees off and would flatten the settled curve.
    double lo = INFINITY, hi = -INFINITY;
    const geo::Term t = layout.term(i);
    for (std::size_t n = c.sightings.size() * 2 / 3; n < c.sightings.size(); ++n) {
      const double y = InFileUnits(t, geo::At(c.nonlinear[n], t)), sd = InFileUnits(t, c.nonlinear_std[n][i]);
      lo = std::min(lo, y - sd), hi = std::max(hi, y + sd);
      if (with_linear) {
        lo = std::min(lo, InFileUnits(t, geo::At(c.linear[n], t)));
        hi = std::max(hi, InFileUnits(t, geo::At(c.linear[n], t)));
      }
    }
    if (hi > lo) {
      s << "set yrange [" << lo - 0.5 * (hi - lo) << ":" << hi + 0.5 * (hi - lo) << "]\n";
    } else {
      s << "set autoscale y\n";
    }
    s << "set title '" << Label(layout.term(i)) << "'\nset xlabel 'sightings'\nplot ";
    if (with_linear) {
      s << "$c using 1:" << 2 + i << " with linespoints pt 7 ps 0.5 lc '#888888' title 'linear', ";
    }
    const int y = 2 + k + i, sd = 2 + 2 * k + i;
    s << "$c using 1:($" << y << " - $" << sd << "):($" << y << " + $" << sd
      << ") with filledcurves fc '#1f77b4' fs transparent solid 0.18 noborder title '1-sigma', "
      << "$c using 1:" << y << " with linespoints pt 7 ps 0.5 lc '#1f77b4' title 'nonlinear'\n";
  }
  s << "unset multiplot\n";
  return RenderSvg(s.str(), kWidth, 275 * rows);
}

// Per observation: ENU error before and after.
struct Errors {
  std::vector<Eigen::Vector3d> before, after;
};

Errors ComputeErrors(const calib::CalibrationProblem& p, const geo::SensorVector& after) {
  Errors e;
  std::vector<geo::EnuFrame> frames;
  for (const calib::Target& cp : p.targets) frames.emplace_back(cp.position);
  const geo::Geolocator uncorrected(geo::SensorVector::Zero());
  const geo::Geolocator corrected(after);
  for (const calib::Observation& o : p.observations) {
    e.before.push_back(frames[o.target].EnuFromEcef(uncorrected.LocateInEcef(o.sighting)));
    e.after.push_back(frames[o.target].EnuFromEcef(corrected.LocateInEcef(o.sighting)));
  }
  return e;
}

std::string BoxPlotChart(const std::vector<std::pair<std::string, std::vector<std::size_t>>>& groups,
                         const Errors& e) {
  std::ostringstream s;
  int block = 0;
  for (const auto& [label, set] : groups) {
    for (const auto* side : {&e.before, &e.after}) {
      s << "$g" << block++ << " << EOD\n";
      for (std::size_t k = 0; k < set.size(); ++k) {
        if (!Drawn(k, set.size())) continue;
        const std::size_t i = set[k];
        s << (*side)[i].x() << " " << (*side)[i].y() << " " << (*side)[i].z() << "\n";
      }
      s << "EOD\n";
    }
  }
  const int boxes = block;
  s << "set multiplot layout 2,3 title 'errors before (grey) and after (blue) correction, by set (m); below, after "
       "alone'\n"
    << "set style data boxplot\nset style fill solid 0.35\nset style boxplot outliers pointtype 7\n"
    << "set pointsize 0.3\nunset key\nset grid y\nset xrange [0.3:" << boxes + 0.7 << "]\nset xtics (";
  for (int b = 0; b < static_cast<int>(groups.size()); ++b) {
    s << (b ? ", " : "") << "'" << groups[b].first << "' " << 2 * b + 1.5;
  }
  s << ") rotate by 30 right font ',9'\n";
  const char* titles[3] = {"longitude (m east)", "latitude (m north)", "altitude (m up)"};
  for (int axis = 0; axis < 3; ++axis) {
    s << "set title '" << titles[axis] << "'\nplot ";
    for (int b = 0; b < boxes; ++b) {
      s << (b ? ", " : "") << "$g" << b << " using (" << b + 1 << "):" << axis + 1 << " lc '"
        << (b % 2 ? "#1f77b4" : "#999999") << "'";
    }
    s << "\n";
  }
  // The after boxes alone, on their own scale: beside errors of tens of
  // metres before, a metre after is a line.
  for (int axis = 0; axis < 3; ++axis) {
    s << "set title '" << titles[axis] << ", after' font ',9'\nplot ";
    for (int b = 1; b < boxes; b += 2) {
      s << (b > 1 ? ", " : "") << "$g" << b << " using (" << b + 1 << "):" << axis + 1 << " lc '#1f77b4'";
    }
    s << "\n";
  }
  s << "unset multiplot\n";
  return RenderSvg(s.str(), kWidth, 640);
}

std::string ScatterChart(const calib::CalibrationProblem& p, const Errors& e) {
  std::ostringstream s;
  // The first four control points (tie targets have no surveyed position).
  std::vector<int> shown;
  for (std::size_t c = 0; c < p.targets.size() && shown.size() < 4; ++c) {
    if (!p.targets[c].is_tie()) shown.push_back(static_cast<int>(c));
  }
  const int n = static_cast<int>(shown.size());
  for (const int c : shown) {
    std::vector<std::size_t> of;
    for (std::size_t i = 0; i < p.observations.size(); ++i) {
      if (p.observations[i].target == c) of.push_back(i);
    }
    for (const auto& [name, side] : {std::pair{"$b", &e.before}, std::pair{"$a", &e.after}}) {
      s << name << c << " << EOD\n";
      for (std::size_t k = 0; k < of.size(); ++k) {
        if (Drawn(k, of.size())) s << (*side)[of[k]].x() << " " << (*side)[of[k]].y() << "\n";
      }
      s << "EOD\n";
    }
  }
  s << "set multiplot layout " << (n > 2 ? 2 : 1) << "," << (n > 1 ? 2 : 1)
    << " title 'geo-located points around each control point (m east, m north)'\n"
    << "set size ratio -1\nset grid\nset key outside bottom center horizontal font ',9'\n";  // not over the points
  for (const int c : shown) {
    s << "set title '" << p.targets[c].id << "'\n"
      << "plot $b" << c << " using 1:2 with points pt 7 ps 0.35 lc '#aaaaaa' title 'before', "
      << "$a" << c << " using 1:2 with points pt 7 ps 0.35 lc '#1f77b4' title 'after', "
      << "'+' using (0):(0) every ::0::0 with points pt 1 ps 2.5 lw 2 lc 'black' title 'control point'\n";
  }
  s << "unset multiplot\n";
  return RenderSvg(s.str(), kWidth, n > 2 ? 760 : 420);
}

std::string ResidualChart(const calib::CalibrationProblem& p, const std::vector<std::size_t>& solve,
                          const calib::NonlinearSummary& nl) {
  std::vector<bool> outlier(solve.size(), false);
  std::map<std::size_t, std::size_t> position;
  for (std::size_t k = 0; k < solve.size(); ++k) position[solve[k]] = k;
  for (const calib::Outlier& o : nl.outliers) {
    if (position.count(o.observation)) outlier[position[o.observation]] = true;
  }
  std::ostringstream s;
  s << "$r << EOD\n";
  for (std::size_t k = 0; k < solve.size(); ++k) {
    if (!Drawn(k, solve.size()) && !outlier[k]) continue;  // every outlier is drawn
    const geo::Sighting& x = p.observations[solve[k]].sighting;
    s << x.gimbal_azimuth_rad * geo::kDegPerRad << " " << x.gimbal_pitch_rad * geo::kDegPerRad << " "
      << x.range_m / 1000 << " " << std::sqrt(nl.whitened_squared[k]) << " " << (outlier[k] ? 1 : 0) << "\n";
  }
  s << "EOD\nset multiplot layout 1,3 title 'whitened residual norm (standard deviations), outliers in red'\n"
    << "unset key\nset grid\nset yrange [0:*]\nset tics font ',8'\n";
  // Range in km: four-digit metres ran into each other at a third of the page.
  const char* xlabels[3] = {"gimbal azimuth (deg)", "gimbal pitch (deg)", "range (km)"};
  for (int c = 0; c < 3; ++c) {
    s << "set xlabel '" << xlabels[c] << "'\n"
      << "plot $r using " << c + 1 << ":($5 == 0 ? $4 : NaN) with points pt 7 ps 0.35 lc '#1f77b4', "
      << "$r using " << c + 1 << ":($5 == 1 ? $4 : NaN) with points pt 7 ps 0.6 lc '#d62728', "
      << "4.03 with lines dt 2 lc 'black'\n";  // sqrt(16.266): the outlier threshold
  }
  s << "unset multiplot\n";
  return RenderSvg(s.str(), kWidth, 330);
}

// The signed residual after correction (target minus point, metres) split
// along the track, across it (to the right) and up, against what a missing
// term would vary with (calib/track_residual.h): a latency leaves an
// along-track error of -v dt on every heading, growing with speed; a range
// bias one along the line of sight, changing with the gimbal's pitch; a
// lever arm one that follows the heading. The red line is a running median.
struct ResidualAxis {
  std::string label;
  std::vector<double> x;
  /// A quantity a flight has a few values of (headings, speeds): drawn as
  /// each bin's mean +/- 2 standard errors, not a running median across
  /// the gaps between them.
  double bin_width = 0;  ///< > 0: bins of this width (30 deg of heading, 5 m/s of speed); < 0: six of equal counts
};

// Per bin of `axis`: x, then each component's mean and 2 standard errors.
std::string BinnedMeans(const ResidualAxis& axis, const std::vector<std::array<double, 3>>& components) {
  std::vector<std::size_t> order(axis.x.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return axis.x[i] < axis.x[j]; });
  std::vector<std::vector<std::size_t>> bins;
  for (std::size_t r = 0; r < order.size(); ++r) {
    const double x = axis.x[order[r]];
    // Fixed bins by the value; else six of equal counts, by the rank.
    const bool next = bins.empty() || (axis.bin_width > 0 ? std::floor(x / axis.bin_width) !=
                                                                std::floor(axis.x[bins.back().front()] / axis.bin_width)
                                                          : r * 6 / order.size() != (r - 1) * 6 / order.size());
    if (next) bins.emplace_back();
    bins.back().push_back(order[r]);
  }
  std::ostringstream s;
  for (const std::vector<std::size_t>& bin : bins) {
    if (bin.size() < 3) continue;
    double x = 0;
    for (const std::size_t i : bin) x += axis.x[i] / bin.size();
    s << x;
    for (int c = 0; c < 3; ++c) {
      double mean = 0, sq = 0;
      for (const std::size_t i : bin) mean += components[i][c] / bin.size();
      for (const std::size_t i : bin) sq += (components[i][c] - mean) * (components[i][c] - mean);
      s << " " << mean << " " << 2 * std::sqrt(sq / (bin.size() - 1) / bin.size());
    }
    s << "\n";
  }
  return s.str();
}

std::string SignedResidualChart(const calib::CalibrationProblem& p, const std::vector<std::size_t>& set,
                                const Errors& e) {
  std::vector<std::array<double, 3>> components;  // along, cross, up
  std::vector<ResidualAxis> axes = {{"gimbal azimuth (deg)", {}}, {"gimbal pitch (deg)", {}},
                                    {"range (km)", {}},            {"heading (deg)", {}, 30}};
  const bool motion = p.has_motion;
  bool timed = false;
  for (const std::size_t i : set) timed = timed || p.observations[i].time_s != 0;
  if (motion) axes.push_back({"ground speed (m/s)", {}, 5});
  if (timed) axes.push_back({"time (s)", {}});
  for (const std::size_t i : set) {
    const geo::Sighting& s = p.observations[i].sighting;
    const calib::TrackResidual r = calib::InTrackFrame(s, e.after[i], motion);
    components.push_back({r.along_m, r.cross_m, r.up_m});
    axes[0].x.push_back(s.gimbal_azimuth_rad * geo::kDegPerRad);
    axes[1].x.push_back(s.gimbal_pitch_rad * geo::kDegPerRad);
    axes[2].x.push_back(s.range_m / 1000);
    axes[3].x.push_back(std::fmod(r.track_rad * geo::kDegPerRad + 720, 360));
    std::size_t next = 4;
    if (motion) axes[next++].x.push_back(r.speed_mps);
    if (timed) axes[next].x.push_back(p.observations[i].time_s);
  }
  // An axis with one value (one speed, no time) shows nothing: dropped.
  std::erase_if(axes, [](const ResidualAxis& a) {
    const auto [lo, hi] = std::minmax_element(a.x.begin(), a.x.end());
    return a.x.empty() || !(*hi - *lo > 1e-9 * std::max(1.0, std::abs(*hi)));
  });
  const std::size_t n = components.size();
  const std::size_t half = std::max<std::size_t>(7, n / 30);
  std::ostringstream s;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    s << "$p" << a << " << EOD\n";
    for (std::size_t k = 0; k < n; ++k) {
      if (!Drawn(k, n, kMaxDrawnPerPanel)) continue;
      s << axes[a].x[k] << " " << components[k][0] << " " << components[k][1] << " " << components[k][2] << "\n";
    }
    if (axes[a].bin_width != 0) {
      s << "EOD\n$m" << a << " << EOD\n" << BinnedMeans(axes[a], components) << "EOD\n";
      continue;
    }
    // The running median of each component over x, every half window.
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return axes[a].x[i] < axes[a].x[j]; });
    s << "EOD\n$m" << a << " << EOD\n";
    for (std::size_t k = half; n > 2 * half && k + half < n; k += std::max<std::size_t>(1, half / 2)) {
      s << axes[a].x[order[k]];
      for (int c = 0; c < 3; ++c) {
        std::vector<double> window;
        for (std::size_t j = k - half; j <= k + half; ++j) window.push_back(components[order[j]][c]);
        std::nth_element(window.begin(), window.begin() + half, window.end());
        s << " " << window[half];
      }
      s << "\n";
    }
    s << "EOD\n";
  }
  const char* names[3] = {"along-track (m)", "cross-track, right (m)", "up (m)"};
  s << "set multiplot layout " << axes.size()
    << ",3 title 'signed residuals after correction: running median in red; per heading and speed, the mean +/- 2 "
       "standard errors'\n"
    << "unset key\nset grid\nset tics font ',8'\nset xtics rotate by -30\n";
  for (std::size_t a = 0; a < axes.size(); ++a) {
    for (int c = 0; c < 3; ++c) {
      s << "set title '" << (a == 0 ? names[c] : "") << "' font ',9'\nset xlabel '" << axes[a].label
        << "' font ',8'\nplot $p" << a << " using 1:" << c + 2 << " with points pt 7 ps 0.25 lc '#888888', $m" << a;
      if (axes[a].bin_width != 0) {
        s << " using 1:" << 2 + 2 * c << ":" << 3 + 2 * c << " with yerrorbars pt 7 ps 0.6 lw 2 lc '#d62728'";
      } else {
        s << " using 1:" << c + 2 << " with lines lw 2 lc '#d62728'";
      }
      s << ", 0 with lines dt 2 lc 'black'\n";
    }
  }
  s << "unset multiplot\n";
  return RenderSvg(s.str(), kWidth, 190 * static_cast<int>(axes.size()) + 30);
}

// The plan view: where the aircraft was for each sighting (solve and
// held-out routes), the control points and the tie targets solved for, and
// each control point's mean horizontal error before and after correction
// as arrows, exaggerated by one factor with a scale bar, in kilometres
// east and north of the first control point. No map tiles: the page opens
// offline.
// The plan view of the flight (kilometres around the first control point):
// the aircraft at each sighting, the control points and tie targets, and
// each control point's mean horizontal error before and after correction,
// exaggerated, with a scale bar. With `close_up`, the points alone in
// metres, so that points too close together for the flight's scale are
// told apart. `crowded` (if given) is set when the flight's scale puts two
// points' labels on top of each other: the map then leaves the labels to
// the close-up.
std::string MapChart(const calib::CalibrationProblem& p, const std::vector<int>& set_of, const Errors& e,
                     const std::vector<calib::TieTarget>& ties, bool close_up, bool* crowded = nullptr,
                     bool held_out_routes = false) {
  int origin = 0;
  while (origin + 1 < static_cast<int>(p.targets.size()) && p.targets[origin].is_tie()) ++origin;
  const geo::EnuFrame frame(p.targets[origin].position);
  const double metres_per_unit = close_up ? 1.0 : 1000.0;
  const char* const unit = close_up ? "m" : "km";
  auto plan = [&](const Eigen::Vector3d& ecef) {
    return Eigen::Vector2d(frame.EnuFromEcef(ecef).head<2>() / metres_per_unit);
  };
  std::ostringstream s;
  double extent = close_up ? 20.0 : 1.0;  // the map's half-width (units), for the arrows' scale
  if (!close_up) {
    // One set of routes a map (`held_out_routes`: the held-out ones), on
    // the scale of every sighting: the two maps side by side in the page,
    // one not drawn over the other.
    s << "$a << EOD\n";
    for (std::size_t i = 0; i < p.observations.size(); ++i) {
      if (!Drawn(i, p.observations.size())) continue;
      const geo::Sighting& x = p.observations[i].sighting;
      const Eigen::Vector2d at = plan(geo::EcefFromGeodetic({x.lat_rad, x.lon_rad, x.height_m}));
      extent = std::max(extent, at.cwiseAbs().maxCoeff());
      if (set_of[i] == (held_out_routes ? 1 : 0)) s << at.x() << " " << at.y() << "\n";
    }
    s << "EOD\n";
  }
  // Each control point's mean horizontal error, before and after.
  struct Arrow {
    Eigen::Vector2d at, before, after;
    std::string id;
  };
  std::vector<Arrow> arrows;
  double largest_m = 0;
  for (std::size_t c = 0; c < p.targets.size(); ++c) {
    if (p.targets[c].is_tie()) continue;
    Eigen::Vector2d before = Eigen::Vector2d::Zero(), after = Eigen::Vector2d::Zero();
    int n = 0;
    for (std::size_t i = 0; i < p.observations.size(); ++i) {
      if (p.observations[i].target != static_cast<int>(c)) continue;
      before += e.before[i].head<2>(), after += e.after[i].head<2>(), ++n;
    }
    if (n == 0) continue;
    arrows.push_back({plan(geo::EcefFromGeodetic(p.targets[c].position)), before / n, after / n,
                      p.targets[c].id});
    largest_m = std::max({largest_m, (before / n).norm(), (after / n).norm()});
  }
  std::vector<Eigen::Vector2d> tie_at;
  for (const calib::TieTarget& t : ties) tie_at.push_back(plan(geo::EcefFromGeodetic(t.position)));
  if (close_up) {
    for (const Arrow& a : arrows) extent = std::max(extent, 1.25 * a.at.cwiseAbs().maxCoeff());
    for (const Eigen::Vector2d& t : tie_at) extent = std::max(extent, 1.25 * t.cwiseAbs().maxCoeff());
  }
  // Labels run into each other when two points are nearer than a label's
  // width: about 6 % of the map's width at the page's width.
  bool too_close = false;
  for (std::size_t i = 0; i < arrows.size(); ++i) {
    for (std::size_t j = i + 1; j < arrows.size(); ++j) {
      too_close = too_close || (arrows[i].at - arrows[j].at).cwiseAbs().maxCoeff() < 0.06 * 2 * extent;
    }
  }
  if (crowded != nullptr) *crowded = too_close;
  const bool labelled = close_up || !too_close;
  // The tie targets named too, where their names do not run into each other.
  bool ties_close = false;
  for (std::size_t i = 0; i < tie_at.size(); ++i) {
    for (std::size_t j = i + 1; j < tie_at.size(); ++j) {
      ties_close = ties_close || (tie_at[i] - tie_at[j]).cwiseAbs().maxCoeff() < 0.06 * 2 * extent;
    }
  }
  const bool ties_labelled = !ties_close && tie_at.size() <= 40;
  // The largest arrow a fifth of the map's half-width; the scale bar the
  // largest 1, 2 or 5 times a power of ten metres within the largest error.
  double bar_m = largest_m > 0 ? std::pow(10.0, std::floor(std::log10(largest_m))) : 1.0;
  if (5 * bar_m <= largest_m) {
    bar_m *= 5;
  } else if (2 * bar_m <= largest_m) {
    bar_m *= 2;
  }
  const double units_per_m = largest_m > 0 ? 0.2 * extent / largest_m : 0.0;
  s << "$p << EOD\n";
  for (const Arrow& a : arrows) s << a.at.x() << " " << a.at.y() << " \"" << a.id << "\"\n";
  s << "EOD\n$v << EOD\n";
  for (const Arrow& a : arrows) {
    s << a.at.x() << " " << a.at.y() << " " << a.before.x() * units_per_m << " " << a.before.y() * units_per_m
      << " " << a.after.x() * units_per_m << " " << a.after.y() * units_per_m << "\n";
  }
  s << "EOD\n$t << EOD\n";
  for (std::size_t k = 0; k < tie_at.size(); ++k) {
    s << tie_at[k].x() << " " << tie_at[k].y() << " \"" << p.targets[ties[k].target].id << "\"\n";
  }
  const double bar_x = -0.9 * extent, bar_y = -0.92 * extent;
  s << "EOD\nset size ratio -1\nset grid\nset xlabel 'east (" << unit << ")'\nset ylabel 'north (" << unit << ")'\n"
    << "set xrange [" << -1.05 * extent << ":" << 1.05 * extent << "]\nset yrange [" << -1.05 * extent << ":"
    << 1.05 * extent << "]\nset key outside bottom center horizontal font ',9'\n"
    << (close_up ? "set title 'the points close up, and each control point''s mean horizontal error (arrows "
                   "exaggerated)'\n"
                 : held_out_routes ? "set title 'plan view of the held-out routes: the aircraft at each sighting "
                                     "and each point''s mean error (arrows exaggerated)'\n"
                                   : "set title 'plan view: the aircraft at each sighting, the points, and each point''s "
                                     "mean horizontal error (arrows exaggerated)'\n")
    << "set arrow 1 from " << bar_x << "," << bar_y << " rto " << bar_m * units_per_m << ",0 nohead lw 3 lc 'black'\n"
    << "set label 1 '" << bar_m << " m of error' at " << bar_x << "," << bar_y + 0.06 * extent << " font ',9'\n"
    << "plot ";
  // No legend entry for what the map does not hold (no tie targets, no
  // held-out route).
  if (!close_up) {
    s << (held_out_routes ? "$a using 1:2 with points pt 7 ps 0.3 lc '#f16913' title 'aircraft, held-out routes', "
                          : "$a using 1:2 with points pt 7 ps 0.3 lc '#4292c6' title 'aircraft, solve routes', ");
  }
  if (!tie_at.empty()) {
    s << "$t using 1:2 with points pt 8 ps 1.2 lc '#2ca02c' title 'tie targets', ";
    if (ties_labelled) s << "$t using 1:2:3 with labels offset 0,-1 font ',8' tc '#2ca02c' notitle, ";
  }
  s << "$v using 1:2:3:4 with vectors head filled lw 2 lc '#999999' title 'error before', "
    << "$v using 1:2:5:6 with vectors head filled lw 2 lc '#1f77b4' title 'error after', "
    << "$p using 1:2 with points pt 2 ps 2 lw 2 lc 'black' title 'control points'";
  if (labelled) s << ", $p using 1:2:3 with labels offset 1.5,1 font ',9' notitle";
  s << "\n";
  return RenderSvg(s.str(), kWidth, 720);
}

// The held-out targets' horizontal and vertical errors after correction
// against slant range, with each one's predicted CE90 and LE90 (the
// noise and the calibration's covariance, target_uncertainty.h) and the
// errors' own 90th percentile per range bin: where the dots run above the
// curve, the stated uncertainty is optimistic.
std::string Ce90Chart(const calib::CalibrationProblem& p, const std::vector<std::size_t>& set, const Errors& e,
                      const calib::TargetUncertainty& uncertainty, const geo::SensorVector& after) {
  const geo::Geolocator geolocator(after);
  struct Row {
    double range, horizontal, vertical, ce90, le90;
  };
  std::vector<Row> rows;
  for (const std::size_t i : set) {
    const geo::Sighting& s = p.observations[i].sighting;
    const geo::EnuFrame frame(geo::GeodeticFromEcef(geolocator.LocateInEcef(s)));
    const calib::TargetErrorFigures f = calib::ErrorFiguresOf(uncertainty.CovarianceInEnu(s, frame).total());
    rows.push_back({s.range_m, e.after[i].head<2>().norm(), std::abs(e.after[i].z()), f.ce90_m, f.le90_m});
  }
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.range < b.range; });
  // The 90th percentile of each bin of 20 or more errors, at its mean range.
  const std::size_t per_bin = std::max<std::size_t>(20, rows.size() / 8);
  std::ostringstream s;
  s << "$r << EOD\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (!Drawn(k, rows.size())) continue;
    const Row& r = rows[k];
    s << r.range / 1000 << " " << r.horizontal << " " << r.vertical << " " << r.ce90 << " " << r.le90 << "\n";
  }
  s << "EOD\n$q << EOD\n";
  for (std::size_t begin = 0; begin + per_bin <= rows.size(); begin += per_bin) {
    std::vector<double> h, v;
    double range = 0;
    for (std::size_t k = begin; k < begin + per_bin; ++k) {
      h.push_back(rows[k].horizontal), v.push_back(rows[k].vertical), range += rows[k].range / per_bin;
    }
    const std::size_t q = static_cast<std::size_t>(std::ceil(0.9 * per_bin)) - 1;
    std::nth_element(h.begin(), h.begin() + q, h.end());
    std::nth_element(v.begin(), v.begin() + q, v.end());
    s << range / 1000 << " " << h[q] << " " << v[q] << "\n";
  }
  s << "EOD\nset multiplot layout 1,2 title 'held-out targets after correction: error against slant range (m)'\n"
    << "set grid\nset key top left font ',9'\nset xlabel 'slant range (km)'\nset xtics font ',8'\n"
    << "set ylabel 'horizontal error (m)'\n"
    << "plot $r using 1:2 with points pt 7 ps 0.35 lc '#aaaaaa' title 'error', "
    << "$r using 1:4 with lines lw 2 lc '#1f77b4' title 'predicted CE90', "
    << "$q using 1:2 with points pt 5 ps 0.9 lc '#d62728' title '90th percentile'\n"
    << "set ylabel 'vertical error (m)'\n"
    << "plot $r using 1:3 with points pt 7 ps 0.35 lc '#aaaaaa' title 'error', "
    << "$r using 1:5 with lines lw 2 lc '#1f77b4' title 'predicted LE90', "
    << "$q using 1:3 with points pt 5 ps 0.9 lc '#d62728' title '90th percentile'\n"
    << "unset multiplot\n";
  return RenderSvg(s.str(), kWidth, 360);
}

std::vector<std::string> StatisticsRow(const std::string& label, const calib::ValidationStatistics& s) {
  return {label,
          std::to_string(s.n),
          Fixed(s.sigma_enu_m.x(), 2),
          Fixed(s.mean_enu_m.x(), 2),
          Fixed(s.sigma_enu_m.y(), 2),
          Fixed(s.mean_enu_m.y(), 2),
          Fixed(s.sigma_enu_m.z(), 2),
          Fixed(s.mean_enu_m.z(), 2),
          Fixed(s.rms_m, 2),
          Fixed(s.mean_m, 2)};
}

// Scientific notation for p-values and scores that span many decades.
std::string Sci(double x) {
  char text[48];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

// The model check: per term not estimated, T and p, or why it was not tested.
void ModelCheckSection(HtmlPage& page, const calib::CalibrationResult& r) {
  const calib::ModelCheck& check = r.model_check_all_sightings ? *r.model_check_all_sightings : *r.model_check;
  page.Heading("Model check: what the model is missing");
  page.Paragraph(
      "For each term not estimated, the score (Lagrange-multiplier) test from the whitened residuals and "
      "Jacobians at the solution: T is chi-square with 1 degree of freedom when the data do not call for the "
      "term, scaled by the variance factor (" + Fixed(check.variance_factor, 3) + "). A term is flagged at p < " +
      Sci(check.threshold_p) + " (0.001 over the " + std::to_string(check.tested) +
      " terms tested, Bonferroni); the one-step estimate is what adding it would change. Computed on " +
      (check.sightings == "kept" ? std::string("the sightings kept by the robust solve")
                                 : "every sighting with the plain loss: the robust solve set aside too many "
                                   "(a model failure, see the warnings)") +
      ".");
  std::vector<std::vector<std::string>> rows = {
      {"term", "status", "score T", "p", "flagged", "one-step estimate &plusmn; 1-sigma"}};
  for (const calib::TermCheck& t : check.terms) {
    const geo::TermInfo& info = geo::InfoOf(t.term);
    std::vector<std::string> row = {"<code>" + Label(t.term) + "</code>", StatusName(t.status)};
    if (t.status == calib::TermCheck::Status::kTested) {
      row.push_back(Sci(t.score));
      row.push_back(Escape(calib::DescribeP(t.p_value)));
      row.push_back(t.flagged ? "<b>yes</b>" : "no");
      row.push_back(Fixed(t.one_step_estimate / info.internal_per_file_unit, info.decimals) + " &plusmn; " +
                    Fixed(t.one_step_std / info.internal_per_file_unit, info.decimals));
    } else {
      row.insert(row.end(), {"", "", "", Escape(t.why_not_tested)});
    }
    rows.push_back(row);
  }
  if (check.terms.empty()) {
    page.Paragraph("Every term of the model is estimated: there is nothing left to check.");
  } else {
    page.Table(rows);
  }
}

// The bundle's points: the adjusted control points, the tie targets solved
// for and the ones left out; and each term's prior and how much of it the
// flight kept.
void PointsAndPriorsSection(HtmlPage& page, const calib::CalibrationProblem& p, const calib::CalibrationResult& r,
                            bool has_user_prior) {
  const calib::NonlinearSummary& s = *r.nonlinear_summary;
  std::vector<std::vector<std::string>> adjusted = {
      {"control point", "shift east (m)", "shift north (m)", "shift up (m)", "survey sigma (m)"}};
  for (const calib::AdjustedTarget& t : s.adjusted_targets) {
    if (p.targets[t.target].is_tie()) continue;
    std::vector<std::string> row = {Escape(p.targets[t.target].id)};
    for (int k = 0; k < 3; ++k) {
      row.push_back(Fixed(t.shift_enu_m[k], 3) + " &plusmn; " + Fixed(std::sqrt(t.covariance_enu_m2(k, k)), 3));
    }
    row.push_back(Fixed(p.targets[t.target].sigma_m, 3));
    adjusted.push_back(row);
  }
  const bool any_left_out = std::any_of(r.tie_placements.begin(), r.tie_placements.end(),
                                        [](const calib::TiePlacement& t) { return !t.left_out.empty(); });
  if (adjusted.size() > 1 || !r.tie_targets.empty() || any_left_out) {
    page.Heading("The bundle's points");
    if (adjusted.size() > 1) {
      page.Paragraph("Control points surveyed with a sigma are parameters of the solve, with their survey as a "
                     "prior: the shift the flight and the survey agree on (1-sigma, marginal over the terms).");
      page.Table(adjusted);
    }
    if (!r.tie_targets.empty()) {
      page.Paragraph("Tie targets (unsurveyed features solved for with the calibration): position, 1-sigma east, "
                     "north and up (their sightings' noise and the calibration's uncertainty), sightings and "
                     "outliers." +
                     std::string(r.tie_targets.size() > 50 ? " The first 50; the calibration file lists all." : ""));
      std::vector<std::vector<std::string>> ties = {
          {"tie target", "lat (deg)", "lon (deg)", "height (m)", "std east (m)", "std north (m)", "std up (m)",
           "sightings (outliers)"}};
      for (std::size_t k = 0; k < r.tie_targets.size() && k < 50; ++k) {
        const calib::TieTarget& t = r.tie_targets[k];
        ties.push_back({Escape(p.targets[t.target].id), Fixed(t.position.lat_rad * geo::kDegPerRad, 8),
                        Fixed(t.position.lon_rad * geo::kDegPerRad, 8), Fixed(t.position.height_m, 2),
                        Fixed(std::sqrt(t.covariance_enu_m2(0, 0)), 3), Fixed(std::sqrt(t.covariance_enu_m2(1, 1)), 3),
                        Fixed(std::sqrt(t.covariance_enu_m2(2, 2)), 3),
                        std::to_string(t.sightings) + " (" + std::to_string(t.outliers) + ")"});
      }
      page.Table(ties);
    }
    if (any_left_out) {
      std::vector<std::vector<std::string>> left = {{"tie target left out", "sightings", "spread (deg)", "why"}};
      for (const calib::TiePlacement& t : r.tie_placements) {
        if (t.left_out.empty()) continue;
        left.push_back({Escape(p.targets[t.target].id), std::to_string(t.sightings), Fixed(t.spread_deg, 1),
                        Escape(t.left_out)});
      }
      page.Table(left);
    }
  }
  // Only when a prior was given: the default prior alone is 200 sizes wide
  // and its table says nothing but "the flight measured everything".
  if (has_user_prior && s.prior_share.size() == s.layout.size() && s.covariance.rows() == s.layout.size()) {
    page.Heading("Priors: what the flight measured");
    page.Paragraph("Each term's prior (a --prior file's, or the solve's weak default), its posterior, and the "
                   "share of its information that came from the prior: near 0, the flight measured the term; "
                   "near 1, its std is the prior's.");
    std::vector<std::vector<std::string>> priors = {{"term", "prior", "prior std", "posterior &plusmn; 1-sigma",
                                                     "prior share"}};
    for (int i = 0; i < s.layout.size(); ++i) {
      const geo::Term t = s.layout.term(i);
      const int d = geo::InfoOf(t).decimals;
      const double information = s.prior_information.rows() == s.layout.size() ? s.prior_information(i, i) : 0;
      priors.push_back({"<code>" + Label(t) + "</code>", s.prior_share[i] > 0.5 ? "<b>sets the std</b>" : "",
                        information > 0 ? Fixed(InFileUnits(t, 1 / std::sqrt(information)), d) : "none",
                        Fixed(InFileUnits(t, geo::At(s.values, t)), d) + " &plusmn; " +
                            Fixed(InFileUnits(t, std::sqrt(s.covariance(i, i))), d),
                        Sci(s.prior_share[i])});
    }
    page.Table(priors);
  }
}

// The path of --estimate auto: each term added, its score, the RMS after.
void AutoPathSection(HtmlPage& page, const calib::AutoEstimate& a) {
  const bool held_out = a.path.front().holdout_n > 0;
  page.Heading("Terms chosen by --estimate auto");
  page.Paragraph(
      "From the five angles, the most significant flagged term was added while the data could determine it, "
      "and the calibration solved again; the 3-D RMS after each step is on the " +
      std::string(held_out ? "held-out routes" : "solve set") + ".");
  std::vector<std::vector<std::string>> rows = {{"step", "term added", "score T", "p", "3-D RMS after (m)"}};
  int step = 0;
  for (const calib::AutoStep& s : a.path) {
    rows.push_back({std::to_string(step++),
                    s.start ? std::string("start: the five angles") : "<code>" + Label(s.term) + "</code>",
                    s.start ? "" : Sci(s.score), s.start ? "" : Escape(calib::DescribeP(s.p_value)),
                    Fixed(held_out ? s.holdout_after.rms_m : s.fit_after.rms_m, 2)});
  }
  page.Table(rows);
  for (const std::string& refused : a.refused) page.Paragraph("Left out: " + Escape(refused) + ".");
}

}  // namespace

// The uncertainty the calibration states for a target: its sightings'
// noise and the calibration's covariance (the file's when it is shown).
calib::TargetUncertainty StatedUncertainty(const CalibrationReportInput& in, const geo::SensorVector& after) {
  if (in.calibration == nullptr) {
    const calib::EstimateReport& chosen = in.result->chosen();
    return calib::TargetUncertainty(after, in.calibrate_options.noise, chosen.layout, chosen.covariance);
  }
  const calib::TermCovariance file =
      calib::InLayoutOrder(in.calibration->estimated, in.calibration->Covariance().value_or(Eigen::MatrixXd()));
  return calib::TargetUncertainty(after, in.calibrate_options.noise, file.layout, file.covariance);
}

// The RMS 3-D error the noise and the calibration's covariance predict for
// the sightings `set`: the floor no calibration goes below.
double NoiseFloorRms(const calib::CalibrationProblem& p, const std::vector<std::size_t>& set,
                     const calib::TargetUncertainty& uncertainty) {
  double sum = 0;
  std::size_t n = 0;
  for (const std::size_t i : set) {
    const calib::Observation& o = p.observations[i];
    if (o.kind != calib::ObservationKind::kRangedSighting) continue;
    sum += uncertainty.CovarianceInEnu(o.sighting, geo::EnuFrame(p.targets[o.target].position)).total().trace();
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : 0;
}

// What a reader asks first: did it work? The verdict with its cause and
// next step, then the errors before and after against the floor the noise
// sets, on the solve set and on the held-out routes.
void DidItWorkSection(HtmlPage& page, const CalibrationReportInput& in, const calib::CalibrationProblem& p,
                      const std::vector<std::size_t>& solve, const std::vector<std::size_t>& holdout,
                      const geo::SensorVector& after) {
  const std::string css = in.status.rfind("calibrated", 0) == 0 ? (in.status == "calibrated" ? "ok" : "caution") : "bad";
  std::string html = "<div class=\"verdict " + css + "\"><strong>Verdict: " + Escape(in.status.empty() ? "not recorded" : in.status) +
                     "</strong>";
  if (!in.cause.empty()) html += "<br>" + Escape(in.cause);
  if (!in.next.empty()) html += "<br>Next: " + Escape(in.next);
  if (!in.command.empty()) html += "<br><code>" + Escape(in.command) + "</code>";
  page.Raw(html + "</div>\n");
  const calib::TargetUncertainty uncertainty = StatedUncertainty(in, after);
  std::vector<std::vector<std::string>> rows = {{"sightings", "n", "3-D RMS before (m)", "3-D RMS after (m)",
                                                 "horizontal RMS after (m)", "predicted RMS (m): noise and calibration"}};
  for (const auto& [label, set] : {std::pair{"solve set", &solve}, std::pair{"held-out routes", &holdout}}) {
    if (set->empty()) continue;
    const calib::ValidationStatistics b = calib::Validate(p, *set, geo::SensorVector::Zero());
    const calib::ValidationStatistics a = calib::Validate(p, *set, after);
    rows.push_back({label, std::to_string(a.n), Fixed(b.rms_m, 2), Fixed(a.rms_m, 2), Fixed(a.horizontal_rms_m, 2),
                    Fixed(NoiseFloorRms(p, *set, uncertainty), 2)});
  }
  page.Heading("Did it work?");
  page.Table(rows);
  page.Paragraph(holdout.empty()
                     ? "No route was held out: the errors after are the fit, not a validation (calibrate "
                       "--holdout-routes leaves routes out to test on)."
                     : "The held-out routes' RMS after correction near the predicted RMS: the calibration holds on "
                       "sightings it did not see. Far above it: it does not.");
}

std::string CalibrationReportHtml(const CalibrationReportInput& in) {
  const calib::CalibrationResult& r = *in.result;
  // The problem with each tie target at its solved position (placed, when
  // left out): what the errors of its sightings are measured from.
  calib::CalibrationProblem solved_positions;
  const bool has_ties = in.inputs->tie_targets > 0;
  if (has_ties) {
    solved_positions = in.inputs->problem;
    const std::vector<geo::Geodetic> positions = calib::TargetPositions(solved_positions, r);
    for (std::size_t t = 0; t < positions.size(); ++t) solved_positions.targets[t].position = positions[t];
  }
  const calib::CalibrationProblem& p = has_ties ? solved_positions : in.inputs->problem;
  // Errors against the ground: the control points' sightings.
  const std::vector<std::size_t> control_solve = calib::ControlPointSightings(p, r.solve_set);
  const std::vector<std::size_t> control_holdout = calib::ControlPointSightings(p, r.holdout_set);
  const bool from_file = in.calibration != nullptr;
  const geo::SensorVector after = from_file ? in.calibration->values : r.chosen().values;

  HtmlPage page("eocal calibration report");
  page.Paragraph("Measurements <code>" + Escape(in.inputs->measurements_path) + "</code>, control points <code>" +
                 Escape(in.inputs->control_points_path.empty() ? std::string("(none)") : in.inputs->control_points_path) +
                 "</code>: " + std::to_string(r.solve_set.size()) + " sightings solved" +
                 (has_ties ? ", " + std::to_string(r.tie_targets.size()) + " of " +
                                 std::to_string(in.inputs->tie_targets) + " tie targets solved for"
                           : std::string()) +
                 (r.holdout_set.empty() ? std::string() : ", " + std::to_string(r.holdout_set.size()) + " held out") +
                 ". " +
                 (from_file ? "Corrected with <code>" + Escape(in.calibration_path) + "</code>."
                            : std::string("Corrected with the ") + r.chosen_method() + " estimate."));
  DidItWorkSection(page, in, p, control_solve, control_holdout, after);
  std::vector<std::string> warnings = from_file ? in.calibration->warnings : r.warnings;
  page.Warnings(warnings);

  page.Heading("Estimates (1-sigma)");
  std::vector<std::vector<std::string>> rows = {{"term"}};
  struct Column {
    std::string name;
    geo::SensorVector values, std;
  };
  std::vector<Column> columns;
  if (from_file) {
    columns.push_back({"file (" + in.calibration->method + ")", in.calibration->values,
                       in.calibration->std.value_or(geo::SensorVector::Zero())});
  }
  if (r.linear) columns.push_back({"linear (the paper's)", r.linear->values, r.linear->Std()});
  if (r.nonlinear) columns.push_back({"nonlinear", r.nonlinear->values, r.nonlinear->Std()});
  for (const Column& c : columns) rows[0].push_back(Escape(c.name));
  std::vector<geo::Term> shown = r.chosen().layout.terms();
  if (from_file) shown = in.calibration->estimated;
  for (const geo::Term t : shown) {
    std::vector<std::string> row = {"<code>" + Label(t) + "</code>"};
    const int d = geo::InfoOf(t).decimals;
    for (const Column& c : columns) {
      row.push_back(Fixed(InFileUnits(t, geo::At(c.values, t)), d) + " &plusmn; " +
                    Fixed(InFileUnits(t, geo::At(c.std, t)), d));
    }
    rows.push_back(row);
  }
  page.Table(rows);
  if (r.nonlinear_summary) {
    page.Paragraph("Variance factor " + Fixed(r.nonlinear_summary->variance_factor, 3) + " (" +
                   std::to_string(r.nonlinear_summary->degrees_of_freedom) +
                   " degrees of freedom; about 1 when the noise model fits). Condition number of the information " +
                   "(scaled by each term's characteristic size) " + Fixed(r.observability.condition_number, 0) +
                   ". Outliers: " + std::to_string(r.nonlinear_summary->outliers.size()) + ".");
  }
  const bool file_correlation = from_file && in.calibration->correlation &&
                                in.calibration->correlation->rows() == static_cast<Eigen::Index>(shown.size());
  const Eigen::MatrixXd correlation =
      file_correlation ? *in.calibration->correlation : calib::CorrelationOf(r.chosen().covariance);
  page.Chart(CorrelationChart(correlation, file_correlation ? shown : r.chosen().layout.terms()),
             "Correlation matrix of the estimate: dark red or blue cells (|r| near 1) are pairs the flight "
             "could not separate.");

  if (in.automatic) AutoPathSection(page, *in.automatic);
  if (r.model_check) ModelCheckSection(page, r);
  if (r.nonlinear_summary && r.nonlinear) {
    PointsAndPriorsSection(page, p, r, !in.calibrate_options.sensor.prior.empty());
  }

  page.Heading("Convergence");
  page.Chart(ConvergenceChart(calib::EstimatesAlongTheFlight(p, r.solve_set, in.calibrate_options),
                              in.calibrate_options.sensor.free,
                              in.calibrate_options.sensor.free == calib::ParameterLayout::PaperAngles(),
                              RouteStarts(p, r.solve_set)),
             "Each estimate from the first n sightings of the solve set in time order within each route (the "
             "paper's figures 7 and 11), the nonlinear one with its 1-sigma band: a curve that has not settled, "
             "or settles late, or a band that stays wide, marks a poorly determined term. Dotted lines mark where "
             "each route begins (named at the top): a jump there is a route that disagrees. Each panel's vertical "
             "axis spans the last third of the points (with half as much again each side): earlier points "
             "beyond it, from a few sightings, are cut at its edge.");

  page.Heading("Geo-location errors before and after correction");
  const Errors errors = ComputeErrors(p, after);
  std::vector<std::pair<std::string, std::vector<std::size_t>>> groups = {{"solve", control_solve}};
  std::map<std::string, std::vector<std::size_t>> by_route;
  for (const std::size_t i : control_holdout) by_route[p.observations[i].route].push_back(i);
  for (const auto& [route, set] : by_route) groups.push_back({"held-out " + route, set});
  page.Chart(BoxPlotChart(groups, errors),
             "Box plots of the longitude, latitude and altitude errors (target minus control point, metres "
             "east, north and up), before (grey) and after (blue), for the solve set and each held-out route "
             "(the paper's figures 8 and 12); below, the after boxes alone on their own scale." +
                 (control_solve.size() > kMaxDrawn ? std::string(" Each box is of an even subsample of its set (at "
                                                                 "most 1000 sightings): its quartiles to within a "
                                                                 "few percent.")
                                                   : std::string()));
  {
    // Each sighting's set: 0 solve, 1 held out, -1 neither (a tie target
    // left out, whose sightings are on no route's map).
    std::vector<int> held_out(p.observations.size(), -1);
    for (const std::size_t i : r.solve_set) held_out[i] = 0;
    for (const std::size_t i : r.holdout_set) held_out[i] = 1;
    bool crowded = false;
    page.Chart(MapChart(p, held_out, errors, r.tie_targets, /*close_up=*/false, &crowded),
               std::string("Plan view (km east and north of the first control point): where the aircraft was at "
                           "each sighting of the solve routes (blue; the held-out routes in the next chart, on the "
                           "same scale), the control "
                           "points and the tie targets solved for, and each control point's mean horizontal error "
                           "before (grey) and after (blue) correction, exaggerated by one factor: the bar in the "
                           "corner is the length of the error it is labelled with. The geometry the estimate came "
                           "from: headings, sides and ranges.") +
                   (crowded ? " The points are too close together to name at this scale: the next chart names them."
                            : "") +
                   SubsampleNote(p.observations.size()));
    if (!r.holdout_set.empty()) {
      page.Chart(MapChart(p, held_out, errors, r.tie_targets, /*close_up=*/false, nullptr, /*held_out_routes=*/true),
                 "The held-out routes (orange), on the same scale as the solve routes above, with the same points "
                 "and errors: beside them, not drawn over them." +
                     SubsampleNote(p.observations.size()));
    }
    if (crowded) {
      page.Chart(MapChart(p, held_out, errors, r.tie_targets, /*close_up=*/true),
                 "The points close up (metres east and north of the first control point), each named, with the "
                 "control points' mean horizontal errors before (grey) and after (blue) correction, exaggerated "
                 "by one factor (the bar).");
    }
  }
  page.Chart(ScatterChart(p, errors), "Horizontal scatter of the geo-located points around each control "
                                      "point, before and after correction (the paper's figure 14)." +
                                          SubsampleNote(control_solve.size() + control_holdout.size()));
  if (r.nonlinear_summary && r.nonlinear_summary->whitened_squared.size() == r.solve_set.size()) {
    page.Chart(ResidualChart(p, r.solve_set, *r.nonlinear_summary),
               "Whitened residuals of the solve set against gimbal azimuth, gimbal pitch and range, at the "
               "nonlinear solution: a trend left in any of them is systematic error the estimated terms do not "
               "model. The dashed line is the outlier threshold (chi-square 99.9 %, 3 dof)." +
                   SubsampleNote(r.solve_set.size()) + (r.solve_set.size() > kMaxDrawn ? " Every outlier is drawn." : ""));
  }

  if (!control_solve.empty()) {
    page.Chart(SignedResidualChart(p, control_solve, errors),
               "Signed residuals of the solve set after correction (target minus control point, metres along "
               "the track, across it to the right, and up) against gimbal azimuth, gimbal pitch, range, "
               "heading, speed and time, with a running median (red). A missing term shows as a trend the "
               "median follows: a latency as an along-track error of the same sign on every heading, "
               "proportional to the speed (the logged position is behind the aircraft); a range bias as an error along the line of sight (up and toward the aircraft) "
               "that changes with the gimbal pitch; a lever arm or a mounting angle as one that follows the "
               "heading. The model check above tests each term." +
                   SubsampleNote(control_solve.size(), kMaxDrawnPerPanel));
  }

  if (!control_holdout.empty()) {
    const calib::TargetUncertainty uncertainty = StatedUncertainty(in, after);
    page.Chart(Ce90Chart(p, control_holdout, errors, uncertainty, after),
               "CE90 and LE90 of the held-out targets after correction against slant range (km): each target's error "
               "(grey), the CE90 and LE90 the calibration predicts for it (its sightings' noise and the "
               "calibration's covariance; blue) and the errors' own 90th percentile per range bin (red). Red above "
               "blue: the stated uncertainty is optimistic." +
                   SubsampleNote(control_holdout.size()));
  }

  page.Heading("Statistics (the paper's tables 2 and 6, in metres)");
  std::vector<std::vector<std::string>> stats = {{"set", "n", "east sigma (m)", "east mean (m)", "north sigma (m)",
                                                  "north mean (m)", "up sigma (m)", "up mean (m)", "3-D RMS (m)",
                                                  "3-D |mean| (m)"}};
  std::vector<std::size_t> all_holdout = r.holdout_set;
  stats.push_back(StatisticsRow("solve, before", r.fit_before));
  stats.push_back(StatisticsRow("solve, after", calib::Validate(p, control_solve, after)));
  if (!control_holdout.empty()) {
    stats.push_back(StatisticsRow("held out, before", r.holdout_before));
    stats.push_back(StatisticsRow("held out, after", calib::Validate(p, control_holdout, after)));
  }
  page.Table(stats);

  page.Heading("Inputs, options, version");
  std::vector<std::vector<std::string>> inputs = {{"input", "rows", "SHA-256"}};
  inputs.push_back({"<code>" + Escape(in.inputs->measurements_path) + "</code>", std::to_string(in.inputs->measurement_rows),
                    "<span class=\"small\">" + io::Sha256OfFile(in.inputs->measurements_path) + "</span>"});
  if (!in.inputs->control_points_path.empty()) {
    inputs.push_back({"<code>" + Escape(in.inputs->control_points_path) + "</code>",
                      std::to_string(in.inputs->control_point_rows),
                      "<span class=\"small\">" + io::Sha256OfFile(in.inputs->control_points_path) + "</span>"});
  }
  if (from_file) {
    inputs.push_back({"<code>" + Escape(in.calibration_path) + "</code>", "",
                      "<span class=\"small\">" + io::Sha256OfFile(in.calibration_path) + "</span>"});
  }
  page.Table(inputs, "wrap");  // long paths and digests wrap within the page
  std::vector<std::vector<std::string>> options = {{"option", "value"}};
  for (const auto& [name, value] : in.options) options.push_back({Escape(name), Escape(value)});
  options.push_back({"eocal version", kVersion});
  page.Table(options, "wrap");
  return page.Html();
}

}  // namespace eocal::apps
