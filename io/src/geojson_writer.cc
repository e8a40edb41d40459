#include "eocal/io/geojson_writer.h"

#include <cmath>
#include <numbers>

#include "eocal/geo/units.h"

namespace eocal::io {

GeoJsonWriter::GeoJsonWriter(std::string path) : out_(std::move(path)) {
  out_.Write("{\"type\":\"FeatureCollection\",\"features\":[\n");
}

void GeoJsonWriter::AddPoint(const geo::Geodetic& position, const nlohmann::json& properties) {
  const double lon_deg =
      std::remainder(position.lon_rad, 2 * std::numbers::pi) * geo::kDegPerRad;  // [-180, 180]
  const nlohmann::json feature = {
      {"type", "Feature"},
      {"geometry",
       {{"type", "Point"},
        {"coordinates", {lon_deg, position.lat_rad * geo::kDegPerRad, position.height_m}}}},
      {"properties", properties}};
  out_.Write(features_++ ? ",\n" : "");
  out_.Write(feature.dump());
}

void GeoJsonWriter::Commit() {
  out_.Write("\n]}\n");
  out_.Commit();
}

}  // namespace eocal::io
