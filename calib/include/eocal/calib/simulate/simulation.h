// Making sightings with the model: what a platform with known installation
// errors reads when it looks at a known point, with or without noise.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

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

/// The errors of the quantities `noise` correlates in time, one vector per
/// sighting time of `time_s` (any order; equal times share their error),
/// zero for the others: for each such quantity a stationary first-order
/// Gauss-Markov process, sigma at the first time in time order and then
/// e(t') = a e(t) + sigma sqrt(1 - a^2) w, a = exp(-(t' - t) / tau), w a
/// fresh unit normal: exactly the covariance sigma^2 exp(-|dt| / tau) at any
/// spacing. Draws quantity by quantity, in time order.
std::vector<geo::NoiseVector> DrawCorrelatedErrors(const std::vector<double>& time_s,
                                                   const geo::SightingNoise& noise, std::mt19937_64& rng);

}  // namespace eocal::calib
