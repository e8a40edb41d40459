// eocal sightings --trajectory T --events E.csv -o measurements.csv

#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "progress_line.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/number.h"
#include "eocal/io/klv_sightings.h"
#include "eocal/io/noise_file.h"
#include "eocal/io/sightings_file.h"
#include "klv_defects.h"

namespace eocal::apps {
namespace {

struct SightingsCommandOptions {
  std::string trajectory_path;
  std::string events_path;
  std::string output_path;
  std::string format = "detect";  // csv, sbet or detect
  double max_gap_s = 0.1;
  bool skip_gaps = false;
  bool sort = false;
  std::string accuracy_path;
  // --klv: the sightings of a MISB ST 0601 recording.
  std::string klv_path;
  std::string klv_format = "detect";
  std::string klv_time = "misp";
  std::optional<int> leap_seconds;
  std::optional<double> geoid_separation_m;
  std::string targets_path;
  std::string control_points_path;
  double gate_m = 150;
  std::string noise_out_path;
  std::string noise_path;
};

int RunKlvSightings(const SightingsCommandOptions& options) {
  if (!options.events_path.empty()) throw InputError("--klv and --events are two sources of events: give one");
  if (!options.accuracy_path.empty() && options.trajectory_path.empty()) {
    throw InputError("--accuracy is the trajectory's accuracy: with --klv it needs --trajectory (without one the pose "
                     "is the packets', whose accuracy KLV does not record)");
  }
  io::KlvSightingsOptions o;
  const std::optional<io::KlvFormat> klv_format = io::KlvFormatFromName(options.klv_format);
  if (!klv_format) throw InputError("--klv-format '" + options.klv_format + "': must be klv, ts or detect");
  o.format = *klv_format;
  if (options.klv_time != "misp" && options.klv_time != "utc") {
    throw InputError("--klv-time '" + options.klv_time + "': must be misp (ST 0603, the default) or utc");
  }
  o.time_base = options.klv_time == "utc" ? io::KlvTimeBase::kUtc : io::KlvTimeBase::kMisp;
  if (options.leap_seconds && o.time_base != io::KlvTimeBase::kUtc) {
    throw InputError("--leap-seconds applies to --klv-time utc (MISP time has none)");
  }
  o.leap_seconds = options.leap_seconds;
  o.geoid_separation_m = options.geoid_separation_m;
  o.trajectory_path = options.trajectory_path;
  const std::optional<io::TrajectoryFormat> format = io::TrajectoryFormatFromName(options.format);
  if (!format) throw InputError("--trajectory-format '" + options.format + "': must be csv, sbet or detect");
  o.trajectory_format = *format;
  o.max_gap_s = options.max_gap_s;
  o.skip_gaps = options.skip_gaps;
  o.accuracy_path = options.accuracy_path;
  o.targets_path = options.targets_path;
  o.control_points_path = options.control_points_path;
  if (!(options.gate_m > 0)) throw InputError("--gate-m " + io::FormatDouble(options.gate_m) + ": must be > 0 m");
  o.gate_m = options.gate_m;
  o.noise_out_path = options.noise_out_path;
  if (!options.noise_path.empty()) o.noise = io::ReadNoiseFile(options.noise_path);
  const io::KlvSightingsSummary s = io::WriteKlvSightings(options.klv_path, options.output_path, o);
  std::cout << "wrote " << s.written << " sightings (" << s.angle_only << " without a laser range) from "
            << s.scan.good() << " good UAS Local Set packets of " << options.klv_path << ", the pose "
            << (s.pose_from_trajectory ? "from " + options.trajectory_path : std::string("from the packets")) << " -> "
            << options.output_path << "\n";
  if (s.outside_targets + s.ambiguous + s.incomplete > 0) {
    std::cout << "not sightings: " << s.outside_targets
              << (options.targets_path.empty() ? " gated to no control point (--gate-m " +
                                                     io::FormatDouble(options.gate_m) + " m)"
                                               : std::string(" outside every target window"))
              << ", " << s.ambiguous << " to more than one, " << s.incomplete
              << " without the fields a sighting needs (time, sensor azimuth and elevation"
              << (s.pose_from_trajectory ? "" : ", position, attitude") << ")\n";
  }
  if (!options.noise_out_path.empty()) {
    std::cout << "noise with the KLV fields' quantisation (step / sqrt(12)) -> " << options.noise_out_path
              << " (use it as calibrate --noise)\n";
    if (!s.steady_columns.empty()) {
      std::cout << "steady between packets, their quantisation error taken as half a step (a real flight's "
                   "height moves over many steps in seconds; a level simulated one does not):";
      for (const std::string& c : s.steady_columns) std::cout << " " << c;
      std::cout << "\n";
    }
  }
  ReportKlvDefects(options.klv_path, s.scan);
  return 0;
}

int RunSightings(const SightingsCommandOptions& options) {
  if (!options.klv_path.empty()) return RunKlvSightings(options);
  if (options.trajectory_path.empty() || options.events_path.empty()) {
    throw InputError("sightings needs --trajectory and --events (or --klv)");
  }
  io::SightingsOptions o;
  const std::optional<io::TrajectoryFormat> format = io::TrajectoryFormatFromName(options.format);
  if (!format) throw InputError("--trajectory-format '" + options.format + "': must be csv, sbet or detect");
  o.format = *format;
  if (!(options.max_gap_s > 0)) throw InputError("--max-gap-s " + io::FormatDouble(options.max_gap_s) + ": must be > 0 s");
  o.max_gap_s = options.max_gap_s;
  o.skip_gaps = options.skip_gaps;
  o.sort_by_time = options.sort;
  o.accuracy_path = options.accuracy_path;
  io::SightingsSummary s;
  {
    ProgressLine progress("sightings " + options.events_path);
    o.progress = [&](std::size_t joined, std::size_t events) {
      progress.Update(static_cast<double>(joined), static_cast<double>(events), "events");
    };
    s = io::WriteSightings(options.trajectory_path, options.events_path, options.output_path, o);
  }
  std::cout << "joined " << s.written << " of " << s.events << " events with " << s.records << " trajectory records ("
            << (s.format == io::TrajectoryFormat::kSbet ? "SBET" : "CSV") << ") -> " << options.output_path << "\n";
  if (!options.accuracy_path.empty()) {
    std::cout << "each row's POS sigmas (sigma_north_m ... sigma_yaw_deg) from " << options.accuracy_path
              << ", interpolated to its time\n";
  }
  if (s.first_line_back_in_time != 0) {
    // Not a warning: every command reads a measurements file in any order.
    std::cout << "the events are not in time order (" << options.events_path << ":" << s.first_line_back_in_time
              << " is earlier than the line above); "
              << (options.sort ? "--sort wrote the rows in time order\n"
                               : "the rows keep the events' order (--sort writes them in time order)\n");
  }
  if (!s.skipped_lines.empty()) {
    std::cerr << "warning: " << s.skipped_lines.size() << " events fall in trajectory gaps longer than "
              << io::FormatDouble(options.max_gap_s)
              << " s, before its first record or after its last, and were left out (--skip-gaps); lines of "
              << options.events_path << ":";
    constexpr std::size_t kListed = 20;
    for (std::size_t k = 0; k < s.skipped_lines.size() && k < kListed; ++k) std::cerr << " " << s.skipped_lines[k];
    if (s.skipped_lines.size() > kListed) std::cerr << " and " << s.skipped_lines.size() - kListed << " more";
    std::cerr << "\n";
  }
  return 0;
}

}  // namespace

Command AddSightingsCommand(CLI::App& app) {
  auto options = std::make_shared<SightingsCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "sightings",
      "Join a POS trajectory with the gimbal and laser events into a measurements file.\n"
      "Writes every events column, in the events file's order, then lat_deg, lon_deg, height_m, roll_deg,\n"
      "pitch_deg, yaw_deg, vel_north_mps, vel_east_mps, vel_down_mps, roll_rate_dps, pitch_rate_dps,\n"
      "yaw_rate_dps interpolated at each event's time (docs/command_line.md, sightings).");
  sub->add_option("--trajectory", options->trajectory_path,
                  "trajectory: CSV (time_s, lat_deg, lon_deg, height_m, roll_deg, pitch_deg, yaw_deg) or "
                  "Applanix SBET (136-byte records); with --klv optional (the pose then comes from the packets)");
  sub->add_option("--events", options->events_path,
                  "events CSV: time_s, gimbal_azimuth_deg, gimbal_pitch_deg, range_m [, target_id, route, ...]");
  sub->add_option("--klv", options->klv_path,
                  "instead of --events: a MISB ST 0601 recording (raw KLV, or an MPEG-2 TS whose KLV stream is "
                  "demultiplexed): a sighting per good packet of a target (docs/command_line.md, sightings --klv)");
  sub->add_option("--klv-format", options->klv_format, "klv, ts or detect (default)");
  sub->add_option("--klv-time", options->klv_time,
                  "what tag 2 counts: misp (ST 0603 MISP time, GPS + 10.999918 s; the default) or utc (POSIX UTC, "
                  "as older producers wrote it: GPS = UTC + the leap seconds of the flight's date)");
  sub->add_option("--leap-seconds", options->leap_seconds,
                  "with --klv-time utc: GPS - UTC (s), instead of the built-in table's (18 since 2017-01-01)");
  sub->add_option("--geoid-separation-m", options->geoid_separation_m,
                  "with --klv and no --trajectory: the geoid's height above the ellipsoid (m), for packets with only "
                  "the altitude above mean sea level (tag 15, no tag 75)");
  sub->add_option("--targets", options->targets_path,
                  "with --klv: target windows CSV (start_s, end_s, target_id in the packets' time)");
  sub->add_option("--control-points", options->control_points_path,
                  "with --klv: a packet whose uncorrected target (or, without a laser range, line of sight) passes "
                  "within --gate-m of exactly one control point is a sighting of it");
  sub->add_option("--gate-m", options->gate_m, "with --control-points: the gate (default 150 m)");
  sub->add_option("--noise-out", options->noise_out_path,
                  "with --klv: write the noise file for calibrate: --noise's sigmas (default Table 1) with each KLV "
                  "field's quantisation (step / sqrt(12)) added in quadrature");
  sub->add_option("--noise", options->noise_path, "with --noise-out: the instrument noise to start from (noise YAML)");
  sub->add_option("-o,--output", options->output_path, "measurements CSV, written atomically; must not be an input")
      ->required();
  sub->add_option("--trajectory-format", options->format, "csv, sbet or detect (default: detected from the content)");
  sub->add_option("--max-gap-s", options->max_gap_s,
                  "an event between two records further apart than this is in a gap (default 0.1 s)");
  sub->add_flag("--skip-gaps", options->skip_gaps,
                "leave events in gaps, before the first record and after the last out (counted and listed on "
                "standard error) instead of refusing them");
  sub->add_option("--accuracy", options->accuracy_path,
                  "the trajectory's accuracy over time: Applanix's smoothed RMS file (smrmsg: 80-byte records) or a\n"
                  "CSV with time_s and sigma_* columns; interpolated to each event into the per-row sigma columns\n"
                  "sigma_north_m ... sigma_yaw_deg, which calibrate uses in place of the noise file's POS sigmas");
  sub->add_flag("--sort", options->sort,
                "write the rows in time order (ties in the events file's order) instead of the events file's\n"
                "(the other commands read either)");
  return {sub, [options] { return RunSightings(*options); }};
}

}  // namespace eocal::apps
