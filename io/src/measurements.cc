#include "eocal/io/measurements.h"

#include <cmath>
#include <numbers>

#include "eocal/geo/input_error.h"
#include "eocal/geo/units.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/number.h"
#include "eocal/io/text.h"

namespace eocal::io {

using geo::kDegPerRad;
using geo::kRadPerDeg;

MeasurementReader::MeasurementReader(std::string path, MeasurementReaderOptions options)
    : csv_(std::move(path)),
      lat_(csv_.RequireColumn("lat_deg")),
      lon_(csv_.RequireColumn("lon_deg")),
      height_(csv_.RequireColumn("height_m")),
      roll_(csv_.RequireColumn("roll_deg")),
      pitch_(csv_.RequireColumn("pitch_deg")),
      yaw_(csv_.RequireColumn("yaw_deg")),
      azimuth_(csv_.RequireColumn("gimbal_azimuth_deg")),
      gimbal_pitch_(csv_.RequireColumn("gimbal_pitch_deg")),
      range_(csv_.RequireColumn("range_m")) {
  if (options.require_target_id) {
    target_id_ = csv_.RequireColumn("target_id");
  } else {
    target_id_ = csv_.FindColumn("target_id");
  }
  time_s_ = csv_.FindColumn("time_s");
  route_ = csv_.FindColumn("route");
  // The motion columns come together or not at all: half of them would be
  // a latency applied to half the state.
  std::array<std::optional<int>, 6> motion;
  std::string present, missing;
  for (int k = 0; k < 6; ++k) {
    motion[k] = csv_.FindColumn(kMotionColumns[k]);
    std::string& list = motion[k] ? present : missing;
    if (!list.empty()) list += ", ";
    list += kMotionColumns[k];
  }
  if (!present.empty() && !missing.empty()) {
    throw InputError(csv_.path() + ":" + std::to_string(csv_.header_line_number()) + ": has " + present +
                     " but not " + missing +
                     ": the platform's velocity and attitude rates come together (all six or none)");
  }
  if (missing.empty()) {
    motion_.emplace();
    for (int k = 0; k < 6; ++k) (*motion_)[k] = *motion[k];
  }
}

void AngleSpread::Add(const double (&deg)[5]) {
  for (int k = 0; k < 5; ++k) {
    max_abs[k] = std::max(max_abs[k], std::abs(deg[k]));
    min[k] = rows ? std::min(min[k], deg[k]) : deg[k];
    max[k] = rows ? std::max(max[k], deg[k]) : deg[k];
  }
  ++rows;
}

void AngleSpread::Merge(const AngleSpread& other) {
  if (other.rows == 0) return;
  for (int k = 0; k < 5; ++k) {
    max_abs[k] = std::max(max_abs[k], other.max_abs[k]);
    min[k] = rows ? std::min(min[k], other.min[k]) : other.min[k];
    max[k] = rows ? std::max(max[k], other.max[k]) : other.max[k];
  }
  rows += other.rows;
}

bool MeasurementReader::Next(Measurement& m) {
  if (!csv_.Next()) return false;
  Parse(csv_.row(), m, spread_);
  return true;
}

void MeasurementReader::Parse(const CsvRow& row, Measurement& m, AngleSpread& spread) const {
  const double lat_deg = row.Number(lat_);
  if (lat_deg < -90.0 || lat_deg > 90.0) row.Fail(lat_, "latitude outside [-90, 90] degrees");
  const double lon_deg = row.Number(lon_);
  if (lon_deg < -180.0 || lon_deg >= 360.0) {
    row.Fail(lon_, "longitude outside [-180, 360) degrees");
  }
  const double range_m = row.Number(range_);
  if (!(range_m > 0.0)) row.Fail(range_, "range must be > 0 metres");

  // Angles in degrees, each within its plausible range.
  struct Angle {
    int column;
    double limit_deg;
    const char* what;
  };
  const Angle angles[5] = {{roll_, 90, "roll beyond +/-90 degrees is not flight"},
                           {pitch_, 90, "pitch beyond +/-90 degrees is not flight"},
                           {yaw_, 360, "yaw beyond +/-360 degrees"},
                           {azimuth_, 360, "gimbal azimuth beyond +/-360 degrees"},
                           {gimbal_pitch_, 180, "gimbal pitch beyond +/-180 degrees"}};
  double deg[5];
  for (int k = 0; k < 5; ++k) {
    deg[k] = row.Number(angles[k].column);
    if (std::abs(deg[k]) > angles[k].limit_deg) row.Fail(angles[k].column, angles[k].what);
  }
  geo::Sighting& s = m.sighting;
  s.lat_rad = lat_deg * kRadPerDeg;
  s.lon_rad = lon_deg * kRadPerDeg;
  s.height_m = row.Number(height_);
  s.roll_rad = deg[0] * kRadPerDeg;
  s.pitch_rad = deg[1] * kRadPerDeg;
  s.yaw_rad = deg[2] * kRadPerDeg;
  s.gimbal_azimuth_rad = deg[3] * kRadPerDeg;
  s.gimbal_pitch_rad = deg[4] * kRadPerDeg;
  s.range_m = range_m;
  if (motion_) {
    // Velocity in m/s, rates in deg/s; beyond these an aircraft is not what
    // the columns describe (a unit slip: km/h, rad/s read as deg/s by 57x).
    double* const fields[6] = {&s.vel_north_mps,  &s.vel_east_mps,   &s.vel_down_mps,
                               &s.roll_rate_rps, &s.pitch_rate_rps, &s.yaw_rate_rps};
    for (int k = 0; k < 6; ++k) {
      const int column = (*motion_)[k];
      const double value = row.Number(column);
      if (k < 3 && std::abs(value) > 1000) row.Fail(column, "velocity beyond +/-1000 m/s is not an aircraft");
      if (k >= 3 && std::abs(value) > 1000) {
        row.Fail(column, "an attitude rate beyond +/-1000 deg/s is not an aircraft");
      }
      *fields[k] = k < 3 ? value : value * kRadPerDeg;
    }
  }

  m.target_id.assign(target_id_ ? TrimBlanks(row.field(*target_id_)) : std::string_view());
  m.time_s = time_s_ ? row.OptionalNumber(*time_s_) : std::nullopt;
  // Any order: files come sorted by target or route, or join two sorties
  // whose clocks both start at 0. What needs time order sorts within each
  // route (calib::InFlightOrder).
  m.route.assign(route_ ? TrimBlanks(row.field(*route_)) : std::string_view());
  m.line = row.line_number();
  m.target_id_column = target_id_ ? row.TextColumnOf(*target_id_) : 0;
  // Last: a row that fails is not counted.
  spread.Add(deg);
}

void MeasurementReader::CheckAnglesLookLikeDegrees() const {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  constexpr std::size_t kMinRows = 10;
  if (spread_.rows < kMinRows) return;
  double spread = 0;
  for (int k = 0; k < 5; ++k) {
    if (spread_.max_abs[k] > kTwoPi + 1e-9) return;  // some angle is plainly degrees
    spread = std::max(spread, spread_.max[k] - spread_.min[k]);
  }
  if (spread > 1.0) {
    throw InputError(csv_.path() +
                     ": every angle column stays within +/-6.2832 and varies by up to " +
                     FormatDouble(std::round(spread * 1000) / 1000) +
                     ": the values look like radians, but the columns are degrees (*_deg); convert "
                     "them (degrees = radians x 57.29578), eocal does not guess");
  }
}

void RequireMotionColumns(const MeasurementReader& reader, const std::string& why) {
  if (reader.has_motion()) return;
  std::string missing;
  for (const char* column : kMotionColumns) missing += (missing.empty() ? "" : ", ") + std::string(column);
  throw InputError(reader.csv().path() + ":" + std::to_string(reader.csv().header_line_number()) + ": " + why +
                   ", which needs the platform's velocity and attitude rates, but the file has no " +
                   missing + " columns");
}

std::vector<Measurement> ReadMeasurements(const std::string& path,
                                          MeasurementReaderOptions options) {
  MeasurementReader reader(path, options);
  std::vector<Measurement> rows;
  Measurement m;
  while (reader.Next(m)) rows.push_back(m);
  reader.CheckAnglesLookLikeDegrees();
  return rows;
}

}  // namespace eocal::io

