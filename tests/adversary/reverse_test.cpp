// The reverse-mode gradient of J(p) (AdversaryProblem::ReverseGradient, theory §7.3)
// against the forward-mode AutoDiff reference it replaces: random short problems with the
// branches on (saturation, projection, clamps, knots tied at ±d̄, rate limits), every
// objective, initial offsets and parameters, and checkpointing on and off.
// (branches: saturation, the rho_hat clamp, knots tied at +-d_bar, rate limits)
#include <catch2/catch.hpp>
#include "tests/common/rc_support.hpp"

#include <cmath>

#include "tests/adversary/problem_fixtures.hpp"
#include "tests/controller/default_scenario.hpp"
#include "adversary/search.hpp"
#include "optim/ipopt_adapter.hpp"

namespace auvform {
namespace adversary {
namespace reverse_test_file {

using test_fixtures::ForwardGradient;
using test_fixtures::MakeProblem;
using test_fixtures::RelativeError;

/// The shared short problem with knots every half second.
AdversaryConfig ShortConfig(ObjectiveKind objective) {
  return test_fixtures::ShortConfig(objective, 0.5);
}

TEST_CASE("reverse-mode gradient equals forward AutoDiff for every objective") {
  const test::FormationScenario sc = test::DefaultScenario(3.0);
  for (ObjectiveKind kind :
       {ObjectiveKind::kMean, ObjectiveKind::kTerminal, ObjectiveKind::kPeak, ObjectiveKind::kLate}) {
    const AdversaryProblem problem = MakeProblem(sc, ShortConfig(kind));
    const Eigen::VectorXd p = StartPoint(problem, 5, 1);
    Eigen::VectorXd forward, reverse;
    const double Jf = ForwardGradient(problem, p, &forward);
    ReverseStats stats;
    const double Jr = problem.ReverseGradient(p, &reverse, 7, &stats);
    INFO("objective " << ObjectiveName(kind) << ": rel error " << RelativeError(reverse, forward)
                      << ", blocks " << stats.blocks << ", ops " << stats.max_tape_operations);
    CHECK(Jr == problem.Evaluate<double>(p));  // the same run, bit for bit
    CHECK(Jr == Approx(Jf).epsilon(1e-14));
    CHECK(forward.lpNorm<Eigen::Infinity>() > 0);
    CHECK(RelativeError(reverse, forward) <= 1e-10);
    CHECK(stats.blocks == 29);  // 200 steps from the cached state at step 99, 7 per tape
  }
}

TEST_CASE("reverse mode covers initial offsets and parameter perturbations") {
  const test::FormationScenario sc = test::DefaultScenario(2.0);
  AdversaryConfig c = ShortConfig(ObjectiveKind::kPeak);
  c.horizon = 2.0;
  c.vehicles = {0, 2};
  c.initial_offset = 0.5;
  c.parameter_perturbation = 0.1;
  const AdversaryProblem problem = MakeProblem(sc, c);
  REQUIRE(problem.SearchesFromZero());
  const Eigen::VectorXd p = StartPoint(problem, 3, 2);
  Eigen::VectorXd forward, reverse;
  ForwardGradient(problem, p, &forward);
  problem.ReverseGradient(p, &reverse, 16);
  INFO("rel error " << RelativeError(reverse, forward));
  CHECK(RelativeError(reverse, forward) <= 1e-10);
  for (int j = problem.size() - 26; j < problem.size(); ++j) CHECK(reverse[j] != 0.0);
}

TEST_CASE("checkpointing on and off give the same gradient") {
  const test::FormationScenario sc = test::DefaultScenario(3.0);
  const AdversaryProblem problem = MakeProblem(sc, ShortConfig(ObjectiveKind::kLate));
  const auto [one_tape, many] = test_fixtures::CheckBlocksAgree<ReverseStats>(
      StartPoint(problem, 9, 0), [&](const Eigen::VectorXd& p, Eigen::VectorXd* g, long steps,
                                     ReverseStats* stats) {
        return problem.ReverseGradient(p, g, steps, stats);
      });
  CHECK(many.max_tape_operations < one_tape.max_tape_operations);
}

TEST_CASE("reverse equals forward on random short problems with the branches on") {
  test_fixtures::BranchTally tally;
  ::auvform::test::FixedProp("reverse vs forward", [&] {
    // The balls ‖Ŵ‖ ≤ W_M, ‖V̂‖ ≤ V_M are left out: after a rescale the norm sits on the
    // sphere to rounding, so which side BallScale takes next — and its one-sided
    // derivative — is decided by the last bit, where AutoDiff's products and sums round
    // differently from double's; the reverse tape follows double bit for bit,
    // docs/theory.md §7.3.
    const test_fixtures::DrawnCase d = test_fixtures::DrawCase(&tally);
    const AdversaryProblem& problem = d.problem;
    const Eigen::VectorXd& p = d.p;
    Eigen::VectorXd forward, reverse;
    const double Jf = ForwardGradient(problem, p, &forward);
    const double Jr = problem.ReverseGradient(p, &reverse, *rc::gen::element(0L, 3L, 20L));
    RC_LOG() << "J reverse " << Jr << ", forward " << Jf << ", difference " << Jr - Jf;
    RC_ASSERT(Jr == d.run.J);
    RC_ASSERT(std::fabs(Jr - Jf) <= 1e-13 * std::fabs(Jf));
    RC_ASSERT(forward.lpNorm<Eigen::Infinity>() > 0.0);
    const double error = RelativeError(reverse, forward);
    RC_LOG() << "n = " << problem.size() << ", rel error " << error;
    RC_ASSERT(error <= 1e-10);
  }, 6);
  tally.CheckCovered();
}

TEST_CASE("the gradient check compares reverse with forward, in full and by directions") {
  const test::FormationScenario sc = test::DefaultScenario(3.0);
  AdversaryConfig c = ShortConfig(ObjectiveKind::kMean);
  c.gradient_method = GradientMethod::kReverse;
  c.channels = {0, 1, 2, 3, 4};
  c.knot_dt = 1.0;  // 4 vehicles x 5 channels x 3 knots = 60 variables: the full comparison
  const AdversaryProblem small = MakeProblem(sc, c);
  REQUIRE(small.size() <= kFullCheckSize);
  const GradientCheck full = CheckGradient(small, StartPoint(small, 3, 0), 1e-3);
  CHECK(full.compared_components.size() == static_cast<std::size_t>(small.size()));
  CHECK(full.reverse_vs_forward <= 1e-10);
  c.knot_dt = 0.5;  // 100 variables: a sample and 8 directions
  const AdversaryProblem large = MakeProblem(sc, c);
  REQUIRE(large.size() > kFullCheckSize);
  const GradientCheck sampled = CheckGradient(large, StartPoint(large, 3, 0), 1e-3);
  CHECK(sampled.compared_components.size() == 16);
  CHECK(std::isfinite(sampled.reverse_vs_forward));
  CHECK(sampled.reverse_vs_forward <= 1e-10);
  // auto: the adjoint where it applies; otherwise forward up to kReverseFromVariables,
  // reverse above.
  CHECK(ResolveGradientMethod(GradientMethod::kAuto, 10, true) == GradientMethod::kAdjoint);
  CHECK(ResolveGradientMethod(GradientMethod::kAuto, kReverseFromVariables, false) ==
        GradientMethod::kForward);
  CHECK(ResolveGradientMethod(GradientMethod::kAuto, kReverseFromVariables + 1, false) ==
        GradientMethod::kReverse);
  CHECK(ResolveGradientMethod(GradientMethod::kForward, 10000, true) == GradientMethod::kForward);
  // Forward mode has nothing to compare with.
  c.gradient_method = GradientMethod::kForward;
  const GradientCheck forward = CheckGradient(MakeProblem(sc, c), StartPoint(large, 3, 0), 1e-3);
  CHECK(std::isnan(forward.reverse_vs_forward));
}

}  // namespace reverse_test_file
}  // namespace adversary
}  // namespace auvform
