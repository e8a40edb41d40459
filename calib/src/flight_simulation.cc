#include "eocal/calib/flight_simulation.h"

#include <cmath>
#include <functional>
#include <numbers>

#include "eocal/calib/simulation.h"
#include "eocal/geo/pointing.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {
namespace {

constexpr double kGravity_mps2 = 9.80665;

// A first-order Gauss-Markov process, started in its stationary state.
class GaussMarkov {
 public:
  GaussMarkov(const geo::RandomAngle& a, std::mt19937_64& rng) : a_(a), rng_(rng) {
    x_ = a_.sigma_rad * gauss_(rng_);
  }
  double At(double t) {
    if (started_) {
      const double rho = std::exp(-(t - t_) / a_.correlation_s);
      x_ = rho * x_ + a_.sigma_rad * std::sqrt(std::max(0.0, 1 - rho * rho)) * gauss_(rng_);
    }
    started_ = true;
    t_ = t;
    return a_.mean_rad + x_;
  }

 private:
  geo::RandomAngle a_;
  std::mt19937_64& rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  double x_ = 0, t_ = 0;
  bool started_ = false;
};

// A point on the path and the direction of travel there, as east-north in
// the frame of the path's reference point, with the distance along it.
struct PathPoint {
  Eigen::Vector2d east_north;
  double track_rad;  // from north, to the east
};

// Positions (s in [0, length]) along a line or an orbit.
struct Path {
  geo::EnuFrame frame;
  double length_m = 0;
  std::function<PathPoint(double)> at;
};

std::vector<Path> PathsOf(const geo::Segment& seg) {
  std::vector<Path> paths;
  if (seg.kind == geo::Segment::Kind::kLine) {
    const geo::EnuFrame frame({seg.start.lat_rad, seg.start.lon_rad, seg.height_m});
    const Eigen::Vector3d end = frame.EnuFromEcef(
        geo::EcefFromGeodetic({seg.end.lat_rad, seg.end.lon_rad, seg.height_m}));
    const Eigen::Vector2d a(0, 0), b = end.head<2>();
    const double length = (b - a).norm();
    auto line = [frame, length](Eigen::Vector2d from, Eigen::Vector2d to) {
      const Eigen::Vector2d u = (to - from) / length;
      return Path{frame, length, [from, u](double s) {
                    return PathPoint{from + s * u, std::atan2(u.x(), u.y())};
                  }};
    };
    if (seg.direction != geo::Segment::Direction::kBackward) paths.push_back(line(a, b));
    if (seg.direction != geo::Segment::Direction::kForward) paths.push_back(line(b, a));
  } else {
    const geo::EnuFrame frame({seg.centre.lat_rad, seg.centre.lon_rad, seg.height_m});
    const double r = seg.radius_m, sign = seg.clockwise ? 1.0 : -1.0;
    paths.push_back(Path{frame, 2 * std::numbers::pi * r * seg.turns, [r, sign](double s) {
                           const double theta = sign * s / r;  // from north, clockwise positive
                           return PathPoint{{r * std::sin(theta), r * std::cos(theta)},
                                            theta + sign * std::numbers::pi / 2};
                         }});
  }
  return paths;
}

}  // namespace

