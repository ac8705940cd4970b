// O4.nn_budget: A_NN together with A_rho's assumed part (docs/theory.md §5.1, §6.4) asks for
// weights W with ||W||_F <= W_M whose approximation error eps_N satisfies
// eps_N + |omega| <= rho_M - d_F on a compact Omega that holds the trajectory. At any point
// x of Omega, ||eps(x)|| >= ||F_free(x)|| - ||W^T sigma_bar|| >= ||F_free(x)|| - W_M sqrt(N_h+1)
// (|sigma| <= 1, sigma_bar = [1; sigma]), so a point where
//     ||F_free(x)|| - W_M sqrt(N_h+1) > rho_M - d_F
// refutes the hypothesis for every admissible W. Every trajectory of the scenario starts at
// x(0), so the start state of each vehicle on the reference is such a point: its F_free is
// enclosed in Boost.Interval and in Arb (verification/inputs.cpp) and the obligation is
// REFUTED when both enclosures exceed the budget.
// When Omega is stated (verification/nn_budget_omega.hpp: O4's level box, O8's PROVED box and
// the reference's ranges), W = V = 0 is declared: then eps = F_free and omega = 0, and the pair
// holds when sup over Omega of ||F_free|| <= rho_M - d_F. A branch and bound over Omega (a leaf
// budget, natural inclusion of the templated F_free) bounds the sup in Boost.Interval; every
// leaf is enclosed again in both arithmetics for the bound, and the leaf midpoint with the
// largest ||F_free|| is the best point (a witness against every admissible W when it exceeds
// the budget and the cover). The checker replays the tree and recomputes every number.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/arb_interval.hpp"
#include "verification/leader_force.hpp"
#include "verification/nn_budget_omega.hpp"
#include "verification/obligations.hpp"
#include "verification/predicate_util.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace {

using nlohmann::json;

/// The budget rho_M - d_F and the NN's cover W_M sqrt(N_h + 1) in arithmetic I (a switched-off
/// term contributes 0: without the robust term nothing is left for eps_N, without the NN
/// all of F_free must fit the budget).
template <class I>
struct NnBudget {
  I budget{0.0};
  I cover{0.0};
};

template <class I>
NnBudget<I> CalcBudget(const json& in) {
  NnBudget<I> b;
  const I rho = in.at("robust_enabled").get<bool>() ? I::DecimalAndBinary(in.at("rho_max").get<double>()) : I(0.0);
  b.budget = rho - I(in.at("disturbance_part_bound").get<double>());
  if (in.at("nn_enabled").get<bool>()) {
    b.cover = I::DecimalAndBinary(in.at("w_max").get<double>()) * sqrt(I(in.at("hidden").get<int>() + 1));
  }
  return b;
}

// ---- Omega: the PROVED branch (W = 0 declared) ----

/// The leaf budget of the search over Omega (boxes evaluated): the verdict then does not
/// depend on the machine's load, and verify stays within a second or so on it.
constexpr long kOmegaBoxBudget = 3000;

/// What W = 0 makes of A_NN with A_rho (docs/theory.md §6.4).
constexpr char kDeclaredW[] =
    "W = 0 declared (and V = 0): W^T sigma_bar = 0, so eps = F_free and the Taylor residual omega = 0; "
    "A_NN with A_rho then asks sup over Omega of ||F_free|| <= rho_M - d_F";

/// What W = 0 makes of A_NN with A_rho under the compensation with an exact nominal model.
constexpr char kDeclaredCompensatedW[] =
    "compensation with the plant as nominal model: F_free - F_hat = 0 identically (the same formula, the "
    "same parameters, the same measured state); W = 0 declared (and V = 0), so eps = 0 and omega = 0, and "
    "A_NN with A_rho asks 0 <= rho_M - d_F";

