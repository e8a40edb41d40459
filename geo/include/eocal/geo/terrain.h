// The ground a line of sight without a laser range is intersected with:
// a surface of ellipsoidal heights over a grid (a DEM, io/dem_file.h), or
// one height everywhere (`--ground-height-m`).
//
// The interface is split in two because a raster is read through handles
// that are not thread-safe (GDAL's datasets): a Terrain is shared and
// immutable, and each thread reads it through its own TerrainReader.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>

namespace eocal::geo {

/// The march over a gridded surface passes over squares of its grid the
/// line cannot meet there, from the surface's highest height in each. A
/// square of level l is TerrainLevelSide(l) grid units on a side: level 0
/// is one cell (between four pixel centres), each level four times the
/// one below, up to level kMaxTerrainLevel (256 cells).
inline constexpr int kMaxTerrainLevel = 4;
constexpr int TerrainLevelSide(int level) { return 1 << (2 * level); }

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
  /// The levels of squares LevelMax knows, from 1 to this: 0 (the
  /// default) where the surface has none, and the line is tested cell by
  /// cell (a surface without a grid is one cell).
  virtual int levels() const { return 0; }
  /// The highest height of the surface (m, ellipsoidal) over the square
  /// (i, j) of `level` (1 to levels()): x from i s to (i + 1) s and y from
  /// j s to (j + 1) s in grid coordinates (s = TerrainLevelSide(level)),
  /// every bilinear height there included; -infinity where it has no
  /// surface (off the grid, or nothing but no-data).
  virtual double LevelMax(int level, std::int64_t i, std::int64_t j) {
    (void)level;
    (void)i;
    (void)j;
    return std::numeric_limits<double>::infinity();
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
