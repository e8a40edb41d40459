#include "eocal/io/measurements.h"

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
}

bool MeasurementReader::Next(Measurement& m) {
  if (!csv_.Next()) return false;
  const double lat_deg = csv_.Number(lat_);
  if (lat_deg < -90.0 || lat_deg > 90.0) csv_.Fail(lat_, "latitude outside [-90, 90] degrees");
  const double lon_deg = csv_.Number(lon_);
  if (lon_deg < -180.0 || lon_deg >= 360.0) {
    csv_.Fail(lon_, "longitude outside [-180, 360) degrees");
  }
  const double range_m = csv_.Number(range_);
  if (!(range_m > 0.0)) csv_.Fail(range_, "range must be > 0 metres");

  geo::Sighting& s = m.sighting;
  s.lat_rad = lat_deg * kRadPerDeg;
  s.lon_rad = lon_deg * kRadPerDeg;
  s.height_m = csv_.Number(height_);
  s.roll_rad = csv_.Number(roll_) * kRadPerDeg;
  s.pitch_rad = csv_.Number(pitch_) * kRadPerDeg;
  s.yaw_rad = csv_.Number(yaw_) * kRadPerDeg;
  s.gimbal_azimuth_rad = csv_.Number(azimuth_) * kRadPerDeg;
  s.gimbal_pitch_rad = csv_.Number(gimbal_pitch_) * kRadPerDeg;
  s.range_m = range_m;

  m.target_id.assign(target_id_ ? TrimBlanks(csv_.field(*target_id_)) : std::string_view());
  m.time_s = time_s_ ? csv_.OptionalNumber(*time_s_) : std::nullopt;
  m.route.assign(route_ ? TrimBlanks(csv_.field(*route_)) : std::string_view());
  m.line = csv_.line_number();
  m.target_id_column = target_id_ ? csv_.TextColumnOf(*target_id_) : 0;
  return true;
}

std::vector<Measurement> ReadMeasurements(const std::string& path,
                                          MeasurementReaderOptions options) {
  MeasurementReader reader(path, options);
  std::vector<Measurement> rows;
  Measurement m;
  while (reader.Next(m)) rows.push_back(m);
  return rows;
}

}  // namespace eocal::io

namespace eocal::io {

void WriteMeasurements(const std::string& path, const std::vector<Measurement>& rows) {
  AtomicOutputFile out(path);
  out.Write(
      "target_id,time_s,route,lat_deg,lon_deg,height_m,roll_deg,pitch_deg,yaw_deg,"
      "gimbal_azimuth_deg,gimbal_pitch_deg,range_m\n");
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
    row.push_back('\n');
    out.Write(row);
  }
  out.Commit();
}

}  // namespace eocal::io
