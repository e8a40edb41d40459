// eocal simulate SCENARIO.yaml -o DIR [--seed N] [--raw [--trajectory-format csv|sbet]
//                [--trajectory-rate-hz R]]

#include <cmath>
#include <filesystem>
#include <numbers>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>

#include "command.h"
#include "eocal/calib/simulate/flight_simulation.h"
#include "eocal/calib/simulate/simulation.h"
#include "eocal/geo/units.h"
#include "eocal/io/accuracy_file.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/control_points.h"
#include "eocal/io/events_file.h"
#include "eocal/io/measurements.h"
#include "eocal/io/noise_file.h"
#include "eocal/io/klv.h"
#include "eocal/io/klv_sightings.h"
#include "eocal/io/klv_writer.h"
#include "eocal/io/number.h"
#include "eocal/io/scenario_file.h"
#include "eocal/io/trajectory_writer.h"
#include "eocal/io/truth_file.h"
#include "eocal/version.h"
#include "simulate_command.h"

namespace eocal::apps {
namespace {

// The GPS week the simulated KLV packets are dated in (2026-01-04 to -10):
// a scenario's times are seconds of one week.
constexpr int kKlvGpsWeek = 2400;

// The flight as the EO system records it (docs/command_line.md, simulate):
// one UAS Local Set packet per event, stamped at the event's time (MISP
// time, GPS week kKlvGpsWeek), with the pose as the POS reports it (the
// measurement row's), the gimbal's azimuth and elevation, and the laser's
// range with tag 47's laser bit. Raw KLV and an MPEG-2 TS of the same.
std::vector<std::string> WriteKlvRecording(const SimulateOptions& options, const geo::Scenario& scenario,
                                           const calib::NoisyFlight& noisy, YAML::Node& truth) {
  const double latency_s = geo::At(scenario.truth, geo::Term::kTimeOffset);
  std::vector<std::pair<double, std::size_t>> order;  // in time: a recording is
  for (std::size_t i = 0; i < noisy.problem.observations.size(); ++i) {
    order.emplace_back(noisy.problem.observations[i].time_s - latency_s, i);
  }
  std::stable_sort(order.begin(), order.end());
  std::vector<io::TimedKlvPacket> packets;
  packets.reserve(order.size());
  const double first = order.empty() ? 0 : order.front().first;
  for (const auto& [time, i] : order) {
    const geo::Sighting& s = noisy.problem.observations[i].sighting;
    using geo::kDegPerRad;
    const double heading = std::fmod(std::fmod(s.yaw_rad * kDegPerRad, 360) + 360, 360);
    const double azimuth = std::fmod(std::fmod(s.gimbal_azimuth_rad * kDegPerRad, 360) + 360, 360);
    const bool laser = s.range_m > 0;
    std::vector<io::KlvItem> items = {
        io::EncodeKlvField(io::KlvField::kTime, io::MispTimeOf(time, kKlvGpsWeek)),
        io::EncodeKlvField(io::KlvField::kPlatformHeading, heading),
        io::EncodeKlvField(io::KlvField::kPlatformPitch, s.pitch_rad * kDegPerRad),
        io::EncodeKlvField(io::KlvField::kPlatformRoll, s.roll_rad * kDegPerRad),
        io::EncodeKlvField(io::KlvField::kSensorLat, s.lat_rad * kDegPerRad),
        io::EncodeKlvField(io::KlvField::kSensorLon, s.lon_rad * kDegPerRad),
        io::EncodeKlvField(io::KlvField::kSensorRelAzimuth, azimuth),
        io::EncodeKlvField(io::KlvField::kSensorRelElevation, s.gimbal_pitch_rad * kDegPerRad - 90),
        io::EncodeKlvField(io::KlvField::kSensorRelRoll, 0),
        io::EncodeKlvField(io::KlvField::kGenericFlag, laser ? 1 : 0),
        io::EncodeKlvField(io::KlvField::kLsVersion, 17),
        io::EncodeKlvField(io::KlvField::kSensorEllipsoidHeight, s.height_m),
    };
    if (laser) items.push_back(io::EncodeKlvField(io::KlvField::kSlantRange, s.range_m));
    packets.push_back({time - first, io::EncodeKlvPacket(items)});
  }
  io::WriteRawKlv(options.output_dir + "/flight.klv", packets);
  io::WriteKlvTransportStream(options.output_dir + "/flight.ts", packets);
  YAML::Node klv;
  klv["raw"] = "flight.klv";
  klv["transport_stream"] = "flight.ts";
  klv["packets"] = packets.size();
  klv["time"] = "MISP time (ST 0603) of the event's stamp, GPS week " + std::to_string(kKlvGpsWeek);
  klv["pose"] = "as the POS reports it (the measurement row's); pitch and roll in the full-range tags 90 and 91";
  truth["klv"] = klv;
  return {"flight.klv", "flight.ts"};
}

// The trajectory carries the POS's errors when the scenario's are
// correlated in time (and not zero).
bool PosErrorsInTheTrajectory(const geo::SightingNoise& noise) {
  if (!noise.IsCorrelated()) return false;
  for (int q = 0; q < 6; ++q) {
    if (noise.sigma[q] > 0) return true;
  }
  return false;
}

// `records` with the scenario's POS errors: Gauss-Markov where a column has
// a correlation time, independent per record otherwise, from a stream of
// their own (the events' draws do not change).
std::vector<geo::PoseRecord> WithPosErrors(std::vector<geo::PoseRecord> records, const geo::SightingNoise& noise,
                                           std::uint64_t seed) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), 0x7a0du};
  std::mt19937_64 rng(seq);
  std::vector<double> times;
  for (const geo::PoseRecord& r : records) times.push_back(r.time_s);
  geo::SightingNoise pos = noise;
  for (int q = 6; q < geo::kNumNoisy; ++q) pos.sigma[q] = 0;
  const std::vector<geo::NoiseVector> correlated = calib::DrawCorrelatedErrors(times, pos, rng);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t k = 0; k < records.size(); ++k) {
    geo::NoiseVector e = correlated[k];
    for (int q = 0; q < 6; ++q) {
      if (pos.correlation_time_s[q] <= 0) e[q] = pos.sigma[q] * gauss(rng);
    }
    geo::PoseRecord& r = records[k];
    r.position.lat_rad += e[0];
    r.position.lon_rad += e[1];
    r.position.height_m += e[2];
    r.roll_rad += e[3];
    r.pitch_rad += e[4];
    r.yaw_rad = std::fmod(r.yaw_rad + e[5] + 4 * std::numbers::pi, 2 * std::numbers::pi);
  }
  return records;
}

