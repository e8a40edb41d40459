#include "calibration_inputs.h"

#include <algorithm>
#include <cstring>
#include <functional>
#include <map>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "eocal/geo/input_error.h"
#include "eocal/io/number.h"

namespace eocal::apps {
namespace {

// Exact duplicates, "the same target and every measured value", found by
// hashing each observation's control point and sighting bytes in place (no
// key is built per row) and comparing the candidates exactly.
// (geo/sighting.h asserts that a Sighting is its doubles, without padding.)

struct SameRowHash {
  const std::vector<calib::Observation>* rows;
  std::size_t operator()(std::size_t i) const {
    const calib::Observation& o = (*rows)[i];
    const std::size_t h = std::hash<std::string_view>{}(
        std::string_view(reinterpret_cast<const char*>(&o.sighting), sizeof o.sighting));
    return h ^ (static_cast<std::size_t>(o.target) * 0x9E3779B97F4A7C15ull);
  }
};

struct SameRow {
  const std::vector<calib::Observation>* rows;
  bool operator()(std::size_t a, std::size_t b) const {
    const calib::Observation& x = (*rows)[a];
    const calib::Observation& y = (*rows)[b];
    return x.target == y.target && std::memcmp(&x.sighting, &y.sighting, sizeof x.sighting) == 0;
  }
};

// A measurements file's rows.
class FileRows final : public MeasurementRows {
 public:
  explicit FileRows(const std::string& path)
      : path_(path), reader_(path, {.require_target_id = true, .allow_angle_only = true}) {}
  const std::string& name() const override { return path_; }
  bool Next(io::Measurement& m) override { return reader_.Next(m); }
  bool has_motion() const override { return reader_.has_motion(); }
  bool has_time() const override { return reader_.has_time(); }
  bool has_row_sigma() const override { return reader_.has_row_sigma(); }
  void RequireMotion(const std::string& why) override { io::RequireMotionColumns(reader_, why); }
  void CheckAnglesLookLikeDegrees() override { reader_.CheckAnglesLookLikeDegrees(); }
  // How many rows the file holds, judged from the first ones, with 5 %
  // to spare: reserved, the observations grow without copying.
  std::size_t ExpectedRows(std::size_t rows_so_far) const override {
    const io::CsvReader& csv = reader_.csv();
    if (csv.file_size() == 0 || csv.bytes_through_line() == 0) return rows_so_far;
    const double per_row = static_cast<double>(csv.bytes_through_line()) / static_cast<double>(rows_so_far);
    return static_cast<std::size_t>(1.05 * static_cast<double>(csv.file_size()) / per_row) + 16;
  }

 private:
  std::string path_;
  io::MeasurementReader reader_;
};

}  // namespace

CalibrationInputs ReadCalibrationInputs(const std::string& measurements_path,
                                        const std::string& control_points_path,
                                        const CalibrationInputOptions& options) {
  const std::vector<io::ControlPoint> points =
      control_points_path.empty() ? std::vector<io::ControlPoint>{} : io::ReadControlPoints(control_points_path);
  FileRows rows(measurements_path);
  return CalibrationInputsOf(rows, points, control_points_path, options);
}

CalibrationInputs CalibrationInputsOf(MeasurementRows& reader, const std::vector<io::ControlPoint>& points,
                                      const std::string& control_points_path,
                                      const CalibrationInputOptions& options) {
  const std::string& measurements_path = reader.name();
  CalibrationInputs in;
  in.measurements_path = measurements_path;
  in.control_points_path = control_points_path;
  in.control_point_rows = points.size();
  std::unordered_map<std::string, int> index_of;
  for (const io::ControlPoint& p : points) {
    index_of.emplace(p.id, static_cast<int>(in.problem.targets.size()));
    in.problem.targets.push_back({p.id, p.position, p.sigma_m.value_or(0.0)});
  }
  if (!options.motion_required_by.empty()) reader.RequireMotion(options.motion_required_by);
  in.problem.has_motion = reader.has_motion();
  io::Measurement m;
  std::map<std::string, std::pair<std::size_t, std::size_t>> unknown;  // id -> (rows, first line)
  std::vector<calib::Observation>& rows = in.problem.observations;
  std::unordered_set<std::size_t, SameRowHash, SameRow> distinct(1024, SameRowHash{&rows}, SameRow{&rows});
  std::vector<std::size_t> sightings_of(points.size(), 0);
  while (reader.Next(m)) {
    ++in.measurement_rows;
    if (in.measurement_rows == 256) {
      const std::size_t expected = reader.ExpectedRows(in.measurement_rows);
      rows.reserve(expected);
      distinct.reserve(expected);  // no rehash of a growing table
    }
    if (m.target_id.empty()) {
      ++in.rows_without_target;
      continue;
    }
    auto it = index_of.find(m.target_id);
    if (it == index_of.end() && options.tie_targets) {
      // A tie target: placed later, from its sightings (calib::PlaceTieTargets).
      it = index_of.emplace(m.target_id, static_cast<int>(in.problem.targets.size())).first;
      in.problem.targets.push_back({m.target_id, {}, 0.0, calib::TargetKind::kTie});
      sightings_of.push_back(0);
      ++in.tie_targets;
    }
    if (it == index_of.end()) {
      auto& [rows, first] = unknown[m.target_id];
      if (rows++ == 0) first = m.line;
      continue;
    }
    if (!options.time_required_by.empty() && !m.time_s) {
      throw InputError(measurements_path + ":" + std::to_string(m.line) + ": " + options.time_required_by +
                       ", which needs each sighting's time, but this row has no time_s" +
                       (reader.has_time() ? "" : " (the file has no time_s column)"));
    }
    calib::Observation& o = rows.emplace_back();
    o.sighting = m.sighting;
    o.target = it->second;
    o.line = m.line;
    o.route = m.route;
    o.time_s = m.time_s.value_or(0.0);
    if (!m.ranged) {
      o.kind = calib::ObservationKind::kAngleOnly;
      ++in.angle_only;
    }
    if (reader.has_row_sigma()) in.problem.row_sigma.push_back(m.row_sigma);
    if (const auto [earlier, inserted] = distinct.insert(rows.size() - 1); !inserted) {
      throw InputError(measurements_path + ":" + std::to_string(m.line) + ": repeats line " +
                       std::to_string(rows[*earlier].line) +
                       " (the same target and every measured value): a sighting logged twice "
                       "would count twice; remove one");
    }
    ++sightings_of[it->second];
  }
  reader.CheckAnglesLookLikeDegrees();
  for (const auto& [id, rows_first] : unknown) {
    in.rows_with_unknown_target += rows_first.first;
    in.unknown_targets += (in.unknown_targets.empty() ? "" : ", ") + id + " (" +
                          std::to_string(rows_first.first) +
                          (rows_first.first == 1 ? " row" : " rows") + ", first line " +
                          std::to_string(rows_first.second) + ")";
  }
  if (!unknown.empty() && !options.ignore_unknown_targets) {
    throw InputError(measurements_path + ": sightings of targets with no control point in " +
                     control_points_path + ": " + in.unknown_targets +
                     "; add them to the control points, or pass --ignore-unknown-targets");
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (sightings_of[k] == 0) in.points_without_sightings.push_back(points[k].id);
  }
  return in;
}

}  // namespace eocal::apps
