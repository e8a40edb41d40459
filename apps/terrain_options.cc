#include "terrain_options.h"

#include "eocal/geo/input_error.h"
#include "eocal/io/dem_file.h"
#include "eocal/io/number.h"

namespace eocal::apps {

void AddTerrainOptions(CLI::App* command, TerrainOptions& options) {
  command->add_option("--dem", options.dem_path,
                      "terrain model for the sightings without a range (an empty range_m): any raster GDAL "
                      "reads, in any CRS it knows, band 1 the heights in metres, ellipsoidal unless "
                      "--dem-geoid-separation-m; a line of sight's target is where it first meets it "
                      "(docs/formats.md, Terrain)");
  command->add_option("--ground-height-m", options.ground_height_m,
                      "instead of --dem: flat ground at this ellipsoidal height (m) for the sightings without "
                      "a range");
  command->add_option("--dem-geoid-separation-m", options.geoid_separation_m,
                      "the geoid's height above the ellipsoid (m), added to every height of a --dem whose "
                      "heights are above mean sea level (default 0: ellipsoidal heights)");
  command->add_option("--dem-sigma-m", options.sigma_m,
                      "the terrain's height error, 1 sigma (m), which --uncertainty adds to a target placed on "
                      "it (default 0: the terrain taken as exact)")
      ->check(CLI::NonNegativeNumber);
}

std::unique_ptr<geo::Terrain> OpenTerrain(const TerrainOptions& options) {
  if (!options.dem_path.empty() && options.ground_height_m) {
    throw InputError("--dem and --ground-height-m are two terrains: give one");
  }
  if (!options.given() && (options.geoid_separation_m != 0 || options.sigma_m != 0)) {
    throw InputError("--dem-geoid-separation-m and --dem-sigma-m describe a terrain: give --dem or --ground-height-m");
  }
  if (options.ground_height_m) {
    if (options.geoid_separation_m != 0) {
      throw InputError("--dem-geoid-separation-m applies to a --dem; --ground-height-m is ellipsoidal already");
    }
    return std::make_unique<geo::FlatTerrain>(*options.ground_height_m, options.sigma_m);
  }
  if (options.dem_path.empty()) return nullptr;
  return io::OpenDem(options.dem_path, {options.geoid_separation_m, options.sigma_m});
}

std::string TerrainDescription(const TerrainOptions& options) {
  if (options.ground_height_m) {
    return "flat ground at ellipsoidal height " + io::FormatDouble(*options.ground_height_m) + " m";
  }
  return "the DEM " + options.dem_path +
         (options.geoid_separation_m != 0
              ? " (heights above mean sea level + " + io::FormatDouble(options.geoid_separation_m) + " m of geoid)"
              : std::string(" (ellipsoidal heights)"));
}

}  // namespace eocal::apps
