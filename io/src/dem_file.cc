#include "eocal/io/dem_file.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <limits>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "eocal/geo/input_error.h"

namespace eocal::io {
namespace {

// The blocks whose highest heights let a line of sight pass over terrain
// it cannot meet (MaxHeightAround): each block's maximum taken with its
// eight neighbours', so that every point within kReachPixels of a block
// (and the four pixels its bilinear height uses) is covered.
constexpr int kBlockPixels = 16;
constexpr double kReachPixels = kBlockPixels - 2;
constexpr GIntBig kBlockCacheBytes = 256 << 20;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetHandle = std::unique_ptr<GDALDataset, DatasetCloser>;

DatasetHandle OpenRaster(const std::string& path) {
  static std::once_flag registered;
  std::call_once(registered, [] {
    GDALAllRegister();
    // GDAL's block cache holds the decompressed blocks every reader shares:
    // bounded at 256 MB (a 10,000 x 10,000 float raster is 400 MB) unless
    // the user set GDAL_CACHEMAX.
    if (CPLGetConfigOption("GDAL_CACHEMAX", nullptr) == nullptr) GDALSetCacheMax64(kBlockCacheBytes);
  });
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
  // The highest height (m, as stored) of each kBlockPixels square block
  // and its eight neighbours, row by row; -inf where all is no-data.
  int blocks_x = 0, blocks_y = 0;
  std::vector<float> block_max;
};

// A pixel of GDAL's native type, as a double.
using PixelReader = double (*)(const void* data, std::size_t index);
template <typename T>
double ReadPixel(const void* data, std::size_t index) {
  return static_cast<double>(static_cast<const T*>(data)[index]);
}
PixelReader PixelReaderFor(GDALDataType type) {
  switch (type) {
    case GDT_Byte: return &ReadPixel<std::uint8_t>;
    case GDT_UInt16: return &ReadPixel<std::uint16_t>;
    case GDT_Int16: return &ReadPixel<std::int16_t>;
    case GDT_UInt32: return &ReadPixel<std::uint32_t>;
    case GDT_Int32: return &ReadPixel<std::int32_t>;
    case GDT_Float32: return &ReadPixel<float>;
    case GDT_Float64: return &ReadPixel<double>;
    default: return nullptr;
  }
}

class DemReader final : public geo::TerrainReader {
 public:
  explicit DemReader(const DemDescription& dem) : dem_(dem), dataset_(OpenRaster(dem.path)) {
    band_ = dataset_->GetRasterBand(1);
    band_->GetBlockSize(&block_width_, &block_height_);
    read_ = PixelReaderFor(band_->GetRasterDataType());
    if (!dem.geographic_wgs84) {
      OGRSpatialReference wgs84;
      wgs84.SetWellKnownGeogCS("WGS84");
      wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      transform_.reset(OGRCreateCoordinateTransformation(&wgs84, &dem.crs));
      if (!transform_) throw InputError(dem.path + ": GDAL cannot transform WGS-84 into the raster's CRS");
    }
  }
  ~DemReader() override {
    for (Cached& c : cached_) {
      if (c.block != nullptr) c.block->DropLock();
    }
  }
  DemReader(const DemReader&) = delete;
  DemReader& operator=(const DemReader&) = delete;

  Eigen::Vector2d GridOf(double lat_deg, double lon_deg) override {
    double x = lon_deg, y = lat_deg;
    if (transform_ && !transform_->Transform(1, &x, &y)) return {kNaN, kNaN};
    const double* g = dem_.pixel_from_crs;
    // GDAL's pixel coordinates count from the raster's corner; the grid's
    // from the first pixel's centre.
    return {g[0] + g[1] * x + g[2] * y - 0.5, g[3] + g[4] * x + g[5] * y - 0.5};
  }

