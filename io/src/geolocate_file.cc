#include "eocal/io/geolocate_file.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <optional>
#include <unordered_map>

#include "eocal/geo/input_error.h"
#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/geojson_writer.h"
#include "eocal/io/csv_row.h"
#include "eocal/io/measurements.h"
#include "eocal/io/number.h"

namespace eocal::io {

using geo::kDegPerRad;
using geo::kRadPerDeg;

namespace {

// Rows travel in batches of this many. Two threads share the work: the
// calling one reads a batch's lines while a helper parses, geo-locates and
// formats the one before; then the calling one joins the helper on the rest
// of that batch, hands it the next, and writes the finished batch out. Two
// batches are all the memory the job needs, whatever the file's size.
constexpr std::size_t kRowsPerBatch = 8192;
// A batch is parsed, geo-located and formatted in chunks of this many rows,
// each into its own text, taken by whichever thread is free: small enough
// for two threads to balance (the uncertainty columns cost several times
// the rest of a row) and for the one that finishes first to wait little at
// the end of a batch (at 512 the two threads used 1.91 cores, at 128 1.95),
// large enough that taking one costs nothing.
constexpr std::size_t kRowsPerChunk = 128;

// A batch of rows as read: their text, not yet split or parsed (the
// calling thread only finds the lines; splitting and parsing, most of a
// row's cost, are shared between the threads).
struct RowBatch {
  std::string text;                 // the rows as written, back to back
  std::vector<std::size_t> ends;    // end of each row in text
  std::vector<std::size_t> lines;   // each row's line in the file
  std::exception_ptr read_error;    // what stopped the reading after the rows, if anything

  void Clear() {
    text.clear();
    ends.clear();
    lines.clear();
    read_error = nullptr;
  }
  std::size_t size() const { return ends.size(); }
};

// Reads up to kRowsPerBatch rows' text into `batch`. A line that cannot be
// read (a NUL byte, a read error) ends the batch and is kept in read_error:
// it is reported after the rows before it, which may hold an earlier error.
void ReadBatch(CsvReader& csv, RowBatch& batch) {
  batch.Clear();
  try {
    while (batch.size() < kRowsPerBatch && csv.NextRowText()) {
      batch.text.append(csv.row_text());
      batch.ends.push_back(batch.text.size());
      batch.lines.push_back(csv.line_number());
    }
  } catch (...) {
    batch.read_error = std::current_exception();
  }
}

// A thread that stays for the whole file and runs the work it is handed
// beside the calling thread (a thread per batch costs milliseconds to start
// on a busy machine).
class HelperThread {
 public:
  HelperThread() : thread_([this] { Run(); }) {}
  // Finishes the work in hand, if any, then stops.
  ~HelperThread() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  HelperThread(const HelperThread&) = delete;
  HelperThread& operator=(const HelperThread&) = delete;

  // Runs `work` on the helper; returns at once. The previous work must be
  // finished (Wait).
  void Start(std::function<void()> work) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      work_ = std::move(work);
      busy_ = true;
    }
    wake_.notify_all();
  }
  // Waits until the work Start gave is done; rethrows its exception, if any.
  void Wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return !busy_; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  void Run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || work_; });
      if (stop_) return;
      const std::function<void()> work = std::exchange(work_, nullptr);
      lock.unlock();
      std::exception_ptr error;
      try {
        work();
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      error_ = error;
      busy_ = false;
      done_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::function<void()> work_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: starts once the rest is built
};

class BatchWriter {
 public:
  // The text and the counts of a chunk of rows. A cache line each: two
  // threads append to neighbouring chunks.
  struct alignas(64) Rows {
    std::string text;
    std::size_t with_control_point = 0;
    std::size_t with_unknown_target = 0;
    std::string first_unknown_target;
    std::size_t on_terrain = 0, without_crossing = 0, first_line_without_crossing = 0;
    AngleSpread angles;             // of the chunk's rows, for the radians check
    std::exception_ptr error;       // the chunk's first bad row: the rows after it are not done
  };
  // What a batch becomes before it is written out.
  struct Written {
    std::vector<Rows> chunks;
    std::atomic<std::size_t> next_chunk{0};
    // Only for GeoJSON, per row (each chunk writes its own rows).
    std::vector<geo::Geodetic> targets;
    std::vector<double> errors_m, ce90_m;
    std::vector<std::string> target_ids, routes;
    std::vector<char> located;  // 0: no target (no terrain crossing), no point
  };
  // What one thread parses with: its own row and measurement.
  struct Parser {
    CsvRow row;
    Measurement measurement;
    std::unique_ptr<geo::TerrainReader> terrain;  // this thread's, when there is terrain
  };

