// O4.nn_budget: A_NN together with A_rho's assumed part (docs/theory.md §5.1, §6.4) asks for
// weights W with ||W||_F <= W_M whose approximation error eps_N satisfies
// eps_N + |omega| <= rho_M - d_F on a compact Omega that holds the trajectory. At any point
// x of Omega, ||eps(x)|| >= ||F_free(x)|| - ||W^T sigma_bar|| >= ||F_free(x)|| - W_M sqrt(N_h+1)
// (|sigma| <= 1, sigma_bar = [1; sigma]), so a point where
//     ||F_free(x)|| - W_M sqrt(N_h+1) > rho_M - d_F
// refutes the hypothesis for every admissible W. Every trajectory of the scenario starts at
// x(0), so the start state of each vehicle on the reference is such a point: its F_free is
// enclosed in Boost.Interval and in Arb (verification/inputs.cpp) and the obligation is
// REFUTED when both enclosures exceed the budget. No search; the checker recomputes every
// number from the stored inputs, which it compares with the scenario's.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/arb_interval.hpp"
#include "verification/leader_force.hpp"
#include "verification/obligations.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace {

using nlohmann::json;

std::string Fmt4(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", x);
  return buf;
}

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

/// The claims, verdict and margin from the inputs, in both arithmetics.
struct NnBudgetResult {
  json claims;
  Verdict verdict{Verdict::kInconclusive};
  double margin{0.0};
  std::string reason;
};

NnBudgetResult ComputeNnBudget(const json& in) {
  const NnBudget<Interval> boost = CalcBudget<Interval>(in);
  const NnBudget<ArbInterval> arb = CalcBudget<ArbInterval>(in);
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
  const std::string numbers = "rho_M - d_F = " + Fmt4(boost.budget.lower()) + " N, W_M sqrt(N_h+1) = " +
                              Fmt4(boost.cover.upper()) + " N";
  const std::string cascade = best.contains("leader_force_bound")
                                  ? " (||F_free without its leader's applied force|| less the bound " +
                                        Fmt4(best.at("leader_force_bound").at(1).get<double>()) +
                                        " N on that force from the leader's saturation)"
                                  : "";
  if (refuted) {
    r.verdict = Verdict::kRefuted;
    r.reason = "at t = 0 s " + best.at("vehicle").get<std::string>() + " has ||F_free|| >= " +
               Fmt4(best.at("free_force_norm_lower").get<double>()) + " N" + cascade + ", more than " + numbers +
               " together: no weights within W_M leave an eps_N the budget covers";
  } else if (best.is_null()) {
    r.reason = "no start point in this group; the sup of ||F_free|| over Omega is not bounded here, " + numbers;
  } else {
    r.reason = "the start points give ||F_free|| >= " + Fmt4(best.at("free_force_norm_lower").get<double>()) +
               " N" + cascade + ", within " + numbers + "; the sup over Omega is not bounded here (no "
               "certified box of the internal states theta, v, w holds the trajectory)";
  }
  return r;
}

Expectation ExpectNnBudget(const json& ob, const std::vector<PartSpec>&, const std::vector<ReplayedPart>&) {
  const NnBudgetResult r = ComputeNnBudget(ob.at("inputs"));
  Expectation e{r.verdict, r.margin, {}, {}, {}};
  // The start points, the budget and the cover; each follower's B_ij as one more number.
  const long followers = static_cast<long>(ob.at("inputs").at("follower_start_forces").size());
  const long points = static_cast<long>(ob.at("inputs").at("start_forces").size()) + 2 * followers;
  e.arb = {points, 2};
  if (ob.at("claims") != r.claims) {
    e.problems.push_back("claims " + ob.at("claims").dump() + " do not match their recomputation " + r.claims.dump());
  }
  e.claims = r.claims;
  e.details = {{"reason", r.reason}};
  return e;
}

json NnBudgetInputsJson(const VehicleGroup& g) {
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
          {"follower_start_forces", followers}};
}

}  // namespace

void AddNnBudgetRecipes(std::vector<std::pair<std::string, Recipe>>* table) {
  table->push_back({recipe::kO4NnBudget,
                    {[](const json&, const json&) { return std::vector<PartSpec>{}; }, ExpectNnBudget}});
}

Obligation DescribeNnBudget(const VehicleGroup& group) {
  Obligation o;
  o.id = recipe::kO4NnBudget + GroupSuffix(group);
  o.recipe = recipe::kO4NnBudget;
  o.spec_section = "docs/theory.md §5.1, §6.4 (O4.nn_budget)";
  o.statement = "some W with ||W||_F <= W_M approximates F_free on Omega with eps_N <= rho_M - d_F "
                "(A_NN with the part of A_rho it leaves)";
  o.method = "F_free at each start state on the reference enclosed in Boost.Interval and Arb, and at a "
             "follower's by the cascade (F_free without the leader's applied force, less its bound B_ij from "
             "the leader's saturation); refuted where ||F_free|| - W_M sqrt(N_h+1) > rho_M - d_F in both";
  o.arithmetic = "rigorous interval";
  o.hypothesis = "none (a statement about the scenario's start states)";
  o.margin_unit = "N (upper end of rho_M - d_F + W_M sqrt(N_h+1) - ||F_free(x(0))||)";
  o.inputs = NnBudgetInputsJson(group);
  return o;
}

Obligation RunNnBudget(const VehicleGroup& group) {
  Obligation o = DescribeNnBudget(group);
  const NnBudgetResult r = ComputeNnBudget(o.inputs);
  o.claims = r.claims;
  o.verdict = r.verdict;
  o.margin = r.margin;
  o.details = {{"reason", r.reason}};
  return o;
}

}  // namespace verification
}  // namespace auvform
