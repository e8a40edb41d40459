#include "statistics_output.h"

#include <cstdio>

#include "eocal/io/number.h"

namespace eocal::apps {

std::string StatisticsTable(const calib::ValidationStatistics& before,
                            const calib::ValidationStatistics& after) {
  std::string text;
  char line[160];
  std::snprintf(line, sizeof line, "  %-20s %13s %13s %9s %9s\n", "", "lon (deg)", "lat (deg)",
                "alt (m)", "3-D (m)");
  text += line;
  for (const auto& [label, s] : {std::pair{"before", &before}, std::pair{"after", &after}}) {
    std::snprintf(line, sizeof line, "  %-6s %-13s %13.7f %13.7f %9.2f %9.2f\n", label,
                  "sigma / rms", s->sigma.lon_deg, s->sigma.lat_deg, s->sigma.alt_m, s->rms_m);
    text += line;
    std::snprintf(line, sizeof line, "  %-6s %-13s %13.7f %13.7f %9.2f %9.2f\n", "",
                  "mean / |mean|", s->mean.lon_deg, s->mean.lat_deg, s->mean.alt_m, s->mean_m);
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
  return node;
}

}  // namespace eocal::apps
