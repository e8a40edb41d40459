#include "eocal/io/geolocate_file.h"

#include <future>
#include <optional>
#include <unordered_map>

#include "eocal/geo/input_error.h"
#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/geojson_writer.h"
#include "eocal/io/measurements.h"
#include "eocal/io/number.h"

namespace eocal::io {

using geo::kDegPerRad;
using geo::kRadPerDeg;

namespace {

// Rows travel in batches through two threads: one reads and parses a batch
// while the other geo-locates, formats and writes the batch before (the two
// halves cost about the same; tests/bench/README.md has the figures). Two
// batches of this many rows are all the memory the job needs, whatever the
// file's size.
constexpr std::size_t kRowsPerBatch = 8192;

struct RowBatch {
  std::string text;               // the rows as written, back to back
  std::vector<std::size_t> ends;  // end of each row in text
  std::vector<geo::Sighting> sightings;
  std::vector<std::string> target_ids;
  std::vector<std::string> routes;   // only for GeoJSON
  std::vector<std::size_t> lines;    // only for GeoJSON

  void Clear() {
    text.clear();
    ends.clear();
    sightings.clear();
    target_ids.clear();
    routes.clear();
    lines.clear();
  }
  std::size_t size() const { return ends.size(); }
};

// Reads and parses up to kRowsPerBatch rows into `batch`.
void ReadBatch(MeasurementReader& reader, bool keep_target_ids, bool keep_labels,
               RowBatch& batch) {
  batch.Clear();
  Measurement m;
  while (batch.size() < kRowsPerBatch && reader.Next(m)) {
    batch.text.append(reader.csv().row_text());
    batch.ends.push_back(batch.text.size());
    batch.sightings.push_back(m.sighting);
    if (keep_target_ids || keep_labels) batch.target_ids.push_back(m.target_id);
    if (keep_labels) {
      batch.routes.push_back(m.route);
      batch.lines.push_back(m.line);
    }
  }
}

class BatchWriter {
 public:
  BatchWriter(const geo::Geolocator& geolocator, const std::vector<ControlPoint>& control_points,
              const RowUncertainty& uncertainty, AtomicOutputFile& out, GeoJsonWriter* geojson,
              GeolocateFileSummary& summary)
      : geolocator_(geolocator),
        uncertainty_(uncertainty),
        with_errors_(!control_points.empty()),
        out_(out),
        geojson_(geojson),
        summary_(summary) {
    for (const ControlPoint& p : control_points) frames_.emplace(p.id, geo::EnuFrame(p.position));
  }

  // Geo-locates and writes every row of `batch`, in order.
  void Write(const RowBatch& batch) {
    text_.clear();
    targets_.resize(batch.size());
    if (uncertainty_) {
      // The uncertainty costs several times the rest of a row: its rows are
      // split between this thread and one more (the reader thread is
      // parsing the next batch meanwhile).
      columns_.resize(batch.size());
      auto compute = [&](std::size_t from, std::size_t to) {
        for (std::size_t i = from; i < to; ++i) {
          targets_[i] = geolocator_.LocateInEcef(batch.sightings[i]);
          columns_[i] = uncertainty_(batch.sightings[i], targets_[i]);
        }
      };
      const std::size_t half = batch.size() / 2;
      std::future<void> first = std::async(std::launch::async, compute, 0, half);
      compute(half, batch.size());
      first.get();
    } else {
      for (std::size_t i = 0; i < batch.size(); ++i) targets_[i] = geolocator_.LocateInEcef(batch.sightings[i]);
    }
    std::size_t begin = 0;
    for (std::size_t i = 0; i < batch.size(); ++i) {
      const Eigen::Vector3d& target_in_ecef = targets_[i];
      const geo::Geodetic target = geo::GeodeticFromEcef(target_in_ecef);
      text_.append(batch.text, begin, batch.ends[i] - begin);
      begin = batch.ends[i];
      text_.push_back(',');
      AppendDouble(target.lat_rad * kDegPerRad, text_);
      text_.push_back(',');
      AppendDouble(target.lon_rad * kDegPerRad, text_);
      text_.push_back(',');
      AppendDouble(target.height_m, text_);
      double ce90_m = -1;
      if (uncertainty_) {
        for (const double v : columns_[i]) {
          text_.push_back(',');
          AppendDouble(v, text_);
        }
        ce90_m = columns_[i][3];
      }
      const double error_m =
          with_errors_ ? AppendError(batch.target_ids[i], target_in_ecef) : -1.0;
      text_.push_back('\n');
      if (geojson_ != nullptr) {
        nlohmann::json properties = {{"row", batch.lines[i]}};
        if (!batch.target_ids[i].empty()) properties["target_id"] = batch.target_ids[i];
        if (!batch.routes[i].empty()) properties["route"] = batch.routes[i];
        if (error_m >= 0) properties["error_m"] = error_m;
        if (ce90_m >= 0) properties["ce90_m"] = ce90_m;
        geojson_->AddPoint(target, properties);
      }
    }
    out_.Write(text_);
    summary_.rows += batch.size();
  }

