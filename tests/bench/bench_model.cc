// The model alone: sightings per second per core.
//
//   build/tests/bench/bench_model
#include <benchmark/benchmark.h>

#include <vector>

#include "eocal/geo/geolocator.h"
#include "eocal/geo/model.h"
#include "eocal/geo/wgs84.h"
#include "bench_sightings.h"

namespace {

using eocal::geo::Sighting;

using eocal::bench::MakeSightings;

eocal::geo::SensorVector PaperErrors() {
  return eocal::geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);
}

constexpr std::size_t kBatch = 4096;

// Geodetic sighting in, target in ECEF out: GeographicLib's forward
// conversion of the platform, then the rotation chain.
void BM_ModelToEcef(benchmark::State& state) {
  const std::vector<Sighting> sightings = MakeSightings(kBatch);
  const eocal::geo::Geolocator geolocator(PaperErrors());
  for (auto _ : state) {
    for (const Sighting& s : sightings) benchmark::DoNotOptimize(geolocator.LocateInEcef(s));
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_ModelToEcef);

// As above, then back to geodetic coordinates: what `eocal geolocate` computes.
void BM_ModelToGeodetic(benchmark::State& state) {
  const std::vector<Sighting> sightings = MakeSightings(kBatch);
  const eocal::geo::Geolocator geolocator(PaperErrors());
  for (auto _ : state) {
    for (const Sighting& s : sightings) benchmark::DoNotOptimize(geolocator.Locate(s));
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_ModelToGeodetic);

// The rotation chain alone, with the errors as angles (the rotations rebuilt
// for every sighting, as a Ceres residual does) and the platform in ECEF given.
void BM_ChainWithErrorAngles(benchmark::State& state) {
  const std::vector<Sighting> sightings = MakeSightings(kBatch);
  std::vector<Eigen::Vector3d> platforms;
  for (const Sighting& s : sightings) {
    platforms.push_back(eocal::geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m}));
  }
  const eocal::geo::SensorVector e = PaperErrors();
  const eocal::geo::TermSet active = eocal::geo::NonzeroTerms(e);
  for (auto _ : state) {
    for (std::size_t i = 0; i < kBatch; ++i) {
      benchmark::DoNotOptimize(
          eocal::geo::TargetInEcef(sightings[i], platforms[i], eocal::geo::SensorModel(e, active)));
    }
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_ChainWithErrorAngles);

// GeographicLib's forward conversion alone, for scale.
void BM_GeographicLibForward(benchmark::State& state) {
  const std::vector<Sighting> sightings = MakeSightings(kBatch);
  for (auto _ : state) {
    for (const Sighting& s : sightings) {
      benchmark::DoNotOptimize(eocal::geo::EcefFromGeodetic({s.lat_rad, s.lon_rad, s.height_m}));
    }
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}
BENCHMARK(BM_GeographicLibForward);

}  // namespace
