#include "eocal/io/sightings_file.h"

#include "eocal/io/accuracy_file.h"
#include "eocal/io/measurements.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>

#include "eocal/geo/input_error.h"
#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/csv_reader.h"
#include "eocal/io/number.h"

namespace eocal::io {
namespace {

using geo::kDegPerRad;

// The events file, whole: each row as written and its time.
struct Events {
  std::string header_text;
  std::string text;               // the rows back to back
  std::vector<std::size_t> ends;  // end of each row in text
  std::vector<double> times_s;
  std::vector<std::size_t> lines;
  std::size_t size() const { return ends.size(); }
};

Events ReadEvents(const std::string& path) {
  CsvReader csv(path);
  for (const char* column : kSightingsColumns) {
    if (csv.FindColumn(column)) {
      throw InputError(path + ":" + std::to_string(csv.header_line_number()) + ": already has a '" + column +
                       "' column; sightings appends it from the trajectory, so it must not be an events column");
    }
  }
  const int time = csv.RequireColumn("time_s"), azimuth = csv.RequireColumn("gimbal_azimuth_deg"),
            pitch = csv.RequireColumn("gimbal_pitch_deg"), range = csv.RequireColumn("range_m");
  Events e;
  e.header_text = csv.header_text();
  // Reserved from the file's size (and, after a thousand rows, its rows'):
  // grown by doubling instead, 10^6 events would take up to twice their
  // memory.
  e.text.reserve(csv.file_size());
  while (csv.Next()) {
    if (e.size() == 1000 && csv.bytes_through_line() > 0) {
      const auto rows = static_cast<std::size_t>(1.02 * static_cast<double>(csv.file_size()) * 1000.0 /
                                                 static_cast<double>(csv.bytes_through_line()));
      e.ends.reserve(rows);
      e.times_s.reserve(rows);
      e.lines.reserve(rows);
    }
    e.times_s.push_back(csv.Number(time));
    if (std::abs(csv.Number(azimuth)) > 360) csv.Fail(azimuth, "gimbal azimuth beyond +/-360 degrees");
    if (std::abs(csv.Number(pitch)) > 180) csv.Fail(pitch, "gimbal pitch beyond +/-180 degrees");
    // Empty: no laser range (an angle-only sighting, docs/formats.md).
    if (!csv.field(range).empty() && !(csv.Number(range) > 0)) csv.Fail(range, "range must be > 0 metres");
    e.text.append(csv.row_text());
    e.ends.push_back(e.text.size());
    e.lines.push_back(csv.line_number());
  }
  return e;
}

// A trajectory record and where it came from.
struct Record {
  geo::PoseRecord pose;
  std::size_t position = 0;  // TrajectoryReader::last_position()
};

// The trajectory as a window of four consecutive records moving forward in
// time: before, a and b (the interval being interpolated), after.
class Window {
 public:
  explicit Window(TrajectoryReader& reader) : reader_(reader) {
    Record first, second;
    if (!Read(first) || !Read(second)) {
      throw InputError(reader_.path() + ": a trajectory needs at least two records; it has " +
                       std::to_string(reader_.records()));
    }
    first_time_s_ = first.pose.time_s;
    a_ = first;
    b_ = second;
    Record next;
    if (Read(next)) after_ = next;
  }

  double first_time_s() const { return first_time_s_; }

  // Moves forward until b is at or after `time_s`; false if the trajectory
  // ends before it.
  bool Reach(double time_s) {
    while (b_.pose.time_s < time_s) {
      if (!after_) return false;
      before_ = a_;
      a_ = b_;
      b_ = *after_;
      Record next;
      if (Read(next)) {
        after_ = next;
      } else {
        after_.reset();
      }
    }
    return true;
  }

  const Record& a() const { return a_; }
  const Record& b() const { return b_; }
  geo::InterpolatedPose At(double time_s) const {
    return geo::InterpolatePose(before_ ? &before_->pose : nullptr, a_.pose, b_.pose,
                                after_ ? &after_->pose : nullptr, time_s);
  }

 private:
  bool Read(Record& r) {
    if (!reader_.Next(r.pose)) return false;
    r.position = reader_.last_position();
    return true;
  }

