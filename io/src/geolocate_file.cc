#include "eocal/io/geolocate_file.h"

#include <numbers>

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
                                   const geo::Geolocator& geolocator) {
  RefuseOutputOverInput(output_path, {measurements_path});
  MeasurementReader reader(measurements_path);
  for (const char* column : kTargetColumns) {
    if (reader.csv().FindColumn(column)) {
      throw InputError(measurements_path + ": already has a '" + std::string(column) +
                       "' column; geolocate appends it, so it must not be an input column");
    }
  }
  AtomicOutputFile out(output_path);
  std::string text = reader.csv().header_text();
  for (const char* column : kTargetColumns) text.append(",").append(column);
  text.push_back('\n');
  out.Write(text);

  GeolocateFileSummary summary;
  Measurement m;
  while (reader.Next(m)) {
    const geo::Geodetic target = geolocator.Locate(m.sighting);
    text.assign(reader.csv().row_text());
    text.push_back(',');
    AppendDouble(target.lat_rad * kDegPerRad, text);
    text.push_back(',');
    AppendDouble(target.lon_rad * kDegPerRad, text);
    text.push_back(',');
    AppendDouble(target.height_m, text);
    text.push_back('\n');
    out.Write(text);
    ++summary.rows;
  }
  out.Commit();
  return summary;
}

}  // namespace eocal::io
