// Test-only libm replacements (tests/verification/libm_fault.hpp).
#include "tests/verification/libm_fault.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cstring>
#include <stdexcept>

namespace {

using Function = double (*)(double);

struct Fault {
  std::atomic<bool> armed{false};
  const char* function{""};
  bool every{false};
  double at{0.0};
  double factor{1.0};
  std::atomic<long> hits{0};
};

Fault& TheFault() {
  static Fault fault;
  return fault;
}

/// libm's own definition (the next one after this program's).
Function Libm(const char* name) {
  void* f = dlsym(RTLD_NEXT, name);
  if (f == nullptr) throw std::runtime_error(std::string("libm_fault: no libm ") + name);
  return reinterpret_cast<Function>(f);
}

double Evaluate(const char* name, Function libm, double x) {
  const double y = libm(x);
  Fault& fault = TheFault();
  if (!fault.armed.load() || std::strcmp(fault.function, name) != 0 || !(fault.every || x == fault.at)) return y;
  ++fault.hits;
  return y * fault.factor;
}

}  // namespace

extern "C" double tanh(double x) noexcept {
  static const Function libm = Libm("tanh");
  return Evaluate("tanh", libm, x);
}

extern "C" double cos(double x) noexcept {
  static const Function libm = Libm("cos");
  return Evaluate("cos", libm, x);
}

extern "C" double log1p(double x) noexcept {
  static const Function libm = Libm("log1p");
  return Evaluate("log1p", libm, x);
}

namespace auvform {
namespace test {

ScopedLibmFault::ScopedLibmFault(const char* function, std::optional<double> at, double factor) {
  Fault& fault = TheFault();
  if (fault.armed.load()) throw std::logic_error("libm_fault: a fault is armed already");
  fault.function = function;
  fault.every = !at.has_value();
  fault.at = at.value_or(0.0);
  fault.factor = factor;
  fault.armed = true;
}

ScopedLibmFault::~ScopedLibmFault() { TheFault().armed = false; }

long ScopedLibmFault::Hits() { return TheFault().hits.load(); }

}  // namespace test
}  // namespace auvform
