// Map export: RFC 7946 GeoJSON that QGIS (or any GIS) opens.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "eocal/geo/wgs84.h"
#include "eocal/io/atomic_file.h"

namespace eocal::io {

/// Writes a FeatureCollection of points, one feature at a time: each feature
/// is built and serialised by nlohmann-json and streamed out, so memory does
/// not grow with the number of points. Coordinates are [longitude, latitude,
/// ellipsoidal height] in degrees and metres, WGS-84 (RFC 7946 section 4),
/// longitude in [-180, 180]. The file is written atomically.
class GeoJsonWriter {
 public:
  /// Starts the collection at `path` (InputError if it cannot be created).
  explicit GeoJsonWriter(std::string path);

  /// Adds a Point feature at `position` with `properties` (a JSON object).
  void AddPoint(const geo::Geodetic& position, const nlohmann::json& properties);

  /// Closes the collection and moves the file into place.
  void Commit();

  std::size_t features() const { return features_; }

 private:
  AtomicOutputFile out_;
  std::size_t features_ = 0;
};

}  // namespace eocal::io
