// A terrain model read with GDAL (`geolocate --dem`): any raster GDAL
// reads, in any coordinate reference system it knows, its first band the
// terrain's heights in metres (docs/formats.md, "Terrain").
#pragma once

#include <memory>
#include <string>

#include "eocal/geo/terrain.h"

namespace eocal::io {

struct DemOptions {
  /// Added to every height of the raster: the geoid's height above the
  /// ellipsoid where the raster's heights are above mean sea level
  /// (`--dem-geoid-separation-m`); 0: the heights are ellipsoidal.
  double geoid_separation_m = 0;
  /// The raster's height error, 1 sigma (m), for the targets' uncertainty
  /// (`--dem-sigma-m`); 0: taken as exact.
  double height_sigma_m = 0;
};

/// Opens `path` as a terrain. Heights are bilinear between pixel centres;
/// a pixel equal to the band's no-data value (or NaN) is no terrain. Reads
/// the raster once to find its lowest and highest height, then through a
/// cache of 128 x 128 pixel tiles per reader (at most 64 of them, 8 MB):
/// the memory is bounded by the tiles a line of sight passes, not by the
/// raster's size. Throws InputError, naming the file, if GDAL cannot read
/// it as a raster, it has no georeferencing or coordinate reference system,
/// or its heights are not in metres.
std::unique_ptr<geo::Terrain> OpenDem(const std::string& path, const DemOptions& options = {});

}  // namespace eocal::io