namespace eocal::io {

void WriteMeasurements(const std::string& path, const std::vector<Measurement>& rows,
                       bool with_motion) {
  AtomicOutputFile out(path);
  std::string header =
      "target_id,time_s,route,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,"
      "gimbal_azimuth_deg,gimbal_pitch_deg,range_m";
  if (with_motion) {
    for (const char* column : kMotionColumns) header.append(",").append(column);
  }
  out.Write(header + "\n");
  std::string row;
  for (const Measurement& m : rows) {
    const geo::Sighting& s = m.sighting;
    row.clear();
    AppendCsvField(m.target_id, row);
    row.push_back(',');
    if (m.time_s) AppendDouble(*m.time_s, row);
    row.push_back(',');
    AppendCsvField(m.route, row);
    for (const double value :
         {s.lat_rad * kDegPerRad, s.lon_rad * kDegPerRad, s.height_m, s.roll_rad * kDegPerRad,
          s.pitch_rad * kDegPerRad, s.yaw_rad * kDegPerRad, s.gimbal_azimuth_rad * kDegPerRad,
          s.gimbal_pitch_rad * kDegPerRad, s.range_m}) {
      row.push_back(',');
      AppendDouble(value, row);
    }
    if (with_motion) {
      for (const double value : {s.vel_north_mps, s.vel_east_mps, s.vel_down_mps, s.roll_rate_rps * kDegPerRad,
                                 s.pitch_rate_rps * kDegPerRad, s.yaw_rate_rps * kDegPerRad}) {
        row.push_back(',');
        AppendDouble(value, row);
      }
    }
    row.push_back('\n');
    out.Write(row);
  }
  out.Commit();
}

}  // namespace eocal::io
