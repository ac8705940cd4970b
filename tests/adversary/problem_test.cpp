// J(p) of the worst-case disturbance search (adversary/problem.hpp, theory §7):
// exact AutoDiff gradients against central differences, J against an independent
// closed-loop simulation, the bounds d̄ of every signal, and the after-step rescale.
#include <catch2/catch.hpp>
#include "tests/common/rc_support.hpp"

#include <cmath>

#include "tests/adversary/problem_fixtures.hpp"
#include "tests/controller/default_scenario.hpp"
#include "adversary/search.hpp"
#include "adversary/simulation.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace adversary {
namespace problem_test_file {

/// theory §8 with every output point ζ on its slot, heading along the helix (ψ = π/2):
/// a gentle start, so the short-horizon checks do not sit on actuator-saturation switches.
test::FormationScenario GentleScenario(double horizon) {
  test::FormationScenario sc = test::DefaultScenario(horizon);
  const Eigen::Vector3d zeta_r0 = EvalReference(sc.formation.reference, 0.0).position;
  for (std::size_t i = 0; i < sc.fleet.size(); ++i) {
    sc.fleet[i].initial[plant::kPsi] = 0.5 * M_PI;
    sc.fleet[i].initial.head<3>() = zeta_r0 + sc.formation.vehicles[i].offset -
                                    Eigen::Vector3d(0.0, 1.0, 0.0);  // ζ = centre + L (0, 1, 0)
  }
  return sc;
}

using test_fixtures::MakeProblem;

/// The shared short problem with knots every second.
AdversaryConfig ShortConfig(ObjectiveKind objective) {
  return test_fixtures::ShortConfig(objective, 1.0);
}

TEST_CASE("AutoDiff gradient of J matches central differences on a short horizon") {
  const test::FormationScenario sc = GentleScenario(3.0);
  for (ObjectiveKind kind :
       {ObjectiveKind::kMean, ObjectiveKind::kTerminal, ObjectiveKind::kPeak, ObjectiveKind::kLate}) {
    const AdversaryProblem problem = MakeProblem(sc, ShortConfig(kind));
    REQUIRE(problem.size() == 4 * 2 * 3);
    const GradientCheck check = CheckGradient(problem, StartPoint(problem, 7, 0), 1e-3);
    INFO("objective " << ObjectiveName(kind) << ", max rel error " << check.max_rel_error);
    CHECK(check.autodiff.lpNorm<Eigen::Infinity>() > 0);
    CHECK(check.max_rel_error < 1e-6);
  }
}

TEST_CASE("the gradient check sets apart a component whose +-h crosses a switch") {
  const test::FormationScenario sc = GentleScenario(3.0);
  const AdversaryProblem problem = MakeProblem(sc, ShortConfig(ObjectiveKind::kMean));
  Eigen::VectorXd p = StartPoint(problem, 7, 0);
  const GradientCheck smooth = CheckGradient(problem, p, 1e-3);
  INFO("smooth point: switches at " << smooth.switch_components.size() << " components");
  CHECK(smooth.switch_components.empty());  // the gentle scenario stays off every branch
  // At the bound d_bar the difference straddles the signal's clamp: set apart, and the
  // rest is still compared.
  p[0] = problem.Upper()[0];
  const GradientCheck at_bound = CheckGradient(problem, p, 1e-3);
  REQUIRE(at_bound.switch_components.size() >= 1);
  CHECK(at_bound.switch_components.front() == 0);
  CHECK(at_bound.max_rel_error < 1e-6);
  // A run whose branches differ has another fingerprint.
  const WitnessRun base = problem.RunWitness(StartPoint(problem, 7, 0));
  CHECK(base.branch_steps == 0);
  const WitnessRun again = problem.RunWitness(StartPoint(problem, 7, 0));
  CHECK(again.branch_signature == base.branch_signature);
}

TEST_CASE("the gradient covers initial offsets and parameter perturbations too") {
  const test::FormationScenario sc = GentleScenario(2.0);
  AdversaryConfig c = ShortConfig(ObjectiveKind::kMean);
  c.horizon = 2.0;
  c.vehicles = {1};
  c.initial_offset = 0.5;
  c.parameter_perturbation = 0.1;
  const AdversaryProblem problem = MakeProblem(sc, c);
  REQUIRE(problem.size() == 2 * 2 + 3 + 10);
  REQUIRE(problem.SearchesFromZero());
  const GradientCheck check = CheckGradient(problem, StartPoint(problem, 3, 0), 1e-3);
  INFO("max rel error " << check.max_rel_error);
  CHECK(check.max_rel_error < 1e-6);
  // Every extra variable moves J.
  for (int j = 4; j < problem.size(); ++j) CHECK(check.autodiff[j] != 0.0);
}

TEST_CASE("the nominal J equals an independent simulation with the windowed trapezoid") {
  const test::FormationScenario sc = GentleScenario(4.0);
  AdversaryConfig c = ShortConfig(ObjectiveKind::kMean);
  c.start = 2.0;
  c.horizon = 4.0;
  c.window = 1.5;
  const AdversaryProblem problem = MakeProblem(sc, c);
  // The model's own simulator with the scenario's disturbance, J by the trapezoid rule.
  const test::FormationSystem system = test::MakeSystem(sc);
  Eigen::VectorXd y = system.InitialState();
  IntegratorSettings st = test::DefaultIntegrator(4.0);
  st.output_dt = st.dt;
  double sum = 0.0;
  Simulate(system, &y, st, [&](double t, const Eigen::VectorXd& yt, const FleetProbe& probe, bool) {
    if (t < 2.5 - 1e-9) return;
    double e2 = 0.0;
    for (const VehicleProbe& p : probe) e2 += p.error.squaredNorm();
    const bool end = std::fabs(t - 2.5) < 1e-9 || std::fabs(t - 4.0) < 1e-9;
    sum += (end ? 0.5 : 1.0) * st.dt * e2;
  });
  const double expected = sum / 1.5;
  CHECK(problem.EvaluateNominal() == Approx(expected).epsilon(1e-12));
}

TEST_CASE("J(p) is the same number in Evaluate, the witness run and AutoDiff") {
  const test::FormationScenario sc = GentleScenario(3.0);
  const AdversaryProblem problem = MakeProblem(sc, ShortConfig(ObjectiveKind::kPeak));
  const Eigen::VectorXd p = StartPoint(problem, 11, 2);
  const double J = problem.Evaluate<double>(p);
  const WitnessRun run = problem.RunWitness(p);
  CHECK(run.J == J);  // the cached prefix changes nothing
  CHECK(run.steps == 300);
  const AutoDiff Ja = problem.Evaluate<AutoDiff>(p.cast<AutoDiff>().eval());
  CHECK(Ja.value() == Approx(J).epsilon(1e-12));
  CHECK(run.max_bound_ratio <= 1.0);
}

TEST_CASE("every disturbance of the box stays within d_bar at every time") {
  const test::FormationScenario sc = GentleScenario(3.0);
  const AdversaryProblem problem = MakeProblem(sc, ShortConfig(ObjectiveKind::kMean));
  ::auvform::test::FixedProp("piecewise-linear signals of points within the bounds respect them", [&] {
    const auto unit = *rc::gen::container<std::vector<int>>(
        static_cast<std::size_t>(problem.size()), rc::gen::inRange(-1000000, 1000001));
    Eigen::VectorXd p(problem.size());
    for (int j = 0; j < problem.size(); ++j) p[j] = problem.Upper()[j] * unit[j] * 1e-6;
    const double t = *rc::gen::inRange(0, 3001) * 1e-3;
    for (int c = 0; c < static_cast<int>(problem.channels().size()); ++c) {
      RC_ASSERT(std::fabs(problem.ChannelValue(p, c, t)) <= problem.channels()[c].bound);
    }
  });
  // Project() puts any point back into the box.
  const Eigen::VectorXd far = 3.0 * problem.Upper();
  CHECK(problem.Project(far) == problem.Upper());
}

TEST_CASE("PostStepAll rescales like the controller and differentiates the branch taken") {
  const test::FormationScenario sc = GentleScenario(1.0);
  const test::FormationSystem system = test::MakeSystem(sc);
  const FormationController& c = system.controller();
  Eigen::VectorXd y = system.InitialState();
  const int off = system.layout().ControllerOffset(1);
  for (int k = 0; k < c.NnSize(1); ++k) y[off + k] = 100.0 * std::sin(1.0 + k);  // past W_M, V_M
  y[off + c.RhoOffset(1)] = c.vehicle(1).rho_max + 5.0;
  y[system.layout().ControllerOffset(2) + c.RhoOffset(2)] = -1.0;
  Eigen::VectorXd expected = y;
  system.PostStep(&expected);
  VecX<AutoDiff> ya = y.cast<AutoDiff>();
  ya[off].derivatives()[0] = 1.0;  // d/d Ŵ[0,0] of vehicle 1
  PostStepAll(c, system.layout(), &ya);
  for (Eigen::Index j = 0; j < y.size(); ++j) {
    CHECK(ya[j].value() == Approx(expected[j]).epsilon(1e-14).margin(1e-14));
  }
  CHECK(ya[off + c.RhoOffset(1)].value() == c.vehicle(1).rho_max);
  // Central difference of the double map along the same direction.
  const double h = 1e-4;
  Eigen::VectorXd plus = y, minus = y;
  plus[off] += h;
  minus[off] -= h;
  system.PostStep(&plus);
  system.PostStep(&minus);
  for (int k = 0; k < 3 * (c.vehicle(1).hidden + 1); ++k) {
    const double fd = (plus[off + k] - minus[off + k]) / (2 * h);
    CHECK(ya[off + k].derivatives()[0] == Approx(fd).margin(1e-8));
  }
}

TEST_CASE("WindowObjective: mean, terminal and smooth peak of known samples") {
  const double samples[5] = {1.0, 4.0, 2.0, 3.0, 5.0};  // E at steps 10..14, dt = 0.5
  WindowObjective<double> mean(ObjectiveKind::kMean, 8, 10, 14, 0.5);
  WindowObjective<double> terminal(ObjectiveKind::kTerminal, 8, 10, 14, 0.5);
  WindowObjective<double> peak(ObjectiveKind::kPeak, 8, 10, 14, 0.5);
  for (long n = 8; n <= 14; ++n) {
    const double e = n >= 10 ? samples[n - 10] : 100.0;  // outside the window: ignored
    mean.Add(n, e);
    terminal.Add(n, e);
    peak.Add(n, e);
  }
  CHECK(mean.Result() == Approx((0.5 * 1 + 4 + 2 + 3 + 0.5 * 5) * 0.5 / 2.0));
  CHECK(terminal.Result() == 5.0);
  double power = 0.0;
  for (double s : samples) power += std::pow(s, 8.0);
  CHECK(peak.Result() == Approx(std::pow(power / 5.0, 1.0 / 8.0)).epsilon(1e-13));
  CHECK(peak.Result() < 5.0);
}

TEST_CASE("WindowObjective late: the smooth maximum over steps and vehicles of the squared errors") {
  // Two vehicles at steps 10..12: the largest ‖e_i‖² is 9 (vehicle 1 at step 11).
  const double e2[3][2] = {{1.0, 4.0}, {2.0, 9.0}, {3.0, 0.5}};
  WindowObjective<double> late(ObjectiveKind::kLate, 8, 10, 12, 0.5);
  REQUIRE(late.PerVehicle());
  for (long n = 9; n <= 12; ++n) {
    for (int i = 0; i < 2; ++i) late.AddVehicle(n, n >= 10 ? e2[n - 10][i] : 100.0);  // step 9: outside
  }
  double power = 0.0;
  for (const auto& row : e2) power += std::pow(row[0], 8.0) + std::pow(row[1], 8.0);
  CHECK(late.Result() == Approx(std::pow(power / 6.0, 1.0 / 8.0)).epsilon(1e-13));
  CHECK(late.Result() < 9.0);
  CHECK(late.Result() > 9.0 * std::pow(1.0 / 6.0, 1.0 / 8.0));  // ≥ max / N^{1/p}
  // On a run: J_late lies between the largest per-vehicle error and that over N^{1/p}.
  const test::FormationScenario sc = GentleScenario(3.0);
  const AdversaryProblem problem = MakeProblem(sc, ShortConfig(ObjectiveKind::kLate));
  const Eigen::VectorXd p = StartPoint(problem, 5, 1);
  const double J = problem.Evaluate<double>(p);
  CHECK(problem.RunWitness(p).J == J);
  CHECK(J > 0.0);
}

TEST_CASE("CheckConfig rejects settings that do not fit the scenario") {
  const test::FormationScenario sc = GentleScenario(10.0);
  const IntegratorSettings in = test::DefaultIntegrator(10.0);
  AdversaryConfig c = ShortConfig(ObjectiveKind::kMean);
  CHECK_FALSE(CheckConfig(c, sc.fleet, in));
  auto key_of = [&](AdversaryConfig bad) {
    const auto problem = CheckConfig(bad, sc.fleet, in);
    return problem ? problem->key : std::string("none");
  };
  AdversaryConfig bad = c;
  bad.horizon = 12.0;
  CHECK(key_of(bad) == "adversary.horizon");
  bad = c;
  bad.knot_dt = 0.7;
  CHECK(key_of(bad) == "adversary.knot_dt");
  bad = c;
  bad.window = 2.5;
  CHECK(key_of(bad) == "adversary.window");
  bad = c;
  bad.vehicles = {4};
  CHECK(key_of(bad) == "adversary.vehicles");
  test::FormationScenario unbounded = sc;
  unbounded.fleet[2].disturbance.bound[4] = std::numeric_limits<double>::infinity();
  const auto problem = CheckConfig(c, unbounded.fleet, in);
  REQUIRE(problem);
  CHECK(problem->key == "adversary.channels");
  CHECK_THAT(problem->message, Catch::Contains("follower2") && Catch::Contains("d_bar"));
}

}  // namespace problem_test_file
}  // namespace adversary
}  // namespace auvform
