// Hypothesis accounting (docs/theory.md §6.9): O4 lists H_sat, A_rho, A_NN, A0 and
// the lemmas it uses, each PROVED (by which obligation), REFUTED (with the numbers) or
// ASSUMED; a REFUTED hypothesis downgrades a PROVED derivation; "PROVED given …" names the
// ASSUMED ones. Cases: the default scenario, scenarios/o3_proved.yaml (rho_M = 16 N against a
// follower's 35.87 N) and synthetic inputs.
#include <catch2/catch.hpp>

#include <string>

#include "scenario/scenario.hpp"
#include "verification/hypotheses.hpp"
#include "verification/obligations.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace hypotheses_test_file {

using nlohmann::json;
using Catch::Matchers::Contains;

const Hypothesis& Named(const std::vector<Hypothesis>& list, const std::string& name) {
  for (const auto& h : list) {
    if (h.name == name) return h;
  }
  FAIL("no hypothesis " << name);
  return list.front();
}

/// O4 of the built-in default (formulas only), without its hypotheses.
const Obligation& DefaultO4() {
  static const Obligation o4 = [] {
    const Scenario sc = LoadBuiltinScenario();
    return RunO4(MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max).groups[0], false);
  }();
  return o4;
}

/// The hypothesis `name` of `o4` given `earlier`.
Hypothesis Derived(const Obligation& o4, const EarlierObligations& earlier, const std::string& name) {
  return Named(DeriveHypotheses(o4.recipe, o4.id, o4.inputs, o4.claims, earlier), name);
}

/// Every lemma O4 uses PROVED, the given O3 verdicts for the box variant, joint not run.
EarlierObligations Lemmas(const Obligation& o4, const std::string& suffix, Verdict o3) {
  EarlierObligations e;
  for (const char* id : {"O1.robust", "O1.frobenius"}) e[id] = {Verdict::kProved, json::object()};
  const O4Claims c = O4Claims::FromJson(o4.claims);
  e["O1.sector_e" + suffix] = {Verdict::kProved, {{"e_bar", c.e_bar ? c.e_bar->hi : 1.0}}};
  e["O1.sector_r" + suffix] = {Verdict::kProved, {{"r_bar", c.r_bar ? c.r_bar->hi : 1.0}}};
  e["O2.M_bounds" + suffix] = {Verdict::kProved, json::object()};
  for (const char* ch : {"u", "q", "r"}) e[std::string("O3.tau_") + ch + suffix] = {o3, json::object()};
  return e;
}

TEST_CASE("H_sat is PROVED only by three PROVED O3 channels of one variant", "[verification][hypotheses]") {
  const Obligation& o4 = DefaultO4();
  EarlierObligations e = Lemmas(o4, "", Verdict::kProved);
  CHECK(Derived(o4, e, "H_sat").status ==
        HypothesisStatus::kProved);
  e["O3.tau_q"].verdict = Verdict::kRefuted;
  e["O3.tau_q"].margin = -1310.68;
  const Hypothesis h = Derived(o4, e, "H_sat");
  // O3's bound is a sufficient condition: its failure leaves H_sat undecided, with the gap.
  CHECK(h.status == HypothesisStatus::kInconclusive);
  CHECK_THAT(h.evidence, Contains("O3.tau_q REFUTED by -1311") && Contains("unsaturated"));
  for (const char* ch : {"u", "q", "r"}) e[std::string("O3.joint_") + ch] = {Verdict::kProved, json::object()};
  const Hypothesis joint = Derived(o4, e, "H_sat");
  CHECK(joint.status == HypothesisStatus::kProved);
  CHECK_THAT(joint.evidence, Contains("O3.joint_q"));
}