 private:
  // Appends the error columns; returns the 3-D error (m), or -1 if unknown.
  double AppendError(const std::string& target_id, const Eigen::Vector3d& target_in_ecef) {
    const auto frame = frames_.find(target_id);
    if (frame == frames_.end()) {
      text_.append(",,,");
      if (!target_id.empty() && summary_.rows_with_unknown_target++ == 0) {
        summary_.first_unknown_target = target_id;
      }
      return -1;
    }
    const Eigen::Vector3d error_enu = frame->second.EnuFromEcef(target_in_ecef);
    for (int axis = 0; axis < 3; ++axis) {
      text_.push_back(',');
      AppendDouble(error_enu[axis], text_);
    }
    ++summary_.rows_with_control_point;
    return error_enu.norm();
  }

  const geo::Geolocator& geolocator_;
  const RowUncertainty& uncertainty_;
  const bool with_errors_;
  std::unordered_map<std::string, geo::EnuFrame> frames_;
  AtomicOutputFile& out_;
  GeoJsonWriter* geojson_;
  GeolocateFileSummary& summary_;
  std::string text_;
  std::vector<Eigen::Vector3d> targets_;            // of the batch being written
  std::vector<std::array<double, 5>> columns_;     // its uncertainty columns
};

}  // namespace

GeolocateFileSummary GeolocateFile(const std::string& measurements_path,
                                   const std::string& output_path,
                                   const geo::Geolocator& geolocator,
                                   const std::vector<ControlPoint>& control_points,
                                   const std::string& geojson_path,
                                   const RowUncertainty& uncertainty) {
  RefuseOutputOverInput(output_path, {measurements_path});
  if (!geojson_path.empty()) RefuseOutputOverInput(geojson_path, {measurements_path});
  MeasurementReader reader(measurements_path);
  if (const double dt = geo::At(geolocator.terms(), geo::Term::kTimeOffset); dt != 0) {
    RequireMotionColumns(reader, "the calibration's time_offset_s is " + FormatDouble(dt) + " s");
  }
  std::vector<const char*> appended(std::begin(kTargetColumns), std::end(kTargetColumns));
  if (uncertainty) appended.insert(appended.end(), std::begin(kUncertaintyColumns), std::end(kUncertaintyColumns));
  if (!control_points.empty()) {
    appended.insert(appended.end(), std::begin(kErrorColumns), std::end(kErrorColumns));
  }
  for (const char* column : appended) {
    if (reader.csv().FindColumn(column)) {
      throw InputError(measurements_path + ": already has a '" + std::string(column) +
                       "' column; geolocate appends it, so it must not be an input column");
    }
  }

  GeolocateFileSummary summary;
  AtomicOutputFile out(output_path);
  std::string header = reader.csv().header_text();
  for (const char* column : appended) header.append(",").append(column);
  header.push_back('\n');
  out.Write(header);

  std::optional<GeoJsonWriter> geojson;
  if (!geojson_path.empty()) geojson.emplace(geojson_path);
  BatchWriter writer(geolocator, control_points, uncertainty, out, geojson ? &*geojson : nullptr, summary);
  RowBatch batches[2];
  int next = 0;
  // Destroyed first: if reading throws, the writer thread finishes before
  // the batches, the writer and the output file go away.
  std::future<void> writing;
  for (;;) {
    ReadBatch(reader, !control_points.empty(), geojson.has_value(), batches[next]);
    if (writing.valid()) writing.get();  // rethrows the writer's error, if any
    if (batches[next].size() == 0) break;
    writing =
        std::async(std::launch::async, [&writer, &batch = batches[next]] { writer.Write(batch); });
    next ^= 1;
  }
  reader.CheckAnglesLookLikeDegrees();  // before anything is moved into place
  out.Commit();
  if (geojson) geojson->Commit();
  return summary;
}

}  // namespace eocal::io
