// What a calibration is solved from: sightings of surveyed control points
// and, in a bundle, of tie targets (unsurveyed features).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "eocal/calib/residuals/observation_kind.h"
#include "eocal/geo/sighting.h"
#include "eocal/geo/sighting_noise.h"
#include "eocal/geo/wgs84.h"

namespace eocal::calib {

/// What a target is to the calibration.
enum class TargetKind {
  /// A surveyed ground control point: fixed where its survey puts it, or,
  /// with a survey sigma, a parameter of the bundle with that prior.
  kControlPoint,
  /// A tie target: an unsurveyed feature whose position is estimated with
  /// the calibration from its sightings alone. Its `position` and `sigma_m`
  /// are not used as data: Calibrate places it from its sightings
  /// (pipeline/tie_targets.h), and the bundle solves for it with no prior.
  kTie,
};

/// A point the sightings are of: a control point or a tie target.
struct Target {
  std::string id;
  geo::Geodetic position;  ///< WGS-84, radians and metres
  double sigma_m = 0;      ///< 1-sigma survey uncertainty per axis (m); 0 = exact
  TargetKind kind = TargetKind::kControlPoint;
  bool is_tie() const { return kind == TargetKind::kTie; }
};

/// Where a target appears in an image (an image observation): pixels from
/// the principal point along the imaging frame's X and Y axes (geo::
/// CorrectedViewInEcef), the lens's focal length in pixels and the
/// measurement's own 1-sigma.
struct ImagePoint {
  double x_px = 0, y_px = 0;
  double focal_length_px = 0;
  double sigma_px = 0;
};

/// One observation of a target.
struct Observation {
  geo::Sighting sighting;  ///< the pose, the encoders and (ranged) the laser's range
  int target = -1;         ///< index into CalibrationProblem::targets
  ObservationKind kind = ObservationKind::kRangedSighting;
  std::size_t line = 0;    ///< line in the measurements file, for messages (0 = unknown)
  std::string route;       ///< flight-line label (may be empty)
  double time_s = 0;       ///< time of the sighting, for ordering (0 = unknown)
};

/// The sightings and the points they sight. Every observation's
/// target indexes targets (the control points and the tie targets alike).
struct CalibrationProblem {
  std::vector<Target> targets;
  std::vector<Observation> observations;
  /// Beside observations, one per observation, when any is an image
  /// observation (its measurement: ImagePoint); empty otherwise, so that a
  /// flight of sightings carries nothing for it.
  std::vector<ImagePoint> images;
  /// Beside observations, one per observation, when any row gives its own
  /// POS sigmas (the measurements' sigma_* columns, docs/formats.md): each
  /// noisy quantity's 1-sigma for that row in internal units, NaN where the
  /// noise file's applies; empty otherwise.
  std::vector<geo::NoiseVector> row_sigma;
  /// Every sighting carries the platform's velocity and attitude rates (the
  /// measurements file has their columns): what time_offset_s needs.
  bool has_motion = false;
};

/// The problem of the observations `set` (indices into problem.observations,
/// in that order; the first `first` of them when given), with every target
/// and what travels with each observation.
/// `noise` with the sigmas row `i` of `problem` gives (row_sigma) in place
/// of the noise file's.
geo::SightingNoise NoiseOfRow(const CalibrationProblem& problem, std::size_t i, const geo::SightingNoise& noise);

CalibrationProblem Subset(const CalibrationProblem& problem, const std::vector<std::size_t>& set,
                          std::size_t first = static_cast<std::size_t>(-1));

}  // namespace eocal::calib