TEST_CASE("A_rho compares rho_M with the certified disturbance bound", "[verification][hypotheses]") {
  const Obligation& o4 = DefaultO4();
  const EarlierObligations e = Lemmas(o4, "", Verdict::kProved);
  json inputs = o4.inputs;
  inputs["disturbance_part_bound"] = 35.87;
  for (const auto& [rho, status] : {std::pair<double, HypothesisStatus>{40.0, HypothesisStatus::kProved},
                                    {16.0, HypothesisStatus::kRefuted},
                                    {35.87, HypothesisStatus::kProved}}) {  // ρ_M = d̄_F exactly
    inputs["rho_max"] = rho;
    const Hypothesis h = Named(DeriveHypotheses(o4.recipe, o4.id, inputs, o4.claims, e), "A_rho");
    INFO("rho_M = " << rho << ": " << h.evidence);
    CHECK(h.status == status);
    CHECK_THAT(h.evidence, Contains("margin rho_M - d_F"));
  }
  // The default's ρ_M = 60 N covers the followers' 35.87 N.
  const Hypothesis def = Derived(o4, e, "A_rho");
  CHECK(def.status == HypothesisStatus::kProved);
  CHECK(o4.inputs.at("disturbance_part_bound").get<double>() == Approx(35.87).epsilon(1e-3));
}

TEST_CASE("o3_proved.yaml: O4's derivation holds but A_rho is REFUTED or A_NN, A0 undecided, so O4 is not PROVED", "[verification][hypotheses]") {
  const Scenario sc = LoadScenarioFile(std::string(AUVFORM_SOURCE_DIR) + "/scenarios/o3_proved.yaml");
  const VerificationInputs in = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  bool follower_seen = false;
  for (const VehicleGroup& g : in.groups) {
    const Obligation o4 = RunO4(g, true);
    INFO(o4.id);
    if (o4.verdict != Verdict::kProved) continue;  // the §5 formulas alone, as before
    const std::vector<Hypothesis> hyps =
        DeriveHypotheses(o4.recipe, o4.id, o4.inputs, o4.claims, Lemmas(o4, GroupSuffix(g), Verdict::kProved));
    const Hypothesis& rho = Named(hyps, "A_rho");
    if (g.f_dist_bound > g.gains.rho_max) {
      follower_seen = true;
      CHECK(rho.status == HypothesisStatus::kRefuted);
      CHECK_THAT(rho.evidence, Contains("rho_M = 16 N"));
      CHECK(VerdictGiven(o4.verdict, hyps) == Verdict::kInconclusive);
    } else {
      CHECK(rho.status == HypothesisStatus::kProved);
      // A_NN and A0 are not decided here (no O4.nn_budget among the earlier obligations, no
      // invariant box of the internal states): the derivation is not a PROVED.
      CHECK(VerdictGiven(o4.verdict, hyps) == Verdict::kInconclusive);
      CHECK_THAT(DowngradeNote(o4.verdict, hyps), Contains("INCONCLUSIVE (undecided)") && Contains("A_NN") &&
                                                      Contains("A0"));
    }
  }
  CHECK(follower_seen);
}

TEST_CASE("lemmas: PROVED by their obligation, REFUTED with it, INCONCLUSIVE when not proved or on another box", "[verification][hypotheses]") {
  const Obligation& o4 = DefaultO4();
  EarlierObligations e = Lemmas(o4, "", Verdict::kProved);
  CHECK(Derived(o4, e, "O1.robust").status ==
        HypothesisStatus::kProved);
  e["O1.robust"].verdict = Verdict::kRefuted;
  CHECK(Derived(o4, e, "O1.robust").status ==
        HypothesisStatus::kRefuted);
  e.erase("O1.frobenius");
  CHECK_THAT(Derived(o4, e, "O1.frobenius").evidence,
             Contains("not in the certificate"));
  CHECK(Derived(o4, e, "O1.frobenius").status == HypothesisStatus::kInconclusive);
  CHECK(Derived(o4, e, "O2.M_bounds").status == HypothesisStatus::kProved);
  e["O2.M_bounds"].verdict = Verdict::kInconclusive;
  CHECK(Derived(o4, e, "O2.M_bounds").status == HypothesisStatus::kInconclusive);
  // No hypothesis of O4 is ASSUMED: each is decided or INCONCLUSIVE with its numbers.
  for (const Hypothesis& h : DeriveHypotheses(o4.recipe, o4.id, o4.inputs, o4.claims, e)) {
    INFO(h.name);
    CHECK(h.status != HypothesisStatus::kAssumed);
  }
}