  BatchWriter(const MeasurementReader& reader, const geo::Geolocator& geolocator,
              const std::vector<ControlPoint>& control_points, const RowUncertainty& uncertainty,
              const TerrainGeolocation& terrain, AtomicOutputFile& out, GeoJsonWriter* geojson,
              GeolocateFileSummary& summary)
      : reader_(reader),
        terrain_(terrain),
        geolocator_(geolocator),
        uncertainty_(uncertainty),
        with_errors_(!control_points.empty()),
        out_(out),
        geojson_(geojson),
        summary_(summary) {
    for (const ControlPoint& p : control_points) frames_.emplace(p.id, geo::EnuFrame(p.position));
  }

  Parser NewParser() const {
    return {reader_.NewRow(), {}, terrain_.terrain != nullptr ? terrain_.terrain->NewReader() : nullptr};
  }

  // Readies `written` for `batch`: before any thread computes it.
  void Begin(const RowBatch& batch, Written& written) const {
    const std::size_t n = batch.size();
    written.chunks.resize((n + kRowsPerChunk - 1) / kRowsPerChunk);
    written.next_chunk = 0;
    if (geojson_ != nullptr) {
      written.targets.resize(n);
      written.errors_m.resize(n);
      written.ce90_m.resize(n);
      written.target_ids.resize(n);
      written.routes.resize(n);
      written.located.resize(n);
    }
  }

  // Parses, geo-locates and formats the chunks of `batch` that no other
  // thread has taken; several threads at once, each with its own parser.
  void Compute(const RowBatch& batch, Written& written, Parser& parser) const {
    const std::size_t n = batch.size();
    for (std::size_t c; (c = written.next_chunk++) < written.chunks.size();) {
      Rows& rows = written.chunks[c];
      rows.text.clear();
      rows.with_control_point = rows.with_unknown_target = 0;
      rows.on_terrain = rows.without_crossing = rows.first_line_without_crossing = 0;
      rows.angles = {};
      rows.error = nullptr;
      try {
        WriteRows(batch, c * kRowsPerChunk, std::min(n, (c + 1) * kRowsPerChunk), written, rows, parser);
      } catch (...) {
        rows.error = std::current_exception();
      }
    }
  }

  // Writes the computed `batch` out, in order; throws the first error in
  // it (a bad row, or the line that stopped the reading).
  void Output(const RowBatch& batch, const Written& written, AngleSpread& angles) {
    for (const Rows& rows : written.chunks) {
      if (rows.error) std::rethrow_exception(rows.error);
      out_.Write(rows.text);
      summary_.rows_with_control_point += rows.with_control_point;
      if (rows.with_unknown_target > 0 && summary_.rows_with_unknown_target == 0) {
        summary_.first_unknown_target = rows.first_unknown_target;
      }
      summary_.rows_with_unknown_target += rows.with_unknown_target;
      summary_.rows_on_terrain += rows.on_terrain;
      if (rows.without_crossing > 0 && summary_.rows_without_crossing == 0) {
        summary_.first_line_without_crossing = rows.first_line_without_crossing;
      }
      summary_.rows_without_crossing += rows.without_crossing;
      angles.Merge(rows.angles);
    }
    if (batch.read_error) std::rethrow_exception(batch.read_error);
    if (geojson_ != nullptr) {
      for (std::size_t i = 0; i < batch.size(); ++i) {
        if (!written.located[i]) continue;
        nlohmann::json properties = {{"row", batch.lines[i]}};
        if (!written.target_ids[i].empty()) properties["target_id"] = written.target_ids[i];
        if (!written.routes[i].empty()) properties["route"] = written.routes[i];
        if (written.errors_m[i] >= 0) properties["error_m"] = written.errors_m[i];
        if (written.ce90_m[i] >= 0) properties["ce90_m"] = written.ce90_m[i];
        geojson_->AddPoint(written.targets[i], properties);
      }
    }
    summary_.rows += batch.size();
  }

