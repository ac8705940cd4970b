#pragma once
/// @file
/// Test-only: one of glibc's elementary functions made wrong on purpose, to show that a
/// mis-rounded function in one arithmetic is caught by the other. Boost.Interval's
/// elementary functions call libm (common/interval.hpp); Arb's do not
/// (common/arb_interval.hpp). libm_fault.cpp defines `tanh`, `cos` and `log1p` in this test
/// program, which the linker prefers to libm.so's; unarmed they forward to libm's.
/// Nothing outside tests/verification links it: the auvform program never sees it.

#include <optional>

namespace auvform {
namespace test {

/// While alive, libm's `function` ("tanh", "cos" or "log1p") returns its true value times
/// `factor` at the argument `at` (every argument when `at` is empty). Not nestable.
class ScopedLibmFault {
 public:
  ScopedLibmFault(const char* function, std::optional<double> at, double factor);
  ~ScopedLibmFault();
  ScopedLibmFault(const ScopedLibmFault&) = delete;
  ScopedLibmFault& operator=(const ScopedLibmFault&) = delete;

  /// How often the fault changed a result so far (a test can see it was reached).
  static long Hits();
};

}  // namespace test
}  // namespace auvform