SimulatedFlight FlyScenario(const geo::Scenario& scenario, std::uint64_t seed) {
  SimulatedFlight flight;
  CalibrationProblem& p = flight.problem;
  for (const geo::ScenarioPoint& cp : scenario.control_points) {
    p.control_points.push_back({cp.id, cp.position, cp.sigma_m});
  }
  std::mt19937_64 rng(seed);
  const geo::SensorModel truth = geo::SensorModelFrom(scenario.truth);
  const geo::GimbalLimits& limits = scenario.gimbal_limits;
  double time_s = 0;
  for (const geo::Segment& seg : scenario.segments) {
    int target = 0;
    while (p.control_points[target].id != seg.target) ++target;
    const Eigen::Vector3d target_in_ecef = geo::EcefFromGeodetic(p.control_points[target].position);
    geo::AttitudeModel attitude = seg.attitude;
    if (seg.kind == geo::Segment::Kind::kOrbit && !seg.roll_given) {
      // A coordinated turn: tan(bank) = v^2 / (g r), right wing down turning right.
      attitude.roll.mean_rad = (seg.clockwise ? 1 : -1) *
                               std::atan(scenario.speed_mps * scenario.speed_mps /
                                         (kGravity_mps2 * seg.radius_m));
    }
    for (const Path& path : PathsOf(seg)) {
      GaussMarkov crab(attitude.crab, rng), roll(attitude.roll, rng), pitch(attitude.pitch, rng);
      double step_m = seg.spacing.every_m > 0   ? seg.spacing.every_m
                      : seg.spacing.every_s > 0 ? seg.spacing.every_s * scenario.speed_mps
                                                : path.length_m / seg.spacing.count;
      const int n = seg.spacing.count > 0 ? seg.spacing.count
                                          : static_cast<int>(std::floor(path.length_m / step_m));
      for (int k = 0; k < n; ++k) {
        const double s = (k + 0.5) * step_m;
        const double t = time_s + s / scenario.speed_mps;
        const PathPoint at = path.at(s);
        const geo::Geodetic where = geo::GeodeticFromEcef(
            path.frame.EcefFromEnu({at.east_north.x(), at.east_north.y(), 0}));
        geo::Sighting pose;
        pose.lat_rad = where.lat_rad;
        pose.lon_rad = where.lon_rad;
        pose.height_m = seg.height_m;
        // As a POS reports it: in [0, 2 pi).
        const double two_pi = 2 * std::numbers::pi;
        pose.yaw_rad = std::fmod(std::fmod(at.track_rad + crab.At(t), two_pi) + two_pi, two_pi);
        pose.roll_rad = roll.At(t);
        pose.pitch_rad = pitch.At(t);
        const Eigen::Vector3d platform = geo::EcefFromGeodetic({pose.lat_rad, pose.lon_rad, pose.height_m});
        const geo::GimbalReading<double> reading =
            geo::PointAt(pose, platform, target_in_ecef, truth);
        if (reading.gimbal_pitch_rad < limits.pitch_min_rad ||
            reading.gimbal_pitch_rad > limits.pitch_max_rad ||
            reading.gimbal_azimuth_rad < limits.azimuth_min_rad ||
            reading.gimbal_azimuth_rad > limits.azimuth_max_rad) {
          ++flight.dropped_by_gimbal_limits;
          continue;
        }
        Observation o;
        o.sighting = pose;
        o.sighting.gimbal_azimuth_rad = reading.gimbal_azimuth_rad;
        o.sighting.gimbal_pitch_rad = reading.gimbal_pitch_rad;
        o.sighting.range_m = reading.range_m;
        o.control_point = target;
        o.route = seg.route;
        o.time_s = t;
        o.line = p.observations.size() + 2;
        p.observations.push_back(o);
        flight.for_validation.push_back(seg.validate);
      }
      time_s += path.length_m / scenario.speed_mps + scenario.turn_s;
    }
  }
  return flight;
}

NoisyFlight AddMeasurementNoise(const SimulatedFlight& flight, const geo::Scenario& scenario,
                                std::mt19937_64& rng) {
  NoisyFlight noisy;
  noisy.problem = flight.problem;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const geo::OutlierModel& outliers = scenario.outliers;
  for (std::size_t i = 0; i < noisy.problem.observations.size(); ++i) {
    geo::Sighting& s = noisy.problem.observations[i].sighting;
    AddNoise(scenario.noise, rng, s);
    if (outliers.fraction > 0 && uniform(rng) < outliers.fraction) {
      const double shortfall = outliers.shortfall_min_m +
                               (outliers.shortfall_max_m - outliers.shortfall_min_m) * uniform(rng);
      // A nearer return, but still a return: never closer than a metre.
      s.range_m = std::max(1.0, s.range_m - shortfall);
      noisy.outliers.push_back(i);
    }
  }
  return noisy;
}

std::vector<std::size_t> ObservationsFor(const SimulatedFlight& flight, bool validation) {
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < flight.for_validation.size(); ++i) {
    if (flight.for_validation[i] == validation) indices.push_back(i);
  }
  return indices;
}

}  // namespace eocal::calib