  double MaxHeightAround(const Eigen::Vector2d& grid) override {
    const double gx = std::floor(grid.x() / kBlockPixels), gy = std::floor(grid.y() / kBlockPixels);
    if (!(gx >= -1 && gy >= -1 && gx <= dem_.blocks_x && gy <= dem_.blocks_y)) {
      return -std::numeric_limits<double>::infinity();  // more than a block off the grid: no terrain near
    }
    const int bx = std::clamp(static_cast<int>(gx), 0, dem_.blocks_x - 1), by = std::clamp(static_cast<int>(gy), 0, dem_.blocks_y - 1);
    return dem_.block_max[static_cast<std::size_t>(by) * dem_.blocks_x + bx] + dem_.geoid_separation_m;
  }
  double block_pixels() const override { return kReachPixels; }

  double HeightAt(const Eigen::Vector2d& grid) override {
    const double gx = grid.x(), gy = grid.y();
    if (!(gx >= 0 && gy >= 0 && gx <= dem_.width - 1 && gy <= dem_.height - 1)) return kNaN;
    const int x0 = std::min(static_cast<int>(gx), std::max(dem_.width - 2, 0));
    const int y0 = std::min(static_cast<int>(gy), std::max(dem_.height - 2, 0));
    const int x1 = std::min(x0 + 1, dem_.width - 1), y1 = std::min(y0 + 1, dem_.height - 1);
    const double fx = gx - x0, fy = gy - y0;
    const double h00 = Pixel(x0, y0), h10 = Pixel(x1, y0), h01 = Pixel(x0, y1), h11 = Pixel(x1, y1);
    const double h = (1 - fy) * ((1 - fx) * h00 + fx * h10) + fy * ((1 - fx) * h01 + fx * h11);
    return h + dem_.geoid_separation_m;  // NaN when any of the four is no-data
  }

 private:
  // A block of GDAL's own cache, locked while this reader holds it.
  struct Cached {
    int bx = -1, by = -1;
    GDALRasterBlock* block = nullptr;
    const void* data = nullptr;
    std::uint64_t used = 0;
  };

  double Pixel(int x, int y) {
    const int bx = x / block_width_, by = y / block_height_;
    const Cached* c = last_;
    if (c == nullptr || c->bx != bx || c->by != by) c = &Find(bx, by);
    const std::size_t index = static_cast<std::size_t>(y - by * block_height_) * static_cast<std::size_t>(block_width_) +
                              static_cast<std::size_t>(x - bx * block_width_);
    const double v = read_ != nullptr ? read_(c->data, index) : kNaN;
    return dem_.has_no_data && v == dem_.no_data ? kNaN : v;
  }

  // The block (bx, by), from this reader's few, else locked in GDAL's
  // block cache (read and decompressed there the first time any reader
  // asks), the least recently used of this reader's released.
  const Cached& Find(int bx, int by) {
    ++clock_;
    Cached* oldest = &cached_[0];
    for (Cached& c : cached_) {
      if (c.bx == bx && c.by == by) {
        c.used = clock_;
        return *(last_ = &c);
      }
      if (c.used < oldest->used) oldest = &c;
    }
    if (oldest->block != nullptr) oldest->block->DropLock();
    *oldest = Cached{};
    GDALRasterBlock* block = band_->GetLockedBlockRef(bx, by);
    if (block == nullptr) {
      throw InputError(dem_.path + ": GDAL failed to read its block " + std::to_string(bx) + "," + std::to_string(by) +
                       ": " + CPLGetLastErrorMsg());
    }
    *oldest = Cached{bx, by, block, block->GetDataRef(), clock_};
    return *(last_ = oldest);
  }