/// The claim on a box of Omega: rho_M - d_F - ||F_free|| > 0; split where ||F_free|| varies most.
Predicate OmegaPredicate(const json& in, const Box& domain) {
  const OmegaModel model = OmegaModel::FromJson(in.at("omega_inputs"));
  Predicate p;
  SetEvaluate(&p, [in, model](auto tag) {
    using I = typename decltype(tag)::type;
    const I budget = CalcBudget<I>(in).budget;
    return [budget, model](const std::vector<I>& b) {
      return Positive(budget - FreeForceNormOnOmega(model, b), "rho_M - d_F - ||F_free||");
    };
  });
  const double budget = CalcBudget<Interval>(in).budget.lower();
  p.point_slack = [budget, model](const Point& x) { return budget - FreeForceNormOnOmega(model, x); };
  p.split_dimension = [model, domain](const Box& b) {
    return SplitBySmear(
        b, domain,
        [&model](const std::vector<OmegaJet<Interval>>& x) {
          const auto F = FreeForceOnOmega(model, x);
          return std::vector<OmegaJet<Interval>>(F.begin(), F.end());
        },
        [&model](const Point& x) { return FreeForceNormOnOmega(model, x); });
  };
  return p;
}

/// The law carries the nominal-model compensation (docs/theory.md §4.10).
bool Compensated(const json& in) { return in.value("compensation", false); }

std::vector<PartSpec> NnBudgetParts(const json& in, const json&) {
  if (Compensated(in)) return {};  // decided by identity, no search (CompensatedBudget)
  const OmegaBox omega = MakeOmega(in.at("omega_inputs"));
  if (!omega.unavailable.empty()) return {};
  const Box domain = omega.AsBox();
  return {{"omega", domain, OmegaPredicate(in, domain)}};
}

using OmegaNumbers = OmegaLeafNumbers;

OmegaNumbers EvaluateOmega(const json& in, const std::vector<Leaf>& leaves) {
  const OmegaModel model = OmegaModel::FromJson(in.at("omega_inputs"));
  return EvaluateOnLeaves(leaves, [&model](const auto& x) { return FreeForceNormOnOmega(model, x); });
}

json OmegaNumbersJson(const OmegaNumbers& n, bool refutes) {
  json point = json::array();
  for (double x : n.best) point.push_back(NumberJson(x));
  return {{"sup_bound", {{"norm_upper", NumberJson(n.sup_upper)}, {"norm_upper_arb", NumberJson(n.sup_upper_arb)},
                         {"leaves", n.leaves}, {"undecided_leaves", n.undecided}}},
          {"best_point", {{"point", point}, {"norm_double", NumberJson(n.best_double)},
                          {"norm_lower", NumberJson(n.best_lower)}, {"norm_lower_arb", NumberJson(n.best_lower_arb)},
                          {"refutes", refutes}}}};
}

/// The claims, verdict and margin from the inputs (and, when Omega is stated, the leaves of
/// its search), in both arithmetics.
using NnBudgetResult = OmegaDecision;

