#include "model_check_output.h"

#include <cstdio>

#include "eocal/calib/checks/observability.h"
#include "eocal/io/number.h"

namespace eocal::apps {

const char* StatusName(calib::TermCheck::Status status) {
  switch (status) {
    case calib::TermCheck::Status::kTested:
      return "tested";
    case calib::TermCheck::Status::kNeedsMotion:
      return "not tested: needs motion columns";
    case calib::TermCheck::Status::kNoEffect:
      return "not tested: no effect";
    case calib::TermCheck::Status::kConfounded:
      return "not tested: confounded";
  }
  return "?";
}

YAML::Node ModelCheckYaml(const calib::ModelCheck& check) {
  YAML::Node node;
  node["test"] = "score (Lagrange multiplier), chi-square 1 dof, scaled by the variance factor";
  node["sightings"] = check.sightings;
  node["variance_factor"] = io::FormatDouble(check.variance_factor);
  node["tested"] = check.tested;
  node["family_p"] = io::FormatDouble(check.threshold_p * std::max(1, check.tested));
  node["threshold_p"] = io::FormatDouble(check.threshold_p);
  for (const calib::TermCheck& t : check.terms) {
    const geo::TermInfo& info = geo::InfoOf(t.term);
    YAML::Node term;
    term["status"] = StatusName(t.status);
    if (t.status == calib::TermCheck::Status::kTested) {
      term["score"] = io::FormatDouble(t.score);
      term["p_value"] = io::FormatDouble(t.p_value);
      term["flagged"] = t.flagged;
      term["correlation"] = io::FormatDouble(t.correlation);
      term["one_step_estimate"] = io::FormatDouble(t.one_step_estimate / info.internal_per_file_unit);
      term["one_step_std"] = io::FormatDouble(t.one_step_std / info.internal_per_file_unit);
      term["unit"] = std::string(info.unit);
    } else {
      term["why"] = t.why_not_tested;
    }
    node["terms"][std::string(info.key)] = term;
  }
  return node;
}

std::string ModelCheckTable(const calib::ModelCheck& check) {
  std::string text;
  char line[256];
  std::snprintf(line, sizeof line,
                "model check (on %s; the score test of each term not estimated, %d tested, flagged "
                "below p %.2g):\n",
                check.sightings == "kept" ? "the sightings kept" : "every sighting, plain loss", check.tested,
                check.threshold_p);
  text += line;
  for (const calib::TermCheck& t : check.terms) {
    const geo::TermInfo& info = geo::InfoOf(t.term);
    if (t.status == calib::TermCheck::Status::kTested) {
      std::snprintf(line, sizeof line, "  %-20s score %10.1f  %-14s %s\n", std::string(info.key).c_str(), t.score,
                    calib::DescribeP(t.p_value).c_str(),
                    t.flagged ? ("FLAGGED, about " + calib::FormatTermValue(t.term, t.one_step_estimate)).c_str() : "");
    } else {
      std::snprintf(line, sizeof line, "  %-20s %s\n", std::string(info.key).c_str(), StatusName(t.status));
    }
    text += line;
  }
  return text;
}

}  // namespace eocal::apps
