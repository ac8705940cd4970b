// The Ipopt adapter (optim/ipopt_adapter.hpp): HS071 through the templated
// interface, chunked AutoDiff gradients, failure statuses with the best point kept, and
// exceptions thrown inside callbacks.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "common/math.hpp"
#include "optim/ipopt_adapter.hpp"

namespace auvform {
namespace optim {
namespace ipopt_adapter_test_file {

/// Hock–Schittkowski problem 71 (Ipopt's hs071 example).
struct Hs071Objective {
  template <class T>
  T operator()(const VecX<T>& x) const {
    return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
  }
};
struct Hs071Constraints {
  template <class T>
  void operator()(const VecX<T>& x, VecX<T>* g) const {
    (*g)[0] = x[0] * x[1] * x[2] * x[3];
    (*g)[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  }
};

Problem Hs071() {
  Problem p;
  p.lower = VectorXd::Constant(4, 1.0);
  p.upper = VectorXd::Constant(4, 5.0);
  p.x0 = (VectorXd(4) << 1.0, 5.0, 5.0, 1.0).finished();
  p.objective = MakeAutoDiffObjective(Hs071Objective{});
  p.constraints = MakeAutoDiffConstraints(2, Hs071Constraints{});
  p.g_lower = (VectorXd(2) << 25.0, 40.0).finished();
  p.g_upper = (VectorXd(2) << std::numeric_limits<double>::infinity(), 40.0).finished();
  return p;
}

/// Rosenbrock in a box, the optimum (1, 1) inside it.
struct Rosenbrock {
  template <class T>
  T operator()(const VecX<T>& x) const {
    const T a = T(1.0) - x[0];
    const T b = x[1] - x[0] * x[0];
    return a * a + T(100.0) * b * b;
  }
};

Problem RosenbrockProblem() {
  Problem p;
  p.lower = VectorXd::Constant(2, -2.0);
  p.upper = VectorXd::Constant(2, 2.0);
  p.x0 = (VectorXd(2) << -1.2, 1.0).finished();
  p.objective = MakeAutoDiffObjective(Rosenbrock{});
  return p;
}

TEST_CASE("HS071 reaches its known optimum through the templated interface") {
  Options options;
  const Result r = Solve(Hs071(), options);
  INFO("status " << r.status_name << ", iterations " << r.iterations);
  REQUIRE(IsSuccess(r.status));
  CHECK(r.objective == Approx(17.014017145179164).epsilon(1e-7));
  const double expected[4] = {1.0, 4.74299963, 3.82114998, 1.37940829};
  for (int j = 0; j < 4; ++j) CHECK(r.x[j] == Approx(expected[j]).margin(1e-6));
  CHECK(r.gradient_evaluations > 0);
  CHECK(r.jacobian_evaluations > 0);
  REQUIRE(r.has_best);
  CHECK(r.best_objective == Approx(17.014017145179164).epsilon(1e-6));
}

TEST_CASE("AutoDiffGradient seeds every chunk of a long vector") {
  // f = Σ_j sin(x_j) x_{j+1} + x_j² over 19 variables: three chunks of 8.
  auto f = [](const auto& x) {
    using T = typename std::decay_t<decltype(x)>::Scalar;
    T s(0.0);
    for (Eigen::Index j = 0; j < x.size(); ++j) {
      const T next = j + 1 < x.size() ? x[j + 1] : T(1.0);
      const T sj = math::sin(x[j]);
      s += sj * next + x[j] * x[j];
    }
    return s;
  };
  VectorXd x(19);
  for (int j = 0; j < 19; ++j) x[j] = 0.1 * j - 0.7;
  VectorXd grad;
  const double value = AutoDiffGradient(f, x, &grad);
  CHECK(value == Approx(f(x)).epsilon(1e-14));
  for (int j = 0; j < 19; ++j) {
    const double next = j + 1 < 19 ? x[j + 1] : 1.0;
    const double prev = j > 0 ? std::sin(x[j - 1]) : 0.0;
    CHECK(grad[j] == Approx(std::cos(x[j]) * next + prev + 2.0 * x[j]).epsilon(1e-13));
  }
}

TEST_CASE("an iteration limit is reported as such, with the best point kept") {
  Options options;
  options.max_iter = 1;
  const Problem p = RosenbrockProblem();
  const Result r = Solve(p, options);
  CHECK(r.status == Status::kMaximumIterationsExceeded);
  CHECK(r.status_name == "Maximum_Iterations_Exceeded");
  CHECK_FALSE(IsSuccess(r.status));
  REQUIRE(r.has_best);
  // The best point is one that was evaluated, and no worse than the start.
  CHECK(p.objective.value(r.best_x) == r.best_objective);
  CHECK(r.best_objective <= p.objective.value(p.x0));
  CHECK(r.best_objective > 1e-3);  // one iteration does not solve Rosenbrock
}

TEST_CASE("the unconstrained Rosenbrock box converges with the limited-memory Hessian") {
  const Result r = Solve(RosenbrockProblem(), Options{});
  REQUIRE(IsSuccess(r.status));
  CHECK(r.x[0] == Approx(1.0).margin(1e-5));
  CHECK(r.x[1] == Approx(1.0).margin(1e-5));
}

TEST_CASE("a wall-time limit stops the solve with its own status") {
  Options options;
  options.max_wall_time = 0.0;
  const Result r = Solve(RosenbrockProblem(), options);
  CHECK(r.status == Status::kWallTimeExceeded);
  CHECK(r.status_name == "Wall_Time_Exceeded");
  CHECK(r.has_best);
}

TEST_CASE("an exception thrown inside a callback is rethrown after the solve") {
  int calls = 0;
  Problem p = RosenbrockProblem();
  const Objective inner = p.objective;
  p.objective.value = [&](const VectorXd& x) {
    if (++calls == 3) throw std::logic_error("objective broke on call 3");
    return inner.value(x);
  };
  CHECK_THROWS_WITH(Solve(p, Options{}), "objective broke on call 3");
  CHECK(calls == 3);  // the solve stopped at the failing call
  p.objective.value = inner.value;
  p.objective.gradient = [&](const VectorXd&, VectorXd*) -> double {
    throw std::domain_error("gradient broke");
  };
  CHECK_THROWS_AS(Solve(p, Options{}), std::domain_error);
}

TEST_CASE("an EvaluationFailure is a failed evaluation, not an abort") {
  // Minimise −x on [0, 10] where f cannot be evaluated beyond 0.5: Ipopt's steps toward
  // 10 fail, it must shorten them, and the best point stays in the evaluable region.
  Problem p;
  p.lower = VectorXd::Constant(1, 0.0);
  p.upper = VectorXd::Constant(1, 10.0);
  p.x0 = VectorXd::Constant(1, 0.1);
  p.objective.value = [](const VectorXd& x) {
    if (x[0] > 0.5) throw EvaluationFailure("outside the evaluable region");
    return -x[0];
  };
  p.objective.gradient = [&](const VectorXd& x, VectorXd* g) {
    *g = VectorXd::Constant(1, -1.0);
    return p.objective.value(x);
  };
  Options options;
  options.max_iter = 30;
  Result r;
  REQUIRE_NOTHROW(r = Solve(p, options));
  CHECK(r.failed_evaluations > 0);
  REQUIRE(r.has_best);
  CHECK(r.best_x[0] <= 0.5);
  CHECK(r.best_x[0] >= 0.1);
  CHECK_FALSE(IsSuccess(r.status));
}

}  // namespace ipopt_adapter_test_file
}  // namespace optim
}  // namespace auvform
