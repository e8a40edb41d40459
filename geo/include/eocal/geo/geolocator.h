// Geo-location of sightings with a fixed calibration: the double fast path
// that `eocal geolocate` streams through.
#pragma once

#include <Eigen/Core>

#include "eocal/geo/installation_errors.h"
#include "eocal/geo/model.h"
#include "eocal/geo/sighting.h"
#include "eocal/geo/wgs84.h"

namespace eocal::geo {

/// Applies one set of installation errors and one lever arm to many
/// sightings. The misalignment rotations are built once, in the constructor;
/// each sighting then costs the model (model.h) plus one GeographicLib
/// forward conversion. Thread-safe: Locate* are const and allocate nothing.
class Geolocator {
 public:
  /// `errors_rad`: the five installation errors (radians, Parameter order),
  /// zero for "before correction". `lever_arm_in_body_m`: body-frame offset
  /// (metres) from the POS reference point to the gimbal's centre of rotation.
  explicit Geolocator(const InstallationErrors& errors_rad = InstallationErrors::Zero(),
                      const Eigen::Vector3d& lever_arm_in_body_m = Eigen::Vector3d::Zero());

  /// The target of `s` in ECEF (metres).
  Eigen::Vector3d LocateInEcef(const Sighting& s) const;

  /// The target of `s` in WGS-84 geodetic coordinates.
  Geodetic Locate(const Sighting& s) const;

  const InstallationErrors& errors_rad() const { return errors_rad_; }
  const Eigen::Vector3d& lever_arm_in_body_m() const { return lever_arm_in_body_m_; }

 private:
  InstallationErrors errors_rad_;
  Eigen::Vector3d lever_arm_in_body_m_;
  Misalignment<double> misalignment_;
};

}  // namespace eocal::geo
