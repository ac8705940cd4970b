// Obligation O6 (adversary/o6.hpp, theory §6): INCONCLUSIVE when the
// semi-global condition fails, the envelope bound B = Σ_i Σ_k sup ē_k,i² recomputed
// independently, PROVED below it and REFUTED above it with the hypotheses recorded.
#include <catch2/catch.hpp>

#include <cmath>

#include "lyapunov/bounds.hpp"
#include "lyapunov/point_check.hpp"
#include "tests/controller/default_scenario.hpp"
#include "adversary/o6.hpp"
#include "adversary/search.hpp"

namespace auvform {
namespace adversary {
namespace o6_test_file {

using Catch::Contains;

AdversaryConfig Config() {
  AdversaryConfig c;
  c.start = 1.0;
  c.horizon = 2.0;
  c.knot_dt = 0.5;
  c.window = 0.5;
  c.vehicles = {0};
  return c;
}

/// Gains that satisfy the semi-global condition: c = 2 + 0.5 + 2.5 + 0.8355·10·0.2 < 16.
test::FormationScenario Admissible() {
  test::FormationScenario sc = test::DefaultScenario(2.0);
  for (auto& v : sc.formation.vehicles) {
    v.w_max = 20.0;
    v.v_max = 10.0;
    v.rho_max = 10.0;
  }
  return sc;
}

AdversaryProblem MakeProblem(const test::FormationScenario& sc) {
  return AdversaryProblem(sc.fleet, sc.formation, test::DefaultIntegrator(2.0), Config());
}

TEST_CASE("O6 is INCONCLUSIVE at the docs/theory.md §8 gains (c = 304.5 >= 16)") {
  const AdversaryProblem problem = MakeProblem(test::DefaultScenario(2.0));
  const Eigen::VectorXd p = StartPoint(problem, 1, 0);
  const O6Result o6 = EvaluateO6(problem, p, problem.RunWitness(p));
  CHECK(o6.verdict == Verdict::kInconclusive);
  REQUIRE(o6.vehicles.size() == 4);
  const double c = 0.5 * 0.01 * 200 * 200 + 0.5 * 0.01 * 30 * 30 + 0.5 * 0.05 * 60 * 60 +
                   3 * 0.2785 * 60 * 0.2;
  for (const VehicleEnvelope& v : o6.vehicles) {
    CHECK(v.c == Approx(c).epsilon(1e-12));
    CHECK(v.threshold == Approx(0.4 * 40).epsilon(1e-12));
    CHECK_FALSE(v.exists);
  }
  CHECK_THAT(o6.reason, Contains("semi-global") && Contains("c = 304.526 >= min lambda * min k_p = 16"));
  const nlohmann::ordered_json j = O6Json(o6);
  CHECK(j["verdict"] == "INCONCLUSIVE");
  CHECK(j["numbers"]["bound"].is_null());
}

TEST_CASE("O6 compares J* with the envelope bound recomputed from V_bar, alpha, c") {
  const test::FormationScenario sc = Admissible();
  const AdversaryProblem problem = MakeProblem(sc);
  const Eigen::VectorXd p = StartPoint(problem, 2, 0);
  const WitnessRun run = problem.RunWitness(p);
  const O6Result o6 = EvaluateO6(problem, p, run);
  // Independent bound: V_env(t) = V̄e^{−αt} + (c/α)(1 − e^{−αt}), ē = acosh(exp(V_env/k_p)).
  const lyapunov::PointEvaluator points(sc.fleet, sc.formation);
  const Eigen::VectorXd y0 = points.system().InitialState();
  double bound = 0.0;
  for (int i = 0; i < 4; ++i) {
    const auto& gains = sc.formation.vehicles[static_cast<std::size_t>(i)];
    const auto in = lyapunov::MakeBoundInputs<double>(gains, sc.fleet[static_cast<std::size_t>(i)].params);
    const int off = points.layout().ControllerOffset(i) + points.controller().VOffset(i);
    const auto sg = lyapunov::CalcSemiGlobalBounds<double>(
        in, points.CalcVe(i, 0.0, y0), y0.segment(off, kNnInputs * gains.hidden).norm());
    REQUIRE(sg.exists == Tribool::kTrue);
    REQUIRE(sg.level_certified);
    double sup = 0.0;  // ē is the same on the three axes (equal k_p)
    for (int n = 150; n <= 200; ++n) {
      const double t = 0.01 * n;
      const double v_env = sg.v_bar * std::exp(-sg.alpha * t) +
                           sg.c / sg.alpha * (1.0 - std::exp(-sg.alpha * t));
      sup = std::max(sup, std::acosh(std::exp(v_env / 40.0)));
    }
    bound += 3.0 * sup * sup;
  }
  CHECK(o6.bound == Approx(bound).epsilon(1e-9));
  REQUIRE(o6.J == run.J);
  // Below the bound a search proves nothing: NOT REFUTED, never PROVED.
  CHECK(o6.verdict == (run.J > bound ? Verdict::kRefuted : Verdict::kNotRefuted));
  if (o6.verdict == Verdict::kNotRefuted) {
    CHECK(O6Json(o6)["verdict"] == "NOT REFUTED");
    CHECK_THAT(o6.reason, Contains("sampled") && Contains("not a proof"));
    CHECK(adversary::O6FromJson(O6Json(o6)).verdict == Verdict::kNotRefuted);
  }
  CHECK(o6.tightness == Approx(run.J / bound));
  CHECK(o6.margin == Approx(bound - run.J));

  SECTION("above the bound: REFUTED, noting the hypotheses the witness voids") {
    WitnessRun worse = run;
    worse.J = 2.0 * o6.bound;
    worse.saturated = true;
    worse.needed_rho_lower_bound.assign(4, 0.0);
    worse.needed_rho_lower_bound[2] = 11.0;  // > ρ_M = 10
    const O6Result refuted = EvaluateO6(problem, p, worse);
    CHECK(refuted.verdict == Verdict::kRefuted);
    CHECK(refuted.witness_saturated);
    CHECK(refuted.witness_needs_rho_above_max);
    CHECK_THAT(refuted.reason, Contains("exceeds") && Contains("H_sat") && Contains("rho > rho_M"));
    CHECK(O6Json(refuted)["verdict"] == "REFUTED");
  }
}

}  // namespace o6_test_file
}  // namespace adversary
}  // namespace auvform