// The accuracy file of such a trajectory: the scenario's POS sigmas at every
// record, north and east in metres at the record's position.
std::vector<io::AccuracyRecord> AccuracyOf(const std::vector<geo::PoseRecord>& records,
                                           const geo::SightingNoise& noise) {
  std::vector<io::AccuracyRecord> out;
  for (const geo::PoseRecord& r : records) {
    const io::MetresPerRadian ground = io::MetresPerRadianAt(r.position.lat_rad, r.position.height_m);
    io::AccuracyRecord a;
    a.time_s = r.time_s;
    a.sigma = {noise.sigma[0] * ground.north,
               noise.sigma[1] * ground.east,
               noise.sigma[2],
               noise.sigma[3] * geo::kDegPerRad,
               noise.sigma[4] * geo::kDegPerRad,
               noise.sigma[5] * geo::kDegPerRad};
    out.push_back(a);
  }
  return out;
}

// The raw logs of the flight (docs/command_line.md, sightings): the true trajectory
// and the events, stamped in the POS's time: a latency dt means the POS
// state at an event's stamp is the one dt before the gimbal and laser read,
// so each event is stamped dt before its sighting. Returns the files'
// names, for the summary; adds what they are to `truth`.
std::vector<std::string> WriteRawLogs(const SimulateOptions& options, const geo::Scenario& scenario,
                                      const calib::SimulatedFlight& flight, const calib::NoisyFlight& noisy,
                                      YAML::Node& truth) {
  const bool sbet = options.trajectory_format == "sbet";
  const std::string trajectory_name = sbet ? "trajectory.sbet" : "trajectory.csv";
  io::TrajectoryWriter trajectory(options.output_dir + "/" + trajectory_name,
                                  sbet ? io::TrajectoryFormat::kSbet : io::TrajectoryFormat::kCsv);
  // A scenario whose POS errors are correlated in time: the trajectory
  // carries them, as a real post-processed one does, and its accuracy file
  // (trajectory.smrmsg) says how large they are. Otherwise it is the true
  // state, as every earlier version wrote it.
  const bool pos_errors = PosErrorsInTheTrajectory(scenario.noise);
  const std::vector<geo::PoseRecord> records =
      pos_errors ? WithPosErrors(flight.trajectory, scenario.noise, options.seed.value_or(scenario.seed))
                 : flight.trajectory;
  for (const geo::PoseRecord& r : records) trajectory.Append(r);
  trajectory.Commit();
  if (pos_errors) io::WriteSmrmsg(options.output_dir + "/trajectory.smrmsg", AccuracyOf(records, scenario.noise));
  const double latency_s = geo::At(scenario.truth, geo::Term::kTimeOffset);
  std::vector<io::Event> events;
  events.reserve(noisy.problem.observations.size());
  for (const calib::Observation& o : noisy.problem.observations) {
    events.push_back({o.time_s - latency_s, o.sighting.gimbal_azimuth_rad, o.sighting.gimbal_pitch_rad,
                      o.sighting.range_m, noisy.problem.targets[o.target].id, o.route});
  }
  io::WriteEvents(options.output_dir + "/events.csv", events);
  // The noise in these logs, for calibrate --noise: the scenario's gimbal
  // and laser noise, and the POS's only when the trajectory carries it.
  geo::SightingNoise noise = scenario.noise;
  for (const geo::QuantityInfo& q : geo::kQuantities) {
    if (!pos_errors && q.noisy &&
        (q.group == geo::QuantityGroup::kPosPosition || q.group == geo::QuantityGroup::kPosAttitude)) {
      noise[q.quantity] = 0;
    }
  }
  io::WriteFileAtomically(options.output_dir + "/raw_noise.yaml",
                          "# The noise of events.csv joined with " + trajectory_name +
                              " (eocal simulate --raw): the\n# scenario's gimbal and laser noise; " +
                              (pos_errors ? std::string("the trajectory's POS errors, correlated in time as the\n# "
                                                        "scenario's (trajectory.smrmsg gives their sigmas).\n")
                                          : std::string("the trajectory is the true one, without the POS's.\n")) +
                              io::NoiseFileText(noise));
  YAML::Node raw;
  raw["trajectory"] = trajectory_name;
  raw["trajectory_rate_hz"] = io::FormatDouble(options.trajectory_rate_hz);
  raw["trajectory_records"] = flight.trajectory.size();
  raw["events"] = "events.csv";
  raw["noise"] = "raw_noise.yaml";
  raw["event_time"] = "sighting time_s - time_offset_s (the POS state at an event's stamp is the latency's earlier one)";
  if (pos_errors) {
    raw["trajectory_noise"] = "the scenario's POS noise, first-order Gauss-Markov in time where it has correlation "
                              "times, drawn at the records; trajectory.smrmsg gives its sigmas";
    raw["accuracy"] = "trajectory.smrmsg";
    truth["raw_logs"] = raw;
    return {trajectory_name, "trajectory.smrmsg", "events.csv", "raw_noise.yaml"};
  }
  raw["trajectory_noise"] = "none: the true state (the events carry the gimbal's and the laser's noise and outliers)";
  truth["raw_logs"] = raw;
  return {trajectory_name, "events.csv", "raw_noise.yaml"};
}

}  // namespace

