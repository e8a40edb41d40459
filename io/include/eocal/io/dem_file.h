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
/// the raster once, on opening, for its lowest and highest height and each
/// 16-pixel block's highest (which lets a line of sight pass over terrain
/// it cannot meet); then each reader reads pixels in place in GDAL's block
/// cache (16 blocks locked per reader; the cache bounded at 256 MB unless
/// GDAL_CACHEMAX is set): the memory is bounded by the blocks, not by the
/// raster's size. Throws InputError, naming the file, if GDAL cannot read
/// it as a raster, it has no georeferencing or coordinate reference system,
/// or its heights are not in metres.
std::unique_ptr<geo::Terrain> OpenDem(const std::string& path, const DemOptions& options = {});

}  // namespace eocal::io
