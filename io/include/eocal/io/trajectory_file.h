// POS trajectories (docs/command_line.md, sightings), read once, in order, in a fixed
// amount of memory whatever their length:
//  - CSV: time_s, lat_deg, lon_deg, height_m, roll_deg, pitch_deg, yaw_deg
//    (section 2 units; other columns are ignored);
//  - Applanix SBET: records of 17 little-endian IEEE float64 (136 bytes):
//    time (s), latitude, longitude (rad), altitude (m, ellipsoidal), x, y, z
//    velocity, roll, pitch, platform heading, wander angle (rad), x, y, z
//    acceleration, x, y, z angular rate. eocal uses the time, the position,
//    roll, pitch and the true heading = platform heading - wander angle.
#pragma once

#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eocal/geo/trajectory.h"
#include "eocal/io/csv_reader.h"

namespace eocal::io {

enum class TrajectoryFormat { kDetect, kCsv, kSbet };

/// "csv", "sbet" or "detect" as a TrajectoryFormat; nullopt for anything else.
std::optional<TrajectoryFormat> TrajectoryFormatFromName(std::string_view name);

/// Bytes per SBET record: 17 float64.
inline constexpr std::size_t kSbetRecordBytes = 17 * 8;

class TrajectoryReader {
 public:
  /// Opens `path` read-only. kDetect: a file whose first line is text that
  /// can be a header (a comment, a time_s column, or six commas) is CSV,
  /// anything else SBET. Throws InputError for an
  /// SBET whose size is not a whole number of records (a truncated file),
  /// a CSV without the columns, or a file that cannot be opened.
  explicit TrajectoryReader(std::string path, TrajectoryFormat format = TrajectoryFormat::kDetect);
  ~TrajectoryReader();
  TrajectoryReader(const TrajectoryReader&) = delete;
  TrajectoryReader& operator=(const TrajectoryReader&) = delete;

  /// The next record, or false at the end. Throws InputError naming the
  /// record (SBET: "record N", from 1; CSV: the line and column) for a NaN
  /// or out-of-range value, or a time not after the previous record's.
  bool Next(geo::PoseRecord& record);

  TrajectoryFormat format() const { return format_; }
  const std::string& path() const { return path_; }
  /// Where the last record read came from: its record number (SBET, from
  /// 1) or its line (CSV); Where() names it.
  std::size_t last_position() const;
  /// "T.out record 12" or "T.csv:14", for a last_position().
  std::string Where(std::size_t position) const;
  /// Records read so far.
  std::size_t records() const { return records_; }

 private:
  bool NextSbet(geo::PoseRecord& record);
  bool NextCsv(geo::PoseRecord& record);
  [[noreturn]] void FailSbet(const std::string& problem) const;

  std::string path_;
  TrajectoryFormat format_;
  std::size_t records_ = 0;
  double last_time_s_ = 0;
  // SBET: the file and a buffer of whole records.
  std::FILE* file_ = nullptr;
  std::vector<unsigned char> buffer_;
  std::size_t buffer_records_ = 0, buffer_next_ = 0;
  // CSV: the reader and its columns.
  std::unique_ptr<CsvReader> csv_;
  int time_ = -1, lat_ = -1, lon_ = -1, height_ = -1, roll_ = -1, pitch_ = -1, yaw_ = -1;
};

}  // namespace eocal::io
