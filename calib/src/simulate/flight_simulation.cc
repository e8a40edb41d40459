#include "eocal/calib/simulate/flight_simulation.h"

#include <cmath>
#include <algorithm>
#include <functional>
#include <numbers>

#include "eocal/calib/simulate/simulation.h"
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

// A slowly varying angle as a smooth function of time: the Gauss-Markov
// draws at the sightings' times (uniformly spaced by h), joined by cubic
// Hermite pieces with Catmull-Rom tangents, so that the attitude has a rate
// (what a POS logs, and what the latency term needs) and passes exactly
// through the draws.
class SmoothAngle {
 public:
  SmoothAngle(double t0, double h, std::vector<double> samples) : t0_(t0), h_(h), x_(std::move(samples)) {
    const std::size_t n = x_.size();
    m_.assign(n, 0.0);
    for (std::size_t k = 0; n >= 2 && k < n; ++k) {
      const std::size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == n ? n - 1 : k + 1;
      m_[k] = (x_[hi] - x_[lo]) / ((hi - lo) * h_);
    }
  }
  double At(double t) const { return Evaluate(t, false); }
  double RateAt(double t) const { return Evaluate(t, true); }
  /// At the k-th draw exactly (no rounding of the time).
  double Sample(std::size_t k) const { return x_[k]; }
  double SampleRate(std::size_t k) const { return m_[k]; }

 private:
  double Evaluate(double t, bool rate) const {
    if (x_.size() < 2) return rate || x_.empty() ? 0.0 : x_[0];
    // Before the first draw or after the last by more than two spacings (a
    // trajectory's margin around a path sighted at 10 Hz is many of them):
    // held, where the end piece's cubic would run away.
    const double unclamped = (t - t0_) / h_;
    const double position = std::clamp(unclamped, -2.0, static_cast<double>(x_.size()) + 1);
    if (rate && position != unclamped) return 0.0;
    const std::size_t k = static_cast<std::size_t>(std::clamp(std::floor(position), 0.0, x_.size() - 2.0));
    const double u = position - k, hm0 = h_ * m_[k], hm1 = h_ * m_[k + 1];
    if (rate) {
      return ((6 * u * u - 6 * u) * x_[k] + (3 * u * u - 4 * u + 1) * hm0 + (-6 * u * u + 6 * u) * x_[k + 1] +
              (3 * u * u - 2 * u) * hm1) / h_;
    }
    return (2 * u * u * u - 3 * u * u + 1) * x_[k] + (u * u * u - 2 * u * u + u) * hm0 +
           (-2 * u * u * u + 3 * u * u) * x_[k + 1] + (u * u * u - u * u) * hm1;
  }
  double t0_, h_;
  std::vector<double> x_, m_;
};

// A point on the path and the direction of travel there, as east-north in
// the frame of the path's reference point, with the distance along it.
struct PathPoint {
  Eigen::Vector2d east_north;
  double track_rad;  // from north, to the east
};

// Positions (s in [0, length]; a little beyond is extrapolated) along a
// line or an orbit.
struct Path {
  geo::EnuFrame frame;
  double length_m = 0;
  std::function<PathPoint(double)> at;
  double track_per_m = 0;  // d(track)/ds: 0 on a line, +/-1/r on an orbit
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
      return Path{frame, length,
                  [from, u](double s) { return PathPoint{from + s * u, std::atan2(u.x(), u.y())}; }, 0.0};
    };
    if (seg.direction != geo::Segment::Direction::kBackward) paths.push_back(line(a, b));
    if (seg.direction != geo::Segment::Direction::kForward) paths.push_back(line(b, a));
  } else {
    const geo::EnuFrame frame({seg.centre.lat_rad, seg.centre.lon_rad, seg.height_m});
    const double r = seg.radius_m, sign = seg.clockwise ? 1.0 : -1.0;
    paths.push_back(Path{frame, 2 * std::numbers::pi * r * seg.turns,
                         [r, sign](double s) {
                           const double theta = sign * s / r;  // from north, clockwise positive
                           return PathPoint{{r * std::sin(theta), r * std::cos(theta)},
                                            theta + sign * std::numbers::pi / 2};
                         },
                         sign / r});
  }
  return paths;
}