  const DemDescription& dem_;
  DatasetHandle dataset_;
  GDALRasterBand* band_ = nullptr;
  int block_width_ = 1, block_height_ = 1;
  PixelReader read_ = nullptr;
  std::unique_ptr<OGRCoordinateTransformation> transform_;
  std::array<Cached, 16> cached_;
  const Cached* last_ = nullptr;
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
    if (PixelReaderFor(band->GetRasterDataType()) == nullptr) {
      throw InputError(path + ": its heights are of type " + GDALGetDataTypeName(band->GetRasterDataType()) +
                       "; eocal reads integer or floating-point heights (Byte, Int16, UInt16, Int32, UInt32, Float32, Float64)");
    }
    const std::string unit = band->GetUnitType();
    if (!unit.empty() && unit != "m" && unit != "metre" && unit != "meter" && unit != "metres" && unit != "meters") {
      throw InputError(path + ": its heights are in '" + unit + "'; eocal reads heights in metres");
    }
    int has_no_data = 0;
    dem_.no_data = band->GetNoDataValue(&has_no_data);
    dem_.has_no_data = has_no_data != 0;
    // The exact extremes (not GDAL's approximate ones, which could put the
    // march's start below a peak) and the blocks' maxima, in one pass.
    ReadBlockMaxima(*band);
    min_height_m_ += options.geoid_separation_m;
    max_height_m_ += options.geoid_separation_m;
    cell_size_m_ = CellSize(crs_from_pixel);
  }

  std::unique_ptr<geo::TerrainReader> NewReader() const override { return std::make_unique<DemReader>(dem_); }
  double min_height_m() const override { return min_height_m_; }
  double max_height_m() const override { return max_height_m_; }
  double cell_size_m() const override { return cell_size_m_; }
  double height_sigma_m() const override { return height_sigma_m_; }

 private:
  void ReadBlockMaxima(GDALRasterBand& band) {
    dem_.blocks_x = (dem_.width + kBlockPixels - 1) / kBlockPixels;
    dem_.blocks_y = (dem_.height + kBlockPixels - 1) / kBlockPixels;
    const float lowest = -std::numeric_limits<float>::infinity();
    std::vector<float> own(static_cast<std::size_t>(dem_.blocks_x) * dem_.blocks_y, lowest);
    std::vector<double> rows(static_cast<std::size_t>(dem_.width) * kBlockPixels);
    double min = std::numeric_limits<double>::infinity(), max = -min;
    for (int by = 0; by < dem_.blocks_y; ++by) {
      const int y0 = by * kBlockPixels, h = std::min(kBlockPixels, dem_.height - y0);
      if (band.RasterIO(GF_Read, 0, y0, dem_.width, h, rows.data(), dem_.width, h, GDT_Float64, 0, 0, nullptr) != CE_None) {
        throw InputError(dem_.path + ": GDAL failed to read rows " + std::to_string(y0) + "-" + std::to_string(y0 + h - 1) +
                         ": " + CPLGetLastErrorMsg());
      }
      for (int r = 0; r < h; ++r) {
        for (int x = 0; x < dem_.width; ++x) {
          const double v = rows[static_cast<std::size_t>(r) * dem_.width + x];
          if (std::isnan(v) || (dem_.has_no_data && v == dem_.no_data)) continue;
          min = std::min(min, v);
          max = std::max(max, v);
          float& m = own[static_cast<std::size_t>(by) * dem_.blocks_x + x / kBlockPixels];
          m = std::max(m, std::nextafter(static_cast<float>(v), INFINITY));  // rounded up: never below v
        }
      }
    }
    if (!(min <= max)) throw InputError(dem_.path + ": the raster has no height that is not no-data");
    min_height_m_ = min;
    max_height_m_ = max;
    dem_.block_max.assign(own.size(), lowest);
    for (int by = 0; by < dem_.blocks_y; ++by) {
      for (int bx = 0; bx < dem_.blocks_x; ++bx) {
        float m = lowest;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = bx + dx, y = by + dy;
            if (x >= 0 && y >= 0 && x < dem_.blocks_x && y < dem_.blocks_y) {
              m = std::max(m, own[static_cast<std::size_t>(y) * dem_.blocks_x + x]);
            }
          }
        }
        dem_.block_max[static_cast<std::size_t>(by) * dem_.blocks_x + bx] = m;
      }
    }
  }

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
