/// @file
/// Cost of the checker's two interval arithmetics (docs/theory.md §9.7): `Interval` (Boost
/// with exact error terms, common/interval_rounding.hpp) and `ArbInterval` (every rounding
/// by Arb), per operation and on the 3×3 rotation products the O3 leaves are made of.
/// The certificate checker evaluates every leaf in both, so the ratio ArbInterval/Interval
/// is what re-checking costs beyond verify's own enclosures.
///
///   build/bench/interval_bench --benchmark_min_time=0.2

#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"

namespace auvform {
namespace {

template <class T>
T Box(double lo, double hi) {
  return T(lo, hi);
}

template <class T>
void BM_Add(benchmark::State& state) {
  T x = Box<T>(0.1, 0.3), y = Box<T>(-2.0, 1.5);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x + y);
  }
}

/// One product per straddling case: positive × positive, positive × straddling, both straddling.
template <class T>
void BM_Mul(benchmark::State& state) {
  const T p = Box<T>(0.1, 0.3), q = Box<T>(1.2, 4.5), s = Box<T>(-2.0, 1.5);
  for (auto _ : state) {
    benchmark::DoNotOptimize(p * q);
    benchmark::DoNotOptimize(p * s);
    benchmark::DoNotOptimize(s * s);
  }
  state.SetItemsProcessed(3 * state.iterations());
}

template <class T>
void BM_Div(benchmark::State& state) {
  const T p = Box<T>(0.1, 0.3), q = Box<T>(1.2, 4.5);
  for (auto _ : state) {
    benchmark::DoNotOptimize(p / q);
  }
}

/// sin and cos of one angle box, as a rotation takes them (the argument moves every step).
template <class T>
void BM_SinCos(benchmark::State& state) {
  double c = 0.1;
  for (auto _ : state) {
    const T a = Box<T>(c, c + 0.01);
    benchmark::DoNotOptimize(sin(a));
    benchmark::DoNotOptimize(cos(a));
    c += 1e-7;
  }
}

/// Rᵀ R + R for a 3×3 interval matrix: the shape of the Gram products of the O3 leaves.
template <class T>
void BM_Gram3(benchmark::State& state) {
  Eigen::Matrix<T, 3, 3> r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = Box<T>(0.1 * (i - j) - 0.05, 0.1 * (i - j) + 0.05);
  }
  for (auto _ : state) {
    Eigen::Matrix<T, 3, 3> g = r.transpose() * r + r;
    benchmark::DoNotOptimize(g);
  }
}

BENCHMARK_TEMPLATE(BM_Add, Interval);
BENCHMARK_TEMPLATE(BM_Add, ArbInterval);
BENCHMARK_TEMPLATE(BM_Mul, Interval);
BENCHMARK_TEMPLATE(BM_Mul, ArbInterval);
BENCHMARK_TEMPLATE(BM_Div, Interval);
BENCHMARK_TEMPLATE(BM_Div, ArbInterval);
BENCHMARK_TEMPLATE(BM_SinCos, Interval);
BENCHMARK_TEMPLATE(BM_SinCos, ArbInterval);
BENCHMARK_TEMPLATE(BM_Gram3, Interval);
BENCHMARK_TEMPLATE(BM_Gram3, ArbInterval);

}  // namespace
}  // namespace auvform

BENCHMARK_MAIN();
