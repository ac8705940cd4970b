#pragma once
// Shared set-up of the adversary's gradient tests (problem_test, reverse_test,
// adjoint_test): short problems on the theory §8 fleet and the forward-mode reference.
#include <algorithm>
#include <cmath>

#include "tests/controller/default_scenario.hpp"
#include "adversary/problem.hpp"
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

}  // namespace test_fixtures
}  // namespace adversary
}  // namespace auvform
