#include "controller/open_loop.hpp"

#include <algorithm>
#include <cmath>

namespace auvform {
namespace {

struct EvalAt {
  double t;
  double operator()(const ConstantSignal& c) const { return c.value; }
  double operator()(const StepSignal& s) const { return t < s.time ? s.before : s.after; }
  double operator()(const SinusoidSignal& s) const {
    double v = s.offset;
    for (const auto& term : s.terms) v += term.amplitude * std::sin(term.frequency * t + term.phase);
    return v;
  }
  double operator()(const TableSignal& tab) const {
    if (tab.times.empty()) return 0.0;
    if (t <= tab.times.front()) return tab.values.front();
    if (t >= tab.times.back()) return tab.values.back();
    const auto it = std::upper_bound(tab.times.begin(), tab.times.end(), t);
    const auto k = static_cast<std::size_t>(it - tab.times.begin());
    const double t0 = tab.times[k - 1], t1 = tab.times[k];
    const double a = (t - t0) / (t1 - t0);
    return tab.values[k - 1] * (1.0 - a) + tab.values[k] * a;
  }
};

}  // namespace

double EvalTorqueSignal(const TorqueSignal& signal, double t) {
  return std::visit(EvalAt{t}, signal);
}

}  // namespace auvform
