/// @file
/// Speed of the open-loop simulator (theory §1 plant, fixed-step RK4, dt = 0.01 s) for a
/// fleet of 1 and 16 AUVs under sinusoidal torques and wave disturbances.
///
/// Reported per benchmark: items_per_second = integrator steps per wall second (one step
/// advances the whole fleet), vehicle_steps_per_second, and real_time_factor = simulated
/// seconds per wall second.

#include <benchmark/benchmark.h>

#include <string>

#include "controller/closed_loop.hpp"
#include "controller/open_loop.hpp"
#include "model/simulator.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace {

SinusoidSignal Sine(double offset, double amplitude, double omega, double phase) {
  SinusoidSignal s;
  s.offset = offset;
  s.terms.push_back({amplitude, omega, phase});
  return s;
}

ClosedLoopSystem<OpenLoopController> MakeFleet(int vehicles, double horizon) {
  Fleet fleet;
  OpenLoopController controller;
  for (int i = 0; i < vehicles; ++i) {
    VehicleConfig veh;
    veh.name = "auv" + std::to_string(i);
    veh.initial[plant::kY] = 10.0 * i;
    veh.initial[plant::kU] = 1.0;
    for (int k = 0; k < 5; ++k) {
      veh.disturbance.bound[k] = 20.0;
      veh.disturbance.channel[k] = DisturbanceChannel(Sine(2.0, 8.0, 0.3 + 0.05 * k, 0.1 * i), 20.0, horizon);
    }
    OpenLoopController::Vehicle torques;
    torques.channel[0] = Sine(120.0, 80.0, 0.7, 0.0);
    torques.channel[1] = Sine(0.0, 15.0, 0.9, 0.3);
    torques.channel[2] = Sine(5.0, 30.0, 0.5, 0.1 * i);
    fleet.push_back(veh);
    controller.vehicles.push_back(torques);
  }
  return ClosedLoopSystem<OpenLoopController>(std::move(fleet), std::move(controller));
}

void BM_OpenLoopRk4(benchmark::State& state) {
  const int vehicles = static_cast<int>(state.range(0));
  IntegratorSettings settings;
  settings.method = IntegratorSettings::Method::kRk4;
  settings.dt = 0.01;
  settings.t_final = 10.0;
  settings.output_dt = 0.1;
  const auto sys = MakeFleet(vehicles, settings.t_final);
  std::int64_t steps = 0;
  for (auto _ : state) {
    Eigen::VectorXd y = sys.InitialState();
    const SimulationStats stats = Simulate(sys, &y, settings, nullptr);
    benchmark::DoNotOptimize(y.data());
    steps += stats.steps;
  }
  state.SetItemsProcessed(steps);
  state.counters["vehicle_steps_per_second"] =
      benchmark::Counter(static_cast<double>(steps * vehicles), benchmark::Counter::kIsRate);
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(steps) * settings.dt, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OpenLoopRk4)->Arg(1)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace auvform

BENCHMARK_MAIN();
