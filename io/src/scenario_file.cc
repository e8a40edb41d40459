#include "eocal/io/scenario_file.h"

#include <algorithm>
#include <cmath>

#include "eocal/geo/units.h"
#include "eocal/io/noise_file.h"
#include "eocal/io/yaml_reader.h"

namespace eocal::io {
namespace {

using geo::kRadPerDeg;

class ScenarioReader {
 public:
  explicit ScenarioReader(const std::string& path) : file_(path) {}

  geo::Scenario Read() {
    file_.RequireFormat(kScenarioFormat);
    const YAML::Node& root = file_.root();
    geo::Scenario s;
    if (const YAML::Node n = root["name"]) s.name = file_.String(n, "key 'name'");
    if (const YAML::Node n = root["seed"]) {
      const double seed = file_.Number(n, "key 'seed'");
      if (seed < 0 || seed != std::floor(seed)) file_.Fail(n, "key 'seed': expected a whole number >= 0");
      s.seed = static_cast<std::uint64_t>(seed);
    }
    if (const YAML::Node n = root["speed_mps"]) s.speed_mps = Positive(n, "speed_mps");
    if (const YAML::Node n = root["turn_s"]) s.turn_s = NonNegative(n, "turn_s");
    file_.PaperAnglesDeg(file_.Require(root, "truth_deg"), "truth_deg", s.truth);
    if (const YAML::Node n = root["noise"]) s.noise = ReadNoiseMap(file_, n, "noise");
    std::vector<geo::Term> terms;
    if (const YAML::Node n = root["truth_terms"]) terms = file_.TermValues(n, "truth_terms", false, s.truth);
    if (const YAML::Node n = root["lever_arm_m"]) {
      for (const geo::Term t : terms) {
        if (geo::IsLeverArm(t)) {
          file_.Fail(n, "key 'lever_arm_m' and key 'truth_terms." + std::string(geo::KeyOf(t)) +
                            "' both give the lever arm; keep one");
        }
      }
      const std::vector<double> xyz = file_.Numbers(n, 3, "key 'lever_arm_m'");
      for (int k = 0; k < 3; ++k) geo::At(s.truth, geo::kLeverArmTerms[k]) = xyz[k];
    }
    if (const YAML::Node n = root["gimbal_limits"]) ReadLimits(n, s.gimbal_limits);
    if (const YAML::Node n = root["outliers"]) ReadOutliers(n, s.outliers);
    geo::AttitudeModel defaults;
    if (const YAML::Node n = root["attitude"]) ReadAttitude(n, "attitude", defaults, nullptr);

    const YAML::Node points = file_.Require(root, "control_points");
    file_.RequireSequence(points, "key 'control_points'");
    for (const YAML::Node& p : points) s.control_points.push_back(ReadPoint(p, s, false));
    if (const YAML::Node ties = root["tie_targets"]) {
      file_.RequireSequence(ties, "key 'tie_targets'");
      for (const YAML::Node& p : ties) s.control_points.push_back(ReadPoint(p, s, true));
    }
    const YAML::Node segments = file_.Require(root, "segments");
    file_.RequireSequence(segments, "key 'segments'");
    if (segments.size() == 0) file_.Fail(segments, "key 'segments': the flight needs at least one");
    for (const YAML::Node& seg : segments) s.segments.push_back(ReadSegment(seg, s, defaults));
    if (const YAML::Node n = root["laser_off_fraction"]) {
      s.laser_off_fraction = file_.Number(n, "key 'laser_off_fraction'");
      if (!(s.laser_off_fraction >= 0 && s.laser_off_fraction <= 1)) {
        file_.Fail(n, "key 'laser_off_fraction': must be in [0, 1]");
      }
    }
    if (const YAML::Node n = root["angle_only_routes"]) {
      file_.RequireSequence(n, "key 'angle_only_routes'");
      for (const YAML::Node& r : n) {
        const std::string route = r.as<std::string>();
        const bool flown = std::any_of(s.segments.begin(), s.segments.end(),
                                       [&](const geo::Segment& seg) { return seg.route == route; });
        if (!flown) file_.Fail(r, "key 'angle_only_routes': '" + route + "' is no segment's route");
        s.angle_only_routes.push_back(route);
      }
    }
    return s;
  }

 private:
  double Positive(const YAML::Node& n, const std::string& key) {
    const double v = file_.Number(n, "key '" + key + "'");
    if (!(v > 0)) file_.Fail(n, "key '" + key + "': must be > 0");
    return v;
  }
  double NonNegative(const YAML::Node& n, const std::string& key) {
    const double v = file_.Number(n, "key '" + key + "'");
    if (v < 0) file_.Fail(n, "key '" + key + "': must be >= 0");
    return v;
  }

