#include "eocal/io/dem_file.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "eocal/geo/input_error.h"

namespace eocal::io {
namespace {

constexpr int kTilePixels = 128;  // a tile's side
constexpr std::size_t kTilesPerReader = 64;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetHandle = std::unique_ptr<GDALDataset, DatasetCloser>;

DatasetHandle OpenRaster(const std::string& path) {
  static std::once_flag registered;
  std::call_once(registered, [] { GDALAllRegister(); });
  CPLErrorReset();
  // Quiet: a failure is reported once, as an InputError naming the file.
  CPLPushErrorHandler(CPLQuietErrorHandler);
  GDALDataset* d = GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY);
  CPLPopErrorHandler();
  if (d == nullptr) {
    const std::string why = CPLGetLastErrorMsg();
    throw InputError(path + ": GDAL cannot read it as a raster" + (why.empty() ? "" : ": " + why));
  }
  return DatasetHandle(d);
}

// What every reader of one raster shares (immutable once built).
struct DemDescription {
  std::string path;
  int width = 0, height = 0;
  double pixel_from_crs[6];       // GDAL's inverse geotransform
  OGRSpatialReference crs;        // the raster's
  bool geographic_wgs84 = false;  // lon/lat on WGS-84: no transformation
  bool has_no_data = false;
  double no_data = 0;
  double geoid_separation_m = 0;
};

class DemReader final : public geo::TerrainReader {
 public:
  explicit DemReader(const DemDescription& dem) : dem_(dem), dataset_(OpenRaster(dem.path)) {
    band_ = dataset_->GetRasterBand(1);
    tiles_x_ = (dem.width + kTilePixels - 1) / kTilePixels;
    if (!dem.geographic_wgs84) {
      OGRSpatialReference wgs84;
      wgs84.SetWellKnownGeogCS("WGS84");
      wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      transform_.reset(OGRCreateCoordinateTransformation(&wgs84, &dem.crs));
      if (!transform_) throw InputError(dem.path + ": GDAL cannot transform WGS-84 into the raster's CRS");
    }
  }

  Eigen::Vector2d GridOf(double lat_deg, double lon_deg) override {
    double x = lon_deg, y = lat_deg;
    if (transform_ && !transform_->Transform(1, &x, &y)) return {kNaN, kNaN};
    const double* g = dem_.pixel_from_crs;
    // GDAL's pixel coordinates count from the raster's corner; the grid's
    // from the first pixel's centre.
    return {g[0] + g[1] * x + g[2] * y - 0.5, g[3] + g[4] * x + g[5] * y - 0.5};
  }

  double HeightAt(const Eigen::Vector2d& grid) override {
    const double gx = grid.x(), gy = grid.y();
    if (!(gx >= 0 && gy >= 0 && gx <= dem_.width - 1 && gy <= dem_.height - 1)) return kNaN;
    const int x0 = std::min(static_cast<int>(gx), dem_.width - 2 < 0 ? 0 : dem_.width - 2);
    const int y0 = std::min(static_cast<int>(gy), dem_.height - 2 < 0 ? 0 : dem_.height - 2);
    const int x1 = std::min(x0 + 1, dem_.width - 1), y1 = std::min(y0 + 1, dem_.height - 1);
    const double fx = gx - x0, fy = gy - y0;
    const double h00 = Pixel(x0, y0), h10 = Pixel(x1, y0), h01 = Pixel(x0, y1), h11 = Pixel(x1, y1);
    const double h = (1 - fy) * ((1 - fx) * h00 + fx * h10) + fy * ((1 - fx) * h01 + fx * h11);
    return h + dem_.geoid_separation_m;  // NaN when any of the four is no-data
  }

 private:
  struct Tile {
    long key = -1;
    std::uint64_t used = 0;
    std::vector<double> heights;  // kTilePixels^2, row by row; NaN for no-data
  };

  double Pixel(int x, int y) {
    const long key = static_cast<long>(y / kTilePixels) * tiles_x_ + x / kTilePixels;
    const Tile& tile = last_ != nullptr && last_->key == key ? *last_ : Load(key);
    return tile.heights[static_cast<std::size_t>(y % kTilePixels) * kTilePixels + x % kTilePixels];
  }

  const Tile& Load(long key) {
    ++clock_;
    if (const auto found = slot_of_.find(key); found != slot_of_.end()) {
      last_ = &tiles_[found->second];
      last_->used = clock_;
      return *last_;
    }
    std::size_t slot = tiles_.size();
    if (tiles_.size() < kTilesPerReader) {
      tiles_.emplace_back();
    } else {  // the least recently used one goes
      slot = static_cast<std::size_t>(
          std::min_element(tiles_.begin(), tiles_.end(), [](const Tile& a, const Tile& b) { return a.used < b.used; }) -
          tiles_.begin());
      slot_of_.erase(tiles_[slot].key);
    }
    last_ = nullptr;  // tiles_ may have moved
    Tile& tile = tiles_[slot];
    tile.key = key;
    tile.used = clock_;
    tile.heights.assign(static_cast<std::size_t>(kTilePixels) * kTilePixels, kNaN);
    const int x = static_cast<int>(key % tiles_x_) * kTilePixels, y = static_cast<int>(key / tiles_x_) * kTilePixels;
    const int w = std::min(kTilePixels, dem_.width - x), h = std::min(kTilePixels, dem_.height - y);
    // Read through GDAL's block cache, into the tile's rows (stride kTilePixels).
    if (band_->RasterIO(GF_Read, x, y, w, h, tile.heights.data(), w, h, GDT_Float64, sizeof(double),
                        sizeof(double) * kTilePixels, nullptr) != CE_None) {
      throw InputError(dem_.path + ": GDAL failed to read pixels " + std::to_string(x) + "," + std::to_string(y) +
                       ": " + CPLGetLastErrorMsg());
    }
    if (dem_.has_no_data) {
      for (double& v : tile.heights) {
        if (v == dem_.no_data) v = kNaN;
      }
    }
    slot_of_[key] = slot;
    last_ = &tile;
    return tile;
  }

