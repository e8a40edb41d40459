#include <cmath>
#include <memory>

#include "eocal/geo/terrain_intersection.h"
#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"
#include "eocal/io/dem_file.h"
#include "fuzz_reader.h"

// The input as a terrain raster (GDAL detects its format: the seeds are
// small GeoTIFFs and ASCII grids near 45 N 10 E): opened, then lines of
// sight marched over it from above and beside it, and heights and normals
// read inside and outside it. An unreadable raster, block or
// georeferencing is an InputError; anything else must not happen.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return eocal::fuzz::FuzzReader(data, size, [&](const std::string& path) {
    const std::unique_ptr<eocal::geo::Terrain> terrain = eocal::io::OpenDem(path);
    const std::unique_ptr<eocal::geo::TerrainReader> reader = terrain->NewReader();
    for (const double lat : {44.999, 45.0, 45.001}) {
      for (const double lon : {9.999, 10.0, 10.001}) {
        const Eigen::Vector2d grid = reader->GridOf(lat, lon);
        (void)reader->HeightAt(grid);
        for (int level = 1; level <= reader->levels(); ++level) {
          const double side = eocal::geo::TerrainLevelSide(level);
          if (std::abs(grid.x()) < 1e9 && std::abs(grid.y()) < 1e9) {
            (void)reader->LevelMax(level, static_cast<std::int64_t>(std::floor(grid.x() / side)),
                                   static_cast<std::int64_t>(std::floor(grid.y() / side)));
          }
        }
        (void)eocal::geo::SurfaceNormalEnu(*reader, lat, lon);
      }
    }
    using eocal::geo::kRadPerDeg;
    const Eigen::Vector3d above = eocal::geo::EcefFromGeodetic({45.0 * kRadPerDeg, 10.0 * kRadPerDeg, 3000});
    const Eigen::Vector3d ground = eocal::geo::EcefFromGeodetic({45.0004 * kRadPerDeg, 10.0006 * kRadPerDeg, 0});
    const Eigen::Vector3d beside = eocal::geo::EcefFromGeodetic({44.99 * kRadPerDeg, 9.99 * kRadPerDeg, 1500});
    eocal::geo::TerrainIntersectionOptions options;
    options.max_distance_m = 20e3;
    for (const auto& [from, to] : {std::pair{above, ground}, std::pair{beside, ground}, std::pair{above, beside}}) {
      (void)eocal::geo::FirstCrossing(*terrain, *reader, from, (to - from).normalized(), options);
    }
  });
}
