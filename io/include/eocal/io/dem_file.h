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
/// a pixel equal to the band's no-data value (or NaN) is no terrain.
/// Opening reads no pixel: the highest heights that let a line of sight
/// pass over terrain it cannot meet (of squares of 4, 16, 64 and 256
/// pixels, geo/terrain.h) are computed a 256-pixel chunk at a time where
/// lines of sight first pass, and shared by every reader. The readers read one dataset
/// (one copy of each block in GDAL's block cache, bounded at 256 MB unless
/// GDAL_CACHEMAX is set; 16 blocks locked per reader, read in place): the
/// memory is bounded by the blocks, not by the raster's size. Throws
/// InputError, naming the file, if GDAL cannot read it as a raster, it has
/// no georeferencing or coordinate reference system, its heights are not
/// in metres, or it has more than 2^36 pixels.
std::unique_ptr<geo::Terrain> OpenDem(const std::string& path, const DemOptions& options = {});

}  // namespace eocal::io
