// eocal sightings --trajectory T --events E.csv -o measurements.csv

#include <iostream>
#include <memory>
#include <string>

#include "command.h"
#include "progress_line.h"
#include "eocal/geo/input_error.h"
#include "eocal/io/number.h"
#include "eocal/io/sightings_file.h"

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
};

int RunSightings(const SightingsCommandOptions& options) {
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
                  "Applanix SBET (136-byte records)")
      ->required();
  sub->add_option("--events", options->events_path,
                  "events CSV: time_s, gimbal_azimuth_deg, gimbal_pitch_deg, range_m [, target_id, route, ...]")
      ->required();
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