/// The start states' part (docs/theory.md §6.4): the budget test at x(0).
NnBudgetResult StartStates(const json& in, const NnBudget<Interval>& boost, const NnBudget<ArbInterval>& arb) {
  NnBudgetResult r;
  json best = nullptr;
  double slack_upper = kInf;  // min over the start points of the upper end of budget + cover - ||F_free||
  bool refuted = false;
  auto consider = [&](const json& p, const Interval& slack, const ArbInterval& slack_arb, const json& free_lower) {
    if (slack.upper() < slack_upper) {
      slack_upper = slack.upper();
      best = {{"vehicle", p.at("vehicle")}, {"t", 0.0}, {"free_force_norm_lower", free_lower},
              {"slack_upper", NumberJson(slack.upper())}, {"slack_upper_arb", NumberJson(slack_arb.upper())}};
    }
    refuted = refuted || (slack.upper() < 0.0 && slack_arb.upper() < 0.0);
  };
  for (const json& p : in.at("start_forces")) {
    consider(p, boost.budget + boost.cover - Interval(p.at("norm_lower").get<double>()),
             arb.budget + arb.cover - ArbInterval(p.at("norm_lower_arb").get<double>()), p.at("norm_lower"));
  }
  json leader_force_bounds = json::array();  // followers, by the cascade (verification/leader_force.hpp)
  for (const json& p : in.at("follower_start_forces")) {
    const FollowerSlack f = CalcFollowerSlack(p, boost.budget + boost.cover, arb.budget + arb.cover);
    consider(p, f.slack, f.slack_arb, NumberJson(f.free_force_lower));
    if (best.is_object() && best.at("vehicle") == p.at("vehicle")) best["leader_force_bound"] = f.claim.at("leader_force_bound");
    leader_force_bounds.push_back(f.claim);
  }
  r.claims = {{"budget", IntervalClaim{boost.budget.lower(), boost.budget.upper()}.ToJson()},
              {"nn_cover", IntervalClaim{boost.cover.lower(), boost.cover.upper()}.ToJson()},
              {"leader_force_bounds", leader_force_bounds},
              {"best_start_point", best}};
  r.margin = slack_upper;
  const std::string numbers = "rho_M - d_F = " + Significant(boost.budget.lower(), 4) + " N, W_M sqrt(N_h+1) = " +
                              Significant(boost.cover.upper(), 4) + " N";
  const std::string cascade = best.contains("leader_force_bound")
                                  ? " (||F_free without its leader's applied force|| less the bound " +
                                        Significant(best.at("leader_force_bound").at(1).get<double>(), 4) +
                                        " N on that force from the leader's saturation)"
                                  : "";
  if (refuted) {
    r.verdict = Verdict::kRefuted;
    r.reason = "at t = 0 s " + best.at("vehicle").get<std::string>() + " has ||F_free|| >= " +
               Significant(best.at("free_force_norm_lower").get<double>(), 4) + " N" + cascade + ", more than " + numbers +
               " together: no weights within W_M leave an eps_N the budget covers";
  } else if (best.is_null()) {
    r.reason = "no start point in this group, " + numbers;
  } else {
    r.reason = "the start points give ||F_free|| >= " + Significant(best.at("free_force_norm_lower").get<double>(), 4) +
               " N" + cascade + ", within " + numbers;
  }
  return r;
}

/// The verdict over Omega with W = 0 declared: PROVED when the interval bound of the sup is
/// below the budget in both arithmetics and every leaf is proved; REFUTED when the best point
/// exceeds budget + cover in both (no admissible W on this Omega); else INCONCLUSIVE.
void DecideOnOmega(const NnBudget<Interval>& boost, const NnBudget<ArbInterval>& arb, const OmegaNumbers& n,
                   bool part_proved, NnBudgetResult* r) {
  const bool refutes = n.best_lower > (boost.budget + boost.cover).upper() &&
                       n.best_lower_arb > (arb.budget + arb.cover).upper();
  const bool proved = part_proved && n.undecided == 0 && n.sup_upper < boost.budget.lower() &&
                      n.sup_upper_arb < arb.budget.lower();
  r->claims.update(OmegaNumbersJson(n, refutes));
  r->margin = boost.budget.lower() - n.sup_upper;
  const std::string sup = "sup over Omega of ||F_free|| <= " + Significant(n.sup_upper, 6) + " N (Arb " +
                          Significant(n.sup_upper_arb, 6) + " N, " + std::to_string(n.leaves) + " boxes)";
  const std::string best = "the best point found has ||F_free|| = " + Significant(n.best_double, 6) + " N";
  const std::string budget = "rho_M - d_F = " + Significant(boost.budget.lower(), 6) + " N";
  if (refutes) {
    r->verdict = Verdict::kRefuted;
    r->margin = (boost.budget + boost.cover).upper() - n.best_lower;
    r->reason = best + " (>= " + Significant(n.best_lower, 4) + " N certified), more than " + budget +
                " and W_M sqrt(N_h+1) = " + Significant(boost.cover.upper(), 4) + " N together: no weights within W_M "
                "approximate F_free on this Omega";
  } else if (proved) {
    r->verdict = Verdict::kProved;
    r->reason = "W = 0 declared: " + sup + " < " + budget;
  } else {
    r->reason = "W = 0 declared: " + sup + "; " + best + ", against " + budget +
                (n.undecided > 0 ? " (" + std::to_string(n.undecided) + " boxes undecided)" : "") +
                "; not decided";
  }
}