 private:
  // Parses, geo-locates and formats rows [from, to) of `batch` into `rows`.
  void WriteRows(const RowBatch& batch, std::size_t from, std::size_t to, Written& written, Rows& rows,
                 Parser& parser) const {
    std::size_t begin = from == 0 ? 0 : batch.ends[from - 1];
    for (std::size_t i = from; i < to; ++i) {
      const std::string_view row_text(batch.text.data() + begin, batch.ends[i] - begin);
      begin = batch.ends[i];
      parser.row.Assign(row_text, batch.lines[i]);
      reader_.Parse(parser.row, parser.measurement, rows.angles);
      const geo::Sighting& sighting = parser.measurement.sighting;
      LocatedWithUncertainty located;
      if (!parser.measurement.ranged) {
        const std::optional<LocatedWithUncertainty> on_terrain = LocateOnTerrain(parser);
        if (!on_terrain) {
          WriteRowWithoutTarget(row_text, batch.lines[i], rows);
          if (geojson_ != nullptr) written.located[i] = 0;
          continue;
        }
        located = *on_terrain;
        ++rows.on_terrain;
      } else if (uncertainty_) {
        located = uncertainty_(sighting, parser.measurement.row_sigma);
      } else {
        located.target_in_ecef_m = geolocator_.LocateInEcef(sighting);
        located.target = geo::GeodeticFromEcef(located.target_in_ecef_m);
      }
      const Eigen::Vector3d& target_in_ecef = located.target_in_ecef_m;
      const geo::Geodetic& target = located.target;
      rows.text.append(row_text);
      AppendTargetColumns(target, rows.text);
      double ce90_m = -1;
      if (uncertainty_) {
        for (const double v : located.columns) {
          rows.text.push_back(',');
          AppendDouble(v, rows.text);
        }
        ce90_m = located.columns[3];
      }
      const double error_m =
          with_errors_ ? AppendError(parser.measurement.target_id, target_in_ecef, rows) : -1.0;
      rows.text.push_back('\n');
      if (geojson_ != nullptr) {
        written.targets[i] = target;
        written.errors_m[i] = error_m;
        written.ce90_m[i] = ce90_m;
        written.target_ids[i] = parser.measurement.target_id;
        written.routes[i] = parser.measurement.route;
        written.located[i] = 1;
      }
    }
  }

  // An angle-only row's target on the terrain, with its uncertainty
  // columns under --uncertainty; nothing when its line meets no terrain.
  std::optional<LocatedWithUncertainty> LocateOnTerrain(Parser& parser) const {
    const geo::Sighting& s = parser.measurement.sighting;
    if (terrain_.uncertainty) return terrain_.uncertainty(s, parser.measurement.row_sigma, *parser.terrain);
    const std::optional<geo::TerrainCrossing> crossing =
        geolocator_.LocateOnTerrain(s, *terrain_.terrain, *parser.terrain);
    if (!crossing) return std::nullopt;
    LocatedWithUncertainty located;
    located.target_in_ecef_m = crossing->point_in_ecef_m;
    located.target = geo::GeodeticFromEcef(located.target_in_ecef_m);
    return located;
  }

  // A row without a target: its input columns and empty appended ones.
  void WriteRowWithoutTarget(std::string_view row_text, std::size_t line, Rows& rows) const {
    rows.text.append(row_text);
    rows.text.append(",,,");
    if (uncertainty_) rows.text.append(",,,,,");
    if (with_errors_) rows.text.append(",,,");
    rows.text.push_back('\n');
    if (rows.without_crossing++ == 0) rows.first_line_without_crossing = line;
  }

  // Appends the error columns; returns the 3-D error (m), or -1 if unknown.
  double AppendError(const std::string& target_id, const Eigen::Vector3d& target_in_ecef, Rows& rows) const {
    const auto frame = frames_.find(target_id);
    if (frame == frames_.end()) {
      rows.text.append(",,,");
      if (!target_id.empty() && rows.with_unknown_target++ == 0) rows.first_unknown_target = target_id;
      return -1;
    }
    const Eigen::Vector3d error_enu = frame->second.EnuFromEcef(target_in_ecef);
    for (int axis = 0; axis < 3; ++axis) {
      rows.text.push_back(',');
      AppendDouble(error_enu[axis], rows.text);
    }
    ++rows.with_control_point;
    return error_enu.norm();
  }

