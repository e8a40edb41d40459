// A simulated calibration flight: what `eocal simulate`, `montecarlo` and
// `plan` are given (read from YAML by io/scenario_file.h). Data only, in
// eocal's internal units (radians, metres, seconds).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "eocal/geo/sensor_model.h"
#include "eocal/geo/sighting_noise.h"
#include "eocal/geo/wgs84.h"

namespace eocal::geo {

/// A point the flight sights: a surveyed control point, or a tie target
/// (an unsurveyed feature; its position is the truth, not given to the
/// calibration).
struct ScenarioPoint {
  std::string id;
  Geodetic position;
  double sigma_m = 0;  ///< 1-sigma survey uncertainty per axis (m)
  bool tie = false;
};

/// An angle the POS reports: a mean plus a slowly varying random part, a
/// first-order Gauss-Markov process (stationary standard deviation sigma,
/// correlation time tau: successive values at dt apart correlate by
/// exp(-dt / tau)).
struct RandomAngle {
  double mean_rad = 0;
  double sigma_rad = 0;
  double correlation_s = 30;
};

/// The attitude the POS reports along a segment: yaw is the track plus the
/// crab angle.
struct AttitudeModel {
  RandomAngle crab, roll, pitch;
};

/// How sightings are spaced along a segment: exactly one of these is > 0.
struct Spacing {
  double every_m = 0;
  double every_s = 0;
  int count = 0;
};

/// One flight line or orbit, sighting one control point.
struct Segment {
  enum class Kind { kLine, kOrbit };
  enum class Direction { kForward, kBackward, kBoth };  ///< lines
  std::string route;       ///< route label written to the measurements
  bool validate = false;   ///< a validation route (else: for solving)
  std::string target;      ///< control point or tie target id
  Kind kind = Kind::kLine;
  Geodetic start, end;     ///< line waypoints (heights ignored)
  Direction direction = Direction::kForward;
  Geodetic centre;         ///< orbit centre (height ignored)
  double radius_m = 0;     ///< orbit radius
  bool clockwise = true;   ///< orbit direction, seen from above
  double turns = 1;        ///< orbit length in turns
  double height_m = 0;     ///< ellipsoidal height flown (m)
  double speed_mps = 0;    ///< ground speed (m/s); 0: the scenario's
  Spacing spacing;
  AttitudeModel attitude;
  bool roll_given = false;  ///< orbit roll mean given (else: the coordinated-turn bank)
};

/// What the gimbal can reach; sightings past it are dropped and counted.
struct GimbalLimits {
  double pitch_min_rad = 0;
  double pitch_max_rad = std::numbers::pi;
  double azimuth_min_rad = -std::numbers::pi;
  double azimuth_max_rad = std::numbers::pi;
};

/// A fraction of the laser ranges replaced by a nearer return (something
/// between the platform and the point): the range is shortened by a
/// uniform draw in [shortfall_min_m, shortfall_max_m].
struct OutlierModel {
  double fraction = 0;
  double shortfall_min_m = 200;
  double shortfall_max_m = 800;
};

struct Scenario {
  std::string name;
  std::uint64_t seed = 1;  ///< default seed (the command line may override it)
  /// The control points, then the tie targets (ScenarioPoint::tie): every
  /// point a segment may sight.
  std::vector<ScenarioPoint> control_points;
  /// The true terms (internal units); a non-zero time_offset_s is flown as a
  /// latency: each POS record holds the state that much earlier.
  SensorVector truth = SensorVector::Zero();
  SightingNoise noise;     ///< default: the paper's Table 1
  double speed_mps = 50;   ///< ground speed along every segment that gives none
  double turn_s = 120;     ///< time between the end of a segment and the start of the next
  GimbalLimits gimbal_limits;
  OutlierModel outliers;
  /// Sightings without a laser range (docs/formats.md, scenario): each
  /// sighting's laser is off with this probability, and on every sighting
  /// of these routes.
  double laser_off_fraction = 0;
  std::vector<std::string> angle_only_routes;
  std::vector<Segment> segments;
};

}  // namespace eocal::geo
