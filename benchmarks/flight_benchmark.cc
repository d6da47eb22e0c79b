// Flight-loop benchmarks on the performance issue's campaign spec
// (benchmarks/specs/bench_corridor.json: 60 s flights, nav_ekf + cascade,
// 1 kHz dynamics and IMU, 400 Hz rangefinder through the 5 cm map, barometer,
// GNSS, magnetometer, a new 130 m world per flight):
//
//   build/release/benchmarks/flight_benchmark [benchmark flags]
//
// - BM_BareDynamicsStep: one dynamics step (the motor lag exactly, the rotor
//   wrench at the stage times, RK4 of the rigid body with drag and ground
//   effect): the baseline of the full-stack step.
// - BM_FullStackStep: one whole flight in a world built beforehand, reported
//   per physics step (sensors at their rates, estimator, controllers, truth,
//   crash check, trace and metrics).
// - BM_WholeFlight: world build + flight, as `ridgeline run` flies it.
// - BM_FlightWorldBuild: the world build alone.
// - BM_Campaign/threads:N: flights 0..15 through a TBB arena of N threads
//   (the campaign engine's parallel loop), per flight.

#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <string>

#include "campaigns/campaign_runner.h"
#include "campaigns/campaign_spec.h"
#include "core/heap_reuse.h"
#include "results/flight_outcome.h"
#include "results/flight_record.h"
#include "sim/flight_simulation.h"
#include "vehicle/quadrotor_dynamics.h"

namespace {

using namespace ridgeline;

const campaigns::CampaignSpec& Spec() {
  static const campaigns::CampaignSpec spec =
      campaigns::LoadCampaignSpec(RIDGELINE_SOURCE_DIR "/benchmarks/specs/bench_corridor.json");
  return spec;
}

campaigns::FlightSetup Setup(int index) {
  const campaigns::CampaignSpec& spec = Spec();
  return campaigns::PrepareFlight(spec, spec.variants[0], index, campaigns::DrawParameters(spec, index));
}

void BM_BareDynamicsStep(benchmark::State& state) {
  const vehicle::VehicleModel model = Setup(0).scenario.vehicle;
  vehicle::VehicleState vehicle_state;
  vehicle_state.position_m = Eigen::Vector3d(0.0, 0.0, 2.0);
  vehicle_state.motor_speed_rad_s.fill(model.HoverMotorSpeed());
  vehicle::VehicleInputs inputs;
  inputs.motor_speed_command_rad_s = vehicle_state.motor_speed_rad_s;
  const vehicle::QuadrotorDynamics dynamics(model);
  for ([[maybe_unused]] auto _ : state) {
    dynamics.Step(inputs, &vehicle_state);
    benchmark::DoNotOptimize(vehicle_state);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BareDynamicsStep);

// Flies flight 0 of `setup` over and over in a world built beforehand.
void FlyFullStack(benchmark::State& state, const campaigns::FlightSetup& setup) {
  const sim::FlightSeed seed{Spec().seed, 0};
  const sim::FlightWorld world(setup.scenario, seed);
  std::int64_t steps = 0;
  double flown = 0.0;
  for ([[maybe_unused]] auto _ : state) {
    const sim::FlightSummary summary = sim::FlyFlight(setup.scenario, seed, world);
    steps += std::llround(summary.flown_s / setup.scenario.vehicle.TimeStep()) + 1;
    flown += summary.flown_s;
  }
  state.SetItemsProcessed(steps);  // items = physics steps
  state.counters["real_time_factor"] = benchmark::Counter(flown, benchmark::Counter::kIsRate);
}

void BM_FullStackStep(benchmark::State& state) { FlyFullStack(state, Setup(0)); }
BENCHMARK(BM_FullStackStep)->Unit(benchmark::kMillisecond);

// The full-stack configuration exactly (1 kHz dynamics and IMU, 400 Hz
// rangefinder, baro, GNSS, magnetometer, nav_ekf, cascade): the same flight in
// calm air, beside BM_FullStackStep's dispersed Dryden wind.
void BM_FullStackStepCalm(benchmark::State& state) {
  campaigns::FlightSetup setup = Setup(0);
  setup.scenario.wind = vehicle::WindConfig{};
  FlyFullStack(state, setup);
}
BENCHMARK(BM_FullStackStepCalm)->Unit(benchmark::kMillisecond);

void BM_WholeFlight(benchmark::State& state) {
  const campaigns::FlightSetup setup = Setup(0);
  const sim::FlightSeed seed{Spec().seed, 0};
  double flown = 0.0;
  for ([[maybe_unused]] auto _ : state) flown += sim::FlyFlight(setup.scenario, seed).flown_s;
  state.counters["real_time_factor"] = benchmark::Counter(flown, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WholeFlight)->Unit(benchmark::kMillisecond);

// cppcheck-suppress constParameterCallback ; Google Benchmark calls it through void(*)(State&)
void BM_FlightWorldBuild(benchmark::State& state) {
  const campaigns::FlightSetup setup = Setup(0);
  const sim::FlightSeed seed{Spec().seed, 0};
  for ([[maybe_unused]] auto _ : state) {
    const sim::FlightWorld world(setup.scenario, seed);
    benchmark::DoNotOptimize(&world);
  }
}
BENCHMARK(BM_FlightWorldBuild)->Unit(benchmark::kMillisecond);

void BM_Campaign(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const campaigns::CampaignSpec& spec = Spec();
  constexpr int kFlights = 16;
  tbb::task_arena arena(threads);
  std::atomic<long> crashed{0};
  for ([[maybe_unused]] auto _ : state) {
    arena.execute([&] {
      tbb::parallel_for(0, kFlights, [&](int index) {
        const results::FlightRecord record = campaigns::FlyRecord(spec, spec.variants[0], index);
        if (record.outcome == results::FlightOutcome::kCrashed) ++crashed;
      });
    });
  }
  state.SetItemsProcessed(state.iterations() * kFlights);  // items = flights
  state.counters["crashed"] = static_cast<double>(crashed.load());
}
BENCHMARK(BM_Campaign)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  ridgeline::KeepFreedHeapForReuse();  // as the ridgeline binary does
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
