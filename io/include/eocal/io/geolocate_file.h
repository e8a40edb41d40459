// `eocal geolocate`: a measurements file in, the same rows with their
// geo-located targets out.
#pragma once

#include <cstddef>
#include <string>

#include "eocal/geo/geolocator.h"

namespace eocal::io {

/// The columns geolocation appends, in this order.
inline constexpr const char* kTargetColumns[] = {"target_lat_deg", "target_lon_deg",
                                                 "target_height_m"};

struct GeolocateFileSummary {
  std::size_t rows = 0;  ///< data rows read and written
};

/// Streams `measurements_path` through `geolocator` into `output_path`:
/// every input column, in input order and as written, then target_lat_deg,
/// target_lon_deg, target_height_m (shortest exact decimal form). Row order
/// is the input's; comment and blank lines are not copied. Memory is one row
/// and fixed buffers. The output is written atomically; an output path that
/// names the input is refused. Throws InputError for bad input, including an
/// input that already has one of the target columns.
GeolocateFileSummary GeolocateFile(const std::string& measurements_path,
                                   const std::string& output_path,
                                   const geo::Geolocator& geolocator);

}  // namespace eocal::io
