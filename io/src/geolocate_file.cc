#include "eocal/io/geolocate_file.h"

#include <numbers>
#include <unordered_map>

#include "eocal/geo/input_error.h"
#include "eocal/io/atomic_file.h"
#include "eocal/io/measurements.h"
#include "eocal/io/number.h"

namespace eocal::io {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

}  // namespace

GeolocateFileSummary GeolocateFile(const std::string& measurements_path,
                                   const std::string& output_path,
                                   const geo::Geolocator& geolocator,
                                   const std::vector<ControlPoint>& control_points) {
  RefuseOutputOverInput(output_path, {measurements_path});
  MeasurementReader reader(measurements_path);
  std::vector<const char*> appended(std::begin(kTargetColumns), std::end(kTargetColumns));
  if (!control_points.empty()) {
    appended.insert(appended.end(), std::begin(kErrorColumns), std::end(kErrorColumns));
  }
  for (const char* column : appended) {
    if (reader.csv().FindColumn(column)) {
      throw InputError(measurements_path + ": already has a '" + std::string(column) +
                       "' column; geolocate appends it, so it must not be an input column");
    }
  }
  // Each control point's ENU frame, built once.
  std::unordered_map<std::string, geo::EnuFrame> frames;
  for (const ControlPoint& p : control_points) frames.emplace(p.id, geo::EnuFrame(p.position));

  AtomicOutputFile out(output_path);
  std::string text = reader.csv().header_text();
  for (const char* column : appended) text.append(",").append(column);
  text.push_back('\n');
  out.Write(text);

  GeolocateFileSummary summary;
  Measurement m;
  while (reader.Next(m)) {
    const Eigen::Vector3d target_in_ecef = geolocator.LocateInEcef(m.sighting);
    const geo::Geodetic target = geo::GeodeticFromEcef(target_in_ecef);
    text.assign(reader.csv().row_text());
    text.push_back(',');
    AppendDouble(target.lat_rad * kDegPerRad, text);
    text.push_back(',');
    AppendDouble(target.lon_rad * kDegPerRad, text);
    text.push_back(',');
    AppendDouble(target.height_m, text);
    if (!control_points.empty()) {
      const auto frame = frames.find(m.target_id);
      if (frame != frames.end()) {
        const Eigen::Vector3d error_enu = frame->second.EnuFromEcef(target_in_ecef);
        for (int i = 0; i < 3; ++i) {
          text.push_back(',');
          AppendDouble(error_enu[i], text);
        }
        ++summary.rows_with_control_point;
      } else {
        text.append(",,,");
        if (!m.target_id.empty() && summary.rows_with_unknown_target++ == 0) {
          summary.first_unknown_target = m.target_id;
        }
      }
    }
    text.push_back('\n');
    out.Write(text);
    ++summary.rows;
  }
  out.Commit();
  return summary;
}

}  // namespace eocal::io
