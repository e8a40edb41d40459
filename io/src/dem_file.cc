#include "eocal/io/dem_file.h"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <cmath>
#include <limits>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "eocal/geo/input_error.h"
#include "eocal/io/number.h"

namespace eocal::io {
namespace {

// The highest heights of the grid's squares of levels 1 to 4 (4, 16, 64
// and 256 cells on a side, geo/terrain.h), which let a line of sight pass
// over terrain it cannot meet. They are computed a chunk (a level-4
// square) at a time, the first time a line of sight passes over it:
// opening a DEM reads none of its pixels, and a flight over a corner of a
// large one reads that corner.
constexpr int kChunkPixels = 256;
// The largest raster read: 2^36 pixels (262,144 x 262,144), whose table
// of chunks is then at most a million pointers.
constexpr double kMaxPixels = 68719476736.0;
constexpr double kMinCellM = 0.01;
// The largest block GDAL may read for a pixel (each reader locks 16).
constexpr double kMaxBlockBytes = 64.0 * (1 << 20);
constexpr GIntBig kBlockCacheBytes = 256 << 20;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct DatasetCloser {
  void operator()(GDALDataset* d) const { GDALClose(d); }
};
using DatasetHandle = std::unique_ptr<GDALDataset, DatasetCloser>;

// GDAL's messages held back while it reads: a failure is reported once, as
// an InputError naming the file and what GDAL said (CPLGetLastErrorMsg).
struct QuietGdalErrors {
  QuietGdalErrors() {
    CPLErrorReset();
    CPLPushErrorHandler(CPLQuietErrorHandler);
  }
  ~QuietGdalErrors() { CPLPopErrorHandler(); }
  QuietGdalErrors(const QuietGdalErrors&) = delete;
  QuietGdalErrors& operator=(const QuietGdalErrors&) = delete;
};

DatasetHandle OpenRaster(const std::string& path) {
  static std::once_flag registered;
  std::call_once(registered, [] {
    GDALAllRegister();
    // GDAL's block cache holds the decompressed blocks every reader shares:
    // bounded at 256 MB (a 10,000 x 10,000 float raster is 400 MB) unless
    // the user set GDAL_CACHEMAX.
    if (CPLGetConfigOption("GDAL_CACHEMAX", nullptr) == nullptr) GDALSetCacheMax64(kBlockCacheBytes);
  });
  GDALDataset* d;
  {
    const QuietGdalErrors quiet;
    d = GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY);
  }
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

// The one open dataset every reader of a raster reads through, so that
// GDAL's block cache holds one copy of each block (a dataset per reader
// held one per reader, and two readers' copies of a large raster's working
// set no longer fitted the cache). GDAL's datasets are not thread-safe:
// every call into the band is made under the mutex; a block once locked is
// read without it (it stays in the cache while locked).
struct SharedRaster {
  explicit SharedRaster(DatasetHandle opened) : dataset(std::move(opened)), band(dataset->GetRasterBand(1)) {}
  DatasetHandle dataset;
  GDALRasterBand* band;
  std::mutex mutex;
};

// One chunk's highest heights (m, as stored, rounded up to a float): of
// its squares at levels 1 to 3, row by row, and its own; -infinity where
// all is no-data. A square's covers the pixels on its far edges too (the
// first column and row of the next square's), on which the bilinear
// heights inside it also depend.
struct Chunk {
  std::array<float, 64 * 64> level1;
  std::array<float, 16 * 16> level2;
  std::array<float, 4 * 4> level3;
  float level4;
};

// The chunks of one raster, each computed by the first reader that needs
// it and shared by all (a chunk two readers compute at once is computed
// twice and kept once).
class ChunkTable {
 public:
  ChunkTable(int width, int height)
      : chunks_x_((width + kChunkPixels - 1) / kChunkPixels),
        chunks_y_((height + kChunkPixels - 1) / kChunkPixels),
        table_(static_cast<std::size_t>(chunks_x_) * static_cast<std::size_t>(chunks_y_)) {}
  int chunks_x() const { return chunks_x_; }
  int chunks_y() const { return chunks_y_; }

  // The chunk (cx, cy) if computed, else nullptr.
  const Chunk* Find(int cx, int cy) const {
    return table_[Index(cx, cy)].load(std::memory_order_acquire);
  }
  const Chunk& Keep(int cx, int cy, std::unique_ptr<Chunk> chunk) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::atomic<const Chunk*>& slot = table_[Index(cx, cy)];
    if (const Chunk* kept = slot.load(std::memory_order_relaxed)) return *kept;
    slot.store(chunk.get(), std::memory_order_release);
    owned_.push_back(std::move(chunk));
    return *owned_.back();
  }

