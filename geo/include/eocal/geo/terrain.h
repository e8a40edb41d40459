// The ground a line of sight without a laser range is intersected with:
// a surface of ellipsoidal heights over a grid (a DEM, io/dem_file.h), or
// one height everywhere (`--ground-height-m`).
//
// The interface is split in two because a raster is read through handles
// that are not thread-safe (GDAL's datasets): a Terrain is shared and
// immutable, and each thread reads it through its own TerrainReader.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>

namespace eocal::geo {

/// Reads one Terrain; used by one thread at a time.
class TerrainReader {
 public:
  virtual ~TerrainReader() = default;
  /// The grid coordinates (x: column, y: row; pixel centres at integers)
  /// of the geodetic point (degrees), exactly; NaN where the point cannot
  /// be mapped. Costs a coordinate transformation for a projected grid.
  virtual Eigen::Vector2d GridOf(double lat_deg, double lon_deg) = 0;
  /// The surface's ellipsoidal height (m) at grid coordinates `grid`,
  /// bilinear between the four pixel centres around it; NaN outside the
  /// grid or where a pixel is the raster's no-data value.
  virtual double HeightAt(const Eigen::Vector2d& grid) = 0;
  /// An upper bound of the surface within `block_pixels()` grid units of
  /// `grid` in every direction (for the march to pass over what it cannot
  /// meet); -infinity where there is no surface (outside the grid), and
  /// +infinity (the default) where nothing is known.
  virtual double MaxHeightAround(const Eigen::Vector2d& grid) {
    (void)grid;
    return std::numeric_limits<double>::infinity();
  }
  /// The reach of MaxHeightAround (grid units); 0: no bound.
  virtual double block_pixels() const { return 0; }
};

/// A surface of ellipsoidal heights. Thread-safe.
class Terrain {
 public:
  virtual ~Terrain() = default;
  virtual std::unique_ptr<TerrainReader> NewReader() const = 0;
  /// The lowest and highest ellipsoidal height of the surface (m): where a
  /// line of sight can meet it.
  virtual double min_height_m() const = 0;
  virtual double max_height_m() const = 0;
  /// The grid's spacing on the ground (m), the smaller of its two: a line
  /// of sight is marched in steps that cannot jump a cell.
  virtual double cell_size_m() const = 0;
  /// The surface's height error (1 sigma, m) that `--uncertainty` adds.
  virtual double height_sigma_m() const = 0;
};

/// One ellipsoidal height everywhere (`--ground-height-m`), known to
/// `height_sigma_m`.
class FlatTerrain final : public Terrain {
 public:
  explicit FlatTerrain(double height_m, double height_sigma_m = 0)
      : height_m_(height_m), height_sigma_m_(height_sigma_m) {}
  std::unique_ptr<TerrainReader> NewReader() const override;
  double min_height_m() const override { return height_m_; }
  double max_height_m() const override { return height_m_; }
  // The surface is the ellipsoid raised by height_m: nothing to jump.
  double cell_size_m() const override { return 1e4; }
  double height_sigma_m() const override { return height_sigma_m_; }

 private:
  double height_m_, height_sigma_m_;
};

}  // namespace eocal::geo
