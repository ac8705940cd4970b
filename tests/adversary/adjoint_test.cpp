// The hand-derived discrete adjoint (AdversaryProblem::AdjointGradient, theory §7.3)
// against the ADOL-C tape of the same run and forward AutoDiff: every objective, initial
// offsets, random short problems with the branches on (saturation, the ρ̂ clamp, knots tied
// at ±d̄, rate limits), each stage's adjoint against differences with the balls and their
// projection on and rotating offsets, and the stored stages in one stretch or recomputed
// block by block, and the nominal-model compensation's product through a chain of leaders.
#include <catch2/catch.hpp>
#include "tests/common/rc_support.hpp"

#include <cmath>
#include <random>

#include "tests/adversary/problem_fixtures.hpp"
#include "adversary/adjoint.hpp"
#include "adversary/search.hpp"
#include "adversary/simulation.hpp"

namespace auvform {
namespace adversary {
namespace adjoint_test_file {

using test_fixtures::ForwardGradient;
using test_fixtures::MakeProblem;
using test_fixtures::RelativeError;
using test_fixtures::ShortConfig;

// The adjoint gradient at p against the reverse tape (1e-12) and forward AutoDiff (1e-10), its
// J the plain run's bit for bit; returns the adjoint's statistics.
AdjointStats CheckAdjointAgrees(const AdversaryProblem& problem, const Eigen::VectorXd& p) {
  Eigen::VectorXd forward, reverse, adjoint;
  ForwardGradient(problem, p, &forward);
  problem.ReverseGradient(p, &reverse, 0);
  AdjointStats stats;
  const double Ja = problem.AdjointGradient(p, &adjoint, 0, &stats);
  INFO("vs reverse " << RelativeError(adjoint, reverse) << ", vs forward " << RelativeError(adjoint, forward));
  CHECK(Ja == problem.Evaluate<double>(p));  // the same run, bit for bit
  CHECK(forward.lpNorm<Eigen::Infinity>() > 0.0);
  CHECK(RelativeError(adjoint, reverse) <= 1e-12);
  CHECK(RelativeError(adjoint, forward) <= 1e-10);
  return stats;
}

TEST_CASE("adjoint gradient equals the reverse tape and forward AutoDiff for every objective") {
  const test::FormationScenario sc = test::DefaultScenario(3.0);
  for (ObjectiveKind kind :
       {ObjectiveKind::kMean, ObjectiveKind::kTerminal, ObjectiveKind::kPeak, ObjectiveKind::kLate}) {
    const AdversaryProblem problem = MakeProblem(sc, ShortConfig(kind, 0.5));
    INFO("objective " << ObjectiveName(kind));
    CHECK(CheckAdjointAgrees(problem, StartPoint(problem, 5, 1)).blocks == 1);
  }
}

TEST_CASE("adjoint gradient covers the nominal-model compensation, through a chain of leaders") {
  test::FormationScenario sc = test::DefaultScenario(3.0);
  for (auto& v : sc.formation.vehicles) v.compensation = true;
  sc.formation.vehicles[3].leader = 1;  // 0 → 1 → 3: F_hat of 3 reads 1's law, which reads 0's
  const AdversaryProblem problem = MakeProblem(sc, ShortConfig(ObjectiveKind::kPeak, 0.5));
  CheckAdjointAgrees(problem, StartPoint(problem, 5, 1));
}

TEST_CASE("adjoint gradient with stages recomputed block by block equals the one-stretch sweep") {
  const test::FormationScenario sc = test::DefaultScenario(3.0);
  const AdversaryProblem problem = MakeProblem(sc, ShortConfig(ObjectiveKind::kPeak, 0.5));
  const auto [one, many] = test_fixtures::CheckBlocksAgree<AdjointStats>(
      StartPoint(problem, 2, 0), [&](const Eigen::VectorXd& p, Eigen::VectorXd* g, long steps,
                                     AdjointStats* stats) {
        return problem.AdjointGradient(p, g, steps, stats);
      });
  CHECK(many.stored_mb < one.stored_mb);
}

TEST_CASE("the search's gradient check compares the adjoint with forward AutoDiff") {
  const test::FormationScenario sc = test::DefaultScenario(3.0);
  AdversaryConfig c = ShortConfig(ObjectiveKind::kMean, 0.5);
  c.gradient_method = GradientMethod::kAuto;  // resolves to the adjoint here
  c.channels = {0, 1, 2, 3, 4};               // 100 variables: a sample and 8 directions
  const AdversaryProblem problem = MakeProblem(sc, c);
  REQUIRE(problem.size() > kFullCheckSize);
  const GradientCheck check = CheckGradient(problem, StartPoint(problem, 3, 0), 1e-3);
  CHECK(check.compared_components.size() == 16);
  CHECK(std::isfinite(check.reverse_vs_forward));
  CHECK(check.reverse_vs_forward <= 1e-10);
  // A perturbed-parameter problem cannot ask for the adjoint.
  c.parameter_perturbation = 0.1;
  c.gradient_method = GradientMethod::kAdjoint;
  CHECK_THROWS_WITH(MakeProblem(sc, c), Catch::Contains("adversary.gradient_method"));
}

TEST_CASE("adjoint gradient covers initial offsets and refuses parameter perturbations") {
  const test::FormationScenario sc = test::DefaultScenario(2.0);
  AdversaryConfig c = ShortConfig(ObjectiveKind::kMean, 0.5);
  c.horizon = 2.0;
  c.initial_offset = 0.5;
  const AdversaryProblem problem = MakeProblem(sc, c);
  REQUIRE(problem.AdjointSupported());
  const Eigen::VectorXd p = StartPoint(problem, 4, 1);
  Eigen::VectorXd forward, adjoint;
  ForwardGradient(problem, p, &forward);
  CHECK(problem.AdjointGradient(p, &adjoint, 7) == problem.Evaluate<double>(p));
  CHECK(RelativeError(adjoint, forward) <= 1e-10);
  // The offsets' entries are not zero (they act through y(0)).
  CHECK(adjoint.tail(3).lpNorm<Eigen::Infinity>() > 0.0);
  c.parameter_perturbation = 0.1;
  const AdversaryProblem perturbed = MakeProblem(sc, c);
  CHECK_FALSE(perturbed.AdjointSupported());
  CHECK_THROWS_AS(perturbed.AdjointGradient(StartPoint(perturbed, 1, 0), &adjoint),
                  std::invalid_argument);
}

TEST_CASE("adjoint equals the reverse tape on random short problems with the branches on") {
  test_fixtures::BranchTally tally;
  ::auvform::test::FixedProp("adjoint vs reverse", [&] {
    // The balls and rotating offsets are checked stage by stage below: once a rescale has
    // put ‖Ŵ‖ on its sphere, the side BallScale and the projection take next is decided by
    // the last bit of ‖Ŵ‖², which the tape rounds differently, and rotating offsets drive
    // this fleet into chattering saturation where the three gradients part at 1e-7..1e-4;
    // docs/theory.md §7.3.
    const test_fixtures::DrawnCase d = test_fixtures::DrawCase(&tally);
    const AdversaryProblem& problem = d.problem;
    const Eigen::VectorXd& p = d.p;
    Eigen::VectorXd reverse, adjoint;
    problem.ReverseGradient(p, &reverse, 0);
    const double Ja = problem.AdjointGradient(p, &adjoint, *rc::gen::element(0L, 3L, 20L));
    RC_ASSERT(Ja == d.run.J);
    RC_ASSERT(reverse.lpNorm<Eigen::Infinity>() > 0.0);
    const double error = RelativeError(adjoint, reverse);
    RC_LOG() << "n = " << problem.size() << ", rel error " << error;
    RC_ASSERT(error <= 1e-10);
  }, 8);
  tally.CheckCovered();
}

/// max_j |ȳ_j − FD_j| / ‖ȳ‖_∞ for the products F(y) = k̄ᵀ g(y) by central differences.
template <class Map>
double WorstAgainstDifferences(const Eigen::VectorXd& y, const Eigen::VectorXd& kbar,
                               const Eigen::VectorXd& adjoint, const Map& g) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < y.size(); ++j) {
    const double h = 1e-6 * std::max(1.0, std::fabs(y[j]));
    Eigen::VectorXd a = y, b = y;
    a[j] += h;
    b[j] -= h;
    const double difference = kbar.dot(g(a) - g(b)) / (2.0 * h);
    worst = std::max(worst, std::fabs(difference - adjoint[j]));
  }
  return worst / adjoint.lpNorm<Eigen::Infinity>();
}

TEST_CASE("each stage's adjoint and the after-step projection's match differences, balls on") {
  test::FormationScenario sc = test::DefaultScenario(2.5);
  // Followers with offsets that turn with their leader's heading (theory §3).
  for (auto& v : sc.formation.vehicles) v.rotating_offset = v.leader >= 0;
  AdversaryConfig c = ShortConfig(ObjectiveKind::kMean, 0.5);
  c.channels = {0, 3};
  const AdversaryProblem problem = MakeProblem(sc, c);
  const Eigen::VectorXd p = StartPoint(problem, 1, 0);
  const AdversarialSystem<double> sys = problem.MakeSystem(p);
  // Random states around y(0) with Ŵ and V̂ inside or outside their balls (BallScale's
  // branch and, where tr(ÂᵀY) > 0, the projection of the laws; away from the spheres,
  // where the derivative is two-sided).
  for (int mode = 0; mode < 4; ++mode) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(mode) + 1);
    std::normal_distribution<double> normal(0.0, 1.0);
    Eigen::VectorXd y = sys.InitialState();
    for (Eigen::Index j = 0; j < y.size(); ++j) y[j] += 0.1 * normal(rng);
    const int outside = test::ScaleEstimates(sys, (mode & 1) ? 1.5 : 0.0, (mode & 2) ? 1.2 : 0.0, &y);
    CHECK(outside == 4 * ((mode & 1) + (mode >> 1)));
    Eigen::VectorXd kbar(y.size());
    for (Eigen::Index j = 0; j < kbar.size(); ++j) kbar[j] = normal(rng);
    const double t = 1.3;  // p acts: the knots' adjoint is checked as well
    Eigen::VectorXd ybar = Eigen::VectorXd::Zero(y.size()), pbar = Eigen::VectorXd::Zero(p.size());
    AddRhsAdjoint(sys, problem.channels(), c, t, y, kbar, &ybar, &pbar);
    auto f = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd dx;
      sys.CalcDerivative(t, x, &dx, nullptr);
      return dx;
    };
    INFO("mode " << mode);
    CHECK(WorstAgainstDifferences(y, kbar, ybar, f) <= 1e-8);
    // ∂f/∂p: f is linear in the knots.
    const double h = 1e-3;
    for (int j = 0; j < problem.size(); ++j) {
      Eigen::VectorXd a = p, b = p;
      a[j] += h;
      b[j] -= h;
      Eigen::VectorXd fa, fb;
      problem.MakeSystem(a).CalcDerivative(t, y, &fa, nullptr);
      problem.MakeSystem(b).CalcDerivative(t, y, &fb, nullptr);
      CHECK(kbar.dot(fa - fb) / (2.0 * h) == Approx(pbar[j]).margin(1e-9 * pbar.lpNorm<Eigen::Infinity>()));
    }
    Eigen::VectorXd lambda = kbar;
    ApplyPostStepAdjoint(sys, y, &lambda);
    auto post = [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd out = x;
      sys.PostStep(&out);
      return out;
    };
    CHECK(WorstAgainstDifferences(y, kbar, lambda, post) <= 1e-8);
  }
}

}  // namespace adjoint_test_file
}  // namespace adversary
}  // namespace auvform
