/// @file
/// The double control law allocates nothing on the heap: the closed-loop derivative
/// (controller of theory §4, saturation, plant) evaluated on preallocated vectors with
/// Eigen's run-time malloc guard armed and with global operator new counted.
///
/// EIGEN_RUNTIME_NO_MALLOC and an always-on eigen_assert must precede every Eigen
/// include, so this file is its own test executable. A tripped malloc guard is recorded
/// (with a backtrace of the first one) instead of aborting.

#include <execinfo.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

namespace no_malloc {
inline std::atomic<int> eigen_failures{0};
inline std::string first_failure;
inline void* first_trace[64];
inline int first_trace_size = 0;
inline void RecordEigenFailure(const char* condition) {
  if (eigen_failures++ == 0) {
    first_failure = condition;  // runs with the guard armed only on a failure path
    first_trace_size = backtrace(first_trace, 64);
  }
}
inline std::atomic<bool> counting{false};
inline std::atomic<long> news{0};
}  // namespace no_malloc

#define EIGEN_RUNTIME_NO_MALLOC
// Eigen's malloc guard is recorded (so the test can say where it fired); any other
// failed Eigen assertion traps (the condition text is a literal, so g++ folds the test).
#define eigen_assert(x)                                                          \
  do {                                                                           \
    if (!(x)) {                                                                  \
      if (__builtin_strstr(#x, "heap allocation is forbidden") != nullptr) {     \
        ::no_malloc::RecordEigenFailure(#x);                                     \
      } else {                                                                   \
        __builtin_trap();                                                        \
      }                                                                          \
    }                                                                            \
  } while (false)

void* operator new(std::size_t n) {
  if (no_malloc::counting.load(std::memory_order_relaxed)) ++no_malloc::news;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
// The replacement operator new above allocates with malloc, so free is the matching
// release; g++ cannot see that through the replacement and would warn.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

#include <catch2/catch.hpp>

#include <sstream>

#include "tests/controller/default_scenario.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace no_malloc_test_file {

std::string FirstFailureTrace() {
  std::ostringstream s;
  s << no_malloc::first_failure << "\n";
  char** symbols = backtrace_symbols(no_malloc::first_trace, no_malloc::first_trace_size);
  for (int k = 0; symbols && k < no_malloc::first_trace_size; ++k) s << "  " << symbols[k] << "\n";
  std::free(symbols);
  return s.str();
}

/// Runs `body` with Eigen's malloc guard armed and operator new counted; checks both
/// stayed silent.
template <class Body>
void CheckNoHeap(const char* what, Body&& body) {
  no_malloc::eigen_failures = 0;
  no_malloc::news = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  no_malloc::counting = true;
  body();
  no_malloc::counting = false;
  Eigen::internal::set_is_malloc_allowed(true);
  INFO(what);
  INFO("first Eigen failure: " << (no_malloc::eigen_failures ? FirstFailureTrace() : "none"));
  CHECK(no_malloc::eigen_failures == 0);
  CHECK(no_malloc::news == 0);
}

/// The guard works: a dynamic Eigen allocation and a std::string are both caught.
TEST_CASE("the heap guards of this test catch an allocation", "[controller][malloc]") {
  no_malloc::eigen_failures = 0;
  no_malloc::news = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  no_malloc::counting = true;
  Eigen::VectorXd v(100);
  std::string* s = new std::string(100, 'x');
  no_malloc::counting = false;
  Eigen::internal::set_is_malloc_allowed(true);
  delete s;
  CHECK(no_malloc::eigen_failures >= 1);
  CHECK(no_malloc::news >= 1);
  CHECK(v.size() == 100);
}

void CheckScenario(const test::FormationScenario& sc, const char* name) {
  const test::FormationSystem sys = test::MakeSystem(sc);
  Eigen::VectorXd y = sys.InitialState();
  Simulate(sys, &y, test::DefaultIntegrator(20.0), nullptr);  // a state with adapted estimates
  Eigen::VectorXd dy(y.size()), k[4], tmp(y.size());
  for (auto& ki : k) ki.resize(y.size());
  FleetProbe probe(static_cast<std::size_t>(sys.vehicle_count()));
  INFO(name);
  CheckNoHeap("CalcDerivative without probe", [&] {
    for (int n = 0; n < 10; ++n) sys.CalcDerivative(20.0 + 0.01 * n, y, &dy, nullptr);
  });
  CheckNoHeap("CalcDerivative with a probe", [&] { sys.CalcDerivative(20.0, y, &dy, &probe); });
  CheckNoHeap("an RK4 step and the post-step rescale", [&] {
    Rk4Step(sys, 20.0, 0.01, &y, k, &tmp);
    sys.PostStep(&y);
  });
  CHECK(dy.allFinite());
}

TEST_CASE("the double closed-loop derivative does not allocate", "[controller][malloc]") {
  CheckScenario(test::DefaultScenario(40.0), "default scenario");
  test::FormationScenario rotating = test::DefaultScenario(40.0);
  for (auto& v : rotating.formation.vehicles) v.rotating_offset = true;
  CheckScenario(rotating, "rotating offsets");
  test::FormationScenario no_nn = test::DefaultScenario(40.0);
  for (auto& v : no_nn.formation.vehicles) v.nn_enabled = false;
  CheckScenario(no_nn, "NN off");
}

}  // namespace no_malloc_test_file
}  // namespace auvform
