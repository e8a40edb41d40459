// Geo-location of sightings with a fixed calibration: the double fast path
// that `eocal geolocate` streams through.
#pragma once

#include <Eigen/Core>

#include "eocal/geo/model.h"
#include <optional>

#include "eocal/geo/sighting.h"
#include "eocal/geo/terrain_intersection.h"
#include "eocal/geo/wgs84.h"

namespace eocal::geo {

/// Applies one set of sensor terms to many sightings. The terms' rotations
/// are built once, in the constructor, and only the non-zero terms cost
/// anything (the five-angle case is the paper's chain alone);
/// each sighting then costs the model (model.h) plus one GeographicLib
/// forward conversion. Thread-safe: Locate* are const and allocate nothing.
class Geolocator {
 public:
  /// `terms`: the sensor model's terms (internal units, indexed by Term),
  /// zero for "before correction". A non-zero time_offset_s uses the
  /// sightings' velocity and rates.
  explicit Geolocator(const SensorVector& terms = SensorVector::Zero());

  /// The target of `s` in ECEF (metres).
  Eigen::Vector3d LocateInEcef(const Sighting& s) const;

  /// The target of the sighting whose geometry is `g` (GeometryOf): to the
  /// bit what LocateInEcef(sighting) gives, for a caller that has the
  /// geometry already.
  Eigen::Vector3d LocateInEcef(const SightingGeometry<double>& g) const { return TargetInEcef(g, model_); }

  /// The target of `s` in WGS-84 geodetic coordinates.
  Geodetic Locate(const Sighting& s) const;

  /// The target of `s` without its range (an angle-only sighting, or one
  /// whose range is not trusted): where the corrected line of sight from
  /// the gimbal's centre first meets `terrain`, read through `reader` (the
  /// calling thread's). The range terms do not apply. Nothing when the line
  /// meets no terrain.
  std::optional<TerrainCrossing> LocateOnTerrain(const Sighting& s, const Terrain& terrain,
                                                 TerrainReader& reader) const;

  const SensorVector& terms() const { return terms_; }

 private:
  SensorVector terms_;
  SensorModel model_;
};

}  // namespace eocal::geo
