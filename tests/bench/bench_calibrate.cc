// Calibration speed: both methods plus covariance and observability, as
// `eocal calibrate` runs them (calib::Calibrate), for 10^2 to 10^6 sightings.
//
//   build/tests/bench/bench_calibrate
#include <benchmark/benchmark.h>

#include "bench_flight.h"

#include <cmath>
#include <numbers>
#include <random>

#include "eocal/calib/pipeline/calibrate.h"
#include "eocal/calib/simulate/simulation.h"
#include "eocal/geo/units.h"
#include "eocal/geo/wgs84.h"

namespace {

using eocal::geo::kRadPerDeg;

// The paper's flight-experiment shape: lines north and south of a point at
// 3 km, plus banked turns, n sightings in all.
eocal::calib::CalibrationProblem PaperLikeProblem(std::size_t n) {
  eocal::calib::CalibrationProblem p;
  p.targets = {{"P3", {44.9523944 * kRadPerDeg, 124.5809611 * kRadPerDeg, 155}, 0.2}};
  const eocal::geo::EnuFrame frame(p.targets[0].position);
  const eocal::geo::SensorVector truth = eocal::geo::PaperAnglesDeg(0.206, -0.198, -0.098, 0.061, 0.097);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const eocal::geo::SightingNoise noise;
  for (std::size_t i = 0; i < n; ++i) {
    const int kind = static_cast<int>(i % 3);
    const double along = 5000 * u(rng);
    Eigen::Vector3d enu;
    double yaw_deg, roll_deg;
    if (kind == 0) {
      enu = {along, 2500, 3000}, yaw_deg = 90, roll_deg = u(rng);
    } else if (kind == 1) {
      enu = {along, -2500, 3000}, yaw_deg = 270, roll_deg = u(rng);
    } else {
      const double t = std::numbers::pi * u(rng);
      enu = {3000 * std::sin(t), 3000 * std::cos(t), 3000}, yaw_deg = t / kRadPerDeg + 90,
      roll_deg = 25;
    }
    const eocal::geo::Geodetic g = eocal::geo::GeodeticFromEcef(frame.EcefFromEnu(enu));
    eocal::geo::Sighting pose;
    pose.lat_rad = g.lat_rad, pose.lon_rad = g.lon_rad, pose.height_m = g.height_m;
    pose.roll_rad = roll_deg * kRadPerDeg, pose.pitch_rad = 1.5 * kRadPerDeg;
    pose.yaw_rad = yaw_deg * kRadPerDeg;
    eocal::calib::Observation o;
    o.sighting = eocal::calib::SightingOf(pose, frame.origin_in_ecef_m(), truth);
    eocal::calib::AddNoise(noise, rng, o.sighting);
    o.target = 0;
    p.observations.push_back(o);
  }
  return p;
}

void BM_CalibrateBoth(benchmark::State& state) {
  const eocal::calib::CalibrationProblem problem =
      PaperLikeProblem(static_cast<std::size_t>(state.range(0)));
  eocal::calib::CalibrateOptions options;  // both methods, huber, covariance
  options.nonlinear.num_threads = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(eocal::calib::Calibrate(problem, options));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
// Arguments: sightings, threads.
BENCHMARK(BM_CalibrateBoth)
    ->ArgNames({"n", "threads"})
    ->ArgsProduct({{100, 260, 1000, 10000, 100000, 1000000}, {1}})
    ->Args({100000, 2})
    ->Args({1000000, 2})
    ->Unit(benchmark::kMillisecond);

// Every term of the catalogue free, on a flight that determines them all
// (two speeds, two heights, turns; today's noise): both methods (the linear
// one as the seed), covariance, observability and the model check.
void BM_CalibrateEveryTerm(benchmark::State& state) {
  const eocal::calib::CalibrationProblem problem = eocal::bench::BenchFlight(
      static_cast<std::size_t>(state.range(0)), eocal::bench::EveryTermTruth(), eocal::bench::ModernNoise());
  eocal::calib::CalibrateOptions options;
  options.noise = eocal::bench::ModernNoise();
  options.sensor.free = eocal::calib::ParameterLayout::AllTerms();
  options.nonlinear.num_threads = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(eocal::calib::Calibrate(problem, options));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_CalibrateEveryTerm)
    ->ArgNames({"n", "threads"})
    ->ArgsProduct({{260, 1000, 10000, 100000}, {1}})
    ->Args({100000, 2})
    ->Unit(benchmark::kMillisecond);

}  // namespace

// `eocal plan` without the process around it: fly the scenario noise-free,
// propagate the noise, sum the Fisher information, analyse it.
#include "eocal/calib/simulate/flight_plan.h"
#include "eocal/io/scenario_file.h"

namespace {

void BM_PlanPaperFlight(benchmark::State& state) {
  const eocal::geo::Scenario scenario =
      eocal::io::ReadScenarioFile(std::string(EOCAL_SOURCE_DIR) + "/examples/paper_flight.yaml");
  for (auto _ : state) benchmark::DoNotOptimize(eocal::calib::PlanFlight(scenario, scenario.seed));
}
BENCHMARK(BM_PlanPaperFlight)->Unit(benchmark::kMillisecond);

}  // namespace

// One residual and its Jacobian: what the solve pays per sighting and step.
#include <memory>

#include "eocal/calib/residuals/observation_cost.h"

namespace {

void BM_SightingResidualWithJacobian(benchmark::State& state) {
  const eocal::calib::CalibrationProblem problem = PaperLikeProblem(1024);
  // The costs as a solve stores them (one store of one kind and size).
  const std::vector<Eigen::Matrix3d> identity(problem.observations.size(), Eigen::Matrix3d::Identity());
  const auto prepared = eocal::calib::PrepareObservations(problem, identity);
  std::vector<eocal::geo::Term> free;
  for (int k = 0; k < state.range(0); ++k) free.push_back(eocal::geo::kTerms[k].term);
  const eocal::calib::SensorBlock sensor(eocal::calib::ParameterLayout(free), eocal::geo::SensorVector::Zero());
  const std::unique_ptr<eocal::calib::ObservationCosts> costs = eocal::calib::MakeObservationCosts(
      eocal::calib::ObservationKind::kRangedSighting, false, problem.observations.size(), prepared.get(), &sensor);
  for (std::size_t i = 0; i < problem.observations.size(); ++i) costs->Add(i, nullptr);
  const Eigen::VectorXd at = Eigen::VectorXd::Constant(state.range(0), 1e-3);
  const double* parameters[] = {at.data()};
  std::vector<double> j(3 * state.range(0));
  double* jacobians[] = {j.data()};
  double r[3];
  for (auto _ : state) {
    for (std::size_t i = 0; i < costs->size(); ++i) benchmark::DoNotOptimize((*costs)[i].Evaluate(parameters, r, jacobians));
  }
  state.SetItemsProcessed(state.iterations() * costs->size());
}
BENCHMARK(BM_SightingResidualWithJacobian)->Arg(5)->Arg(eocal::geo::kNumTerms);

}  // namespace
