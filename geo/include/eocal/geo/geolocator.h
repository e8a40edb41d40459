// Geo-location of sightings with a fixed calibration: the double fast path
// that `eocal geolocate` streams through.
#pragma once

#include <Eigen/Core>

#include "eocal/geo/model.h"
#include "eocal/geo/sighting.h"
#include "eocal/geo/wgs84.h"

namespace eocal::geo {

/// Applies one set of sensor terms and one lever arm to many sightings. The
/// terms' rotations are built once, in the constructor;
/// each sighting then costs the model (model.h) plus one GeographicLib
/// forward conversion. Thread-safe: Locate* are const and allocate nothing.
class Geolocator {
 public:
  /// `terms`: the sensor model's terms (internal units, indexed by Term),
  /// zero for "before correction". `lever_arm_in_body_m`: body-frame offset
  /// (metres) from the POS reference point to the gimbal's centre of rotation.
  explicit Geolocator(const SensorVector& terms = SensorVector::Zero(),
                      const Eigen::Vector3d& lever_arm_in_body_m = Eigen::Vector3d::Zero());

  /// The target of `s` in ECEF (metres).
  Eigen::Vector3d LocateInEcef(const Sighting& s) const;

  /// The target of `s` in WGS-84 geodetic coordinates.
  Geodetic Locate(const Sighting& s) const;

  const SensorVector& terms() const { return terms_; }
  const Eigen::Vector3d& lever_arm_in_body_m() const { return lever_arm_in_body_m_; }

 private:
  SensorVector terms_;
  Eigen::Vector3d lever_arm_in_body_m_;
  SensorModel model_;
};

}  // namespace eocal::geo