  const MeasurementReader& reader_;
  const TerrainGeolocation& terrain_;
  const geo::Geolocator& geolocator_;
  const RowUncertainty& uncertainty_;
  const bool with_errors_;
  std::unordered_map<std::string, geo::EnuFrame> frames_;
  AtomicOutputFile& out_;
  GeoJsonWriter* geojson_;
  GeolocateFileSummary& summary_;
};

}  // namespace

void AppendTargetColumns(const geo::Geodetic& target, std::string& row) {
  char columns[3 * (1 + kMaxDoubleChars)];
  char* end = columns;
  for (const double v : {target.lat_rad * kDegPerRad, target.lon_rad * kDegPerRad, target.height_m}) {
    *end++ = ',';
    end = WriteDouble(v, end);
  }
  row.append(columns, end);
}

GeolocateFileSummary GeolocateFile(const std::string& measurements_path,
                                   const std::string& output_path,
                                   const geo::Geolocator& geolocator,
                                   const std::vector<ControlPoint>& control_points,
                                   const std::string& geojson_path,
                                   const RowUncertainty& uncertainty,
                                   const FileProgress& progress,
                                   const TerrainGeolocation& terrain) {
  RefuseOutputOverInput(output_path, {measurements_path});
  if (!geojson_path.empty()) RefuseOutputOverInput(geojson_path, {measurements_path});
  MeasurementReaderOptions reader_options;
  reader_options.allow_angle_only = terrain.terrain != nullptr;
  MeasurementReader reader(measurements_path, reader_options);
  if (const std::string why = geo::WhyMotionIsNeeded({}, geolocator.terms(), "the calibration's"); !why.empty()) {
    RequireMotionColumns(reader, why);
  }
  std::vector<const char*> appended(std::begin(kTargetColumns), std::end(kTargetColumns));
  if (uncertainty && reader.has_row_sigma()) {
    appended.insert(appended.end(), std::begin(kUncertaintyColumnsBesideRowSigmas),
                    std::end(kUncertaintyColumnsBesideRowSigmas));
  } else if (uncertainty) {
    appended.insert(appended.end(), std::begin(kUncertaintyColumns), std::end(kUncertaintyColumns));
  }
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
  summary.has_row_sigma = reader.has_row_sigma();
  AtomicOutputFile out(output_path);
  std::string header = reader.csv().header_text();
  for (const char* column : appended) header.append(",").append(column);
  header.push_back('\n');
  out.Write(header);

  std::optional<GeoJsonWriter> geojson;
  if (!geojson_path.empty()) geojson.emplace(geojson_path);
  BatchWriter writer(reader, geolocator, control_points, uncertainty, terrain, out,
                     geojson ? &*geojson : nullptr, summary);
  BatchWriter::Parser parser = writer.NewParser(), helper_parser = writer.NewParser();
  RowBatch batches[2];
  BatchWriter::Written written[2];
  AngleSpread angles;
  // Destroyed first: if writing throws, the helper finishes the batch in
  // hand before the batches, the writer and the output file go away.
  HelperThread helper;
  auto start = [&](int k) {
    writer.Begin(batches[k], written[k]);
    helper.Start([&writer, &batch = batches[k], &w = written[k], &helper_parser] {
      writer.Compute(batch, w, helper_parser);
    });
  };
  CsvReader& csv = reader.csv();
  int current = 0;
  ReadBatch(csv, batches[current]);
  start(current);
  for (;;) {
    const int next = current ^ 1;
    const bool more = batches[current].size() == kRowsPerBatch && !batches[current].read_error;
    if (more) ReadBatch(csv, batches[next]);
    writer.Compute(batches[current], written[current], parser);  // what the helper has not taken
    helper.Wait();
    if (more) start(next);
    writer.Output(batches[current], written[current], angles);  // throws the batch's first error
    if (progress) progress(csv.bytes_through_line(), csv.file_size());
    if (!more) break;
    current = next;
  }
  reader.Account(angles);
  reader.CheckAnglesLookLikeDegrees();  // before anything is moved into place
  out.Commit();
  if (geojson) geojson->Commit();
  return summary;
}

}  // namespace eocal::io
