// The measurements file (docs/formats.md): one laser-ranged sighting per row.
//
// Columns (order free, unknown ones kept for pass-through):
//   target_id                      control point sighted (may be empty)
//   lat_deg, lon_deg, height_m     platform position from the POS (WGS-84)
//   roll_deg, pitch_deg, yaw_deg   platform attitude from the POS
//   gimbal_azimuth_deg, gimbal_pitch_deg   encoder angles
//   range_m                        laser range, > 0
//   time_s, route                  optional
//   vel_north_mps, vel_east_mps, vel_down_mps       optional, all or none: the
//   roll_rate_dps, pitch_rate_dps, yaw_rate_dps     platform's motion (time_offset_s)
// Degrees are converted to radians here, once.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "eocal/geo/sighting.h"
#include "eocal/geo/sighting_noise.h"
#include "eocal/io/csv_reader.h"

namespace eocal::io {

/// One row of a measurements file.
struct Measurement {
  geo::Sighting sighting;        ///< the nine measured quantities, radians and metres
  std::string target_id;         ///< empty when unknown or when the column is absent
  std::optional<double> time_s;  ///< when the file has a time_s value for the row
  std::string route;             ///< empty when the file has no route value
  std::size_t line = 0;          ///< the row's line in the file, from 1
  std::size_t target_id_column = 0;  ///< where target_id starts on that line, from 1 (0: no column)
  /// False for an angle-only sighting (an empty range_m, with
  /// MeasurementReaderOptions::allow_angle_only): its sighting's range_m is
  /// 0 and means nothing; its line of sight is what it measures.
  bool ranged = true;
  /// The row's own 1-sigma of the noisy quantities (internal units), from
  /// the optional sigma_* columns (kRowSigmaColumns); NaN where the row
  /// gives none (the noise file's applies).
  geo::NoiseVector row_sigma = geo::NoiseVector::Constant(std::numeric_limits<double>::quiet_NaN());
};

/// The per-row POS sigma columns (docs/formats.md, measurements): each
/// replaces the noise file's sigma of its quantity for that row. North and
/// east are metres on the ground, converted to latitude and longitude at
/// the row's position (WGS-84 radii of curvature); down is the height's.
/// Metres on the ground per radian of latitude (north) and of longitude
/// (east) at `lat_rad` and `height_m`: WGS-84's radii of curvature. What
/// turns a north or east sigma into latitude's or longitude's, and back.
struct MetresPerRadian {
  double north = 0, east = 0;
};
MetresPerRadian MetresPerRadianAt(double lat_rad, double height_m);

struct RowSigmaColumn {
  std::string_view column;
  geo::Quantity quantity;
};
inline constexpr std::array<RowSigmaColumn, 6> kRowSigmaColumns{{
    {"sigma_north_m", geo::Quantity::kLat},
    {"sigma_east_m", geo::Quantity::kLon},
    {"sigma_down_m", geo::Quantity::kHeight},
    {"sigma_roll_deg", geo::Quantity::kRoll},
    {"sigma_pitch_deg", geo::Quantity::kPitch},
    {"sigma_yaw_deg", geo::Quantity::kYaw},
}};

/// What a measurements reader insists on.
struct MeasurementReaderOptions {
  /// Require a `target_id` column (calibration needs it; geolocation does not).
  bool require_target_id = false;
  /// An empty range_m is an angle-only sighting (Measurement::ranged
  /// false) instead of bad input: what calibrate uses (docs/formats.md,
  /// measurements). A command that places targets by their range refuses
  /// it, naming the line.
  bool allow_angle_only = false;
};

/// The range of the five angle columns (roll, pitch, yaw, gimbal azimuth,
/// gimbal pitch; degrees as written) over the rows seen: what tells radians
/// in degree columns (MeasurementReader::CheckAnglesLookLikeDegrees).
struct AngleSpread {
  std::size_t rows = 0;
  std::array<double, 5> max_abs{}, min{}, max{};
  void Add(const double (&deg)[5]);
  /// Adds the rows `other` has seen.
  void Merge(const AngleSpread& other);
};

/// The quantities AngleSpread holds, in kQuantities' order: the attitude's
/// and the gimbal's angles.
constexpr bool IsCheckedAngle(const geo::QuantityInfo& q) {
  return q.group == geo::QuantityGroup::kPosAttitude || q.group == geo::QuantityGroup::kGimbal;
}

/// Throws InputError, its message starting with `source` (a file's path,
/// or what else the rows came from), when every angle column stays within
/// +/-2 pi yet varies by more than a radian's worth over at least 10 rows:
/// values that look like radians in columns that are degrees.
void CheckAnglesLookLikeDegrees(const AngleSpread& spread, const std::string& source);

/// Reads a measurements file a row at a time; memory does not grow with it.
class MeasurementReader {
 public:
  /// Opens `path` and checks its header. Throws InputError on a missing
  /// required column.
  explicit MeasurementReader(std::string path, MeasurementReaderOptions options = {});

