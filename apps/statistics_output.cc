#include "statistics_output.h"

#include <cstdio>

#include "eocal/io/number.h"

namespace eocal::apps {

std::string StatisticsTable(const calib::ValidationStatistics& before,
                            const calib::ValidationStatistics& after) {
  std::string text;
  char line[200];
  // Metres at each control point (east, north, up); the paper's degrees
  // are in the files (StatisticsYaml, StatisticsJson).
  // Metres first (what a user reads), then the paper's table's longitude
  // and latitude in degrees (the contract's columns, as the files hold them).
  std::snprintf(line, sizeof line, "  %-20s %10s %10s %10s %15s %10s %12s %12s\n", "", "east (m)", "north (m)",
                "up (m)", "horizontal (m)", "3-D (m)", "lon (deg)", "lat (deg)");
  text += line;
  for (const auto& [label, s] : {std::pair{"before", &before}, std::pair{"after", &after}}) {
    std::snprintf(line, sizeof line, "  %-6s %-13s %10.2f %10.2f %10.2f %15.2f %10.2f %12.7f %12.7f\n", label,
                  "sigma / rms", s->sigma_enu_m.x(), s->sigma_enu_m.y(), s->sigma_enu_m.z(), s->horizontal_rms_m,
                  s->rms_m, s->sigma.lon_deg, s->sigma.lat_deg);
    text += line;
    std::snprintf(line, sizeof line, "  %-6s %-13s %10.2f %10.2f %10.2f %15.2f %10.2f %12.7f %12.7f\n", "",
                  "mean / |mean|", s->mean_enu_m.x(), s->mean_enu_m.y(), s->mean_enu_m.z(),
                  s->mean_enu_m.head<2>().norm(), s->mean_m, s->mean.lon_deg, s->mean.lat_deg);
    text += line;
  }
  std::snprintf(line, sizeof line, "  (%zu sightings)\n", after.n);
  text += line;
  return text;
}

nlohmann::json StatisticsJson(const calib::ValidationStatistics& s) {
  return {{"rms_m", s.rms_m},
          {"mean_m", s.mean_m},
          {"sigma", {{"lon_deg", s.sigma.lon_deg}, {"lat_deg", s.sigma.lat_deg}, {"alt_m", s.sigma.alt_m}}},
          {"mean", {{"lon_deg", s.mean.lon_deg}, {"lat_deg", s.mean.lat_deg}, {"alt_m", s.mean.alt_m}}},
          {"horizontal_rms_m", s.horizontal_rms_m},
          {"sigma_enu_m", {{"east", s.sigma_enu_m.x()}, {"north", s.sigma_enu_m.y()}, {"up", s.sigma_enu_m.z()}}},
          {"mean_enu_m", {{"east", s.mean_enu_m.x()}, {"north", s.mean_enu_m.y()}, {"up", s.mean_enu_m.z()}}},
          {"n", s.n}};
}

YAML::Node StatisticsYaml(const calib::ValidationStatistics& s) {
  YAML::Node node;
  node["n"] = s.n;
  node["rms_m"] = io::FormatDouble(s.rms_m);
  node["mean_m"] = io::FormatDouble(s.mean_m);
  node["sigma"]["lon_deg"] = io::FormatDouble(s.sigma.lon_deg);
  node["sigma"]["lat_deg"] = io::FormatDouble(s.sigma.lat_deg);
  node["sigma"]["alt_m"] = io::FormatDouble(s.sigma.alt_m);
  node["mean"]["lon_deg"] = io::FormatDouble(s.mean.lon_deg);
  node["mean"]["lat_deg"] = io::FormatDouble(s.mean.lat_deg);
  node["mean"]["alt_m"] = io::FormatDouble(s.mean.alt_m);
  node["horizontal_rms_m"] = io::FormatDouble(s.horizontal_rms_m);
  const char* axes[3] = {"east", "north", "up"};
  for (int k = 0; k < 3; ++k) node["sigma_enu_m"][axes[k]] = io::FormatDouble(s.sigma_enu_m[k]);
  for (int k = 0; k < 3; ++k) node["mean_enu_m"][axes[k]] = io::FormatDouble(s.mean_enu_m[k]);
  return node;
}

}  // namespace eocal::apps