/// With the compensation and the plant as the nominal model, F_free - F_hat is identically 0:
/// F_hat is the one formula of F_free (controller/second_order_terms.hpp) evaluated with the
/// same parameters on the same measured state (a follower's with its leader's measured state
/// and applied torque, which its own F carries). W = 0 declared, eps = 0 and omega = 0, so the
/// pair asks 0 <= rho_M - d_F: PROVED when the budget's lower end is >= 0 in both
/// arithmetics, REFUTED when budget + cover < 0 in both (eps_N >= 0 for every W), else
/// INCONCLUSIVE. With a nominal model other than the plant's the residual is not bounded here.
NnBudgetResult CompensatedBudget(const json& in, const NnBudget<Interval>& boost, const NnBudget<ArbInterval>& arb) {
  NnBudgetResult r;
  const bool exact = in.at("model_exact").get<bool>();
  r.claims = {{"budget", IntervalClaim{boost.budget.lower(), boost.budget.upper()}.ToJson()},
              {"nn_cover", IntervalClaim{boost.cover.lower(), boost.cover.upper()}.ToJson()},
              {"residual", exact ? json("identically 0") : json()},
              {"declared_w", exact ? json(kDeclaredCompensatedW) : json()}};
  const std::string budget = "rho_M - d_F = " + Significant(boost.budget.lower(), 6) + " N";
  r.margin = boost.budget.lower();
  if (!exact) {
    r.reason = "the nominal model differs from the plant's parameters: F_free - F_hat is not bounded here, " + budget;
  } else if (boost.budget.lower() >= 0.0 && arb.budget.lower() >= 0.0) {
    r.verdict = Verdict::kProved;
    r.reason = std::string(kDeclaredCompensatedW) + "; " + budget + " >= 0";
  } else if ((boost.budget + boost.cover).upper() < 0.0 && (arb.budget + arb.cover).upper() < 0.0) {
    r.verdict = Verdict::kRefuted;
    r.margin = (boost.budget + boost.cover).upper();
    r.reason = budget + " and W_M sqrt(N_h+1) = " + Significant(boost.cover.upper(), 4) +
               " N together are below 0: rho_M does not cover the disturbance part, whatever W";
  } else {
    r.reason = std::string(kDeclaredCompensatedW) + "; " + budget + ": not decided";
  }
  return r;
}

NnBudgetResult ComputeNnBudget(const json& in, const std::vector<Leaf>* leaves, bool part_proved) {
  const NnBudget<Interval> boost = CalcBudget<Interval>(in);
  const NnBudget<ArbInterval> arb = CalcBudget<ArbInterval>(in);
  if (Compensated(in)) return CompensatedBudget(in, boost, arb);
  NnBudgetResult r = StartStates(in, boost, arb);
  const OmegaBox omega = MakeOmega(in.at("omega_inputs"));
  r.claims["omega"] = omega.ToJson();
  r.claims["declared_w"] = omega.unavailable.empty() ? json(kDeclaredW) : json();
  if (!omega.unavailable.empty()) {
    if (r.verdict != Verdict::kRefuted) r.reason += "; Omega not available: " + omega.unavailable;
    return r;
  }
  if (leaves == nullptr || leaves->empty()) throw std::invalid_argument("O4.nn_budget: Omega has no search");
  const OmegaNumbers n = EvaluateOmega(in, *leaves);
  if (r.verdict == Verdict::kRefuted) {  // the start states already refute it
    r.claims.update(OmegaNumbersJson(n, false));
    return r;
  }
  const std::string start = r.reason;
  DecideOnOmega(boost, arb, n, part_proved, &r);
  r.reason += "; " + start;
  return r;
}

Expectation ExpectNnBudget(const json& ob, const std::vector<PartSpec>& specs,
                           const std::vector<ReplayedPart>& replayed) {
  const json& in = ob.at("inputs");
  const bool searched = !specs.empty() && !replayed.empty();
  const NnBudgetResult r =
      ComputeNnBudget(in, searched ? &replayed[0].leaves : nullptr, searched && replayed[0].proved);
  Expectation e{r.verdict, r.margin, {}, {}, {}};
  // The start points (each follower's F0_i and B_ij as two numbers) and the best point; the
  // budget, the cover and the leaves' sup.
  const long followers = static_cast<long>(in.at("follower_start_forces").size());
  const long points = static_cast<long>(in.at("start_forces").size()) + 2 * followers;
  const long omega = searched ? static_cast<long>(replayed[0].leaves.size()) + 1 : 0;
  e.boost = {points + (searched ? 1 : 0), 2 + omega};
  e.arb = e.boost;
  ExpectDecision(ob, r, &e);
  return e;
}