  const DemDescription& dem_;
  DatasetHandle dataset_;
  GDALRasterBand* band_ = nullptr;
  std::unique_ptr<OGRCoordinateTransformation> transform_;
  long tiles_x_ = 0;
  std::vector<Tile> tiles_;
  std::unordered_map<long, std::size_t> slot_of_;
  Tile* last_ = nullptr;
  std::uint64_t clock_ = 0;
};

class Dem final : public geo::Terrain {
 public:
  Dem(const std::string& path, const DemOptions& options) : height_sigma_m_(options.height_sigma_m) {
    DatasetHandle dataset = OpenRaster(path);
    dem_.path = path;
    dem_.geoid_separation_m = options.geoid_separation_m;
    dem_.width = dataset->GetRasterXSize();
    dem_.height = dataset->GetRasterYSize();
    if (dataset->GetRasterCount() < 1 || dem_.width < 1 || dem_.height < 1) {
      throw InputError(path + ": the raster has no band of heights");
    }
    double crs_from_pixel[6];
    if (dataset->GetGeoTransform(crs_from_pixel) != CE_None ||
        !GDALInvGeoTransform(crs_from_pixel, dem_.pixel_from_crs)) {
      throw InputError(path + ": the raster has no georeferencing (no geotransform): GDAL cannot say where it is");
    }
    const OGRSpatialReference* crs = dataset->GetSpatialRef();
    if (crs == nullptr || crs->IsEmpty()) {
      throw InputError(path + ": the raster has no coordinate reference system");
    }
    dem_.crs = *crs;
    dem_.crs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    OGRSpatialReference wgs84;
    wgs84.SetWellKnownGeogCS("WGS84");
    dem_.geographic_wgs84 = dem_.crs.IsGeographic() && dem_.crs.IsSameGeogCS(&wgs84) &&
                            std::abs(dem_.crs.GetAngularUnits() - M_PI / 180) < 1e-15;
    GDALRasterBand* band = dataset->GetRasterBand(1);
    const std::string unit = band->GetUnitType();
    if (!unit.empty() && unit != "m" && unit != "metre" && unit != "meter" && unit != "metres" && unit != "meters") {
      throw InputError(path + ": its heights are in '" + unit + "'; eocal reads heights in metres");
    }
    int has_no_data = 0;
    dem_.no_data = band->GetNoDataValue(&has_no_data);
    dem_.has_no_data = has_no_data != 0;
    // The exact extremes (not GDAL's approximate ones, which could put the
    // march's start below a peak).
    double extremes[2];
    CPLPushErrorHandler(CPLQuietErrorHandler);
    const CPLErr status = band->ComputeRasterMinMax(FALSE, extremes);
    CPLPopErrorHandler();
    if (status != CE_None) throw InputError(path + ": the raster has no height that is not no-data");
    min_height_m_ = extremes[0] + options.geoid_separation_m;
    max_height_m_ = extremes[1] + options.geoid_separation_m;
    cell_size_m_ = CellSize(crs_from_pixel);
  }

  std::unique_ptr<geo::TerrainReader> NewReader() const override { return std::make_unique<DemReader>(dem_); }
  double min_height_m() const override { return min_height_m_; }
  double max_height_m() const override { return max_height_m_; }
  double cell_size_m() const override { return cell_size_m_; }
  double height_sigma_m() const override { return height_sigma_m_; }

 private:
  // The ground distance of a pixel's smaller side, at the raster's
  // highest latitude for a geographic one (meridians converge).
  double CellSize(const double* crs_from_pixel) const {
    const double dx = std::hypot(crs_from_pixel[1], crs_from_pixel[4]);
    const double dy = std::hypot(crs_from_pixel[2], crs_from_pixel[5]);
    if (!dem_.crs.IsGeographic()) {
      const double metres = dem_.crs.GetLinearUnits();
      return std::min(dx, dy) * metres;
    }
    const double degree = 6378137.0 * M_PI / 180 * dem_.crs.GetAngularUnits() / (M_PI / 180);
    double max_abs_lat = 0;
    for (const double row : {0.0, static_cast<double>(dem_.height)}) {
      for (const double col : {0.0, static_cast<double>(dem_.width)}) {
        max_abs_lat = std::max(max_abs_lat, std::abs(crs_from_pixel[3] + crs_from_pixel[4] * col + crs_from_pixel[5] * row));
      }
    }
    // 0.99: the ellipsoid's meridian degree is at least 0.993 of the equator's.
    return std::min(dx * std::cos(std::min(max_abs_lat, 89.9) * M_PI / 180), dy) * degree * 0.99;
  }

  DemDescription dem_;
  double min_height_m_ = 0, max_height_m_ = 0, cell_size_m_ = 0, height_sigma_m_ = 0;
};

}  // namespace

std::unique_ptr<geo::Terrain> OpenDem(const std::string& path, const DemOptions& options) {
  return std::make_unique<Dem>(path, options);
}

}  // namespace eocal::io
