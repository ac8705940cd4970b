// Vehicle sections of a scenario: params, limits, disturbance, open_loop (theory §1).
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "scenario/scenario_parts.hpp"

namespace auvform::scenario_detail {

Layered Layered::Of(const NodeReader& vehicle, const std::optional<NodeReader>& defaults,
                    const std::string& key) {
  return Layered(vehicle.Find(key), defaults ? defaults->Find(key) : std::nullopt);
}

std::optional<NodeReader> Layered::Find(const std::string& key) const {
  if (own_) {
    if (auto v = own_->Find(key)) return v;
  }
  if (fallback_) return fallback_->Find(key);
  return std::nullopt;
}

void Layered::CheckKeys(const std::vector<std::string>& allowed) const {
  if (own_) own_->CheckKeys(allowed);
  if (fallback_) fallback_->CheckKeys(allowed);
}

double NumberOr(const Layered& s, const std::string& key, const NumberRule& rule,
                double fallback) {
  const auto v = s.Find(key);
  return v ? v->Number(rule) : fallback;
}

double NumberOr(const NodeReader& s, const std::string& key, const NumberRule& rule,
                double fallback) {
  const auto v = s.Find(key);
  return v ? v->Number(rule) : fallback;
}

namespace {

std::vector<std::string> ParamKeys() {
  std::vector<std::string> keys;
  for (const AuvParamSpec& e : kAuvParams) keys.push_back(e.key);
  return keys;
}

NumberRule ParamRule(const AuvParamSpec& e) { return e.positive ? Positive(e.unit) : NonNegative(e.unit); }

}  // namespace

AuvParams<double> ReadParams(const Layered& s) {
  AuvParams<double> p;
  if (s.Empty()) return p;
  s.CheckKeys(ParamKeys());
  for (const AuvParamSpec& e : kAuvParams) p.*e.field = NumberOr(s, e.key, ParamRule(e), p.*e.field);
  return p;
}

UncertaintyClass ReadUncertainty(const Layered& s) {
  UncertaintyClass c;
  if (s.Empty()) return c;
  s.CheckKeys(ParamKeys());
  const std::string expected =
      "a relative half-width in [0, 1) or [lo, hi] with -1 < lo <= 0 <= hi (-)";
  for (int k = 0; k < kAuvParamCount; ++k) {
    const auto n = s.Find(kAuvParams[k].key);
    if (!n) continue;
    double lo = 0.0, hi = 0.0;
    if (n->IsSequence()) {
      if (n->node().size() != 2) n->Fail(expected);
      const std::vector<double> pair = n->Numbers(AnyNumber("-"), 2);
      lo = pair[0];
      hi = pair[1];
    } else {
      NumberRule half = NonNegative("-");
      half.hi = 1.0;
      half.hi_open = true;
      if (!half.Accepts(n->Number(AnyNumber("-")))) n->Fail(expected);
      hi = n->Number(half);
      lo = -hi;
    }
    if (!(lo > -1.0 && lo <= 0.0 && hi >= 0.0 && std::isfinite(hi))) n->Fail(expected);
    c.lo[static_cast<std::size_t>(k)] = lo;
    c.hi[static_cast<std::size_t>(k)] = hi;
  }
  return c;
}

AuvParams<double> ReadPlant(const Layered& s, const AuvParams<double>& nominal,
                            const UncertaintyClass& c) {
  AuvParams<double> p = nominal;
  if (s.Empty()) return p;
  s.CheckKeys(ParamKeys());
  for (int k = 0; k < kAuvParamCount; ++k) {
    const AuvParamSpec& e = kAuvParams[k];
    const auto n = s.Find(e.key);
    if (!n) continue;
    const double value = n->Number(ParamRule(e));
    const double base = nominal.*e.field;
    const double lo = c.lo[static_cast<std::size_t>(k)], hi = c.hi[static_cast<std::size_t>(k)];
    // The class in the products' own rounding: p̂(1 + lo) ≤ p ≤ p̂(1 + hi).
    if (!(value >= base * (1.0 + lo) && value <= base * (1.0 + hi))) {
      n->Fail("a value in [" + PlainDecimal(base * (1.0 + lo)) + ", " + PlainDecimal(base * (1.0 + hi)) + "] " +
              e.unit + ": params." + e.key + " = " + PlainDecimal(base) + " " + e.unit + " with uncertainty." +
              e.key + " = [" + PlainDecimal(lo) + ", " + PlainDecimal(hi) + "]");
    }
    p.*e.field = value;
  }
  return p;
}

ActuatorLimits ReadLimits(const Layered& s) {
  ActuatorLimits l;
  if (s.Empty()) return l;
  s.CheckKeys({"tau_u", "tau_q", "tau_r"});
  l.tau_u = NumberOr(s, "tau_u", Positive("N"), l.tau_u);
  l.tau_q = NumberOr(s, "tau_q", Positive("N·m"), l.tau_q);
  l.tau_r = NumberOr(s, "tau_r", Positive("N·m"), l.tau_r);
  return l;
}

namespace {

const char* const kDisturbanceUnit[5] = {"N", "N", "N", "N·m", "N·m"};
const char* const kChannels[5] = {"u", "v", "w", "q", "r"};

SinusoidSignal ReadSinusoids(const NodeReader& n, const std::string& unit) {
  n.CheckKeys({"type", "offset", "terms"});
  SinusoidSignal s;
  s.offset = NumberOr(n, "offset", AnyNumber(unit), 0.0);
  const auto terms = n.Get("terms", "a list of {amplitude, frequency, phase}");
  for (const auto& t : terms.Items("a list of {amplitude, frequency, phase}")) {
    t.CheckKeys({"amplitude", "frequency", "phase"});
    SinusoidSignal::Term term;
    term.amplitude = t.Get("amplitude", AnyNumber(unit).Expected()).Number(AnyNumber(unit));
    term.frequency = t.Get("frequency", "a number (rad/s)").Number(AnyNumber("rad/s"));
    term.phase = NumberOr(t, "phase", AnyNumber("rad"), 0.0);
    s.terms.push_back(term);
  }
  return s;
}

GaussMarkovSignal ReadGaussMarkov(const NodeReader& n, const std::string& unit, double horizon,
                                  std::uint64_t derived_seed) {
  n.CheckKeys({"type", "sigma", "time_constant", "sample_dt", "mean", "initial", "seed"});
  GaussMarkovSignal g;
  g.sigma = n.Get("sigma", NonNegative(unit).Expected()).Number(NonNegative(unit));
  g.time_constant = n.Get("time_constant", "a positive number (s)").Number(Positive("s"));
  g.sample_dt = NumberOr(n, "sample_dt", Positive("s"), g.sample_dt);
  if (horizon / g.sample_dt > 1e7) {
    n.Get("sample_dt", "").Fail("at most 1e7 samples over t_final (a larger sample_dt)");
  }
  g.mean = NumberOr(n, "mean", AnyNumber(unit), 0.0);
  g.initial = NumberOr(n, "initial", AnyNumber(unit), 0.0);
  const auto seed = n.Find("seed");
  g.seed = seed ? seed->Unsigned() : derived_seed;
  return g;
}

SignalSpec ReadSignal(const NodeReader& n, const std::string& unit, double horizon,
                      std::uint64_t derived_seed) {
  const std::string type = n.Get("type", "one of: constant, sinusoids, piecewise_linear, "
                                         "gauss_markov")
                               .Choice({"constant", "sinusoids", "piecewise_linear",
                                        "gauss_markov"});
  if (type == "constant") {
    n.CheckKeys({"type", "value"});
    return ConstantSignal{n.Get("value", AnyNumber(unit).Expected()).Number(AnyNumber(unit))};
  }
  if (type == "sinusoids") return ReadSinusoids(n, unit);
  if (type == "piecewise_linear") {
    n.CheckKeys({"type", "knot_dt", "points"});
    PiecewiseLinearSignal<double> p;
    p.knot_dt = n.Get("knot_dt", "a positive number (s)").Number(Positive("s"));
    p.points = n.Get("points", "a list of numbers").Numbers(AnyNumber(unit), 0, 1);
    return p;
  }
  return ReadGaussMarkov(n, unit, horizon, derived_seed);
}

}  // namespace

VehicleDisturbance ReadDisturbance(const Layered& s, double horizon, std::uint64_t seed,
                                   int vehicle) {
  VehicleDisturbance d;
  d.bound.setZero();
  if (s.Empty()) return d;
  s.CheckKeys({"bound", "u", "v", "w", "q", "r"});
  const auto bound = s.Find("bound");
  if (bound) {
    const std::vector<double> b = bound->Numbers(NonNegative("N, N, N, N·m, N·m"), 5);
    for (int k = 0; k < 5; ++k) d.bound[k] = b[static_cast<std::size_t>(k)];
  }
  for (int k = 0; k < 5; ++k) {
    const auto channel = s.Find(kChannels[k]);
    if (!channel) continue;
    if (!bound) {
      s.Primary().Get("bound", "5 numbers >= 0 (N, N, N, N·m, N·m): the bound d̄ of each "
                               "channel, required when a channel is given");
    }
    const SignalSpec spec = ReadSignal(*channel, kDisturbanceUnit[k], horizon,
                                       DeriveSeed(seed, static_cast<std::uint64_t>(vehicle),
                                                  static_cast<std::uint64_t>(k)));
    try {
      d.channel[k] = DisturbanceChannel(spec, d.bound[k], horizon);
    } catch (const std::invalid_argument& e) {
      channel->Fail("a signal within its bound d̄ = " + FormatNumber(d.bound[k]) + " " + kDisturbanceUnit[k] + " (" + e.what() + ")");
    }
  }
  return d;
}

namespace {

TorqueSignal ReadTorque(const NodeReader& n, const std::string& unit) {
  const std::string type = n.Get("type", "one of: constant, step, sinusoid, table")
                               .Choice({"constant", "step", "sinusoid", "table"});
  const NumberRule any = AnyNumber(unit);
  if (type == "constant") {
    n.CheckKeys({"type", "value"});
    return ConstantSignal{n.Get("value", any.Expected()).Number(any)};
  }
  if (type == "step") {
    n.CheckKeys({"type", "time", "before", "after"});
    StepSignal s;
    s.time = n.Get("time", "a number >= 0 (s)").Number(NonNegative("s"));
    s.before = NumberOr(n, "before", any, 0.0);
    s.after = n.Get("after", any.Expected()).Number(any);
    return s;
  }
  if (type == "sinusoid") {
    n.CheckKeys({"type", "offset", "amplitude", "frequency", "phase"});
    SinusoidSignal s;
    s.offset = NumberOr(n, "offset", any, 0.0);
    SinusoidSignal::Term term;
    term.amplitude = n.Get("amplitude", any.Expected()).Number(any);
    term.frequency = n.Get("frequency", "a number (rad/s)").Number(AnyNumber("rad/s"));
    term.phase = NumberOr(n, "phase", AnyNumber("rad"), 0.0);
    s.terms.push_back(term);
    return s;
  }
  n.CheckKeys({"type", "times", "values"});
  TableSignal tab;
  const auto times = n.Get("times", "a list of strictly increasing times (s)");
  tab.times = times.Numbers(AnyNumber("s"), 0, 1);
  for (std::size_t i = 1; i < tab.times.size(); ++i) {
    if (!(tab.times[i] > tab.times[i - 1])) {
      times.Items("")[i].Fail("a time greater than the previous one " +
                              times.Items("")[i - 1].node().Scalar() + " (s)");
    }
  }
  const auto values = n.Get("values", "a list of numbers");
  tab.values = values.Numbers(any, tab.times.size());
  return tab;
}

}  // namespace

OpenLoopController::Vehicle ReadOpenLoop(const Layered& s) {
  OpenLoopController::Vehicle v;
  for (auto& c : v.channel) c = ConstantSignal{0.0};
  if (s.Empty()) return v;
  const char* const keys[3] = {"tau_u", "tau_q", "tau_r"};
  const char* const units[3] = {"N", "N·m", "N·m"};
  s.CheckKeys({"tau_u", "tau_q", "tau_r"});
  for (int k = 0; k < 3; ++k) {
    if (const auto n = s.Find(keys[k])) v.channel[k] = ReadTorque(*n, units[k]);
  }
  return v;
}

}  // namespace auvform::scenario_detail