  // [lat_deg, lon_deg] with the measurements' ranges.
  geo::Geodetic LatLon(const YAML::Node& node, const std::string& key) {
    const std::vector<double> v = file_.Numbers(node, 2, "key '" + key + "' ([lat_deg, lon_deg])");
    if (v[0] < -90 || v[0] > 90) file_.Fail(node, "key '" + key + "': latitude outside [-90, 90] degrees");
    if (v[1] < -180 || v[1] >= 360) file_.Fail(node, "key '" + key + "': longitude outside [-180, 360) degrees");
    return {v[0] * kRadPerDeg, v[1] * kRadPerDeg, 0};
  }

  void ReadLimits(const YAML::Node& n, geo::GimbalLimits& l) {
    file_.RequireMap(n, "key 'gimbal_limits'");
    auto get = [&](const char* key, double& rad) {
      if (const YAML::Node v = n[key]) rad = file_.Number(v, std::string("key 'gimbal_limits.") + key + "'") * kRadPerDeg;
    };
    get("pitch_min_deg", l.pitch_min_rad);
    get("pitch_max_deg", l.pitch_max_rad);
    get("azimuth_min_deg", l.azimuth_min_rad);
    get("azimuth_max_deg", l.azimuth_max_rad);
    if (!(l.pitch_min_rad < l.pitch_max_rad) || !(l.azimuth_min_rad < l.azimuth_max_rad)) {
      file_.Fail(n, "key 'gimbal_limits': each minimum must be below its maximum");
    }
  }

  void ReadOutliers(const YAML::Node& n, geo::OutlierModel& o) {
    file_.RequireMap(n, "key 'outliers'");
    const YAML::Node f = file_.Require(n, "fraction");
    o.fraction = file_.Number(f, "key 'outliers.fraction'");
    if (o.fraction < 0 || o.fraction > 1) file_.Fail(f, "key 'outliers.fraction': must be in [0, 1]");
    if (const YAML::Node v = n["shortfall_min_m"]) o.shortfall_min_m = NonNegative(v, "outliers.shortfall_min_m");
    if (const YAML::Node v = n["shortfall_max_m"]) o.shortfall_max_m = NonNegative(v, "outliers.shortfall_max_m");
    if (o.shortfall_min_m > o.shortfall_max_m) {
      file_.Fail(n, "key 'outliers': shortfall_min_m must not exceed shortfall_max_m");
    }
  }

  // Reads the angles present in `n` over `a`; sets *roll_given if roll's mean is given.
  void ReadAttitude(const YAML::Node& n, const std::string& where, geo::AttitudeModel& a,
                    bool* roll_given) {
    file_.RequireMap(n, "key '" + where + "'");
    for (const auto& [key, angle] : {std::pair{"crab_deg", &a.crab}, std::pair{"roll_deg", &a.roll},
                                     std::pair{"pitch_deg", &a.pitch}}) {
      const YAML::Node v = n[key];
      if (!v) continue;
      const std::string name = where + "." + key;
      file_.RequireMap(v, "key '" + name + "'");
      if (const YAML::Node m = v["mean"]) {
        angle->mean_rad = file_.Number(m, "key '" + name + ".mean'") * kRadPerDeg;
        if (roll_given && angle == &a.roll) *roll_given = true;
      }
      if (const YAML::Node m = v["sigma"]) angle->sigma_rad = NonNegative(m, name + ".sigma") * kRadPerDeg;
      if (const YAML::Node m = v["correlation_s"]) angle->correlation_s = Positive(m, name + ".correlation_s");
    }
  }

  geo::ScenarioPoint ReadPoint(const YAML::Node& p, const geo::Scenario& s, bool tie) {
    const std::string what = tie ? "a tie target" : "a control point";
    file_.RequireMap(p, what);
    geo::ScenarioPoint point;
    point.tie = tie;
    const YAML::Node id = file_.Require(p, "id");
    point.id = file_.String(id, "key 'id'");
    if (point.id.empty()) file_.Fail(id, "key 'id': " + what + " needs an id");
    for (const geo::ScenarioPoint& other : s.control_points) {
      if (other.id == point.id) file_.Fail(id, "key 'id' value '" + point.id + "': duplicate id");
    }
    const YAML::Node lat = file_.Require(p, "lat_deg"), lon = file_.Require(p, "lon_deg");
    const double lat_deg = file_.Number(lat, "key 'lat_deg'"), lon_deg = file_.Number(lon, "key 'lon_deg'");
    if (lat_deg < -90 || lat_deg > 90) file_.Fail(lat, "key 'lat_deg': latitude outside [-90, 90] degrees");
    if (lon_deg < -180 || lon_deg >= 360) file_.Fail(lon, "key 'lon_deg': longitude outside [-180, 360) degrees");
    point.position = {lat_deg * kRadPerDeg, lon_deg * kRadPerDeg,
                      file_.Number(file_.Require(p, "height_m"), "key 'height_m'")};
    if (const YAML::Node sigma = p["sigma_m"]) {
      if (tie) file_.Fail(sigma, "key 'sigma_m': a tie target is not surveyed (make it a control point)");
      point.sigma_m = NonNegative(sigma, "sigma_m");
    }
    return point;
  }