  /// Reads the next row into `m`; false at the end of the file. Throws
  /// InputError naming the line, column and value of anything unusable: an
  /// empty or unparsable number, NaN or Inf, latitude outside [-90, 90],
  /// longitude outside [-180, 360), range <= 0, roll or pitch beyond +/-90
  /// degrees, yaw or gimbal azimuth beyond +/-360, gimbal pitch beyond
  /// +/-180, a non-finite time_s. Rows may come in any time order.
  bool Next(Measurement& m);
  /// Parses `row`, a row of this reader's file split by a CsvRow of the
  /// reader's own file (NewRow), into `m`, as Next() does, and accounts its
  /// angles in `spread` instead of the reader's. Const and thread-safe: rows
  /// can be parsed on several threads at once (CsvReader::NextRowText reads
  /// them). Merge the spreads with Account before CheckAnglesLookLikeDegrees.
  void Parse(const CsvRow& row, Measurement& m, AngleSpread& spread) const;
  /// A row for this file's rows, to Assign and Parse.
  CsvRow NewRow() const { return CsvRow(csv_.path(), csv_.columns()); }
  /// Adds angles parsed outside Next() (Parse) to the radians check.
  void Account(const AngleSpread& spread) { spread_.Merge(spread); }

  /// After the last row: throws InputError when every angle column stays
  /// within +/-2 pi yet varies by more than a radian's worth: values that
  /// look like radians in columns that are degrees (at least 10 rows).
  void CheckAnglesLookLikeDegrees() const;

  /// The file has the six motion columns (velocity north, east, down and
  /// the Euler angles' rates), so every sighting carries them.
  bool has_motion() const { return has_motion_; }
  /// The file has a time_s column.
  bool has_time() const { return time_s_.has_value(); }
  /// The file has some of the per-row sigma columns (kRowSigmaColumns).
  bool has_row_sigma() const { return has_row_sigma_; }
  /// The current row's (after Next) value of quantity `k` (geo::kQuantities
  /// index) as the file writes it, in its file unit: what the sighting's
  /// internal value was converted from (0 for an empty range_m).
  double FileValue(int k) const;

  /// The underlying CSV reader: the header and the current row's raw text.
  const CsvReader& csv() const { return csv_; }
  CsvReader& csv() { return csv_; }

 private:
  void ParseRowSigma(const CsvRow& row, Measurement& m) const;
  CsvReader csv_;
  bool allow_angle_only_ = false;
  std::optional<int> target_id_, time_s_, route_;
  // Per quantity (geo::kQuantities order): its column, -1 where the file
  // has none (the motion group, when absent).
  std::array<int, geo::kNumQuantities> column_{};
  bool has_motion_ = false;
  std::array<int, kRowSigmaColumns.size()> sigma_column_{};  // -1: absent
  bool has_row_sigma_ = false;
  AngleSpread spread_;
};

/// Throws InputError naming the reader's file and the motion columns it
/// lacks, unless it has them; `why` says what needs them ("time_offset_s is
/// estimated").
void RequireMotionColumns(const MeasurementReader& reader, const std::string& why);

/// The motion columns, in the order of a Sighting's fields: "vel_north_mps,
/// vel_east_mps, ..." (geo::kQuantities' motion group).
std::string MotionColumnList();

/// Writes `rows` as a measurements file, atomically: columns target_id,
/// time_s, route, then the nine measured quantities in degrees and metres,
/// and with `with_motion` the six motion columns, each number in its
/// shortest exact form.
void WriteMeasurements(const std::string& path, const std::vector<Measurement>& rows,
                       bool with_motion = false);

/// Reads a whole measurements file.
std::vector<Measurement> ReadMeasurements(const std::string& path,
                                          MeasurementReaderOptions options = {});

}  // namespace eocal::io
