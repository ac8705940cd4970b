// The hypotheses of a verdict (verification/hypotheses.hpp, docs/theory.md §6.9).
#include "verification/hypotheses.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"
#include "verification/leader_force.hpp"
#include "verification/obligations_o8.hpp"
#include "verification/predicate_util.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {

using nlohmann::json;

namespace {

/// The status a hypothesis gets from the obligation `lemma` that proves it.
Hypothesis FromLemma(const std::string& name, const std::string& statement, const std::string& lemma,
                     const EarlierObligations& earlier) {
  Hypothesis h{name, statement, HypothesisStatus::kInconclusive, ""};
  const auto it = earlier.find(lemma);
  if (it == earlier.end()) {
    h.evidence = lemma + " is not in the certificate";
    return h;
  }
  switch (it->second.verdict) {
    case Verdict::kProved:
      h.status = HypothesisStatus::kProved;
      h.evidence = "by " + lemma;
      break;
    case Verdict::kRefuted:
      h.status = HypothesisStatus::kRefuted;
      h.evidence = lemma + " is REFUTED";
      break;
    default:
      h.evidence = lemma + " is " + VerdictName(it->second.verdict) + ", not proved";
      break;
  }
  return h;
}

/// H_sat: every channel of the box variant, or every channel of the joint variant, PROVED.
Hypothesis SaturationHypothesis(const std::string& suffix, const EarlierObligations& earlier) {
  Hypothesis h{"H_sat",
               "no actuator saturation along the run (tau_s = tau_c), docs/theory.md §5.1",
               HypothesisStatus::kInconclusive, ""};
  std::string not_proved;
  // With the compensation the group has O3.comp_k, which adds J^T F_hat to O3's bound: only
  // they decide H_sat then.
  const bool compensated = earlier.count("O3.comp_u" + suffix) > 0;
  for (const char* variant : {"O3.tau_", "O3.joint_", "O3.comp_"}) {
    if ((std::string(variant) == "O3.comp_") != compensated) continue;
    std::string ids;
    bool all = true;
    for (const char* ch : {"u", "q", "r"}) {
      const std::string id = std::string(variant) + ch + suffix;
      const auto it = earlier.find(id);
      const Verdict v = it == earlier.end() ? Verdict::kInconclusive : it->second.verdict;
      ids += (ids.empty() ? "" : ", ") + id;
      if (v != Verdict::kProved) {
        all = false;
        not_proved += (not_proved.empty() ? "" : ", ") + id + " " +
                      (it == earlier.end() ? std::string("missing") : VerdictName(v));
        if (it != earlier.end() && std::isfinite(it->second.margin)) {
          not_proved += " by " + Significant(it->second.margin, 4);
        }
      }
    }
    if (all) {
      h.status = HypothesisStatus::kProved;
      h.evidence = "by " + ids;
      return h;
    }
  }
  if (compensated) {
    h.evidence = "O3.comp does not prove it (" + not_proved +
                 "): the paper's terms' bound plus sup over Omega of |J^T F_hat| is not certified below the "
                 "limit, so whether the loop saturates is not decided; the bounds hold only while the run stays "
                 "unsaturated";
    return h;
  }
  h.evidence = "O3 does not prove it (" + not_proved +
               "): the certified sup of |tau_c| over the envelope exceeds the limit, so whether the loop "
               "saturates is not decided (O3's point is a worst case of that bound, not a state of the loop); "
               "the bounds hold only while the run stays unsaturated";
  return h;
}

/// A_rho's checkable part: ρ_M ≥ d̄_F, both enclosed (ρ_M from its decimal text).
Hypothesis DisturbanceHypothesis(const json& inputs) {
  Hypothesis h{"A_rho",
               "rho_M >= d_F, the certified bound of sup_k |disturbance part of F_k| over the "
               "group (the checkable part of A_rho, docs/theory.md §10.6)",
               HypothesisStatus::kInconclusive, ""};
  if (!inputs.contains("disturbance_part_bound")) {
    h.evidence = "no disturbance bound among the inputs";
    return h;
  }
  const double rho = inputs.at("rho_max").get<double>();
  const double bound = inputs.at("disturbance_part_bound").get<double>();
  const Interval rho_iv = EncloseDecimalAndBinary(rho);
  const Interval margin = rho_iv - Interval(bound);
  const std::string numbers = "rho_M = " + Significant(rho, 4) + " N, d_F = " + Significant(bound, 4) +
                              " N, margin rho_M - d_F = " + Significant(margin.lower(), 4) + " N";
  if (margin.lower() >= 0.0) {
    h.status = HypothesisStatus::kProved;
    h.evidence = numbers + " (what is left for eps_N + |omega|, which A_NN assumes)";
  } else if (margin.upper() < 0.0) {
    h.status = HypothesisStatus::kRefuted;
    h.evidence = numbers + ": rho_M does not cover the disturbances";
  } else {
    h.evidence = numbers + ": the enclosures overlap, not decided";
  }
  return h;
}

/// A_NN with the budget A_rho leaves it, decided by O4.nn_budget of the group.
Hypothesis NnHypothesis(const std::string& suffix, const EarlierObligations& earlier) {
  Hypothesis h{"A_NN",
               "ideal weights W, V with ||W||_F <= W_M, ||V||_F <= V_M approximate the "
               "disturbance-free smooth part of F on Omega_x with eps_N + |omega| <= rho_M - d_F "
               "(docs/theory.md §5.1)",
               HypothesisStatus::kInconclusive, ""};
  const std::string id = recipe::kO4NnBudget + suffix;
  const auto it = earlier.find(id);
  if (it == earlier.end()) {
    h.evidence = id + " is not in the certificate";
    return h;
  }
  double largest = 0.0;
  for (const json& p : it->second.inputs.value("start_forces", json::array())) {
    largest = std::max(largest, p.value("norm_lower", 0.0));
  }
  for (const json& p : it->second.inputs.value("follower_start_forces", json::array())) {  // by the cascade
    const Interval lower = Interval(p.value("norm_lower", 0.0)) - CalcLeaderForceBound<Interval>(p);
    largest = std::max(largest, lower.lower());
  }
  const std::string start = "||F_free|| >= " + Significant(largest, 4) + " N at a start state";
  // Omega's numbers, when O4.nn_budget states Omega (W = 0 declared).
  const json& claims = it->second.claims;
  const json sup = claims.is_object() ? claims.value("sup_bound", json()) : json();
  const json omega = claims.is_object() ? claims.value("omega", json()) : json();
  const std::string on_omega =
      sup.is_object() ? "W = 0 declared, sup over Omega of ||F_free|| <= " + Significant(NumberFrom(sup.at("norm_upper")), 4) +
                            " N"
                      : "Omega not available (" + (omega.is_object() ? omega.value("reason", std::string("?"))
                                                                      : std::string("not stated")) + ")";
  const bool compensated = it->second.inputs.value("compensation", false);
  if (compensated) {  // decided by identity (F_free - F_hat = 0), no Omega needed
    h.status = it->second.verdict == Verdict::kProved    ? HypothesisStatus::kProved
               : it->second.verdict == Verdict::kRefuted ? HypothesisStatus::kRefuted
                                                         : HypothesisStatus::kInconclusive;
    const bool exact = claims.is_object() && claims.value("residual", json()).is_string();
    const double budget = claims.is_object() ? NumberFrom(claims.at("budget").at(0)) : 0.0;
    h.evidence = id + " is " + VerdictName(it->second.verdict) + ": " +
                 (exact ? "F_free - F_hat = 0 identically (the compensation with the plant as nominal model), "
                          "W = 0 declared, against rho_M - d_F = " + Significant(budget, 4) + " N"
                        : std::string("the nominal model differs from the plant's, F_free - F_hat is not bounded"));
    return h;
  }
  if (it->second.verdict == Verdict::kProved) {
    h.status = HypothesisStatus::kProved;
    h.evidence = id + " is PROVED: " + on_omega + " < rho_M - d_F";
  } else if (it->second.verdict == Verdict::kRefuted) {
    h.status = HypothesisStatus::kRefuted;
    h.evidence = id + " is REFUTED (" + (sup.is_object() && claims.at("best_point").value("refutes", false)
                                             ? std::string("a point of Omega")
                                             : start) +
                 " exceeds W_M sqrt(N_h+1) + rho_M - d_F): no admissible W";
  } else {
    h.evidence = id + " is " + VerdictName(it->second.verdict) + ": " +
                 (largest > 0.0 ? start + " does not refute it; " : std::string()) + on_omega;
  }
  return h;
}

/// A0 from O8 of the same group: its verdict, and when it is not proved O8's reason.
Hypothesis AttitudeHypothesis(const std::string& suffix, const EarlierObligations& earlier) {
  const std::string lemma = std::string(recipe::kO8InvariantBox) + suffix;
  Hypothesis h = FromLemma("A0",
                           "the closed loop stays in the attitude envelope |theta| <= theta_max with v, w "
                           "bounded, so x-bar stays in the compact Omega_x (docs/theory.md §2, §5.1)",
                           lemma, earlier);
  const auto it = earlier.find(lemma);
  if (h.status == HypothesisStatus::kInconclusive && it != earlier.end() && it->second.claims.is_object()) {
    const std::string why = O8Reason(it->second.inputs, it->second.claims);
    if (!why.empty()) h.evidence += ": " + why;
  }
  return h;
}

std::vector<Hypothesis> O4Hypotheses(const std::string& id, const json& inputs, const json& claims,
                                     const EarlierObligations& earlier) {
  const std::string suffix = id.substr(std::string(recipe::kO4UltimateBound).size());
  std::vector<Hypothesis> out;
  out.push_back(SaturationHypothesis(suffix, earlier));
  out.push_back(DisturbanceHypothesis(inputs));
  out.push_back(NnHypothesis(suffix, earlier));
  out.push_back(AttitudeHypothesis(suffix, earlier));
  out.push_back(FromLemma("O1.robust", "|x| - x tanh(x/eps) <= 0.2785 eps (the constant in c)",
                          recipe::kO1Robust, earlier));
  out.push_back(FromLemma("O1.frobenius", "the Frobenius-norm inequality of the leakage terms",
                          recipe::kO1Frobenius, earlier));
  // The sector lemmas must hold on the box of the level set O4 certifies.
  const O4Claims c = O4Claims::FromJson(claims);
  const std::pair<const char*, std::optional<IntervalClaim>> sectors[2] = {
      {recipe::kO1SectorE, c.e_bar}, {recipe::kO1SectorR, c.r_bar}};
  const char* const keys[2] = {"e_bar", "r_bar"};
  for (int k = 0; k < 2; ++k) {
    const std::string lemma = std::string(sectors[k].first) + suffix;
    Hypothesis h = FromLemma(std::string(sectors[k].first) + suffix,
                             std::string("the sector bound in ") + (k == 0 ? "e" : "r") +
                                 " on the box of the certified level set",
                             lemma, earlier);
    const auto it = earlier.find(lemma);
    if (h.status == HypothesisStatus::kProved && sectors[k].second &&
        it->second.inputs.value(keys[k], -1.0) != sectors[k].second->hi) {
      h.status = HypothesisStatus::kInconclusive;
      h.evidence = lemma + " is proved on another box (" + keys[k] + " = " +
                   Significant(it->second.inputs.value(keys[k], -1.0), 4) + ", the level set needs " +
                   Significant(sectors[k].second->hi, 4) + ")";
    }
    out.push_back(std::move(h));
  }
  // m1 I <= M <= m2 I: O2.M_bounds proves it exactly (T1 T1^T = I reduced symbolically).
  out.push_back(FromLemma("O2.M_bounds", "m1 I <= M <= m2 I at every attitude", "O2.M_bounds" + suffix, earlier));
  return out;
}

}  // namespace

