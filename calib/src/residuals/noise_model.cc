#include "eocal/calib/residuals/noise_model.h"

#include <ceres/jet.h>

#include <GeographicLib/Ellipsoid.hpp>
#include <cmath>

#include "eocal/geo/model.h"

#include "eocal/calib/residuals/observation_kinds.h"
#include "parallel.h"
#include "residuals/target_jacobian_impl.h"

namespace eocal::calib {

// Flattened (target_jacobian_impl.h says why).
EOCAL_FLATTEN_JET_CHAIN geo::MeasurementsJacobian TargetJacobianInEnu(const geo::Sighting& s,
                                                                        const geo::EnuFrame& frame,
                                                                        const geo::SensorVector& terms) {
  return frame.ecef_from_enu().transpose() *
         internal::MeasurementsJacobianInEcef(s, internal::GeometryPieces(s),
                                              internal::MeasurementJetModel(terms, geo::NonzeroTerms(terms)));
}

Eigen::Matrix3d TargetCovarianceInEnu(const geo::Sighting& s, const geo::EnuFrame& frame,
                                      const geo::SensorVector& terms,
                                      const SightingNoise& noise, double extra_sigma_m) {
  const geo::MeasurementsJacobian j = TargetJacobianInEnu(s, frame, terms);
  const geo::NoiseVector variance = noise.sigma.cwiseAbs2();
  return j * variance.asDiagonal() * j.transpose() +
         extra_sigma_m * extra_sigma_m * Eigen::Matrix3d::Identity();
}

geo::SensorVector NoisePropagatedAt(const geo::SensorVector& values) {
  geo::SensorVector at = values;
  for (const geo::Term t : geo::kPaperAngles) geo::At(at, t) = 0;
  return at;
}

std::vector<Eigen::Matrix3d> ObservationCovariances(const CalibrationProblem& problem, const SightingNoise& noise,
                                                    const geo::SensorVector& at, int threads, bool white_part) {
  std::vector<geo::EnuFrame> frames;
  for (const Target& p : problem.targets) frames.emplace_back(p.position);
  std::vector<Eigen::Matrix3d> covariances(problem.observations.size());
  internal::ForEachChunk(covariances.size(), threads, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      const Observation& o = problem.observations[i];
      const SightingNoise row = white_part ? NoiseOfRow(problem, i, noise).WhitePart() : NoiseOfRow(problem, i, noise);
      covariances[i] = VisitKind(o.kind, [&]<class Kind>(Kind) {
        return Kind::Covariance(problem, i, frames[o.target], at, row);
      });
    }
  });
  return covariances;
}

}  // namespace eocal::calib
