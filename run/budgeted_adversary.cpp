// A budgeted worst-case search (run/budgeted_adversary.hpp).
#include "run/budgeted_adversary.hpp"

#include <stdexcept>

#include "adversary/o6.hpp"
#include "adversary/problem.hpp"
#include "adversary/search.hpp"
#include "common/interrupt.hpp"
#include "scenario/scenario_adversary.hpp"

namespace auvform {

bool StoppedByWallTimeCap(const std::string& ipopt_status) {
  return ipopt_status == optim::StatusName(optim::Status::kWallTimeExceeded);
}

BudgetedAdversary RunBudgetedAdversary(const Scenario& sc, double cap_seconds, int max_iter) {
  BudgetedAdversary out;
  if (!(cap_seconds > 0.0)) {
    out.why_not = "budget 0";
    return out;
  }
  if (max_iter < 1) throw std::invalid_argument("budgeted adversary: max_iter must be at least 1");
  adversary::AdversaryConfig config;
  try {
    config = AdversaryConfigOf(sc);
  } catch (const std::exception& e) {
    out.why_not = e.what();
    return out;
  }
  adversary::SearchSettings s;
  s.optimizers = {adversary::Optimizer::kIpopt};
  s.starts = 1;
  s.budget_seconds = cap_seconds;
  s.seed = config.seed;
  s.max_iter = max_iter;
  s.gradient_check = false;
  const adversary::AdversaryProblem problem(sc.fleet, sc.formation, sc.integrator, config);
  const adversary::SearchReport rep = adversary::RunSearch(problem, s);
  if (rep.interrupted) throw Interrupted("interrupted during the budgeted adversary");
  const adversary::WitnessRun w = problem.RunWitness(rep.best_p);
  const adversary::O6Result o6 = adversary::EvaluateO6(problem, rep.best_p, w);
  out.ran = true;
  out.variables = problem.size();
  out.nominal_j = rep.nominal_J;
  out.j_star = w.J;
  out.witness_saturated = w.saturated;
  out.o6 = VerdictName(o6.verdict);
  out.o6_reason = o6.reason;
  out.simulations = rep.total_evaluations;
  out.wall_seconds = rep.wall_time;
  out.max_iter = max_iter;
  if (!rep.starts.empty()) {
    const optim::Result& r = rep.starts.front().result;
    out.iterations = r.iterations;
    out.ipopt_status = r.status_name;
  }
  return out;
}

}  // namespace auvform
