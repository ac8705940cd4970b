/// @file
/// Wall time of the theory §8 default run under the formation controller of theory §4:
/// 4 AUVs, fixed-step RK4, dt = 0.01 s, 400 s, single thread (target: < 0.3 s per
/// run on the 2-core reference machine), and the same run with the NN off.
///
/// Reported per benchmark: the wall time per 400 s run (ms),
/// seconds_per_run (the same figure as a counter), real_time_factor = simulated seconds
/// per wall second and items_per_second = integrator steps per wall second.
///
/// The scenario is the built-in default (scenarios/paper_default.yaml, loaded once before
/// timing), so the benchmark times exactly what `auvform simulate` runs.

#include <benchmark/benchmark.h>

#include "controller/closed_loop.hpp"
#include "controller/formation_controller.hpp"
#include "scenario/scenario.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace {

constexpr double kHorizon = 400.0;  // s (theory §8)

void RunDefault(benchmark::State& state, bool nn_enabled) {
  Scenario sc = LoadBuiltinScenario();
  for (auto& v : sc.formation.vehicles) v.nn_enabled = nn_enabled;
  const ClosedLoopSystem<FormationController> sys(
      sc.fleet, FormationController(sc.formation, sc.fleet));
  IntegratorSettings settings = sc.integrator;
  settings.t_final = kHorizon;
  settings.output_dt = 0.1;
  std::int64_t steps = 0, runs = 0;
  for (auto _ : state) {
    Eigen::VectorXd y = sys.InitialState();
    const SimulationStats stats = Simulate(sys, &y, settings, nullptr);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
    steps += stats.steps;
    ++runs;
  }
  state.SetItemsProcessed(steps);
  state.counters["seconds_per_run"] =
      benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate |
                                                        benchmark::Counter::kInvert);
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(steps) * settings.dt, benchmark::Counter::kIsRate);
}

void BM_FormationDefault400s(benchmark::State& state) { RunDefault(state, true); }
void BM_FormationDefaultNnOff400s(benchmark::State& state) { RunDefault(state, false); }

BENCHMARK(BM_FormationDefault400s)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FormationDefaultNnOff400s)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace auvform

BENCHMARK_MAIN();
