// The search (adversary/search.hpp, theory §7): equal measured budgets,
// bounds respected by every returned disturbance, an Ipopt failure status reported with
// the best point kept, and the report's best point reproducing its J.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "tests/controller/default_scenario.hpp"
#include "adversary/report.hpp"
#include "adversary/search.hpp"

namespace auvform {
namespace adversary {
namespace search_test_file {

/// Surge of the leader and follower1 on [2, 3] s, knots every 0.5 s, J over the last 0.5 s.
AdversaryConfig SmallConfig() {
  AdversaryConfig c;
  c.start = 2.0;
  c.horizon = 3.0;
  c.knot_dt = 0.5;
  c.window = 0.5;
  c.vehicles = {0, 1};
  c.channels = {0};
  return c;
}

AdversaryProblem SmallProblem() {
  const test::FormationScenario sc = test::DefaultScenario(3.0);
  return AdversaryProblem(sc.fleet, sc.formation, test::DefaultIntegrator(3.0), SmallConfig());
}

/// Every channel of p within d̄ at every step time and half step of [0, T_h].
void CheckWithinBounds(const AdversaryProblem& problem, const Eigen::VectorXd& p) {
  REQUIRE(p.size() == problem.size());
  const double dt = problem.integrator().dt;
  for (long n = 0; n <= 2 * problem.horizon_step(); ++n) {
    const double t = 0.5 * dt * static_cast<double>(n);
    for (int c = 0; c < static_cast<int>(problem.channels().size()); ++c) {
      REQUIRE(std::fabs(problem.ChannelValue(p, c, t)) <= problem.channels()[c].bound);
    }
  }
}

TEST_CASE("every method spends the same measured budget and returns points within d_bar") {
  const AdversaryProblem problem = SmallProblem();
  SearchSettings s;
  s.starts = 2;
  s.budget_seconds = 3.0;
  s.max_iter = 8;
  s.seed = 4;
  s.optimizers.push_back(Optimizer::kIsres);  // the default five, and ISRES on request
  const SearchReport r = RunSearch(problem, s);
  REQUIRE(r.methods.size() == 6);
  const MethodResult* ipopt = r.Find(Optimizer::kIpopt);
  REQUIRE(ipopt);
  CHECK(ipopt->gradients > 0);
  CHECK(r.gradient_cost > 1.0);  // a gradient costs more than one simulation
  CHECK(ipopt->simulations ==
        Approx(ipopt->evaluations + ipopt->gradients * r.gradient_cost).epsilon(1e-12));
  CHECK(r.budget_simulations == ipopt->simulations);
  const long budget = static_cast<long>(std::floor(r.budget_simulations));
  CHECK(r.Find(Optimizer::kRandom)->evaluations == budget);
  CHECK(r.Find(Optimizer::kCrs2)->evaluations <= budget);
  for (Optimizer o : {Optimizer::kEsch, Optimizer::kIsres}) {
    INFO(OptimizerName(o));
    REQUIRE(r.Find(o));
    CHECK(r.Find(o)->evaluations <= budget);
    CHECK(r.Find(o)->evaluations > budget / 2);  // they spend the budget, not stop early
  }
  CHECK(r.Find(Optimizer::kNelderMead)->evaluations <= budget);
  CHECK(r.Find(Optimizer::kNelderMead)->evaluations > budget - problem.size() - 2);
  double best = -1.0;
  for (const MethodResult& m : r.methods) {
    INFO(OptimizerName(m.optimizer));
    CHECK(m.ran);
    CheckWithinBounds(problem, m.best_p);
    CHECK(problem.Evaluate<double>(m.best_p) == m.best_J);
    best = std::max(best, m.best_J);
  }
  CHECK(r.best_J == best);
  CheckWithinBounds(problem, r.best_p);
  const WitnessRun w = problem.RunWitness(r.best_p);
  CHECK(w.J == r.best_J);
  CHECK(w.max_bound_ratio <= 1.0);
  CHECK(r.check.ran);
  CHECK(r.check.max_rel_error < 1e-6);
  // Each Ipopt start improves on (or keeps) its starting point, which Ipopt may first push
  // 1 % of the range away from a bound (bound_push).
  for (const IpoptStart& start : r.starts) {
    const double J0 = problem.Evaluate<double>(start.x0);
    CHECK(start.best_J >= J0 - 1e-3 * std::fabs(J0));
  }
}

TEST_CASE("an Ipopt iteration limit is reported as such, with the best point kept") {
  const AdversaryProblem problem = SmallProblem();
  SearchSettings s;
  s.optimizers = {Optimizer::kIpopt};
  s.starts = 1;
  s.max_iter = 1;
  s.gradient_check = false;
  const SearchReport r = RunSearch(problem, s);
  REQUIRE(r.starts.size() == 1);
  const optim::Result& result = r.starts[0].result;
  CHECK(result.status == optim::Status::kMaximumIterationsExceeded);
  CHECK(result.status_name == "Maximum_Iterations_Exceeded");
  REQUIRE(result.has_best);
  CHECK(r.Find(Optimizer::kIpopt)->status == "Maximum_Iterations_Exceeded");
  CHECK(r.best_J == r.starts[0].best_J);
  const double J0 = problem.Evaluate<double>(r.starts[0].x0);
  CHECK(r.best_J >= J0 - 1e-3 * std::fabs(J0));
  CHECK(problem.Evaluate<double>(r.best_p) == r.best_J);
  CheckWithinBounds(problem, r.best_p);
}

TEST_CASE("without Ipopt the budget is the wall-time budget in simulations") {
  const AdversaryProblem problem = SmallProblem();
  SearchSettings s;
  s.optimizers = {Optimizer::kRandom};
  s.budget_seconds = 0.5;
  s.gradient_check = false;
  const SearchReport r = RunSearch(problem, s);
  CHECK(r.starts.empty());
  REQUIRE(r.Find(Optimizer::kRandom));
  CHECK(r.Find(Optimizer::kRandom)->evaluations == static_cast<long>(std::floor(r.budget_simulations)));
  CHECK(r.Find(Optimizer::kIpopt) == nullptr);
}


TEST_CASE("Nelder-Mead with fewer simulations than its first simplex says so and has no best J") {
  const AdversaryProblem problem = SmallProblem();  // 6 variables: a simplex of 7 points
  SearchSettings s;
  s.optimizers = {Optimizer::kRandom, Optimizer::kNelderMead};
  s.budget_seconds = 1e-9;  // a budget of a few simulations at most
  s.gradient_check = false;
  const SearchReport r = RunSearch(problem, s);
  REQUIRE(r.budget_simulations < problem.size() + 2);
  const MethodResult* nm = r.Find(Optimizer::kNelderMead);
  REQUIRE(nm);
  CHECK(nm->evaluations == 0);
  CHECK_FALSE(std::isfinite(nm->best_J));
  CHECK_THAT(nm->status, Catch::StartsWith("NOT_RUN: its start and first simplex need 1 + (n + 1) = 8 simulations"));
  const std::string table = FormatComparisonTable(r);
  CHECK(table.find("inf") == std::string::npos);
  const std::size_t at = table.find("\nneldermead");
  REQUIRE(at != std::string::npos);
  CHECK_THAT(table.substr(at, table.find('\n', at + 1) - at), Catch::Contains(" - "));
}

TEST_CASE("every method starts from the scenario's own disturbance and none reports less than it") {
  const AdversaryProblem problem = SmallProblem();
  SearchSettings s;
  s.starts = 2;
  s.budget_seconds = 3.0;
  s.max_iter = 4;
  s.seed = 2;
  s.gradient_check = false;
  s.optimizers.push_back(Optimizer::kIsres);
  const SearchReport r = RunSearch(problem, s);
  // The default scenario's sinusoids are not piecewise linear: measured, not assumed.
  const AdversaryProblem::NominalFit& fit = r.nominal_fit;
  CHECK_FALSE(fit.InClass());
  CHECK(fit.max_deviation > 0.0);
  CHECK(fit.max_deviation < 1e-3);  // 10 + 5 sin 0.2t between knots 0.5 s apart: ~ 5·0.04·0.25/8 N
  CHECK_FALSE(fit.repaired);
  REQUIRE(std::isfinite(r.nominal_point_J));
  CHECK(r.nominal_point_J == problem.Evaluate<double>(problem.NominalPoint()));
  CHECK(r.nominal_point_J == Approx(r.nominal_J).epsilon(1e-3));
  REQUIRE(r.methods.size() == 6);
  for (const MethodResult& m : r.methods) {
    INFO(OptimizerName(m.optimizer));
    REQUIRE(m.ran);
    REQUIRE(std::isfinite(m.best_J));
    CHECK(m.start_best_J >= r.nominal_point_J);
    CHECK(m.best_J >= r.nominal_point_J);  // by construction: its start
    CHECK(m.best_evaluation >= 1);
    CHECK(m.best_evaluation <= m.evaluations);
  }
  CHECK(r.best_J >= r.nominal_J);  // and the search found more than the scenario's own J
  REQUIRE(r.starts.size() == 2);
  CHECK(r.starts[0].x0 == StartPoint(problem, s.seed, 0));  // a seeded point, then the nominal
  CHECK(r.starts[1].x0 == problem.NominalPoint());
  // ISRES's initial population, 20(n + 1), is larger than this budget: it cannot leave its
  // initial sample, and says so rather than passing a sample off as a search result.
  const MethodResult* isres = r.Find(Optimizer::kIsres);
  CHECK(isres->initial_sample == 1 + 20 * (problem.size() + 1));
  REQUIRE(isres->evaluations <= isres->initial_sample);
  CHECK_FALSE(isres->ImprovedOnStart());
  const std::string notes = FormatStartNotes(problem, r, r.best_J);
  CHECK_THAT(notes, Catch::Contains("isres: did not improve on its start: its " + std::to_string(isres->evaluations) +
                                    " simulations end inside its initial sample of " +
                                    std::to_string(isres->initial_sample)));
  CHECK_THAT(notes, Catch::Contains("the scenario's own disturbance is not in the search's class (piecewise linear, "
                                    "knots every 0.5 s)"));
  CHECK(notes.find("is below the scenario's own J") == std::string::npos);
  CHECK_THAT(FormatStartNotes(problem, r, 0.5 * r.nominal_J), Catch::Contains("is below the scenario's own J"));
}

TEST_CASE("a scenario disturbance that is piecewise linear on the knots is in the search's class") {
  test::FormationScenario sc = test::DefaultScenario(3.0);
  PiecewiseLinearSignal<double> surge;  // knots every 0.5 s from 0, so also at 2.0, 2.5, 3.0
  surge.knot_dt = 0.5;
  surge.points = {10, 12, 9, 14, -3, 6, 11};
  for (VehicleConfig& v : sc.fleet) v.disturbance.channel[0] = DisturbanceChannel(surge, v.disturbance.bound[0], 3.0);
  const AdversaryProblem problem(sc.fleet, sc.formation, test::DefaultIntegrator(3.0), SmallConfig());
  const AdversaryProblem::NominalFit fit = problem.FitNominal();
  CHECK(fit.InClass());
  CHECK(fit.max_deviation <= 1e-12);
  CHECK(problem.NominalPoint().head(3) == Eigen::Vector3d(-3, 6, 11));
  CHECK(problem.Evaluate<double>(problem.NominalPoint()) == Approx(problem.EvaluateNominal()).epsilon(1e-12));
}

TEST_CASE("the ETA follows the measured rate and not a configured budget") {
  // 10 of 40 units in 5 s: 30 more at 0.5 s each, and 20 later ones.
  CHECK(RemainingTime(10, 40, 5.0) == Approx(15.0));
  CHECK(RemainingTime(10, 40, 5.0, 20) == Approx(25.0));
  CHECK(std::isnan(RemainingTime(0, 40, 5.0)));
  CHECK(RemainingTime(50, 40, 5.0) == Approx(0.0));
  // Ipopt: 20 of 80 iterations in 4 s with 100 simulations; a 60 s cap does not bind: 12 s more
  // of Ipopt, which ends at 400 simulations, then 4 baselines of 400 simulations at 0.01 s.
  CHECK(SearchRemainingTime(20, 80, 4.0, 60.0, 100, 4, 0.01) == Approx(12.0 + 4 * 4.0));
  // A 6 s cap binds: 2 s more of Ipopt, which then ends at 150 simulations.
  CHECK(SearchRemainingTime(20, 80, 4.0, 6.0, 100, 4, 0.01) == Approx(2.0 + 4 * 1.5));
  CHECK(std::isnan(SearchRemainingTime(0, 80, 1.0, 60.0, 3, 4, 0.01)));
}

TEST_CASE("the comparison table divides by the random search's J, or shows '-' without it") {
  SearchReport r;
  r.nominal_J = 0.15;
  MethodResult ipopt;
  ipopt.optimizer = Optimizer::kIpopt;
  ipopt.ran = true;
  ipopt.best_J = 0.3;
  r.methods.push_back(ipopt);
  const auto row = [](const std::string& table, const std::string& name) {
    const std::size_t at = table.find("\n" + name);
    REQUIRE(at != std::string::npos);
    return table.substr(at + 1, table.find('\n', at + 1) - at - 1);
  };
  SECTION("Ipopt alone (--optimizer ipopt): no ratio, not 'nan'") {
    const std::string t = FormatComparisonTable(r);
    CHECK(t.find("nan") == std::string::npos);
    CHECK_THAT(row(t, "ipopt"), Catch::Contains("0.3 ") && Catch::Contains(" - "));
  }
  SECTION("with random search: J over random's best") {
    MethodResult random;
    random.optimizer = Optimizer::kRandom;
    random.ran = true;
    random.best_J = 0.2;
    r.methods.push_back(random);
    const std::string t = FormatComparisonTable(r);
    CHECK_THAT(row(t, "ipopt"), Catch::Contains("1.500"));
    CHECK_THAT(row(t, "random"), Catch::Contains("1.000"));
    CHECK_THAT(row(t, "nominal"), Catch::Contains("0.750"));
  }
}

}  // namespace search_test_file
TEST_CASE("with a rate limit every method returns a disturbance within d_bar and the limit at every time") {
  const test::FormationScenario sc = test::DefaultScenario(3.0);
  AdversaryConfig c;
  c.start = 1.0;
  c.horizon = 3.0;
  c.knot_dt = 0.25;
  c.window = 1.0;
  c.vehicles = {0, 1};
  c.channels = {0, 4};  // u (d̄ 15 N) and r (2 N·m)
  c.rate_limit = {8.0, 5.0, 5.0, 2.0, 1.0};  // N/s: 2 N per knot on u, 0.25 N·m on r
  const AdversaryProblem problem(sc.fleet, sc.formation, test::DefaultIntegrator(3.0), c);
  REQUIRE(problem.HasRateLimit());
  REQUIRE(problem.RateRows() == 4 * 8);
  // Repair: idempotent, inside the box and the limit, the identity on a point already in.
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd p(problem.size());
    for (Eigen::Index j = 0; j < p.size(); ++j) p[j] = std::uniform_real_distribution<double>(-40.0, 40.0)(rng);
    const Eigen::VectorXd q = problem.Repair(p);
    CHECK(problem.WithinLimits(q));
    CHECK(problem.Repair(q) == q);
    CHECK_FALSE(problem.WithinLimits(p));
  }
  SearchSettings s;
  s.optimizers.push_back(Optimizer::kIsres);
  s.starts = 1;
  // The iteration count binds, not the wall time (only a cap here: on a slow machine, or
  // under the sanitizers, 2 s ended Ipopt before its 12 iterations and left the baselines
  // fewer simulations than the check below needs).
  s.budget_seconds = 30.0;
  // Enough iterations that the baselines' budget (Ipopt's simulations, at the adjoint's few
  // simulations per gradient) covers Nelder–Mead's first simplex of n + 1 = 37 points.
  s.max_iter = 12;
  s.seed = 9;
  s.gradient_check = false;
  const SearchReport r = RunSearch(problem, s);
  REQUIRE(r.methods.size() == 6);
  REQUIRE(r.budget_simulations >= problem.size() + 2);
  for (const MethodResult& m : r.methods) {
    INFO(OptimizerName(m.optimizer));
    REQUIRE(m.best_p.size() == problem.size());
    CHECK(problem.WithinLimits(m.best_p));
    search_test_file::CheckWithinBounds(problem, m.best_p);
    CHECK(problem.Evaluate<double>(m.best_p) == m.best_J);
  }
  CHECK(problem.WithinLimits(r.best_p));
  // |dτ/dt| ≤ rate at every half step: the signal is linear between knots.
  const double dt = problem.integrator().dt;
  for (int ch = 0; ch < static_cast<int>(problem.channels().size()); ++ch) {
    const double rate = c.rate_limit[static_cast<std::size_t>(problem.channels()[ch].channel)];
    for (double t = c.start; t + 0.5 * dt <= c.horizon; t += 0.5 * dt) {
      const double slope = (problem.ChannelValue(r.best_p, ch, t + 0.5 * dt) - problem.ChannelValue(r.best_p, ch, t)) / (0.5 * dt);
      REQUIRE(std::fabs(slope) <= rate * (1.0 + 1e-9));
    }
  }
}

}  // namespace adversary
}  // namespace auvform