// The attitude's random part and its rates at one time.
struct AttitudeSample {
  double crab = 0, roll = 0, pitch = 0;
  double crab_rate = 0, roll_rate = 0, pitch_rate = 0;
};

// The POS state at path distance `s`: position, attitude (yaw = track +
// crab, in [0, 2 pi) as a POS reports it), velocity and the Euler angles'
// rates, at height `height_m` and ground speed `speed_mps`.
geo::Sighting StateAt(const Path& path, double s, const AttitudeSample& a, double height_m, double speed_mps) {
  const PathPoint at = path.at(s);
  const geo::Geodetic where =
      geo::GeodeticFromEcef(path.frame.EcefFromEnu({at.east_north.x(), at.east_north.y(), 0}));
  geo::Sighting state;
  state.lat_rad = where.lat_rad;
  state.lon_rad = where.lon_rad;
  state.height_m = height_m;
  const double two_pi = 2 * std::numbers::pi;
  state.yaw_rad = std::fmod(std::fmod(at.track_rad + a.crab, two_pi) + two_pi, two_pi);
  state.roll_rad = a.roll;
  state.pitch_rad = a.pitch;
  // The velocity is along the track in the path's frame, a tangent plane at
  // its reference point, and level. Its azimuth is off the local one by the
  // meridians' convergence, (distance / R) tan(lat): 0.14 deg at the end of
  // a 15 km line at 45 deg, 0.17 m/s at 70 m/s, which a 50 ms latency turns
  // into 9 mm. (The yaw is the plane's track plus the crab: the geometry,
  // not an approximation.)
  state.vel_north_mps = speed_mps * std::cos(at.track_rad);
  state.vel_east_mps = speed_mps * std::sin(at.track_rad);
  state.vel_down_mps = 0;
  state.yaw_rate_rps = path.track_per_m * speed_mps + a.crab_rate;
  state.roll_rate_rps = a.roll_rate;
  state.pitch_rate_rps = a.pitch_rate;
  return state;
}

// One path of a segment as flown: where it starts in time, its speed and
// height, and the attitude's random part, smoothed over its sightings.
struct PathFlight {
  const Path& path;
  const geo::Segment& segment;
  double start_s, speed_mps;
  const SmoothAngle &crab, &roll, &pitch;
};

// The true state on a grid of times k / rate, from the margin before the
// path to the margin after it, each record after the last one.
void RecordTrajectory(const PathFlight& f, const geo::Scenario& scenario, const FlightOptions& options,
                      SimulatedFlight& flight) {
  const double margin = std::min(options.trajectory_margin_s, 0.5 * scenario.turn_s);
  const double rate = options.trajectory_rate_hz;
  const double end_s = f.start_s + f.path.length_m / f.speed_mps + margin;
  for (double k = std::ceil((f.start_s - margin) * rate);; ++k) {
    const double t = k / rate;
    if (t > end_s) break;
    if (!flight.trajectory.empty() && t <= flight.trajectory.back().time_s) continue;
    const AttitudeSample a{f.crab.At(t), f.roll.At(t), f.pitch.At(t), 0, 0, 0};
    const geo::Sighting state = StateAt(f.path, f.speed_mps * (t - f.start_s), a, f.segment.height_m, f.speed_mps);
    flight.trajectory.push_back(
        {t, {state.lat_rad, state.lon_rad, state.height_m}, state.roll_rad, state.pitch_rad, state.yaw_rad});
  }
}

