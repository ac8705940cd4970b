// O4.nn_budget (docs/theory.md §5.1, §6.4): A_NN with the budget A_rho leaves it is refuted at
// a start state where ||F_free|| - W_M sqrt(N_h+1) > rho_M - d_F in both arithmetics; the
// refutation reaches O4 through its A_NN hypothesis; the checker rejects a forged verdict,
// claim or start force. Cases: the built-in default (not refuted: W_M sqrt(11) = 663 N covers
// its start) and the same scenario with a tuner's small W_M, rho_M and large lambda.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "lyapunov/second_order.hpp"
#include "scenario/scenario.hpp"
#include "tests/verification/verification_fixtures.hpp"
#include "verification/certificate.hpp"
#include "verification/hypotheses.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace nn_budget_test_file {

using nlohmann::json;
using Catch::Matchers::Contains;
using fixtures::DefaultCertificate;
using fixtures::DefaultInputs;

/// The default scenario with the gains a certified tuning once chose: W_M = 4.4e-5,
/// rho_M = 36.36 N, lambda = 10 1/s, L = 0.758 m (their F_free at the start is ~18 N).
VerificationInputs TunedInputs() {
  Scenario sc = LoadBuiltinScenario();
  for (auto& v : sc.formation.vehicles) {
    v.w_max = 4.4e-5;
    v.rho_max = 36.36;
    v.L = 0.758;
    v.lambda = Eigen::Vector3d::Constant(10.0);
  }
  return MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
}

json& Find(json& cert, const std::string& id) {
  for (json& o : cert.at("obligations")) {
    if (o.at("id") == id) return o;
  }
  FAIL("no obligation " << id);
  return cert;
}

bool Names(const CheckReport& r, const std::string& text) {
  for (const std::string& p : r.problems) {
    if (p.find(text) != std::string::npos) return true;
  }
  INFO("problems: " << json(r.problems).dump());
  return false;
}

TEST_CASE("the start forces enclose the double F_free in both arithmetics", "[verification][nn_budget]") {
  const VehicleGroup& g = DefaultInputs().groups.at(0);
  REQUIRE(g.start_forces.size() == 1);  // the leader; three followers carry its force
  CHECK(g.followers == 3);
  const StartForce& p = g.start_forces[0];
  const double norm = p.value.norm();
  CHECK(norm > 1.0);
  CHECK(p.norm_lower <= norm);
  CHECK(p.norm_lower_arb <= norm);
  CHECK(p.norm_lower >= norm * (1.0 - 1e-9));
  CHECK(p.norm_lower_arb >= norm * (1.0 - 1e-9));
}

TEST_CASE("O4.nn_budget: not refuted on the default, refuted on small W_M and rho_M", "[verification][nn_budget]") {
  const Obligation def = RunNnBudget(DefaultInputs().groups.at(0));
  CHECK(def.verdict == Verdict::kInconclusive);
  CHECK(def.margin > 600.0);  // 24.1 N + 663 N - 10.8 N
  CHECK_THAT(def.details.at("reason").get<std::string>(), Contains("not bounded"));
  const VerificationInputs tuned = TunedInputs();
  const Obligation o = RunNnBudget(tuned.groups.at(0));
  CHECK(o.verdict == Verdict::kRefuted);
  CHECK(o.margin < -10.0);
  CHECK_THAT(o.details.at("reason").get<std::string>(), Contains("t = 0 s leader") && Contains("no weights"));
  // Dropping the budget test (a cover as large as the default's) gives no refutation: the
  // verdict comes from the numbers, not from the gains' names.
  VehicleGroup wide = tuned.groups.at(0);
  wide.gains.w_max = 200.0;
  CHECK(RunNnBudget(wide).verdict == Verdict::kInconclusive);
  // Its refutation is A_NN's, and a PROVED derivation of O4 becomes INCONCLUSIVE.
  EarlierObligations earlier;
  earlier[o.id] = {o.verdict, o.inputs};
  const Obligation o4 = RunO4(tuned.groups.at(0), false);
  const std::vector<Hypothesis> h = DeriveHypotheses(o4.recipe, o4.id, o4.inputs, o4.claims, earlier);
  bool seen = false;
  for (const Hypothesis& x : h) {
    if (x.name != "A_NN") continue;
    seen = true;
    CHECK(x.status == HypothesisStatus::kRefuted);
    CHECK_THAT(x.evidence, Contains("O4.nn_budget is REFUTED"));
  }
  CHECK(seen);
  CHECK(VerdictGiven(Verdict::kProved, h) == Verdict::kInconclusive);
}

TEST_CASE("the checker re-derives O4.nn_budget and rejects a forged one", "[verification][nn_budget]") {
  json cert = DefaultCertificate();
  const json& ob = Find(cert, "O4.nn_budget");
  CHECK(ob.at("verdict") == "INCONCLUSIVE");
  {
    json forged = cert;
    Find(forged, "O4.nn_budget")["verdict"] = "REFUTED";
    CHECK(Names(CheckCertificate(forged, &DefaultInputs()), "O4.nn_budget: verdict REFUTED but the re-check gives"));
  }
  {
    json forged = cert;
    Find(forged, "O4.nn_budget")["claims"]["nn_cover"] = IntervalClaim{1.0, 1.0}.ToJson();
    CHECK(Names(CheckCertificate(forged, &DefaultInputs()), "do not match their recomputation"));
  }
  {
    // A start force raised until it refutes: the verdict follows the inputs, but the inputs
    // are the scenario's, re-derived by the checker.
    json forged = cert;
    json& o = Find(forged, "O4.nn_budget");
    o["inputs"]["start_forces"][0]["norm_lower"] = 1e4;
    o["inputs"]["start_forces"][0]["norm_lower_arb"] = 1e4;
    CHECK(Names(CheckCertificate(forged, &DefaultInputs()), "input 'start_forces' differs from the scenario's"));
  }
}

}  // namespace nn_budget_test_file
}  // namespace verification
}  // namespace auvform
