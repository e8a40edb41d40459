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

/// No point of the surface within `reach` grid units of a point (in
/// either grid direction) is higher than `height_m`.
struct HeightBound {
  double height_m = std::numeric_limits<double>::infinity();
  double reach = 0;
};
inline constexpr int kMaxHeightBounds = 2;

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
  /// Upper bounds of the surface around `grid`, for the march to pass
  /// over what it cannot meet: up to kMaxHeightBounds of them written to
  /// `bounds` (finer first), their number returned; 0 (the default) where
  /// nothing is known. A bound of -infinity says there is no surface there.
  virtual int HeightBoundsAround(const Eigen::Vector2d& grid, HeightBound* bounds) {
    (void)grid;
    (void)bounds;
    return 0;
  }
  /// Whether a line whose ground track goes from `from` to `to` (grid
  /// coordinates) has left the surface for good: `to` is far off the grid
  /// and further off than `from` on that side. False (the default) where
  /// the surface has no edge.
  virtual bool LeavesTheGrid(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
    (void)from;
    (void)to;
    return false;
  }
};

/// A surface of ellipsoidal heights. Thread-safe.
class Terrain {
 public:
  virtual ~Terrain() = default;
  virtual std::unique_ptr<TerrainReader> NewReader() const = 0;
  /// The lowest and highest ellipsoidal height of the surface (m): where a
  /// line of sight can meet it; -infinity and +infinity where they are not
  /// known (a DEM, which is read only where a line of sight passes).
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
