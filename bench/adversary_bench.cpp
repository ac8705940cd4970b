/// @file
/// Cost of the worst-case disturbance search of theory §7 on its default problem
/// (scenarios/paper_default.yaml `adversary:`: 4 AUVs, surge channel, knots at 68, 72, 76,
/// 80 s, window 6 s; the state at 67.99 s is cached): one simulation J(p) in double, one
/// AutoDiff pass of 8 directions, and one full gradient (2 passes for the 16 variables).
/// gradient_cost_in_simulations = (time of a gradient) / (time of a simulation) is the
/// figure `auvform adversary` measures at run time and counts against the budget. Then the
/// reverse-mode gradient on this problem and on an 820-variable one.
///
///   build/bench/adversary_bench --benchmark_min_time=2

#include <benchmark/benchmark.h>

#include <chrono>

#include "adversary/heap.hpp"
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

/// The same problem on every channel of every vehicle over [40, 80] s with 1-s knots: 820
/// variables, the size where reverse mode pays (docs/theory.md §7.3).
const AdversaryProblem& WideProblem() {
  static const AdversaryProblem problem = [] {
    const Scenario sc = LoadBuiltinScenario();
    IntegratorSettings integrator = sc.integrator;
    integrator.t_final = 80.0;
    AdversaryConfig c;
    c.start = 40.0;
    c.knot_dt = 1.0;
    c.channels = {0, 1, 2, 3, 4};
    return AdversaryProblem(sc.fleet, sc.formation, integrator, c);
  }();
  return problem;
}

/// A gradient method's cost: the counter `simulations` is the gradient's wall time over one
/// simulation's of the same problem.
template <class Gradient>
void GradientCost(benchmark::State& state, const AdversaryProblem& problem, Gradient gradient) {
  const Eigen::VectorXd p = StartPoint(problem, 1, 0);
  Eigen::VectorXd g;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 3; ++k) benchmark::DoNotOptimize(problem.Evaluate<double>(p));
  const double simulation =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 3.0;
  double total = 0.0;
  long runs = 0;
  for (auto _ : state) {
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(gradient(p, &g));
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    ++runs;
  }
  state.counters["variables"] = problem.size();
  state.counters["simulations"] = total / static_cast<double>(runs) / simulation;
}

/// Reverse-mode gradients (ADOL-C, checkpoint blocks of `checkpoint_steps` = the argument).
void ReverseGradient(benchmark::State& state, const AdversaryProblem& problem) {
  GradientCost(state, problem, [&](const Eigen::VectorXd& p, Eigen::VectorXd* g) {
    return problem.ReverseGradient(p, g, state.range(0));
  });
}
void BM_ReverseGradient(benchmark::State& state) { ReverseGradient(state, DefaultProblem()); }
BENCHMARK(BM_ReverseGradient)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond);
void BM_ReverseGradientWide(benchmark::State& state) { ReverseGradient(state, WideProblem()); }
BENCHMARK(BM_ReverseGradientWide)->Arg(20)->Unit(benchmark::kMillisecond);

/// The hand-derived adjoint (target: at most 5 simulations at 800 or more
/// variables); the argument is `block_steps` (0: every stage stored at once).
void AdjointGradient(benchmark::State& state, const AdversaryProblem& problem) {
  GradientCost(state, problem, [&](const Eigen::VectorXd& p, Eigen::VectorXd* g) {
    return problem.AdjointGradient(p, g, state.range(0));
  });
}
void BM_AdjointGradient(benchmark::State& state) { AdjointGradient(state, DefaultProblem()); }
BENCHMARK(BM_AdjointGradient)->Arg(0)->Unit(benchmark::kMillisecond);
void BM_AdjointGradientWide(benchmark::State& state) { AdjointGradient(state, WideProblem()); }
BENCHMARK(BM_AdjointGradientWide)->Arg(0)->Arg(500)->Unit(benchmark::kMillisecond);


}  // namespace
}  // namespace adversary
}  // namespace auvform

// The allocator setting of the CLI (app/main.cpp, adversary/heap.hpp), so that the
// reverse-mode figures are those of `auvform adversary`.
int main(int argc, char** argv) {
  auvform::adversary::KeepLargeBuffersInHeap();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
