// Making sightings with the model: what a platform with known installation
// errors reads when it looks at a known point, with or without noise.
#pragma once

#include <Eigen/Core>
#include <random>

#include "eocal/geo/sensor_model.h"
#include "eocal/geo/sighting.h"
#include "eocal/geo/sighting_noise.h"

namespace eocal::calib {

/// The noise-free sighting of `target_in_ecef_m` from a platform at `pose`
/// (position, attitude, and velocity and rates, as the POS reports them; its
/// gimbal and range are ignored) whose sensor terms are `truth`: the gimbal
/// angles and range come from running the model backwards (geo::PointAt),
/// so that the model returns the target exactly, latency included.
geo::Sighting SightingOf(const geo::Sighting& pose, const Eigen::Vector3d& target_in_ecef_m,
                         const geo::SensorVector& truth);

/// Adds independent normal noise of `noise` to each of the nine
/// measurements (one draw each, in SightingT field order).
void AddNoise(const geo::SightingNoise& noise, std::mt19937_64& rng, geo::Sighting& s);

}  // namespace eocal::calib
