#include "eocal/io/dem_writer.h"

#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>

#include "eocal/geo/input_error.h"
#include "eocal/io/atomic_file.h"

namespace eocal::io {

void WriteGeoTiff(const std::string& path, const DemGrid& grid) {
  if (grid.width < 1 || grid.height < 1 ||
      grid.heights.size() != static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height)) {
    throw InputError(path + ": a terrain grid of " + std::to_string(grid.width) + " x " + std::to_string(grid.height) +
                     " needs as many heights, not " + std::to_string(grid.heights.size()));
  }
  static std::once_flag registered;
  std::call_once(registered, [] { GDALAllRegister(); });
  OGRSpatialReference crs;
  if (crs.SetFromUserInput(grid.crs.c_str()) != OGRERR_NONE) {
    throw InputError(path + ": GDAL does not know the coordinate reference system '" + grid.crs + "'");
  }
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (driver == nullptr) throw std::runtime_error("GDAL has no GTiff driver");
  // A name of its own in GDAL's memory file system: two threads may write at once.
  static std::atomic<unsigned> counter{0};
  const std::string memory_path = "/vsimem/eocal_dem_" + std::to_string(counter++) + ".tif";
  const char* creation_options[] = {"TILED=YES", "BLOCKXSIZE=256", "BLOCKYSIZE=256", "COMPRESS=DEFLATE", nullptr};
  {
    std::unique_ptr<GDALDataset, void (*)(GDALDataset*)> dataset(
        driver->Create(memory_path.c_str(), grid.width, grid.height, 1, GDT_Float64,
                       const_cast<char**>(creation_options)),
        [](GDALDataset* d) { GDALClose(d); });
    if (!dataset) throw std::runtime_error(path + ": GDAL could not create the GeoTIFF: " + CPLGetLastErrorMsg());
    double transform[6];
    for (int k = 0; k < 6; ++k) transform[k] = grid.crs_from_pixel[static_cast<std::size_t>(k)];
    dataset->SetGeoTransform(transform);
    dataset->SetSpatialRef(&crs);
    GDALRasterBand* band = dataset->GetRasterBand(1);
    band->SetUnitType("m");
    std::vector<double> heights = grid.heights;
    bool any_missing = false;
    for (double& h : heights) {
      if (!std::isfinite(h)) {
        h = kDemNoData;
        any_missing = true;
      }
    }
    if (any_missing) band->SetNoDataValue(kDemNoData);
    if (band->RasterIO(GF_Write, 0, 0, grid.width, grid.height, heights.data(), grid.width, grid.height, GDT_Float64,
                       0, 0, nullptr) != CE_None) {
      throw std::runtime_error(path + ": GDAL could not write the heights: " + CPLGetLastErrorMsg());
    }
  }  // closed: the file is complete in memory
  vsi_l_offset size = 0;
  GByte* bytes = VSIGetMemFileBuffer(memory_path.c_str(), &size, FALSE);
  if (bytes == nullptr) throw std::runtime_error(path + ": GDAL wrote no GeoTIFF");
  try {
    AtomicOutputFile out(path);
    out.Write(std::string_view(reinterpret_cast<const char*>(bytes), static_cast<std::size_t>(size)));
    out.Commit();
  } catch (...) {
    VSIUnlink(memory_path.c_str());
    throw;
  }
  VSIUnlink(memory_path.c_str());
}

}  // namespace eocal::io
