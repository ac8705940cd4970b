// O4.nn_budget (docs/theory.md §5.1, §6.4): A_NN with the budget A_rho leaves it is refuted at
// a start state where ||F_free|| - W_M sqrt(N_h+1) > rho_M - d_F in both arithmetics; the
// refutation reaches O4 through its A_NN hypothesis; the checker rejects a forged verdict,
// claim or start force. Cases: the built-in default (not refuted: W_M sqrt(11) = 663 N covers
// its start) and the same scenario with a tuner's small W_M, rho_M and large lambda.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "controller/formation_controller.hpp"
#include "lyapunov/second_order.hpp"
#include "model/auv_dynamics.hpp"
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

/// F_free of follower i (F with tau_w = 0 everywhere) at t = 0 of `sc` when its leader applies
/// the torque `tau`, by the route the monitor takes (the leader's plant derivative, the
/// double CalcTargetAcceleration): what the cascade's F0 + G tau must equal [N].
Eigen::Vector3d FollowerForceWithLeaderTorque(const Scenario& sc, int i, const Torque<double>& tau) {
  const FormationController controller(sc.formation, sc.fleet);
  std::vector<int> sizes;
  for (std::size_t v = 0; v < sc.fleet.size(); ++v) sizes.push_back(controller.StateSize(static_cast<int>(v)));
  const FleetLayout layout = FleetLayout::Make(sizes);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(layout.total), y_dot = Eigen::VectorXd::Zero(layout.total);
  for (std::size_t v = 0; v < sc.fleet.size(); ++v) {
    y.segment<kPlantSize>(layout.PlantOffset(static_cast<int>(v))) = sc.fleet[v].initial;
  }
  const DisturbanceVec<double> none = DisturbanceVec<double>::Zero();
  const int j = sc.formation.vehicles[static_cast<std::size_t>(i)].leader;
  const auto ju = static_cast<std::size_t>(j), iu = static_cast<std::size_t>(i);
  y_dot.segment<kPlantSize>(layout.PlantOffset(j)) = CalcPlantDerivative(sc.fleet[ju].params, sc.fleet[ju].initial, tau, none);
  const Torque<double> no_torque = Torque<double>::Zero();
  const PlantState<double> x_dot = CalcPlantDerivative(sc.fleet[iu].params, sc.fleet[iu].initial, no_torque, none);
  const ReferenceSample ref = EvalReference(sc.formation.reference, 0.0);
  const Eigen::Vector3d acc = lyapunov::CalcTargetAcceleration(controller, i, ref, y, y_dot, layout);
  const VehicleSignals<double> s = controller.CalcSignals<double>(i, ref, y, layout);
  return lyapunov::CalcSecondOrderTerms<double>(sc.fleet[iu].params, sc.formation.vehicles[iu], s, sc.fleet[iu].initial,
                                                x_dot[plant::kV], x_dot[plant::kW], none, acc)
      .F;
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

TEST_CASE("the cascade: a follower's F_free is F0 plus its leader's torque term, bounded by B_ij over the limits",
          "[verification][nn_budget]") {
  Scenario sc = LoadBuiltinScenario();
  sc.formation.vehicles[1].rotating_offset = true;  // the offset's yaw term enters G_ij too
  const VehicleGroup g = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max).groups.at(0);
  REQUIRE(g.follower_forces.size() == 3);
  for (const FollowerStartForce& f : g.follower_forces) {
    INFO(f.vehicle);
    int i = 0;
    while (sc.fleet[static_cast<std::size_t>(i)].name != f.vehicle) ++i;
    // F0 is F_free at tau_j = 0, enclosed in both arithmetics.
    const Eigen::Vector3d f0 = FollowerForceWithLeaderTorque(sc, i, Torque<double>::Zero());
    CHECK((f.value - f0).norm() <= 1e-9 * (1.0 + f0.norm()));
    CHECK(f.norm_lower <= f0.norm());
    CHECK(f.norm_lower_arb <= f0.norm());
    CHECK(f.norm_lower >= f0.norm() * (1.0 - 1e-9));
    // Every corner of the limits moves F_free by at most B_ij, and the largest move is B_ij.
    const json entry = FollowerStartForceJson(f);
    const Interval b = CalcLeaderForceBound<Interval>(entry);
    const ArbInterval b_arb = CalcLeaderForceBound<ArbInterval>(entry);
    double largest = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d lim = f.leader_limits;
      const Torque<double> tau((corner & 1) ? lim[0] : -lim[0], (corner & 2) ? lim[1] : -lim[1],
                               (corner & 4) ? lim[2] : -lim[2]);
      largest = std::max(largest, (FollowerForceWithLeaderTorque(sc, i, tau) - f0).norm());
    }
    CHECK(largest > 100.0);  // 300 N of surge alone moves it by about m11,i / m11,j * 300 N
    CHECK(largest <= b.upper());
    CHECK(largest <= b_arb.upper());
    CHECK(b.upper() <= largest * (1.0 + 1e-9));
    CHECK(b_arb.upper() <= largest * (1.0 + 1e-9));
  }
}