// The path's n sightings of target `target`, every `step_m`: the gimbal
// reading that sights it through the true terms (`truth`), the POS state
// logged `latency_s` earlier; those past the gimbal's limits are dropped
// and counted.
void SightAlongThePath(const PathFlight& f, int n, double step_m, int target, const Eigen::Vector3d& target_in_ecef,
                       const geo::SensorModel& truth, double latency_s, const geo::GimbalLimits& limits,
                       SimulatedFlight& flight) {
  CalibrationProblem& p = flight.problem;
  const double speed = f.speed_mps;
  for (int k = 0; k < n; ++k) {
    const double s = (k + 0.5) * step_m;
    const double t = f.start_s + s / speed;
    const AttitudeSample sample{f.crab.Sample(k),     f.roll.Sample(k),     f.pitch.Sample(k),
                                f.crab.SampleRate(k), f.roll.SampleRate(k), f.pitch.SampleRate(k)};
    const geo::Sighting now = StateAt(f.path, s, sample, f.segment.height_m, speed);
    const Eigen::Vector3d platform = geo::EcefFromGeodetic({now.lat_rad, now.lon_rad, now.height_m});
    const geo::GimbalReading<double> reading = geo::PointAt(now, platform, target_in_ecef, truth);
    if (reading.gimbal_pitch_rad < limits.pitch_min_rad || reading.gimbal_pitch_rad > limits.pitch_max_rad ||
        reading.gimbal_azimuth_rad < limits.azimuth_min_rad || reading.gimbal_azimuth_rad > limits.azimuth_max_rad) {
      ++flight.dropped_by_gimbal_limits;
      continue;
    }
    Observation o;
    if (latency_s == 0) {
      o.sighting = now;
    } else {
      const double logged = t - latency_s;
      const AttitudeSample earlier{f.crab.At(logged),     f.roll.At(logged),     f.pitch.At(logged),
                                   f.crab.RateAt(logged), f.roll.RateAt(logged), f.pitch.RateAt(logged)};
      o.sighting = StateAt(f.path, s - speed * latency_s, earlier, f.segment.height_m, speed);
    }
    o.sighting.gimbal_azimuth_rad = reading.gimbal_azimuth_rad;
    o.sighting.gimbal_pitch_rad = reading.gimbal_pitch_rad;
    o.sighting.range_m = reading.range_m;
    o.target = target;
    o.route = f.segment.route;
    o.time_s = t;
    o.line = p.observations.size() + 2;
    p.observations.push_back(o);
    flight.for_validation.push_back(f.segment.validate);
  }
}

}  // namespace