TEST_CASE("a REFUTED or INCONCLUSIVE hypothesis downgrades PROVED, and ASSUMED ones are named", "[verification][hypotheses]") {
  std::vector<Hypothesis> h = {{"A", "", HypothesisStatus::kProved, "by X"},
                               {"B", "", HypothesisStatus::kAssumed, "why"},
                               {"C", "", HypothesisStatus::kAssumed, "why"}};
  CHECK(VerdictGiven(Verdict::kProved, h) == Verdict::kProved);
  CHECK(VerdictText(Verdict::kProved, h) == "PROVED given B, C");
  CHECK(VerdictText(Verdict::kInconclusive, h) == "INCONCLUSIVE");
  h[0].status = HypothesisStatus::kInconclusive;
  CHECK(VerdictGiven(Verdict::kProved, h) == Verdict::kInconclusive);
  CHECK(DowngradeNote(Verdict::kProved, h) == "the derivation gives PROVED but it rests on INCONCLUSIVE (undecided) A");
  h[0].status = HypothesisStatus::kRefuted;
  CHECK(VerdictGiven(Verdict::kProved, h) == Verdict::kInconclusive);
  CHECK(DowngradeNote(Verdict::kProved, h) == "the derivation gives PROVED but it rests on REFUTED A");
  CHECK(VerdictGiven(Verdict::kRefuted, h) == Verdict::kRefuted);
  CHECK(HypothesesFrom(HypothesesJson(h)).size() == 3);
  CHECK(HypothesesJson(HypothesesFrom(HypothesesJson(h))) == HypothesesJson(h));
  CHECK(VerdictText(Verdict::kProved, {}) == "PROVED");
}

TEST_CASE("verify's reason column: every INCONCLUSIVE says why, also with a positive margin", "[verification][hypotheses]") {
  // O7 on o3_proved.yaml: INCONCLUSIVE with margin +1.5e-4 W, the box cap reached.
  Obligation o7;
  o7.verdict = Verdict::kInconclusive;
  o7.margin = 1.5e-4;
  o7.details = {{"blocking", "-sup_d Vdot_core in [-1.93, -1.92]"}};
  ProofPart part;
  part.result.undecided = 78975;
  part.result.evaluations = 399999;
  part.result.budget_exhausted = true;
  part.result.blocking = "-sup_d Vdot_core in [-1.93, -1.92]";
  o7.parts = {part};
  CHECK(VerdictReason(o7) == "78975 boxes undecided after 399999 evaluations (the box or time budget ran out; the "
                             "margin is over the decided boxes only); widest: -sup_d Vdot_core in [-1.93, -1.92]");
  o7.parts[0].result.budget_exhausted = false;
  CHECK_THAT(VerdictReason(o7), Contains("the depth or width limit was reached"));
  // O4 on semi_global.yaml: a positive margin, downgraded by a REFUTED A_rho.
  Obligation o4;
  o4.verdict = Verdict::kInconclusive;
  o4.margin = 4.329;
  o4.details = {{"downgraded", "the derivation gives PROVED"}};
  o4.hypotheses = {{"A_NN", "", HypothesisStatus::kAssumed, "why"},
                   {"A_rho", "", HypothesisStatus::kRefuted, "rho_M = 10 N, d_F = 35.87 N"}};
  CHECK(VerdictReason(o4) == "A_rho REFUTED: rho_M = 10 N, d_F = 35.87 N");
  // A stated reason wins over the boxes; PROVED names what it assumes.
  o7.details["reason"] = "c >= min lambda * min k_p";
  CHECK(VerdictReason(o7) == "c >= min lambda * min k_p");
  o4.verdict = Verdict::kProved;
  o4.details = json::object();
  o4.hypotheses[1].status = HypothesisStatus::kProved;
  CHECK(VerdictReason(o4) == "given A_NN");
}

}  // namespace hypotheses_test_file
}  // namespace verification
}  // namespace auvform