  TrajectoryReader& reader_;
  double first_time_s_ = 0;
  std::optional<Record> before_, after_;
  Record a_, b_;
};

// The twelve appended values of a pose, in kSightingsColumns order and file units.
std::array<double, 12> ColumnsOf(const geo::InterpolatedPose& p) {
  return {p.position.lat_rad * kDegPerRad,
          p.position.lon_rad * kDegPerRad,
          p.position.height_m,
          p.roll_rad * kDegPerRad,
          p.pitch_rad * kDegPerRad,
          p.yaw_rad * kDegPerRad,
          p.vel_ned_mps.x(),
          p.vel_ned_mps.y(),
          p.vel_ned_mps.z(),
          p.euler_rates_rps.x() * kDegPerRad,
          p.euler_rates_rps.y() * kDegPerRad,
          p.euler_rates_rps.z() * kDegPerRad};
}

}  // namespace

SightingsSummary WriteSightings(const std::string& trajectory_path, const std::string& events_path,
                                const std::string& output_path, const SightingsOptions& options) {
  RefuseOutputOverInput(output_path, {trajectory_path, events_path});
  const Events events = ReadEvents(events_path);
  const std::vector<AccuracyRecord> accuracy =
      options.accuracy_path.empty() ? std::vector<AccuracyRecord>{} : ReadAccuracyFile(options.accuracy_path);
  for (const RowSigmaColumn& c : kRowSigmaColumns) {
    const std::string header = "," + events.header_text + ",";
    // Built by append: GCC 12's -Wrestrict misreads "," + std::string(...)
    // here (its bug 105329).
    std::string column = ",";
    column.append(c.column).append(",");
    if (!accuracy.empty() && header.find(column) != std::string::npos) {
      throw InputError(events_path + ": already has a '" + std::string(c.column) + "' column; --accuracy appends "
                       "it from " + options.accuracy_path + ", so it must not be an events column");
    }
  }
  TrajectoryReader reader(trajectory_path, options.format);
  SightingsSummary summary;
  summary.events = events.size();
  summary.format = reader.format();
  for (std::size_t i = 1; i < events.size() && summary.first_line_back_in_time == 0; ++i) {
    if (events.times_s[i] < events.times_s[i - 1]) summary.first_line_back_in_time = events.lines[i];
  }

  // The events in time order (ties in file order), the trajectory read once
  // alongside.
  std::vector<std::size_t> order(events.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return events.times_s[i] < events.times_s[j]; });
  // Events in time order (the usual case), or to be written in it, are
  // written as they are joined; others are kept (96 bytes each) and written
  // in their order at the end.
  const bool in_order = summary.first_line_back_in_time == 0 || options.sort_by_time;
  std::vector<std::array<double, 12>> columns(in_order ? 0 : events.size());
  std::vector<std::array<double, 6>> sigmas(in_order || accuracy.empty() ? 0 : events.size());
  std::vector<bool> skipped(events.size(), false);
  AtomicOutputFile out(output_path);
  std::string text = events.header_text;
  for (const char* column : kSightingsColumns) text.append(",").append(column);
  if (!accuracy.empty()) {
    for (const RowSigmaColumn& c : kRowSigmaColumns) text.append(",").append(c.column);
  }
  text.push_back('\n');
  std::array<double, 6> sigma{};
  auto write_row = [&](std::size_t i, const std::array<double, 12>& values, const std::array<double, 6>* row_sigma) {
    text.append(events.text, i == 0 ? 0 : events.ends[i - 1], events.ends[i] - (i == 0 ? 0 : events.ends[i - 1]));
    for (const double v : values) {
      text.push_back(',');
      AppendDouble(v, text);
    }
    for (std::size_t k = 0; row_sigma != nullptr && k < row_sigma->size(); ++k) {
      text.push_back(',');
      if (std::isfinite((*row_sigma)[k])) AppendDouble((*row_sigma)[k], text);  // empty: the noise file's
    }
    text.push_back('\n');
    ++summary.written;
    if (text.size() > (1 << 20)) {
      out.Write(text);
      text.clear();
    }
  };
  if (!events.times_s.empty()) {
    Window window(reader);
    std::size_t joined = 0;
    for (const std::size_t i : order) {
      if (options.progress && ++joined % 65536 == 0) options.progress(joined, events.size());
      const double t = events.times_s[i];
      // Named only when refused: this loop runs once per event.
      auto event = [&] { return events_path + ":" + std::to_string(events.lines[i]) + ": event at " + FormatDouble(t) + " s"; };
      // Before the first record or after the last is a gap without end:
      // skipped with --skip-gaps like one between records.
      if (t < window.first_time_s() && options.skip_gaps) {
        skipped[i] = true;
        continue;
      }
      if (t < window.first_time_s()) {
        throw InputError(event() + " is before the trajectory's first record (" + reader.Where(window.a().position) +
                         ", " + FormatDouble(window.first_time_s()) + " s)");
      }
      if (!window.Reach(t) && options.skip_gaps) {
        skipped[i] = true;
        continue;
      }
      if (!window.Reach(t)) {
        throw InputError(event() + " is after the trajectory's last record (" + reader.Where(window.b().position) +
                         ", " + FormatDouble(window.b().pose.time_s) + " s)");
      }
      const double gap_s = window.b().pose.time_s - window.a().pose.time_s;
      if (gap_s > options.max_gap_s) {
        if (options.skip_gaps) {
          skipped[i] = true;
          continue;
        }
        throw InputError(event() + " falls in a " + FormatDouble(std::round(gap_s * 1e6) / 1e6) +
                         " s gap of the trajectory, between " + reader.Where(window.a().position) + " (" +
                         FormatDouble(window.a().pose.time_s) + " s) and " + reader.Where(window.b().position) +
                         " (" + FormatDouble(window.b().pose.time_s) + " s), longer than --max-gap-s " +
                         FormatDouble(options.max_gap_s) + " s; --skip-gaps leaves such events out");
      }
      if (!accuracy.empty() && !AccuracyAt(accuracy, t, sigma)) {
        throw InputError(event() + " is outside " + options.accuracy_path + "'s span (" +
                         FormatDouble(accuracy.front().time_s) + " to " + FormatDouble(accuracy.back().time_s) +
                         " s)");
      }
      if (in_order) {
        write_row(i, ColumnsOf(window.At(t)), accuracy.empty() ? nullptr : &sigma);
      } else {
        columns[i] = ColumnsOf(window.At(t));
        if (!accuracy.empty()) sigmas[i] = sigma;
      }
    }
    // Read to the end: a record that goes back in time, a NaN or a
    // truncation after the last event is still bad input.
    geo::PoseRecord rest;
    while (reader.Next(rest)) {
    }
  }
  summary.records = reader.records();
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (skipped[i]) {
      summary.skipped_lines.push_back(events.lines[i]);
    } else if (!in_order) {
      write_row(i, columns[i], accuracy.empty() ? nullptr : &sigmas[i]);
    }
  }
  out.Write(text);
  out.Commit();
  return summary;
}

}  // namespace eocal::io