int RunSimulate(const SimulateOptions& options) {
  const geo::Scenario scenario = io::ReadScenarioFile(options.scenario_path);
  const std::uint64_t seed = options.seed.value_or(scenario.seed);
  std::error_code ec;
  std::filesystem::create_directories(options.output_dir, ec);
  if (ec || !std::filesystem::is_directory(options.output_dir)) {
    throw InputError(options.output_dir + ": cannot create the output folder: " + ec.message());
  }
  calib::FlightOptions flight_options;
  if (options.raw) flight_options.trajectory_rate_hz = options.trajectory_rate_hz;
  const calib::SimulatedFlight flight = calib::FlyScenario(scenario, seed, flight_options);
  // Noise from a stream of its own, so that the same seed gives the same files.
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), 0x5eedu};
  std::mt19937_64 rng(seq);
  const calib::NoisyFlight noisy = calib::AddMeasurementNoise(flight, scenario, rng);

  std::vector<io::Measurement> rows;
  std::set<std::string> solve_routes, validate_routes;
  for (std::size_t i = 0; i < noisy.problem.observations.size(); ++i) {
    const calib::Observation& o = noisy.problem.observations[i];
    io::Measurement m;
    m.sighting = o.sighting;
    m.ranged = o.kind != calib::ObservationKind::kAngleOnly;
    m.target_id = noisy.problem.targets[o.target].id;
    m.time_s = o.time_s;
    m.route = o.route;
    rows.push_back(std::move(m));
    (flight.for_validation[i] ? validate_routes : solve_routes).insert(o.route);
  }
  // The control points as surveyed (a point with sigma_m is off by its
  // survey error); the truth file keeps where they are.
  // Tie targets are not surveyed: they are in the truth file only.
  std::vector<io::ControlPoint> points;
  std::size_t ties = 0;
  for (std::size_t k = 0; k < scenario.control_points.size(); ++k) {
    const geo::ScenarioPoint& p = scenario.control_points[k];
    if (p.tie) {
      ++ties;
      continue;
    }
    points.push_back({p.id, noisy.problem.targets[k].position, p.sigma_m, 0});
  }
  const std::string dir = options.output_dir;
  io::WriteMeasurements(dir + "/measurements.csv", rows, /*with_motion=*/true);
  io::WriteControlPoints(dir + "/control_points.csv", points);

  YAML::Node extra;
  extra["scenario"] = scenario.name;
  extra["scenario_file"] = options.scenario_path;
  extra["seed"] = seed;
  extra["sightings"] = rows.size();
  for (const auto& r : solve_routes) extra["solve_routes"].push_back(r);
  for (const auto& r : validate_routes) extra["validate_routes"].push_back(r);
  extra["dropped_by_gimbal_limits"] = flight.dropped_by_gimbal_limits;
  extra["outliers"]["fraction"] = io::FormatDouble(scenario.outliers.fraction);
  extra["outliers"]["lines"] = YAML::Node(YAML::NodeType::Sequence);
  for (const std::size_t i : noisy.outliers) {
    extra["outliers"]["lines"].push_back(noisy.problem.observations[i].line);
  }
  // Where the control points are, and what their surveys (the file) got wrong.
  // and where the tie targets are.
  extra["control_points"] = YAML::Node(YAML::NodeType::Sequence);
  if (ties > 0) extra["tie_targets"] = YAML::Node(YAML::NodeType::Sequence);
  for (std::size_t k = 0; k < scenario.control_points.size(); ++k) {
    const geo::ScenarioPoint& p = scenario.control_points[k];
    const Eigen::Vector3d& e = noisy.survey_errors_enu_m[k];
    YAML::Node node;
    node["id"] = p.id;
    node["lat_deg"] = io::FormatDouble(p.position.lat_rad * geo::kDegPerRad);
    node["lon_deg"] = io::FormatDouble(p.position.lon_rad * geo::kDegPerRad);
    node["height_m"] = io::FormatDouble(p.position.height_m);
    if (p.tie) {
      extra["tie_targets"].push_back(node);
      continue;
    }
    node["survey_error_east_m"] = io::FormatDouble(e.x());
    node["survey_error_north_m"] = io::FormatDouble(e.y());
    node["survey_error_up_m"] = io::FormatDouble(e.z());
    extra["control_points"].push_back(node);
  }
  std::vector<std::string> raw_files;
  if (options.raw) raw_files = WriteRawLogs(options, scenario, flight, noisy, extra);
  std::vector<std::string> klv_files;
  if (options.klv) klv_files = WriteKlvRecording(options, scenario, noisy, extra);
  extra["eocal_version"] = std::string(kVersion);
  io::WriteTruthFile(dir + "/truth.yaml", scenario.truth, scenario.noise, extra);

  std::cout << "simulated " << rows.size() << " sightings of " << points.size()
            << (points.size() == 1 ? " control point" : " control points");
  if (ties > 0) std::cout << " and " << ties << " tie targets (calibrate with --tie-targets)";
  std::cout << " (seed " << seed << ")";
  if (!validate_routes.empty()) {
    std::cout << "; validation routes:";
    for (const auto& r : validate_routes) std::cout << " " << r;
  }
  std::cout << "\n";
  if (flight.dropped_by_gimbal_limits > 0) {
    std::cout << flight.dropped_by_gimbal_limits
              << " sightings were past the gimbal limits and are not in the file\n";
  }
  if (!noisy.outliers.empty()) {
    std::cout << noisy.outliers.size() << " ranges were replaced by a nearer return (lines in truth.yaml)\n";
  }
  std::cout << "wrote " << dir << "/measurements.csv, " << dir << "/control_points.csv, " << dir
            << "/truth.yaml";
  for (const std::string& f : raw_files) std::cout << ", " << dir << "/" << f;
  std::cout << "\n";
  if (options.raw) {
    const bool accuracy = raw_files.size() == 4;  // the trajectory carries the POS's errors, and its smrmsg
    std::cout << "raw logs: " << flight.trajectory.size() << " trajectory records at "
              << io::FormatDouble(options.trajectory_rate_hz) << " Hz ("
              << (accuracy ? "with the POS's errors, correlated in time" : "the true state, no POS noise") << ") and "
              << rows.size() << " events; join them with eocal sightings --trajectory " << dir << "/"
              << raw_files[0] << " --events " << dir << "/events.csv"
              << (accuracy ? " --accuracy " + dir + "/" + raw_files[1] : std::string()) << " -o M.csv, and calibrate M.csv with --noise "
              << dir << "/raw_noise.yaml\n";
  }
  if (options.klv) {
    std::cout << "KLV recording (MISB ST 0601): " << dir << "/" << klv_files[0] << " and " << dir << "/"
              << klv_files[1] << " (MPEG-2 TS); turn it into sightings with eocal sightings --klv " << dir << "/"
              << klv_files[0] << " --control-points " << dir << "/control_points.csv --noise-out N.yaml -o M.csv\n";
  }
  return 0;
}

