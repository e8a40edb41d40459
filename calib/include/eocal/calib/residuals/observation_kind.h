// The kinds of observation a calibration is solved from.
#pragma once

namespace eocal::calib {

/// What an observation measures of its target. Each kind is a header of
/// residuals/ (its rows, its error as a template over the scalar, its
/// Jacobian with respect to the target, its noise) and a row of
/// residuals/observation_kinds.h's list; the bundle, the information and
/// every check are written over kinds, not for one.
enum class ObservationKind {
  /// A laser-ranged sighting: 3 rows, the target east, north and up of
  /// where the model puts it (residuals/ranged_sighting.h).
  kRangedSighting,
  /// A sighting without a laser range: 2 rows, the target across the line
  /// of sight (residuals/angle_only_sighting.h).
  kAngleOnly,
  /// The target's position in an image: 2 rows, pixels in the image plane
  /// (residuals/image_observation.h).
  kImage,
  kCount  ///< not a kind: how many there are
};

}  // namespace eocal::calib
