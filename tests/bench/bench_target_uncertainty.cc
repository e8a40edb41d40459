// One target's uncertainty, what `geolocate --uncertainty` and `locate`
// compute per row: the input noise and the calibration's covariance
// propagated through the model, then sigma, CE90 and LE90.
//
//   build/tests/bench/bench_target_uncertainty
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "eocal/calib/targets/circular_error.h"
#include "eocal/calib/targets/target_uncertainty.h"
#include "eocal/geo/geolocator.h"
#include "eocal/geo/wgs84.h"
#include "bench_sightings.h"

namespace {

using eocal::geo::Sighting;
using eocal::geo::Term;
constexpr std::size_t kBatch = 4096;

std::vector<Sighting> MakeSightings(std::size_t n) { return eocal::bench::MakeSightings(n, /*moving=*/true); }

// The first `k` terms of the catalogue estimated, each with a 1-sigma of its
// characteristic size and a mild correlation: a calibration file's covariance.
eocal::calib::TargetUncertainty UncertaintyOf(int k) {
  eocal::geo::SensorVector values = eocal::geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);
  std::vector<Term> free;
  for (int i = 0; i < k; ++i) free.push_back(eocal::geo::kTerms[i].term);
  const eocal::calib::ParameterLayout layout(free);
  const Eigen::VectorXd sigma = layout.TypicalSizes();
  Eigen::MatrixXd covariance = sigma * sigma.transpose() * 0.2;
  covariance.diagonal() = sigma.cwiseAbs2();
  for (int i = 5; i < k; ++i) values[eocal::geo::IndexOf(layout.term(i))] = 0.5 * sigma[i];
  return eocal::calib::TargetUncertainty(values, eocal::geo::SightingNoise(),
                                         k > 0 ? layout : eocal::calib::ParameterLayout(),
                                         k > 0 ? covariance : Eigen::MatrixXd());
}

// state.range(0): the number of estimated terms (0: the noise alone).
void BM_TargetCovariance(benchmark::State& state) {
  const std::vector<Sighting> sightings = MakeSightings(kBatch);
  const eocal::calib::TargetUncertainty uncertainty =
      UncertaintyOf(static_cast<int>(state.range(0)));
  const eocal::geo::Geolocator geolocator(uncertainty.values());
  std::vector<eocal::geo::EnuFrame> frames;
  for (const Sighting& s : sightings)
    frames.emplace_back(eocal::geo::GeodeticFromEcef(geolocator.LocateInEcef(s)));
  for (auto _ : state) {
    for (std::size_t i = 0; i < kBatch; ++i) {
      benchmark::DoNotOptimize(uncertainty.CovarianceInEnu(sightings[i], frames[i]));
    }
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_TargetCovariance)->Arg(0)->Arg(5)->Arg(9)->Arg(14);

// CE90 of an elliptical error, from its 2 x 2 covariance.
void BM_Ce90(benchmark::State& state) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.1, 10);
  std::vector<Eigen::Matrix2d> covariances(kBatch);
  for (Eigen::Matrix2d& c : covariances) {
    const double a = u(rng), b = u(rng), r = 0.9 * (u(rng) / 10 - 0.5);
    c << a * a, r * a * b, r * a * b, b * b;
  }
  for (auto _ : state) {
    for (const Eigen::Matrix2d& c : covariances) benchmark::DoNotOptimize(eocal::calib::Ce90(c));
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_Ce90);

// The whole row as geolocate --uncertainty computes it, five angles with a
// covariance: the target, its geodetic position and frame, both
// covariances (LocateWithUncertainty), the figures.
void BM_UncertaintyRow(benchmark::State& state) {
  const std::vector<Sighting> sightings = MakeSightings(kBatch);
  const eocal::calib::TargetUncertainty uncertainty = UncertaintyOf(5);
  const eocal::geo::Geolocator geolocator(uncertainty.values());
  for (auto _ : state) {
    for (const Sighting& s : sightings) {
      const eocal::calib::TargetUncertainty::Located located = uncertainty.LocateWithUncertainty(s, geolocator);
      benchmark::DoNotOptimize(eocal::calib::ErrorFiguresOf(located.covariance.total()));
    }
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_UncertaintyRow)->Threads(1)->Threads(2)->UseRealTime();

}  // namespace
