// O4: the ultimate bound of theory §5 with outward rounding — c, the existence criterion
// c < min λ·min k_p, V̄ = max(V̄₀, V̄*), α(V̄), r_∞ and e_∞ — from lyapunov/bounds.hpp under
// Interval. No search: the checker recomputes every number from the stored inputs.
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "controller/gains.hpp"
#include "lyapunov/bounds.hpp"
#include "verification/predicate_util.hpp"
#include "verification/obligations.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace {

using nlohmann::json;

IntervalClaim Pair(const Interval& x) { return {x.lower(), x.upper()}; }

/// O4's inputs: every gain of kGains under its key (a per-axis one as [x, y, z]), N_h,
/// the switches, the masses and the bounds of the group.
json GainsJson(const VehicleGroup& g, bool saturation_free) {
  const auto& c = g.gains;
  json out = {{"hidden", c.hidden}, {"nn_enabled", c.nn_enabled}, {"robust_enabled", c.robust_enabled},
              {"m11", g.params.m11}, {"m55", g.params.m55}, {"m66", g.params.m66},
              {"v_e0_upper", g.v_e0_max}, {"vhat0_frobenius", g.vhat0_frobenius},
              {"saturation_free", saturation_free},
              {"disturbance_part_bound", g.f_dist_bound},
              {"disturbance_part_source", g.f_dist_bound_source},
              {"window_start", g.window_start ? json(*g.window_start) : json(nullptr)}};
  for (const GainSpec& gain : kGains) {
    out[gain.key] = gain.PerAxis() ? json{GainValue(c, gain, 0), GainValue(c, gain, 1), GainValue(c, gain, 2)}
                                   : json(GainValue(c, gain, -1));
  }
  return out;
}

void GainsFrom(const json& in, VehicleControlConfig* c, AuvParams<double>* p) {
  for (const GainSpec& gain : kGains) {
    const json& value = in.at(gain.key);
    for (int k = 0; k < gain.Width(); ++k) {
      GainField(*c, gain, k) = (gain.PerAxis() ? value[k] : value).get<double>();
    }
  }
  c->hidden = in.at("hidden"); c->nn_enabled = in.at("nn_enabled");
  c->robust_enabled = in.at("robust_enabled");
  p->m11 = in.at("m11"); p->m55 = in.at("m55"); p->m66 = in.at("m66");
}

/// The adversary window's start from O4's inputs (absent in certificates written before it).
std::optional<double> WindowStart(const json& in) {
  if (!in.contains("window_start") || in.at("window_start").is_null()) return std::nullopt;
  return in.at("window_start").get<double>();
}

/// arccosh(exp(V_env(t0) / min k_p)): the envelope of §5.8 at t0, with α(V̄), bounds ‖e‖ for
/// every t ≥ t0 (V_env decreases when V̄ ≥ c/α, and Σ k_p ln cosh e_k ≤ V bounds ‖e‖ by the
/// single-axis value since ln cosh √s is concave in s) [m].
template <class I>
I WindowErrorBound(const lyapunov::BoundInputs<I>& bi, const lyapunov::SemiGlobalBounds<I>& b, double t0) {
  const I v_env = lyapunov::CalcEnvelope(I(b.v_bar), b.alpha, b.c, t0);
  const I kp_min = min(min(bi.kp[0], bi.kp[1]), bi.kp[2]);
  // V_env decreases from V̄ towards c/α only when V̄ ≥ c/α, which a certified level gives.
  return lyapunov::CalcEnvelopeErrorBound(max(v_env, b.c / b.alpha), kp_min);
}

struct O4Result {
  json claims;
  Verdict verdict{Verdict::kInconclusive};
  double margin{0.0};
  lyapunov::SemiGlobalBounds<Interval> bounds;
};

