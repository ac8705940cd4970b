#pragma once
// Shared set-up of the adversary's gradient tests (problem_test, reverse_test,
// adjoint_test): short problems on the theory §8 fleet and the forward-mode reference.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>
#include <rapidcheck.h>
#include <utility>

#include "tests/controller/default_scenario.hpp"
#include "adversary/problem.hpp"
#include "adversary/search.hpp"
#include "optim/ipopt_adapter.hpp"

namespace auvform {
namespace adversary {
namespace test_fixtures {

inline AdversaryProblem MakeProblem(const test::FormationScenario& sc, const AdversaryConfig& c) {
  return AdversaryProblem(sc.fleet, sc.formation, test::DefaultIntegrator(c.horizon), c);
}

/// The search's disturbance on u and r over [1, 3] s, J over the last second.
inline AdversaryConfig ShortConfig(ObjectiveKind objective, double knot_dt) {
  AdversaryConfig c;
  c.start = 1.0;
  c.horizon = 3.0;
  c.knot_dt = knot_dt;
  c.window = 1.0;
  c.channels = {0, 4};  // u and r
  c.objective = objective;
  return c;
}

/// Forward AutoDiff's J and gradient (the reference).
inline double ForwardGradient(const AdversaryProblem& problem, const Eigen::VectorXd& p,
                              Eigen::VectorXd* grad) {
  return optim::AutoDiffGradient(
      [&](const VecX<AutoDiff>& x) { return problem.Evaluate<AutoDiff>(x); }, p, grad);
}

/// max_j |a_j − b_j| / max(‖b‖_∞, tiny): the error relative to the gradient's size.
inline double RelativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double scale = std::max(b.lpNorm<Eigen::Infinity>(), 1e-300);
  return (a - b).lpNorm<Eigen::Infinity>() / scale;
}

/// A block-checkpointed gradient method (`gradient(p, &g, block_steps, &stats)`) with one
/// block, blocks of 1 step and blocks of 13 steps: the same J and, to 1e-14, the same
/// gradient; returns the stats of one block and of 1-step blocks (201 of them here).
template <class Stats, class Gradient>
std::pair<Stats, Stats> CheckBlocksAgree(const Eigen::VectorXd& p, Gradient gradient) {
  Eigen::VectorXd whole, every1, every13;
  Stats one, many, thirteen;
  const double J0 = gradient(p, &whole, 0L, &one);
  const double J1 = gradient(p, &every1, 1L, &many);
  gradient(p, &every13, 13L, &thirteen);
  CHECK(one.blocks == 1);
  CHECK(many.blocks == 201);
  CHECK(J0 == J1);
  CHECK(RelativeError(every1, whole) <= 1e-14);
  CHECK(RelativeError(every13, whole) <= 1e-14);
  return {one, many};
}

/// A random short problem for the gradient properties, drawn inside a RapidCheck property:
/// the theory §8 fleet over 2.5 s with the search's disturbance from 0.5 s, a random window,
/// knot spacing, objective and subset of channels, optionally a rate limit and ρ_M = 0.5 (the
/// ρ̂ clamp then acts within the first steps).
struct BranchCase {
  test::FormationScenario scenario;
  AdversaryConfig config;
  bool clamped{false};  ///< ρ_M = 0.5
  bool limited{false};  ///< a rate limit
};

inline BranchCase DrawBranchCase() {
  BranchCase b{test::DefaultScenario(2.5), AdversaryConfig{}, false, false};
  b.clamped = *rc::gen::arbitrary<bool>();
  if (b.clamped) {
    for (auto& v : b.scenario.formation.vehicles) v.rho_max = 0.5;
  }
  AdversaryConfig& c = b.config;
  c.start = 0.5;
  c.horizon = 2.5;
  c.window = *rc::gen::element(0.5, 1.0, 2.0);
  c.knot_dt = *rc::gen::element(0.25, 0.5, 1.0);
  c.objective = *rc::gen::element(ObjectiveKind::kMean, ObjectiveKind::kTerminal,
                                  ObjectiveKind::kPeak, ObjectiveKind::kLate);
  c.channels.clear();
  for (int k = 0; k < 5; ++k) {
    if (*rc::gen::arbitrary<bool>()) c.channels.push_back(k);
  }
  if (c.channels.empty()) c.channels.push_back(*rc::gen::inRange(0, 5));
  b.limited = *rc::gen::arbitrary<bool>();
  if (b.limited) c.rate_limit = {40.0, 40.0, 40.0, 20.0, 20.0};
  return b;
}

/// A seeded start point with a run of knots tied at +d̄ or −d̄ (the signal's clamp to its
/// segment is then active), repaired into the limits.
inline Eigen::VectorXd DrawTiedPoint(const AdversaryProblem& problem) {
  Eigen::VectorXd p = StartPoint(problem, *rc::gen::inRange<std::uint64_t>(1, 1000), 0);
  const int from = *rc::gen::inRange(0, problem.size());
  const int count = *rc::gen::inRange(1, 4);
  const bool up = *rc::gen::arbitrary<bool>();
  for (int j = from; j < std::min(problem.size(), from + count); ++j) {
    p[j] = up ? problem.Upper()[j] : problem.Lower()[j];
  }
  return problem.Repair(p);
}

/// How many drawn cases reached each branch (saturation; the ρ̂ clamp; a rate limit).
struct BranchTally {
  int cases{0}, saturated{0}, clamped{0}, rate_limited{0};
  /// The cases did reach the branches they are meant to cover.
  void CheckCovered() const {
    CHECK(cases > 0);  // every case ties a run of knots at ±d̄
    CHECK(saturated > 0);
    CHECK(clamped > 0);
    CHECK(rate_limited > 0);
  }
};

/// A drawn problem, its tied point within the limits and the witness run there.
struct DrawnCase {
  AdversaryProblem problem;
  Eigen::VectorXd p;
  WitnessRun run;
};

/// Draws a BranchCase and its tied point (inside a property) and counts its branches.
inline DrawnCase DrawCase(BranchTally* tally) {
  const BranchCase b = DrawBranchCase();
  AdversaryProblem problem = MakeProblem(b.scenario, b.config);
  Eigen::VectorXd p = DrawTiedPoint(problem);
  RC_ASSERT(problem.WithinLimits(p));
  WitnessRun run = problem.RunWitness(p);
  tally->cases++;
  tally->saturated += run.saturated ? 1 : 0;
  tally->clamped += b.clamped && run.branch_steps > 0 ? 1 : 0;
  tally->rate_limited += b.limited ? 1 : 0;
  return {std::move(problem), std::move(p), std::move(run)};
}

}  // namespace test_fixtures
}  // namespace adversary
}  // namespace auvform