TEST_CASE("a follower refutes by the cascade where its leader's start does not", "[verification][nn_budget]") {
  // A follower started at 10 m/s surge and 1 rad/s yaw rate has its damping, Coriolis and
  // M_dot terms in F, well beyond the leader's force bound (~515 N); W_M = 30 covers the
  // leader's start (13.6 N against W_M sqrt(11) = 99.5 N + 24.1 N) but not the follower's.
  Scenario sc = LoadBuiltinScenario();
  for (auto& v : sc.formation.vehicles) {
    v.w_max = 30.0;
    v.lambda = Eigen::Vector3d::Constant(10.0);
  }
  const Scenario calm = sc;
  sc.fleet[2].initial[plant::kU] = 10.0;
  sc.fleet[2].initial[plant::kR] = 1.0;
  const VehicleGroup g = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max).groups.at(0);
  const Obligation o = RunNnBudget(g);
  for (const FollowerStartForce& f : g.follower_forces) INFO(f.vehicle << " ||F0|| >= " << f.norm_lower << " N");
  INFO(o.details.dump() << o.claims.dump());
  CHECK(o.verdict == Verdict::kRefuted);
  CHECK(o.claims.at("best_start_point").at("vehicle") == sc.fleet[2].name);
  CHECK(o.claims.at("leader_force_bounds").size() == 3);
  CHECK_THAT(o.details.at("reason").get<std::string>(),
             Contains("at t = 0 s " + sc.fleet[2].name + " has ||F_free|| >= ") &&
                 Contains("less the bound ") && Contains("from the leader's saturation"));
  // Started at rest the group is not refuted: the verdict comes from the follower's number.
  CHECK(RunNnBudget(MakeVerificationInputs(calm.fleet, calm.formation, calm.integrator.theta_max).groups.at(0)).verdict ==
        Verdict::kInconclusive);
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
  {
    // A follower's leader-force bound forged small (it would let the follower refute).
    json forged = cert;
    Find(forged, "O4.nn_budget")["claims"]["leader_force_bounds"][0]["leader_force_bound"] = IntervalClaim{1.0, 1.0}.ToJson();
    CHECK(Names(CheckCertificate(forged, &DefaultInputs()), "do not match their recomputation"));
  }
  {
    // ... or through its inputs: smaller leader limits give a smaller B_ij, but they are the scenario's.
    json forged = cert;
    Find(forged, "O4.nn_budget")["inputs"]["follower_start_forces"][0]["leader_limits"] = {1.0, 1.0, 1.0};
    CHECK(Names(CheckCertificate(forged, &DefaultInputs()), "input 'follower_start_forces' differs from the scenario's"));
  }
}

}  // namespace nn_budget_test_file
}  // namespace verification
}  // namespace auvform