/// Everything O4 certifies, from its stored inputs. ‖V̂(0)‖_F comes from a floating-point
/// norm and is widened by 10⁻¹² relative (far above its rounding error ~n·2⁻⁵³).
O4Result Compute(const json& in) {
  VehicleControlConfig gains;
  AuvParams<double> params;
  GainsFrom(in, &gains, &params);
  const auto bi = lyapunov::MakeBoundInputs<Interval>(gains, params);
  const double vhat = in.at("vhat0_frobenius").get<double>();
  const Interval vhat_iv(vhat * (1.0 - 1e-12), vhat * (1.0 + 1e-12));
  O4Result r;
  r.bounds = lyapunov::CalcSemiGlobalBounds<Interval>(bi, Interval(in.at("v_e0_upper").get<double>()), vhat_iv);
  const auto& b = r.bounds;
  O4Claims claims;
  claims.c = Pair(b.c);
  claims.threshold = Pair(b.threshold);
  claims.criterion = b.exists;
  claims.v_bar0 = Pair(b.v_bar0);
  claims.m1 = Pair(bi.m1);
  claims.m2 = Pair(bi.m2);
  // The robust term carries A_rho; the NN may be off (W = V = 0 declared, §5.4).
  const bool enabled = gains.robust_enabled;
  if (b.exists == Tribool::kTrue) {
    claims.v_bar_star = b.v_bar_star;
    claims.v_bar = b.v_bar;
    claims.level_certified = b.level_certified;
  }
  if (b.exists == Tribool::kTrue && b.level_certified) {
    claims.alpha = Pair(b.alpha);
    claims.alpha_star = Pair(b.alpha_star);
    claims.e_bar = Pair(b.e_bar);
    claims.r_bar = Pair(b.r_bar);
    claims.r_inf = Pair(b.r_inf);
    claims.e_inf = std::array<IntervalClaim, 3>{Pair(b.e_inf[0]), Pair(b.e_inf[1]), Pair(b.e_inf[2])};
    claims.e_inf_at_v_bar = std::array<IntervalClaim, 3>{Pair(b.e_inf_at_v_bar[0]), Pair(b.e_inf_at_v_bar[1]),
                                                         Pair(b.e_inf_at_v_bar[2])};
    if (const auto t0 = WindowStart(in)) claims.e_bound_window = Pair(WindowErrorBound(bi, b, *t0));
    r.verdict = enabled ? Verdict::kProved : Verdict::kInconclusive;
  }
  r.claims = claims.ToJson();
  r.margin = (b.threshold - b.c).lower();
  return r;
}

/// O4's details, from its inputs and their interval evaluation: why it is not PROVED (the
/// switches, the criterion) and the §5 figures in double arithmetic, for people.
json DetailsOf(const json& in, const O4Result& r) {
  VehicleControlConfig gains;
  AuvParams<double> params;
  GainsFrom(in, &gains, &params);
  O4Details details;
  if (!gains.robust_enabled) {
    details.note = "§5 needs the robust term (it covers the disturbance part and eps of A_rho); not PROVED without it";
  } else if (!gains.nn_enabled) {
    details.note = "NN off: W = V = 0 declared, so V, c, alpha and V_bar0 have no weight terms (docs/theory.md §5.4)";
  }
  if (r.bounds.exists != Tribool::kTrue) {
    details.reason = "criterion fails: c = " + Significant(r.bounds.c.upper(), 6) +
                     " is not below min lambda * min k_p = " + Significant(r.bounds.threshold.lower(), 6);
  }
  const auto d = lyapunov::CalcSemiGlobalBounds<double>(lyapunov::MakeBoundInputs<double>(gains, params),
                                                        in.at("v_e0_upper").get<double>(),
                                                        in.at("vhat0_frobenius").get<double>());
  details.double_figures.c = d.c;
  details.double_figures.threshold = d.threshold;
  details.double_figures.v_bar0 = d.v_bar0;
  if (d.exists == Tribool::kTrue) {
    details.double_figures.v_bar = d.v_bar;
    details.double_figures.alpha = d.alpha;
    details.double_figures.r_inf = d.r_inf;
    details.double_figures.e_inf = std::array<double, 3>{d.e_inf[0], d.e_inf[1], d.e_inf[2]};
  }
  return details.ToJson();
}

Expectation ExpectO4(const json& ob, const std::vector<PartSpec>&, const std::vector<ReplayedPart>&) {
  const O4Result r = Compute(ob.at("inputs"));
  Expectation e{r.verdict, r.margin, {}, {}, {}};
  e.claims = r.claims;
  e.details = DetailsOf(ob.at("inputs"), r);
  for (const auto& item : r.claims.items()) {
    if (!ob.at("claims").contains(item.key()) || ob.at("claims").at(item.key()) != item.value()) {
      e.problems.push_back("claim '" + item.key() + "' does not match its recomputation " +
                           item.value().dump());
    }
  }
  if (ob.at("claims").size() != r.claims.size()) e.problems.push_back("unexpected extra claims");
  if (e.problems.empty()) {
    for (const std::string& p : CrossCheckO4InArb(ob.at("inputs"), ob.at("claims"), &e.arb.derived)) {
      e.problems.push_back(p);
    }
    e.boost.derived = e.arb.derived;  // the same claims, recomputed in Boost.Interval above
  }
  return e;
}

const char* Word(Tribool t) { return t == Tribool::kTrue ? "true" : t == Tribool::kFalse ? "false" : "unknown"; }

/// "lo ≤ Arb's enclosure ≤ hi", or the line saying it is not.
void RequireInside(const char* name, const std::optional<IntervalClaim>& claim, const ArbInterval& arb,
                   std::vector<std::string>* problems) {
  if (!claim) {
    problems->push_back(std::string("claim '") + name + "' is missing but Arb certifies the level");
    return;
  }
  if (!(claim->lo <= arb.lower() && arb.upper() <= claim->hi)) {
    char buf[240];
    std::snprintf(buf, sizeof(buf), "claim '%s' [%.17g, %.17g] does not contain Arb's enclosure [%.17g, %.17g]",
                  name, claim->lo, claim->hi, arb.lower(), arb.upper());
    problems->push_back(buf);
  }
}

}  // namespace