void AddSimulateOptions(CLI::App* sub, SimulateOptions& options_ref) {
  SimulateOptions* options = &options_ref;
  sub->add_option("scenario", options->scenario_path, "scenario YAML (format eocal-scenario/1)")
      ->required();
  sub->add_option("-o,--output", options->output_dir,
                  "folder for measurements.csv, control_points.csv and truth.yaml (created if "
                  "missing)")
      ->required();
  sub->add_option("--seed", options->seed,
                  "random seed (default: the scenario's); the same seed gives identical files");
  CLI::Option* raw = sub->add_flag("--raw", options->raw,
                "also write the raw logs eocal sightings joins: the true POS trajectory (trajectory.csv\n"
                "or trajectory.sbet, without the POS's noise) and the gimbal and laser events\n"
                "(events.csv, stamped in the POS's time: time_offset_s before each sighting), and\n"
                "their noise (raw_noise.yaml: the gimbal's and the laser's)");
  sub->add_option("--trajectory-format", options->trajectory_format, "with --raw: csv (default) or sbet")
      ->check(CLI::IsMember({"csv", "sbet"}))
      ->needs(raw);
  sub->add_flag("--klv", options->klv,
                "with --raw: also the EO system's own recording of the flight as MISB ST 0601 KLV, one packet per\n"
                "event: flight.klv (raw) and flight.ts (an MPEG-2 transport stream, libavformat)")
      ->needs(raw);
  sub->add_option("--trajectory-rate-hz", options->trajectory_rate_hz,
                  "with --raw: trajectory records per second (default 50; 20 to 1000, so that the\n"
                  "records are closer than eocal sightings' default --max-gap-s of 0.1 s)")
      ->check(CLI::Range(20.0, 1000.0))
      ->needs(raw);
}

Command AddSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Fly a scenario: write the measurements a platform with the scenario's installation\n"
      "errors would log (with noise), its control points, and the truth.");
  AddSimulateOptions(sub, *options);
  return {sub, [options] { return RunSimulate(*options); }};
}

}  // namespace eocal::apps