SimulatedFlight FlyScenario(const geo::Scenario& scenario, std::uint64_t seed, const FlightOptions& options) {
  SimulatedFlight flight;
  CalibrationProblem& p = flight.problem;
  p.has_motion = true;
  for (const geo::ScenarioPoint& cp : scenario.control_points) {
    p.targets.push_back({cp.id, cp.position, cp.sigma_m, cp.tie ? TargetKind::kTie : TargetKind::kControlPoint});
  }
  std::mt19937_64 rng(seed);
  // The latency is physical: the POS record logged at a sighting holds the
  // state dt earlier (docs/formats.md: "the POS state is taken dt later than
  // logged"), and the gimbal and laser read what the true state at the
  // sighting sees, through every other term.
  const double latency_s = geo::At(scenario.truth, geo::Term::kTimeOffset);
  geo::SensorVector pointing_terms = scenario.truth;
  geo::At(pointing_terms, geo::Term::kTimeOffset) = 0;
  const geo::SensorModel truth = geo::SensorModelFrom(pointing_terms);
  double time_s = 0;
  for (const geo::Segment& seg : scenario.segments) {
    int target = 0;
    while (p.targets[target].id != seg.target) ++target;
    const Eigen::Vector3d target_in_ecef = geo::EcefFromGeodetic(p.targets[target].position);
    const double speed = seg.speed_mps > 0 ? seg.speed_mps : scenario.speed_mps;
    geo::AttitudeModel attitude = seg.attitude;
    if (seg.kind == geo::Segment::Kind::kOrbit && !seg.roll_given) {
      // A coordinated turn: tan(bank) = v^2 / (g r), right wing down turning right.
      attitude.roll.mean_rad = (seg.clockwise ? 1 : -1) * std::atan(speed * speed / (kGravity_mps2 * seg.radius_m));
    }
    for (const Path& path : PathsOf(seg)) {
      const double step_m = seg.spacing.every_m > 0   ? seg.spacing.every_m
                            : seg.spacing.every_s > 0 ? seg.spacing.every_s * speed
                                                      : path.length_m / seg.spacing.count;
      const int n = seg.spacing.count > 0 ? seg.spacing.count : static_cast<int>(std::floor(path.length_m / step_m));
      // The attitude's random part, drawn at the sightings' times.
      GaussMarkov crab(attitude.crab, rng), roll(attitude.roll, rng), pitch(attitude.pitch, rng);
      std::vector<double> crab_x(n), roll_x(n), pitch_x(n);
      const double t0 = time_s + 0.5 * step_m / speed, h = step_m / speed;
      for (int k = 0; k < n; ++k) {
        const double t = time_s + (k + 0.5) * step_m / speed;
        crab_x[k] = crab.At(t);
        roll_x[k] = roll.At(t);
        pitch_x[k] = pitch.At(t);
      }
      const SmoothAngle crab_t(t0, h, crab_x), roll_t(t0, h, roll_x), pitch_t(t0, h, pitch_x);
      const PathFlight f{path, seg, time_s, speed, crab_t, roll_t, pitch_t};
      if (options.trajectory_rate_hz > 0) RecordTrajectory(f, scenario, options, flight);
      SightAlongThePath(f, n, step_m, target, target_in_ecef, truth, latency_s, scenario.gimbal_limits, flight);
      time_s += path.length_m / speed + scenario.turn_s;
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
  // The errors correlated in time first (none without a correlation time:
  // the draws are then those of every earlier version), then each
  // sighting's independent ones.
  std::vector<geo::NoiseVector> correlated;
  if (scenario.noise.IsCorrelated()) {
    std::vector<double> times;
    for (const Observation& o : noisy.problem.observations) times.push_back(o.time_s);
    correlated = DrawCorrelatedErrors(times, scenario.noise, rng);
  }
  const geo::SightingNoise white = scenario.noise.WhitePart();
  for (std::size_t i = 0; i < noisy.problem.observations.size(); ++i) {
    geo::Sighting& s = noisy.problem.observations[i].sighting;
    AddNoise(white, rng, s);
    if (!correlated.empty()) {
      for (int q = 0; q < geo::kNumNoisy; ++q) s[geo::kQuantities[q].quantity] += correlated[i][q];
    }
    if (outliers.fraction > 0 && uniform(rng) < outliers.fraction) {
      const double shortfall = outliers.shortfall_min_m +
                               (outliers.shortfall_max_m - outliers.shortfall_min_m) * uniform(rng);
      // A nearer return, but still a return: never closer than a metre.
      s.range_m = std::max(1.0, s.range_m - shortfall);
      noisy.outliers.push_back(i);
    }
    // The laser off: a sighting of the line of sight alone. Drawn only when
    // asked for, so that every other scenario's draws are unchanged.
    Observation& o = noisy.problem.observations[i];
    const bool off_route = std::find(scenario.angle_only_routes.begin(), scenario.angle_only_routes.end(), o.route) !=
                           scenario.angle_only_routes.end();
    const bool off_draw = scenario.laser_off_fraction > 0 && uniform(rng) < scenario.laser_off_fraction;
    if (off_route || off_draw) {
      o.kind = ObservationKind::kAngleOnly;
      s.range_m = 0;
      if (!noisy.outliers.empty() && noisy.outliers.back() == i) noisy.outliers.pop_back();  // no range, no false return
    }
  }
  // The surveys: the sightings are of the true points, the file holds
  // where the survey put them.
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Target& p : noisy.problem.targets) {
    Eigen::Vector3d error = Eigen::Vector3d::Zero();
    if (p.sigma_m > 0 && !p.is_tie()) {
      for (int k = 0; k < 3; ++k) error[k] = p.sigma_m * normal(rng);
      p.position = geo::GeodeticFromEcef(geo::EnuFrame(p.position).EcefFromEnu(error));
    }
    noisy.survey_errors_enu_m.push_back(error);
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