  geo::Segment ReadSegment(const YAML::Node& n, const geo::Scenario& s,
                           const geo::AttitudeModel& defaults) {
    file_.RequireMap(n, "a segment");
    geo::Segment seg;
    seg.route = file_.String(file_.Require(n, "route"), "key 'route'");
    const YAML::Node use = file_.Require(n, "use");
    const std::string use_text = file_.String(use, "key 'use'");
    if (use_text != "solve" && use_text != "validate") {
      file_.Fail(use, "key 'use' value '" + use_text + "': expected 'solve' or 'validate'");
    }
    seg.validate = use_text == "validate";
    const YAML::Node target = file_.Require(n, "target");
    seg.target = file_.String(target, "key 'target'");
    bool known = false;
    for (const geo::ScenarioPoint& p : s.control_points) known |= p.id == seg.target;
    if (!known) {
      file_.Fail(target, "key 'target' value '" + seg.target + "': no control point or tie target with this id");
    }
    seg.height_m = file_.Number(file_.Require(n, "height_m"), "key 'height_m'");
    if (const YAML::Node v = n["speed_mps"]) seg.speed_mps = Positive(v, "speed_mps");

    const YAML::Node line = n["line"], orbit = n["orbit"];
    if (bool(line) == bool(orbit)) file_.Fail(n, "a segment needs exactly one of 'line' and 'orbit'");
    if (line) {
      file_.RequireMap(line, "key 'line'");
      seg.kind = geo::Segment::Kind::kLine;
      seg.start = LatLon(file_.Require(line, "from"), "line.from");
      seg.end = LatLon(file_.Require(line, "to"), "line.to");
      if (const YAML::Node d = line["direction"]) {
        const std::string text = file_.String(d, "key 'line.direction'");
        if (text == "forward") seg.direction = geo::Segment::Direction::kForward;
        else if (text == "backward") seg.direction = geo::Segment::Direction::kBackward;
        else if (text == "both") seg.direction = geo::Segment::Direction::kBoth;
        else file_.Fail(d, "key 'line.direction' value '" + text + "': expected forward, backward or both");
      }
    } else {
      file_.RequireMap(orbit, "key 'orbit'");
      seg.kind = geo::Segment::Kind::kOrbit;
      seg.centre = LatLon(file_.Require(orbit, "centre"), "orbit.centre");
      seg.radius_m = Positive(file_.Require(orbit, "radius_m"), "orbit.radius_m");
      if (const YAML::Node d = orbit["direction"]) {
        const std::string text = file_.String(d, "key 'orbit.direction'");
        if (text != "clockwise" && text != "counterclockwise") {
          file_.Fail(d, "key 'orbit.direction' value '" + text + "': expected clockwise or counterclockwise");
        }
        seg.clockwise = text == "clockwise";
      }
      if (const YAML::Node t = orbit["turns"]) seg.turns = Positive(t, "orbit.turns");
    }

    int spacings = 0;
    if (const YAML::Node v = n["count"]) {
      const double count = file_.Number(v, "key 'count'");
      if (count < 1 || count != std::floor(count)) file_.Fail(v, "key 'count': expected a whole number >= 1");
      seg.spacing.count = static_cast<int>(count);
      ++spacings;
    }
    if (const YAML::Node v = n["every_m"]) seg.spacing.every_m = Positive(v, "every_m"), ++spacings;
    if (const YAML::Node v = n["every_s"]) seg.spacing.every_s = Positive(v, "every_s"), ++spacings;
    if (spacings != 1) file_.Fail(n, "a segment needs exactly one of 'count', 'every_m' and 'every_s'");

    seg.attitude = defaults;
    if (const YAML::Node a = n["attitude"]) ReadAttitude(a, "attitude", seg.attitude, &seg.roll_given);
    return seg;
  }

  YamlFile file_;
};

}  // namespace

geo::Scenario ReadScenarioFile(const std::string& path) { return ScenarioReader(path).Read(); }

}  // namespace eocal::io
