// The options that give geolocate and locate a terrain for sightings
// without a range (docs/command_line.md, "Terrain").
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "eocal/geo/terrain.h"

namespace eocal::apps {

struct TerrainOptions {
  std::string dem_path;                   ///< --dem: a raster GDAL reads
  std::optional<double> ground_height_m;  ///< --ground-height-m: one ellipsoidal height
  double geoid_separation_m = 0;          ///< --dem-geoid-separation-m: added to the DEM's heights
  double sigma_m = 0;                     ///< --dem-sigma-m: the terrain's height error, 1 sigma

  bool given() const { return !dem_path.empty() || ground_height_m.has_value(); }
};

/// Adds --dem, --ground-height-m, --dem-geoid-separation-m, --dem-sigma-m.
void AddTerrainOptions(CLI::App* command, TerrainOptions& options);

/// The terrain the options name, or null when they name none. Throws
/// InputError for both at once, or a DEM that cannot be read.
std::unique_ptr<geo::Terrain> OpenTerrain(const TerrainOptions& options);

/// "the DEM F (heights ellipsoidal / + N m of geoid)" or "the ellipsoidal
/// height H m", for the summary.
std::string TerrainDescription(const TerrainOptions& options);

}  // namespace eocal::apps