std::vector<std::string> CrossCheckO4InArb(const json& inputs, const json& stored_claims, long* evaluated) {
  std::vector<std::string> problems;
  long count = 0;
  auto inside = [&](const char* name, const std::optional<IntervalClaim>& claim, const ArbInterval& arb) {
    ++count;
    RequireInside(name, claim, arb, &problems);
  };
  VehicleControlConfig gains;
  AuvParams<double> params;
  GainsFrom(inputs, &gains, &params);
  const O4Claims claims = O4Claims::FromJson(stored_claims);
  const auto bi = lyapunov::MakeBoundInputs<ArbInterval>(gains, params);
  const double vhat = inputs.at("vhat0_frobenius").get<double>();
  const ArbInterval vhat_iv(vhat * (1.0 - 1e-12), vhat * (1.0 + 1e-12));
  const ArbInterval v_e0(inputs.at("v_e0_upper").get<double>());
  const double v_star = claims.v_bar_star.value_or(std::numeric_limits<double>::infinity());
  const auto b = lyapunov::CalcSemiGlobalBoundsAtLevel<ArbInterval>(bi, v_e0, vhat_iv, v_star);
  inside("c", claims.c, b.c);
  inside("threshold", claims.threshold, b.threshold);
  inside("v_bar0", claims.v_bar0, b.v_bar0);
  inside("m1", claims.m1, bi.m1);
  inside("m2", claims.m2, bi.m2);
  if (claims.criterion != Tribool::kUnknown && b.exists != Tribool::kUnknown && b.exists != claims.criterion) {
    problems.push_back(std::string("criterion: Arb decides c < threshold as ") + Word(b.exists) +
                       ", the claim says " + Word(claims.criterion));
  }
  if (claims.criterion == Tribool::kTrue && b.exists != Tribool::kTrue) {
    problems.push_back("criterion: Arb does not confirm c < min lambda * min k_p");
  }
  if (claims.level_certified.value_or(false)) {
    if (!b.level_certified) {
      problems.push_back("level: Arb does not confirm c <= alpha(V_bar) V_bar and c <= alpha(V_bar*) V_bar* at "
                         "the stored levels");
    } else {
      inside("alpha", claims.alpha, b.alpha);
      inside("alpha_star", claims.alpha_star, b.alpha_star);
      inside("e_bar", claims.e_bar, b.e_bar);
      inside("r_bar", claims.r_bar, b.r_bar);
      inside("r_inf", claims.r_inf, b.r_inf);
      for (int k = 0; k < 3; ++k) {
        const std::string e = "e_inf[" + std::to_string(k) + "]";
        const std::string ev = "e_inf_at_v_bar[" + std::to_string(k) + "]";
        inside(e.c_str(), claims.e_inf ? std::optional<IntervalClaim>((*claims.e_inf)[k]) : std::nullopt,
                      b.e_inf[k]);
        inside(ev.c_str(),
                      claims.e_inf_at_v_bar ? std::optional<IntervalClaim>((*claims.e_inf_at_v_bar)[k]) : std::nullopt,
                      b.e_inf_at_v_bar[k]);
      }
      if (const auto t0 = WindowStart(inputs)) inside("e_bound_window", claims.e_bound_window, WindowErrorBound(bi, b, *t0));
    }
  }
  if (evaluated != nullptr) *evaluated += count;
  return problems;
}

void AddO4Recipes(std::vector<std::pair<std::string, Recipe>>* table) {
  table->push_back({recipe::kO4UltimateBound,
                    {[](const json&, const json&) { return std::vector<PartSpec>{}; }, ExpectO4}});
}

Obligation RunO4(const VehicleGroup& group, bool saturation_free) {
  Obligation o;
  o.id = recipe::kO4UltimateBound + GroupSuffix(group);
  o.recipe = recipe::kO4UltimateBound;
  o.spec_section = "docs/theory.md §5.5–§5.7, §6.4 (O4)";
  o.statement = "the semi-global condition c < min lambda * min k_p holds, {V <= V_bar} is invariant "
                "and |r| <= r_inf, |e_k| <= e_inf,k ultimately";
  o.method = "outward-rounded evaluation of the §5 formulas (lyapunov/bounds.hpp under Interval); "
             "V_bar* by bisection, certified by c <= alpha(V_bar) V_bar";
  o.arithmetic = "rigorous interval";
  o.margin_unit = "W (min lambda * min k_p - c)";
  o.inputs = GainsJson(group, saturation_free);
  const O4Result r = Compute(o.inputs);
  o.claims = r.claims;
  o.verdict = r.verdict;
  o.margin = r.margin;
  // The hypotheses (H_sat, A_rho, A_NN, A0, the lemmas) are filled in by RunAllObligations
  // once the obligations they rest on have run (verification/hypotheses.hpp).
  o.hypothesis = "see hypotheses";
  o.details = DetailsOf(o.inputs, r);
  return o;
}

}  // namespace verification
}  // namespace auvform