std::string CrossCheckHypothesesInArb(const json& inputs, const std::vector<Hypothesis>& hypotheses,
                                      long* evaluated) {
  for (const Hypothesis& h : hypotheses) {
    if (h.name != "A_rho" || (h.status != HypothesisStatus::kProved && h.status != HypothesisStatus::kRefuted)) continue;
    ++*evaluated;
    const ArbInterval margin = ArbInterval::DecimalAndBinary(inputs.at("rho_max").get<double>()) -
                               ArbInterval(inputs.at("disturbance_part_bound").get<double>());
    const bool agrees = h.status == HypothesisStatus::kProved ? margin.lower() >= 0.0 : margin.upper() < 0.0;
    if (!agrees) {
      return std::string("A_rho is ") + HypothesisStatusName(h.status) + " in Boost.Interval, but Arb's margin "
             "rho_M - d_F is [" + Significant(margin.lower(), 4) + ", " + Significant(margin.upper(), 4) + "] N";
    }
  }
  return "";
}

std::vector<Hypothesis> DeriveHypotheses(const std::string& recipe_id, const std::string& id,
                                         const json& inputs, const json& claims,
                                         const EarlierObligations& earlier) {
  if (recipe_id == recipe::kO4UltimateBound) return O4Hypotheses(id, inputs, claims, earlier);
  return {};
}

}  // namespace verification
}  // namespace auvform
