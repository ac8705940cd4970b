// O7: region certificate of the saturated core loop of theory §6 — a certificate for the
// SIMPLIFIED loop (one ζ axis, nominal model, NN off, ρ̂ = 0, |d| ≤ d̄):
//   ė = r − λ tanh e,  m ṙ = −k_p tanh e − k_d tanh r − d,  V_core = ½ m r² + k_p ln cosh e,
//   sup_d V̇_core = −k_p λ tanh²e − k_d r tanh r + |r| d̄.
// V̇_core < 0 is proved on {ℓ ≤ V_core ≤ ℓ_box} ∩ B by branch and bound, ℓ by bisection.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "common/interrupt.hpp"
#include "lyapunov/bounds.hpp"
#include "verification/obligations.hpp"
#include "verification/predicate_util.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"
#include "verification/split_tree.hpp"

namespace auvform {
namespace verification {
namespace {

using nlohmann::json;

/// The loop's numbers in arithmetic I, every scenario number enclosed as decimal and
/// binary (one policy for all obligations).
template <class I>
struct CoreLoopT {
  I kp, kd, lambda, d_bar;
};
using CoreLoop = CoreLoopT<Interval>;

template <class I>
CoreLoopT<I> LoopFrom(const O7Inputs& in) {
  return {I::DecimalAndBinary(in.kp), I::DecimalAndBinary(in.kd), I::DecimalAndBinary(in.lambda),
          I::DecimalAndBinary(in.d_bar)};
}
CoreLoop LoopFrom(const O7Inputs& in) { return LoopFrom<Interval>(in); }

/// m₂ (part "m2") or m₁ ("m1") of Λ_M = diag(m11, m66/L², m55/L²), enclosed.
template <class I>
I MassEnclosure(const O7Inputs& in, const std::string& part) {
  const I l = I::DecimalAndBinary(in.L);
  const I l2 = l * l;
  const I a = I::DecimalAndBinary(in.m11), b = I::DecimalAndBinary(in.m66) / l2,
          c = I::DecimalAndBinary(in.m55) / l2;
  return part == "m1" ? min(min(a, b), c) : max(max(a, b), c);
}

/// Enclosure of min(½ m r̄², k_p ln cosh ē) in arithmetic I.
template <class I>
I LevelBoxEnclosure(const CoreLoopT<I>& loop, const I& m, double e_box, double r_box) {
  const I by_r = I(0.5) * m * square(I(r_box));
  const I by_e = loop.kp * math::LogCosh(I(e_box));
  return min(by_r, by_e);
}

/// ℓ_box = min(½ m r̄², k_p ln cosh ē), rounded down: {V_core ≤ ℓ_box} ⊂ B for every m
/// in the mass enclosure.
double LevelBox(const CoreLoop& loop, const Interval& m, double e_box, double r_box) {
  return LevelBoxEnclosure(loop, m, e_box, r_box).lower();
}

Predicate CorePredicate(const O7Inputs& in, const std::string& part, double level, double level_box) {
  Predicate p;
  SetEvaluate(&p, [&in, part, level, level_box](auto tag) {
    using I = typename decltype(tag)::type;
    const CoreLoopT<I> loop = LoopFrom<I>(in);
    const I m = MassEnclosure<I>(in, part);
    return [loop, m, level, level_box](const std::vector<I>& b) {
      const I v = I(0.5) * m * square(b[1]) + loop.kp * math::LogCosh(b[0]);
      if (v.upper() < level || v.lower() > level_box) return BoxVerdict{Tribool::kTrue, kInf, {}};
      // V̇ = A(e) + B(|r|) is separable; A and V are monotone in |e|, |r| (exact ranges), and
      // B(u) = d̄u − k_d u tanh u gets natural ∩ mean-value enclosures.
      const I u = abs(b[1]);
      const I t = tanh(u);
      const I c(SplitPoint(u.lower(), u.upper()));
      const I b_natural = u * (loop.d_bar - loop.kd * t);
      const I b_slope = loop.d_bar - loop.kd * (t + u * (I(1.0) - square(t)));
      const I b_mv = c * (loop.d_bar - loop.kd * tanh(c)) + b_slope * (u - c);
      const I vdot = -(loop.kp * loop.lambda * square(tanh(b[0]))) + Intersect(b_natural, b_mv);
      BoxVerdict verdict = Positive(-vdot, "-sup_d Vdot_core");
      const bool inside = v.lower() >= level && v.upper() <= level_box;
      if (verdict.value == Tribool::kFalse && !inside) verdict.value = Tribool::kUnknown;
      return verdict;
    };
  });
  const double kp = in.kp, kd = in.kd, lam = in.lambda, d = in.d_bar, m = in.MassOf(part);
  p.point_slack = [=](const Point& x) {
    const double v = 0.5 * m * x[1] * x[1] + kp * math::LogCosh(x[0]);
    if (v < level || v > level_box) return 1.0;
    const double te = std::tanh(x[0]);
    return kp * lam * te * te + kd * x[1] * std::tanh(x[1]) - std::fabs(x[1]) * d;
  };
  return p;
}

Box CoreDomain(const O7Inputs& in) {
  return {Interval(-in.e_box, in.e_box), Interval(-in.r_box, in.r_box)};
}

std::vector<PartSpec> CoreParts(const json& inputs, const json& stored_claims) {
  const O7Inputs in = O7Inputs::FromJson(inputs);
  const O7Claims claims = O7Claims::FromJson(stored_claims);
  std::vector<PartSpec> parts;
  for (const char* name : {"m2", "m1"}) {
    const O7Level& c = claims.Of(name);
    parts.push_back({name, CoreDomain(in), CorePredicate(in, name, c.level, c.level_box)});
  }
  return parts;
}

/// Divergence witness (theory §6): with d ≡ −d̄ and d̄ > k_p + k_d tanh λ, the loop drifts
/// to e → ∞ (the quasi-equilibrium r* = artanh((d̄ − k_p)/k_d) exceeds λ). RK4 replay.
O7Replay ReplayDivergence(const O7Inputs& in, double e0, double r0, double dt, long steps) {
  const double kp = in.kp, kd = in.kd, lam = in.lambda, d = -in.d_bar;
  const double m = in.mass_m2;
  auto f = [&](double e, double r, double* de, double* dr) {
    *de = r - lam * std::tanh(e);
    *dr = (-kp * std::tanh(e) - kd * std::tanh(r) - d) / m;
  };
  double e = e0, r = r0;
  for (long i = 0; i < steps; ++i) {
    double k1e, k1r, k2e, k2r, k3e, k3r, k4e, k4r;
    f(e, r, &k1e, &k1r);
    f(e + 0.5 * dt * k1e, r + 0.5 * dt * k1r, &k2e, &k2r);
    f(e + 0.5 * dt * k2e, r + 0.5 * dt * k2r, &k3e, &k3r);
    f(e + dt * k3e, r + dt * k3r, &k4e, &k4r);
    e += dt / 6 * (k1e + 2 * k2e + 2 * k3e + k4e);
    r += dt / 6 * (k1r + 2 * k2r + 2 * k3r + k4r);
  }
  return {e0, r0, d, dt, steps, e, r};
}

/// d̄ > k_p + k_d tanh λ, certainly.
template <class I>
bool DivergenceCondition(const CoreLoopT<I>& loop) {
  return Less(loop.kp + loop.kd * tanh(loop.lambda), loop.d_bar) == Tribool::kTrue;
}

/// The level box and the error bound of each part again in Arb: the stored level box (a
/// lower bound) may not exceed Arb's lower end, the error bound (an upper bound) may not be
/// below Arb's upper end.
void CheckLevelsInArb(const O7Inputs& in, const O7Claims& claims, Expectation* e) {
  const CoreLoopT<ArbInterval> loop = LoopFrom<ArbInterval>(in);
  for (const char* name : {"m2", "m1"}) {
    const O7Level& c = claims.Of(name);
    const ArbInterval box = LevelBoxEnclosure(loop, MassEnclosure<ArbInterval>(in, name), in.e_box, in.r_box);
    const ArbInterval bound = lyapunov::ArccoshExp(ArbInterval(c.level) / loop.kp);
    e->arb.derived += 2;
    e->boost.derived += 2;
    if (!(c.level_box <= box.lower())) {
      e->problems.push_back(std::string(name) + ": level_box " + NumberJson(c.level_box).dump() +
                            " is above Arb's lower end " + NumberJson(box.lower()).dump() +
                            " of min(m r_box^2 / 2, k_p ln cosh e_box)");
    }
    if (!(c.error_bound >= bound.upper())) {
      e->problems.push_back(std::string(name) + ": error_bound " + NumberJson(c.error_bound).dump() +
                            " is below Arb's upper end " + NumberJson(bound.upper()).dump() +
                            " of arccosh(exp(level / k_p))");
    }
  }
}

/// The divergence witness: it starts in B, replays as stored, leaves B, and the condition
/// that makes it diverge holds in Boost.Interval and in Arb.
bool DivergenceRefutes(const json& w, const O7Inputs& in, Expectation* e) {
  const O7Replay r = O7Replay::FromJson(w.at("replay"));
  const O7Replay again = ReplayDivergence(in, r.e0, r.r0, r.dt, r.steps);
  ++e->boost.witnesses;
  ++e->arb.witnesses;
  if (!InBox(CoreDomain(in), {r.e0, r.r0})) {
    e->problems.push_back("the divergence witness starts outside B = " + BoxJson(CoreDomain(in)).dump());
    return false;
  }
  if (again.ToJson() != w.at("replay") || !DivergenceCondition(LoopFrom(in)) || !(again.e_final > in.e_box)) {
    e->problems.push_back("the divergence witness does not replay");
    return false;
  }
  if (!DivergenceCondition(LoopFrom<ArbInterval>(in))) {
    e->problems.push_back("the divergence condition d_bar > k_p + k_d tanh(lambda) holds in Boost.Interval "
                          "but not in Arb");
    return false;
  }
  return true;
}

/// details.d_bar_source: where O7's d̄ comes from, for a group of "leader"s or with a "follower".
std::string DBarSource(const std::string& source) {
  return source == "follower"
             ? "max over the group of the bound of the disturbance part of F_k; a "
               "follower's F also carries -M_i M_j^-1 F_dist,j of its leader j (docs/theory.md "
               "§3 names only F_dist, which is the whole part for the leader alone)"
             : "docs/theory.md §3 bound of |F_dist,k| (the whole disturbance part of F for a "
               "vehicle on the reference)";
}

/// O7's details from its inputs, claims and parts; d_bar_source is one of its two texts
/// (which one, the scenario says: verification/checker.cpp), "bisection" is the record of
/// verify's search (not re-derived).
json DetailsOf(const O7Inputs& in, const O7Claims& claims, const json& stored,
               const std::vector<ReplayedPart>& parts) {
  const CoreLoop loop = LoopFrom(in);
  const json source = stored.value("d_bar_source", json());
  json d = {{"divergence_threshold_kp_plus_kd_tanh_lambda", (loop.kp + loop.kd * tanh(loop.lambda)).lower()},
            {"d_bar_source", source == DBarSource("follower") ? source : json(DBarSource("leader"))}};
  if (parts.empty() || !parts.front().proved) d["blocking"] = parts.empty() ? "" : parts.front().blocking;
  for (const char* part : {"m2", "m1"}) {
    if (!claims.Of(part).bisection_cut_short.empty()) {
      d[std::string("level_not_minimised_") + part] =
          "bisection cut short (" + claims.Of(part).bisection_cut_short +
          "): the level is certified but a smaller one was not tried";
    }
  }
  return d;
}

Expectation ExpectO7(const json& ob, const std::vector<PartSpec>&, const std::vector<ReplayedPart>& parts) {
  Expectation e;
  const O7Inputs in = O7Inputs::FromJson(ob.at("inputs"));
  const O7Claims claims = O7Claims::FromJson(ob.at("claims"));
  const CoreLoop loop = LoopFrom(in);
  for (const char* name : {"m2", "m1"}) {
    const O7Level& c = claims.Of(name);
    const double box = LevelBox(loop, MassEnclosure<Interval>(in, name), in.e_box, in.r_box);
    if (box != c.level_box) e.problems.push_back(std::string(name) + ": level_box mismatch");
    if (!(c.level < box)) e.problems.push_back(std::string(name) + ": level not below level_box");
    const double bound = lyapunov::ArccoshExp(Interval(c.level) / loop.kp).upper();
    if (bound != c.error_bound) e.problems.push_back(std::string(name) + ": error_bound mismatch");
  }
  for (const auto& part : parts) {
    if (claims.Of(part.name).certified != part.proved) {
      e.problems.push_back(part.name + ": 'certified' does not match the replayed boxes");
    }
  }
  CheckLevelsInArb(in, claims, &e);
  e.margin = parts.empty() ? 0.0 : parts.front().margin;
  e.verdict = !parts.empty() && parts.front().proved ? Verdict::kProved : Verdict::kInconclusive;
  const json& w = ob.at("witness");
  if (!w.is_null() && DivergenceRefutes(w, in, &e)) {
    e.verdict = Verdict::kRefuted;
    e.witness = w;  // replayed as stored above, key for key
    e.witness_derived = true;
  }
  e.claims = claims.ToJson();  // its keys as verify writes them; the values checked above
  e.details = DetailsOf(in, claims, ob.at("details"), parts);
  e.unvouched_details = {"bisection"};
  return e;
}

/// Smallest provable ℓ by bisection (geometric once bracketed); fills the part's claims.
ProofPart Bisect(const CoreLoop& loop, const O7Inputs& in, const char* name, const BnbOptions& options,
                 O7Level* claims, json* history) {
  const double box = LevelBox(loop, MassEnclosure<Interval>(in, name), in.e_box, in.r_box);
  const Box domain = CoreDomain(in);
  BnbOptions opt = options;
  opt.label = std::string("O7/") + name;
  // The box cap, not the clock, normally ends a hopeless attempt, so the bisection (and
  // the level it certifies) does not depend on the machine's load.
  opt.max_boxes = std::min(options.max_boxes, 400'000L);
  auto attempt = [&](double level) {
    return RunBranchAndBound(domain, CorePredicate(in, name, level, box), opt);
  };
  // An attempt the clock or Ctrl-C ended says nothing about its level: it must not raise
  // "unprovable_below". The bisection stops there and says so; the level proved so far
  // stays a valid (looser) certificate.
  auto cut_by_clock = [&](const BnbResult& r) -> std::string {
    if (!r.budget_exhausted) return "";
    if (InterruptRequested()) return "interrupted";
    const bool deadline = opt.deadline && std::chrono::steady_clock::now() >= *opt.deadline;
    if (deadline || r.seconds >= opt.time_budget) return "time budget";
    return "";  // the box cap: the attempt failed within its budget
  };
  double hi = box * (1.0 - 1e-9), lo = 0.0;
  BnbResult best = attempt(hi);
  int tries = 1;
  std::string cut_short;
  if (best.verdict == Verdict::kProved) {
    while (tries < 60 && (lo == 0.0 ? hi > 1e-9 : hi > lo * 1.003)) {
      const double mid = lo == 0.0 ? hi / 4.0 : std::sqrt(lo * hi);
      BnbResult r = attempt(mid);
      ++tries;
      if (r.verdict == Verdict::kProved) {
        hi = mid;
        best = std::move(r);
      } else if (cut_short = cut_by_clock(r); !cut_short.empty()) {
        break;
      } else {
        lo = mid;
      }
    }
  }
  const double bound = lyapunov::ArccoshExp(Interval(hi) / loop.kp).upper();
  claims->level = hi;
  claims->level_box = box;
  claims->error_bound = bound;
  *history = {{"unprovable_below", lo}, {"steps", tries}};
  claims->bisection_cut_short = cut_short;
  claims->certified = best.verdict == Verdict::kProved;
  return {name, std::move(best)};
}

}  // namespace

void AddO7Recipes(std::vector<std::pair<std::string, Recipe>>* table) {
  table->push_back({recipe::kO7Core, {CoreParts, ExpectO7}});
}

void DefaultCoreBox(const VehicleGroup& group, Eigen::Vector3d* e_bar, Eigen::Vector3d* r_bar) {
  *e_bar = (2.0 * group.e0_max).cwiseMax(0.1);
  *r_bar = (2.0 * group.r0_max).cwiseMax(0.1);
}

namespace {

/// One axis' obligation without its search: id, texts and inputs.
Obligation DescribeAxis(const VehicleGroup& group, int axis, double e_box, double r_box) {
  const auto& g = group.gains;
  const auto& p = group.params;
  const double l2 = g.L * g.L;
  const char* const names[4] = {"x", "y", "z", "all"};
  const int k = axis < 3 ? axis : 0;
  Obligation o;
  o.id = std::string(recipe::kO7Core) + (axis < 3 ? std::string("_") + names[axis] : "") + GroupSuffix(group);
  o.recipe = recipe::kO7Core;
  o.spec_section = "docs/theory.md §6.7 (O7)";
  o.statement = "SIMPLIFIED core loop (one zeta axis, nominal model, NN off, rho^ = 0, |d| <= d_bar): "
                "sup_d dV_core/dt < 0 on {level <= V_core <= level_box} within B = {|e| <= e_box, "
                "|r| <= r_box}, so {V_core <= level_box} is a region of attraction and ultimately "
                "|e| <= arccosh(exp(level/k_p))";
  o.method = "interval branch and bound on (e, r) for each level; smallest provable level by "
             "bisection; V_core with m = m2 (part m2) and with m = m1 (part m1)";
  o.hypothesis = "certificate for the simplified loop only (not the full closed loop)";
  o.margin_unit = "W (min of -sup_d dV/dt over the region)";
  O7Inputs in;
  in.axis = names[axis];
  in.kp = g.kp[k];
  in.kd = g.kd[k];
  in.lambda = g.lambda[k];
  in.d_bar = group.f_dist_bound;
  in.mass_m2 = std::max({p.m11, p.m66 / l2, p.m55 / l2});
  in.mass_m1 = std::min({p.m11, p.m66 / l2, p.m55 / l2});
  in.m11 = p.m11;
  in.m55 = p.m55;
  in.m66 = p.m66;
  in.L = g.L;
  in.e_box = e_box;
  in.r_box = r_box;
  o.inputs = in.ToJson();
  o.details = {{"d_bar_source", DBarSource(group.f_dist_bound_source)}};  // bound to the scenario
  return o;
}

Obligation RunAxis(const VehicleGroup& group, int axis, double e_box, double r_box,
                   const BnbOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Obligation o = DescribeAxis(group, axis, e_box, r_box);
  const O7Inputs in = O7Inputs::FromJson(o.inputs);
  const CoreLoop loop = LoopFrom(in);
  O7Claims claims;
  json bisection = json::object();
  o.parts.push_back(Bisect(loop, in, "m2", options, &claims.m2, &bisection["m2"]));
  o.parts.push_back(Bisect(loop, in, "m1", options, &claims.m1, &bisection["m1"]));
  o.claims = claims.ToJson();
  if (DivergenceCondition(loop)) {
    const O7Replay replay = ReplayDivergence(in, e_box, 0.0, 0.01, 100000);
    if (replay.e_final > e_box) o.witness = {{"replay", replay.ToJson()}};
  }
  const bool proved = o.parts.front().result.verdict == Verdict::kProved;
  o.verdict = !o.witness.is_null() ? Verdict::kRefuted : proved ? Verdict::kProved : Verdict::kInconclusive;
  o.margin = o.parts.front().result.margin;
  o.details["divergence_threshold_kp_plus_kd_tanh_lambda"] = (loop.kp + loop.kd * tanh(loop.lambda)).lower();
  o.details["bisection"] = bisection;  // the bisection's history: informational, not re-derivable
  if (!proved) {
    o.details["blocking"] = o.parts.front().result.blocking;
  }
  for (const char* part : {"m2", "m1"}) {
    if (!claims.Of(part).bisection_cut_short.empty()) {
      o.details[std::string("level_not_minimised_") + part] =
          "bisection cut short (" + claims.Of(part).bisection_cut_short +
          "): the level is certified but a smaller one was not tried";
    }
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

}  // namespace

/// The axes O7 runs: one ("all") when the gains are equal on every axis, else x, y, z, with
/// their boxes.
static std::vector<std::array<double, 3>> O7Axes(const VehicleGroup& group) {
  Eigen::Vector3d e_bar, r_bar;
  DefaultCoreBox(group, &e_bar, &r_bar);
  const auto& g = group.gains;
  const bool equal = g.kp.minCoeff() == g.kp.maxCoeff() && g.kd.minCoeff() == g.kd.maxCoeff() &&
                     g.lambda.minCoeff() == g.lambda.maxCoeff();
  if (equal) return {{3.0, e_bar.maxCoeff(), r_bar.maxCoeff()}};
  std::vector<std::array<double, 3>> out;
  for (int k = 0; k < 3; ++k) out.push_back({static_cast<double>(k), e_bar[k], r_bar[k]});
  return out;
}

std::vector<Obligation> DescribeO7(const VehicleGroup& group) {
  std::vector<Obligation> out;
  for (const auto& a : O7Axes(group)) out.push_back(DescribeAxis(group, static_cast<int>(a[0]), a[1], a[2]));
  return out;
}

std::vector<Obligation> RunO7(const VehicleGroup& group, const BnbOptions& options) {
  std::vector<Obligation> out;
  for (const auto& a : O7Axes(group)) out.push_back(RunAxis(group, static_cast<int>(a[0]), a[1], a[2], options));
  return out;
}


}  // namespace verification
}  // namespace auvform
