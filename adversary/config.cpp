#include "adversary/config.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstring>
#include <sstream>

namespace auvform {
namespace adversary {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

bool IsMultiple(double value, double step) {
  const double ratio = value / step;
  return std::fabs(ratio - std::round(ratio)) <= 1e-9 * std::max(1.0, ratio);
}

std::optional<ConfigProblem> CheckTimes(const AdversaryConfig& c, const IntegratorSettings& in) {
  if (in.method != IntegratorSettings::Method::kRk4) {
    return ConfigProblem{"integrator.method",
                         "the adversary differentiates the fixed-step integrator: needs rk4"};
  }
  const std::string dt = " (integrator.dt = " + Num(in.dt) + " s)";
  if (!(c.start >= 0) || !IsMultiple(c.start, in.dt)) {
    return ConfigProblem{"adversary.start", "start = " + Num(c.start) +
                                                " s must be >= 0 and a multiple of dt" + dt};
  }
  if (!(c.horizon > c.start) || c.horizon > in.t_final * (1 + 1e-12) ||
      !IsMultiple(c.horizon, in.dt)) {
    return ConfigProblem{"adversary.horizon",
                         "horizon = " + Num(c.horizon) + " s must lie in (start = " +
                             Num(c.start) + " s, integrator.t_final = " + Num(in.t_final) +
                             " s] and be a multiple of dt" + dt};
  }
  if (!(c.knot_dt > 0) || !IsMultiple(c.horizon - c.start, c.knot_dt)) {
    return ConfigProblem{"adversary.knot_dt",
                         "knot_dt = " + Num(c.knot_dt) + " s must be > 0 and divide horizon - "
                         "start = " + Num(c.horizon - c.start) + " s"};
  }
  if (c.KnotCount() > 10001) {
    return ConfigProblem{"adversary.knot_dt", "at most 10001 control points per channel"};
  }
  if (!(c.window > 0) || c.window > (c.horizon - c.start) * (1 + 1e-12) ||
      !IsMultiple(c.window, in.dt)) {
    return ConfigProblem{"adversary.window",
                         "window = " + Num(c.window) + " s must lie in (0, horizon - start = " +
                             Num(c.horizon - c.start) + " s] and be a multiple of dt" + dt};
  }
  return std::nullopt;
}

std::optional<ConfigProblem> CheckSelection(const AdversaryConfig& c, const Fleet& fleet) {
  const int n = static_cast<int>(fleet.size());
  std::vector<int> seen;
  for (int v : c.vehicles) {
    if (v < 0 || v >= n) {
      return ConfigProblem{"adversary.vehicles", "vehicle index " + std::to_string(v) +
                                                     " does not exist (0.." +
                                                     std::to_string(n - 1) + ")"};
    }
    if (std::count(c.vehicles.begin(), c.vehicles.end(), v) > 1) {
      return ConfigProblem{"adversary.vehicles", "vehicle " + fleet[v].name + " listed twice"};
    }
  }
  if (c.channels.empty()) return ConfigProblem{"adversary.channels", "select at least one channel"};
  for (int k : c.channels) {
    if (k < 0 || k > 4) return ConfigProblem{"adversary.channels", "unknown channel index"};
    if (std::count(c.channels.begin(), c.channels.end(), k) > 1) {
      return ConfigProblem{"adversary.channels",
                           std::string("channel ") + kDisturbanceNames[k] + " listed twice"};
    }
    for (int v : c.SelectedVehicles(n)) {
      const double bound = fleet[static_cast<std::size_t>(v)].disturbance.bound[k];
      if (!std::isfinite(bound) || !(bound > 0)) {
        return ConfigProblem{"adversary.channels",
                             "channel " + std::string(kDisturbanceNames[k]) + " of vehicle " +
                                 fleet[v].name + " has no finite bound d_bar > 0 (set "
                                 "disturbance.bound): the search needs |d| <= d_bar"};
      }
    }
  }
  return std::nullopt;
}

std::optional<ConfigProblem> CheckSettings(const AdversaryConfig& c) {
  if (c.peak_exponent < 1 || c.peak_exponent > 64) {
    return ConfigProblem{"adversary.peak_exponent", "an integer in 1..64"};
  }
  if (c.starts < 1 || c.starts > 1000) return ConfigProblem{"adversary.starts", "an integer in 1..1000"};
  if (!(c.budget > 0) || !std::isfinite(c.budget)) {
    return ConfigProblem{"adversary.budget", "a positive number of seconds"};
  }
  if (c.max_iter < 1) return ConfigProblem{"adversary.max_iter", "an integer >= 1"};
  if (c.checkpoint_steps < 0) {
    return ConfigProblem{"adversary.checkpoint_steps", "an integer >= 0 (0: one tape)"};
  }
  if (!(c.initial_offset >= 0) || !std::isfinite(c.initial_offset)) {
    return ConfigProblem{"adversary.initial_offset", "a number >= 0 (m)"};
  }
  if (!(c.parameter_perturbation >= 0) || !(c.parameter_perturbation < 1)) {
    return ConfigProblem{"adversary.parameter_perturbation", "a number in [0, 1) (-)"};
  }
  if (c.gradient_method == GradientMethod::kAdjoint && c.parameter_perturbation > 0) {
    return ConfigProblem{"adversary.gradient_method",
                         "adjoint does not cover parameter_perturbation > 0: use auto, reverse "
                         "or forward"};
  }
  if (!c.rate_limit.empty()) {
    if (c.rate_limit.size() != 5) {
      return ConfigProblem{"adversary.rate_limit", "5 numbers > 0, one per channel u, v, w, q, r (N/s, N/s, N/s, "
                                                   "N*m/s, N*m/s)"};
    }
    for (double r : c.rate_limit) {
      if (!(r > 0) || !std::isfinite(r)) {
        return ConfigProblem{"adversary.rate_limit", "every rate limit must be a finite number > 0 (N/s or N*m/s)"};
      }
    }
  }
  return std::nullopt;
}

}  // namespace

const char* GradientMethodName(GradientMethod method) {
  switch (method) {
    case GradientMethod::kAuto: return "auto";
    case GradientMethod::kReverse: return "reverse";
    case GradientMethod::kAdjoint: return "adjoint";
    default: return "forward";
  }
}

GradientMethod ResolveGradientMethod(GradientMethod method, int n, bool adjoint_applies) {
  if (method != GradientMethod::kAuto) return method;
  if (adjoint_applies) return GradientMethod::kAdjoint;
  return n > kReverseFromVariables ? GradientMethod::kReverse : GradientMethod::kForward;
}

const char* ObjectiveName(ObjectiveKind kind) {
  switch (kind) {
    case ObjectiveKind::kMean: return "mean";
    case ObjectiveKind::kTerminal: return "terminal";
    case ObjectiveKind::kPeak: return "peak";
    case ObjectiveKind::kLate: return "late";
  }
  return "mean";
}

std::optional<ObjectiveKind> ParseObjective(const std::string& text) {
  for (ObjectiveKind k : {ObjectiveKind::kMean, ObjectiveKind::kTerminal, ObjectiveKind::kPeak, ObjectiveKind::kLate}) {
    if (text == ObjectiveName(k)) return k;
  }
  return std::nullopt;
}

int ChannelIndex(const std::string& name) {
  for (int k = 0; k < 5; ++k) {
    if (name == kDisturbanceNames[k]) return k;
  }
  return -1;
}

std::vector<int> AdversaryConfig::SelectedVehicles(int vehicle_count) const {
  if (!vehicles.empty()) return vehicles;
  std::vector<int> all(static_cast<std::size_t>(vehicle_count));
  for (int i = 0; i < vehicle_count; ++i) all[static_cast<std::size_t>(i)] = i;
  return all;
}

int AdversaryConfig::KnotCount() const {
  return static_cast<int>(std::llround((horizon - start) / knot_dt)) + 1;
}

double AdversaryConfig::KnotStepLimit(int channel) const {
  if (rate_limit.empty()) return std::numeric_limits<double>::infinity();
  return rate_limit.at(static_cast<std::size_t>(channel)) * knot_dt;
}

std::optional<ConfigProblem> CheckConfig(const AdversaryConfig& config, const Fleet& fleet,
                                         const IntegratorSettings& integrator) {
  if (auto p = CheckTimes(config, integrator)) return p;
  if (auto p = CheckSelection(config, fleet)) return p;
  return CheckSettings(config);
}

}  // namespace adversary
}  // namespace auvform
