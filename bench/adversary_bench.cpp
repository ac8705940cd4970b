/// @file
/// Cost of the worst-case disturbance search of theory §7 on its default problem
/// (scenarios/paper_default.yaml `adversary:`: 4 AUVs, surge channel, knots at 68, 72, 76,
/// 80 s, window 6 s; the state at 67.99 s is cached): one simulation J(p) in double, one
/// AutoDiff pass of 8 directions, and one full gradient (2 passes for the 16 variables).
/// gradient_cost_in_simulations = (time of a gradient) / (time of a simulation) is the
/// figure `auvform adversary` measures at run time and counts against the budget.
///
///   build/bench/adversary_bench --benchmark_min_time=2

#include <benchmark/benchmark.h>

#include "adversary/search.hpp"
#include "scenario/scenario.hpp"

namespace auvform {
namespace adversary {
namespace {

const AdversaryProblem& DefaultProblem() {
  static const AdversaryProblem problem = [] {
    const Scenario sc = LoadBuiltinScenario();
    IntegratorSettings integrator = sc.integrator;
    integrator.t_final = 80.0;
    return AdversaryProblem(sc.fleet, sc.formation, integrator, AdversaryConfig{});
  }();
  return problem;
}

void BM_Simulation(benchmark::State& state) {
  const AdversaryProblem& problem = DefaultProblem();
  const Eigen::VectorXd p = StartPoint(problem, 1, 0);
  for (auto _ : state) benchmark::DoNotOptimize(problem.Evaluate<double>(p));
}
BENCHMARK(BM_Simulation)->Unit(benchmark::kMillisecond);

void BM_AutoDiffPass(benchmark::State& state) {
  const AdversaryProblem& problem = DefaultProblem();
  VecX<AutoDiff> p;
  optim::SeedChunk(StartPoint(problem, 1, 0), 0, &p);
  for (auto _ : state) benchmark::DoNotOptimize(problem.Evaluate<AutoDiff>(p).value());
}
BENCHMARK(BM_AutoDiffPass)->Unit(benchmark::kMillisecond);

void BM_Gradient(benchmark::State& state) {
  const AdversaryProblem& problem = DefaultProblem();
  const Eigen::VectorXd p = StartPoint(problem, 1, 0);
  Eigen::VectorXd g;
  auto f = [&](const VecX<AutoDiff>& x) { return problem.Evaluate<AutoDiff>(x); };
  for (auto _ : state) benchmark::DoNotOptimize(optim::AutoDiffGradient(f, p, &g));
  state.counters["variables"] = problem.size();
}
BENCHMARK(BM_Gradient)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace adversary
}  // namespace auvform

BENCHMARK_MAIN();