json NnBudgetInputsJson(const VehicleGroup& g, const Obligation& o8) {
  json points = json::array(), followers = json::array();
  for (const FollowerStartForce& f : g.follower_forces) followers.push_back(FollowerStartForceJson(f));
  for (const StartForce& p : g.start_forces) {
    points.push_back({{"vehicle", p.vehicle}, {"norm_lower", NumberJson(p.norm_lower)},
                      {"norm_lower_arb", NumberJson(p.norm_lower_arb)},
                      {"F_free_double", {p.value[0], p.value[1], p.value[2]}}});
  }
  return {{"rho_max", g.gains.rho_max}, {"disturbance_part_bound", g.f_dist_bound},
          {"w_max", g.gains.w_max},     {"hidden", g.gains.hidden},
          {"nn_enabled", g.gains.nn_enabled}, {"robust_enabled", g.gains.robust_enabled},
          {"start_forces", points},     {"followers", g.followers},
          {"follower_start_forces", followers}, {"omega_inputs", OmegaInputsJson(g, o8)},
          {"compensation", g.compensation}, {"model_exact", g.model_exact}};
}

}  // namespace

void AddNnBudgetRecipes(std::vector<std::pair<std::string, Recipe>>* table) {
  table->push_back({recipe::kO4NnBudget, {NnBudgetParts, ExpectNnBudget}});
}

Obligation DescribeNnBudget(const VehicleGroup& group, const Obligation& o8) {
  Obligation o;
  o.id = recipe::kO4NnBudget + GroupSuffix(group);
  o.recipe = recipe::kO4NnBudget;
  o.spec_section = "docs/theory.md §5.1, §6.4 (O4.nn_budget)";
  o.statement = "some W with ||W||_F <= W_M approximates F_free on Omega with eps_N <= rho_M - d_F "
                "(A_NN with the part of A_rho it leaves); Omega = O4's level box x O8's box x the "
                "reference's ranges (claims.omega)";
  o.method = "F_free at each start state on the reference enclosed in Boost.Interval and Arb, and at a "
             "follower's by the cascade (F_free without the leader's applied force, less its bound B_ij from "
             "the leader's saturation); refuted where ||F_free|| - W_M sqrt(N_h+1) > rho_M - d_F in both. "
             "With Omega stated and W = 0 declared: interval branch and bound of sup over Omega of "
             "||F_free|| (natural inclusion, split where ||F_free|| varies most, at most 3000 boxes) against "
             "rho_M - d_F";
  o.arithmetic = "rigorous interval";
  o.hypothesis = "none (a statement about the scenario's start states and the stated Omega)";
  o.margin_unit = "N (with Omega: lower end of rho_M - d_F - sup over Omega of ||F_free||; without: upper end "
                  "of rho_M - d_F + W_M sqrt(N_h+1) - ||F_free(x(0))||)";
  o.inputs = NnBudgetInputsJson(group, o8);
  return o;
}

void SearchNnBudget(const BnbOptions& options, Obligation* o) {
  SearchAndDecideOnOmega(options, kOmegaBoxBudget, [](const json& in) { return NnBudgetParts(in, json()); }, ComputeNnBudget, o);
}

Obligation RunNnBudget(const VehicleGroup& group, const Obligation& o8, const BnbOptions& options) {
  Obligation o = DescribeNnBudget(group, o8);
  SearchNnBudget(options, &o);
  return o;
}

Obligation RunNnBudget(const VehicleGroup& group) {
  Obligation o8;  // not run: Omega is not available, the start states decide alone
  o8.id = "O8.invariant_box" + GroupSuffix(group);
  o8.inputs = {{"e_bar", nullptr}, {"r_bar", nullptr}};
  o8.claims = nullptr;
  return RunNnBudget(group, o8, BnbOptions{});
}

}  // namespace verification
}  // namespace auvform