 private:
  std::size_t Index(int cx, int cy) const {
    return static_cast<std::size_t>(cy) * static_cast<std::size_t>(chunks_x_) + static_cast<std::size_t>(cx);
  }
  int chunks_x_, chunks_y_;
  std::vector<std::atomic<const Chunk*>> table_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Chunk>> owned_;
};

// The float at or above v.
float RoundedUp(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

class DemReader final : public geo::TerrainReader {
 public:
  DemReader(const DemDescription& dem, ChunkTable& chunks, SharedRaster& raster)
      : dem_(dem), chunks_(chunks), raster_(raster) {
    raster_.band->GetBlockSize(&block_width_, &block_height_);
    read_ = PixelReaderFor(raster_.band->GetRasterDataType());
    height_at_ = HeightAtFor(raster_.band->GetRasterDataType());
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

  int levels() const override { return geo::kMaxTerrainLevel; }

  double LevelMax(int level, std::int64_t i, std::int64_t j) override {
    const std::int64_t per_chunk = kChunkPixels / geo::TerrainLevelSide(level);
    const std::int64_t cx = FloorDiv(i, per_chunk), cy = FloorDiv(j, per_chunk);
    if (cx < 0 || cy < 0 || cx >= chunks_.chunks_x() || cy >= chunks_.chunks_y()) {
      return -std::numeric_limits<double>::infinity();
    }
    const Chunk& chunk = ChunkAt(static_cast<int>(cx), static_cast<int>(cy));
    const auto k = static_cast<std::size_t>((j - cy * per_chunk) * per_chunk + (i - cx * per_chunk));
    const float m = level == 1 ? chunk.level1[k] : level == 2 ? chunk.level2[k] : level == 3 ? chunk.level3[k] : chunk.level4;
    return m + dem_.geoid_separation_m;
  }

  bool LeavesTheGrid(const Eigen::Vector2d& from, const Eigen::Vector2d& to) override {
    const double right = dem_.width - 1 + kChunkPixels, bottom = dem_.height - 1 + kChunkPixels;
    return (from.x() < -kChunkPixels && to.x() < from.x()) || (from.x() > right && to.x() > from.x()) ||
           (from.y() < -kChunkPixels && to.y() < from.y()) || (from.y() > bottom && to.y() > from.y());
  }

  double HeightAt(const Eigen::Vector2d& grid) override { return (this->*height_at_)(grid); }

 private:
  // A block of GDAL's own cache, locked while this reader holds it.
  struct Cached {
    int bx = -1, by = -1;
    GDALRasterBlock* block = nullptr;
    const void* data = nullptr;
    std::uint64_t used = 0;
  };

  static std::int64_t FloorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

  // HeightAt for pixels of type T: the four pixels around the point read
  // from one block where they share it (all but a block's last row and
  // column), through its own copies of GDAL's blocks otherwise.
  template <typename T>
  double HeightAtOf(const Eigen::Vector2d& grid) {
    const double gx = grid.x(), gy = grid.y();
    if (!(gx >= 0 && gy >= 0 && gx <= dem_.width - 1 && gy <= dem_.height - 1)) return kNaN;
    const int x0 = std::min(static_cast<int>(gx), std::max(dem_.width - 2, 0));
    const int y0 = std::min(static_cast<int>(gy), std::max(dem_.height - 2, 0));
    const int x1 = std::min(x0 + 1, dem_.width - 1), y1 = std::min(y0 + 1, dem_.height - 1);
    const double fx = gx - x0, fy = gy - y0;
    double h00, h10, h01, h11;
    const int bx = x0 / block_width_, by = y0 / block_height_;
    const int col = x0 - bx * block_width_, row = y0 - by * block_height_;
    if (col + 1 < block_width_ && row + 1 < block_height_) {
      const T* data = static_cast<const T*>(BlockData(bx, by)) +
                      static_cast<std::size_t>(row) * static_cast<std::size_t>(block_width_) + static_cast<std::size_t>(col);
      const std::size_t dx = static_cast<std::size_t>(x1 - x0), dy = static_cast<std::size_t>(y1 - y0) * block_width_;
      h00 = Valid(static_cast<double>(data[0]));
      h10 = Valid(static_cast<double>(data[dx]));
      h01 = Valid(static_cast<double>(data[dy]));
      h11 = Valid(static_cast<double>(data[dy + dx]));
    } else {
      h00 = Pixel(x0, y0), h10 = Pixel(x1, y0), h01 = Pixel(x0, y1), h11 = Pixel(x1, y1);
    }
    const double h = (1 - fy) * ((1 - fx) * h00 + fx * h10) + fy * ((1 - fx) * h01 + fx * h11);
    return h + dem_.geoid_separation_m;  // NaN when any of the four is no-data
  }
  using HeightAtFunction = double (DemReader::*)(const Eigen::Vector2d&);
  static HeightAtFunction HeightAtFor(GDALDataType type) {
    switch (type) {
      case GDT_Byte: return &DemReader::HeightAtOf<std::uint8_t>;
      case GDT_UInt16: return &DemReader::HeightAtOf<std::uint16_t>;
      case GDT_Int16: return &DemReader::HeightAtOf<std::int16_t>;
      case GDT_UInt32: return &DemReader::HeightAtOf<std::uint32_t>;
      case GDT_Int32: return &DemReader::HeightAtOf<std::int32_t>;
      case GDT_Float32: return &DemReader::HeightAtOf<float>;
      case GDT_Float64: return &DemReader::HeightAtOf<double>;
      default: return nullptr;  // refused when the DEM is opened
    }
  }
  double Valid(double v) const { return dem_.has_no_data && v == dem_.no_data ? kNaN : v; }
  const void* BlockData(int bx, int by) {
    const Cached* c = last_;
    if (c == nullptr || c->bx != bx || c->by != by) c = &Find(bx, by);
    return c->data;
  }

  const Chunk& ChunkAt(int cx, int cy) {
    if (const Chunk* c = chunks_.Find(cx, cy)) return *c;
    return chunks_.Keep(cx, cy, ReadChunk(cx, cy));
  }

  // The chunk's pixels (and the first column and row of the next ones')
  // through GDAL's block cache, their highest per square.
  std::unique_ptr<Chunk> ReadChunk(int cx, int cy) {
    const int x0 = cx * kChunkPixels, y0 = cy * kChunkPixels;
    const int w = std::min(kChunkPixels + 1, dem_.width - x0), h = std::min(kChunkPixels + 1, dem_.height - y0);
    scratch_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    CPLErr read;
    {
      const std::lock_guard<std::mutex> lock(raster_.mutex);
      const QuietGdalErrors quiet;
      read = raster_.band->RasterIO(GF_Read, x0, y0, w, h, scratch_.data(), w, h, GDT_Float64, 0, 0, nullptr);
    }
    if (read != CE_None) {
      throw InputError(dem_.path + ": GDAL failed to read pixels " + std::to_string(x0) + "-" + std::to_string(x0 + w - 1) +
                       " of rows " + std::to_string(y0) + "-" + std::to_string(y0 + h - 1) + ": " + CPLGetLastErrorMsg());
    }
    constexpr double kNone = -std::numeric_limits<double>::infinity();
    constexpr int kSquares = 64, kSide = 4;  // level 1
    // Each row's highest per level-1 square (pixels 4a to 4a + 4), then
    // each square's over its rows (4b to 4b + 4).
    std::vector<double>& row_max = highest_;
    row_max.assign(static_cast<std::size_t>(h) * kSquares, kNone);
    for (int r = 0; r < h; ++r) {
      const double* row = &scratch_[static_cast<std::size_t>(r) * static_cast<std::size_t>(w)];
      double* out = &row_max[static_cast<std::size_t>(r) * kSquares];
      for (int a = 0; a < kSquares && a * kSide < w; ++a) {
        double m = kNone;
        for (int x = a * kSide; x <= std::min(a * kSide + kSide, w - 1); ++x) {
          const double v = row[x];
          if (!std::isnan(v) && !(dem_.has_no_data && v == dem_.no_data)) m = std::max(m, v);
        }
        out[a] = m;
      }
    }
    auto chunk = std::make_unique<Chunk>();
    chunk->level2.fill(-std::numeric_limits<float>::infinity());
    chunk->level3.fill(-std::numeric_limits<float>::infinity());
    chunk->level4 = -std::numeric_limits<float>::infinity();
    for (int b = 0; b < kSquares; ++b) {
      for (int a = 0; a < kSquares; ++a) {
        double m = kNone;
        for (int r = b * kSide; r <= std::min(b * kSide + kSide, h - 1); ++r) {
          m = std::max(m, row_max[static_cast<std::size_t>(r) * kSquares + static_cast<std::size_t>(a)]);
        }
        const float f = std::isfinite(m) ? RoundedUp(m) : -std::numeric_limits<float>::infinity();
        chunk->level1[static_cast<std::size_t>(b) * 64 + static_cast<std::size_t>(a)] = f;
        float& l2 = chunk->level2[static_cast<std::size_t>(b / 4) * 16 + static_cast<std::size_t>(a / 4)];
        l2 = std::max(l2, f);
        float& l3 = chunk->level3[static_cast<std::size_t>(b / 16) * 4 + static_cast<std::size_t>(a / 16)];
        l3 = std::max(l3, f);
        chunk->level4 = std::max(chunk->level4, f);
      }
    }
    return chunk;
  }

  double Pixel(int x, int y) {
    const int bx = x / block_width_, by = y / block_height_;
    const std::size_t index = static_cast<std::size_t>(y - by * block_height_) * static_cast<std::size_t>(block_width_) +
                              static_cast<std::size_t>(x - bx * block_width_);
    return Valid(read_(BlockData(bx, by), index));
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
    GDALRasterBlock* block;
    {
      const std::lock_guard<std::mutex> lock(raster_.mutex);
      const QuietGdalErrors quiet;
      block = raster_.band->GetLockedBlockRef(bx, by);
    }
    if (block == nullptr) {
      throw InputError(dem_.path + ": GDAL failed to read its block " + std::to_string(bx) + "," + std::to_string(by) +
                       ": " + CPLGetLastErrorMsg());
    }
    *oldest = Cached{bx, by, block, block->GetDataRef(), clock_};
    return *(last_ = oldest);
  }

  const DemDescription& dem_;
  ChunkTable& chunks_;
  std::vector<double> scratch_, highest_;
  SharedRaster& raster_;
  int block_width_ = 1, block_height_ = 1;
  PixelReader read_ = nullptr;
  HeightAtFunction height_at_ = nullptr;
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
    if (static_cast<double>(dem_.width) * static_cast<double>(dem_.height) > kMaxPixels) {
      throw InputError(path + ": the raster is " + std::to_string(dem_.width) + " x " + std::to_string(dem_.height) +
                       " pixels, more than the 2^36 eocal reads");
    }
    int block_width = 0, block_height = 0;
    band->GetBlockSize(&block_width, &block_height);
    // A pixel-interleaved raster's block holds every band's pixels.
    const char* interleave = dataset->GetMetadataItem("INTERLEAVE", "IMAGE_STRUCTURE");
    const double bands = interleave != nullptr && std::string(interleave) == "PIXEL" ? dataset->GetRasterCount() : 1;
    const double block_bytes = static_cast<double>(block_width) * block_height * bands *
                               GDALGetDataTypeSizeBytes(band->GetRasterDataType());
    if (!(block_bytes <= kMaxBlockBytes)) {
      throw InputError(path + ": GDAL reads it in blocks of " + std::to_string(block_width) + " x " +
                       std::to_string(block_height) + " pixels" +
                       (bands > 1 ? " of " + FormatDouble(bands) + " interleaved bands" : std::string()) + " (" +
                       FormatDouble(block_bytes / (1 << 20)) +
                       " MB), more than the 64 MB eocal holds at a time: rewrite it tiled (gdal_translate -co TILED=YES)");
    }
    chunks_ = std::make_unique<ChunkTable>(dem_.width, dem_.height);
    raster_ = std::make_unique<SharedRaster>(std::move(dataset));
    cell_size_m_ = CellSize(crs_from_pixel);
    // A line of sight is marched cell by cell near the surface: a pixel of
    // less than a centimetre is a broken geotransform, not a terrain model.
    if (!(cell_size_m_ >= kMinCellM && std::isfinite(cell_size_m_))) {
      throw InputError(path + ": its pixels are " + FormatDouble(cell_size_m_) + " m on the ground; eocal reads DEMs with pixels of " +
                       FormatDouble(kMinCellM) + " m or more");
    }
  }

  std::unique_ptr<geo::TerrainReader> NewReader() const override {
    return std::make_unique<DemReader>(dem_, *chunks_, *raster_);
  }
  // Not known: the raster is read only where lines of sight pass.
  double min_height_m() const override { return -std::numeric_limits<double>::infinity(); }
  double max_height_m() const override { return std::numeric_limits<double>::infinity(); }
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
  std::unique_ptr<ChunkTable> chunks_;
  std::unique_ptr<SharedRaster> raster_;
  double cell_size_m_ = 0, height_sigma_m_ = 0;
};

}  // namespace

std::unique_ptr<geo::Terrain> OpenDem(const std::string& path, const DemOptions& options) {
  return std::make_unique<Dem>(path, options);
}

}  // namespace eocal::io
