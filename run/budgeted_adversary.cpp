// A budgeted worst-case search (run/budgeted_adversary.hpp).
#include "run/budgeted_adversary.hpp"

#include <limits>
#include <stdexcept>

#include "adversary/o6.hpp"
#include "adversary/problem.hpp"
#include "adversary/search.hpp"
#include "common/interrupt.hpp"
#include "common/json_fields.hpp"
#include "scenario/scenario_adversary.hpp"

namespace auvform {

bool StoppedByWallTimeCap(const std::optional<optim::Status>& ipopt_status) {
  return ipopt_status == optim::Status::kWallTimeExceeded;
}

nlohmann::ordered_json BudgetedAdversary::ToJson() const {
  if (!ran) return {{"run", false}, {"why", why_not}};
  return {{"run", true},
          {"variables", variables},
          {"budget_s", cap_seconds},
          {"max_iter", max_iter},
          {"iterations", iterations},
          {"ipopt_status", ipopt_status ? optim::StatusName(*ipopt_status) : ""},
          {"stopped_by_wall_time_cap", StoppedByWallTimeCap(ipopt_status)},
          {"nominal_J_m2", nominal_j},
          {"J_star_m2", j_star},
          {"witness_saturated", witness_saturated},
          {"O6", VerdictName(o6)},
          {"O6_reason", o6_reason},
          {"simulations", simulations},
          {"wall_seconds", wall_seconds},
          {"how", "Ipopt, one start, no baselines; the full search is `auvform adversary`"}};
}

BudgetedAdversary BudgetedAdversary::FromJson(const nlohmann::json& j) {
  const JsonFields f(j, "budgeted adversary");
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  BudgetedAdversary a;
  a.ran = f.Get<bool>("run");
  if (!a.ran) {
    a.why_not = f.Get<std::string>("why");
    return a;
  }
  a.variables = f.Get<int>("variables");
  a.cap_seconds = f.Get<double>("budget_s");
  a.max_iter = f.Get<int>("max_iter");
  a.iterations = f.Get<int>("iterations");
  const std::string status = f.Get<std::string>("ipopt_status");
  if (!status.empty()) {
    a.ipopt_status = optim::StatusFromName(status);
    if (!a.ipopt_status) f.Fail("ipopt_status", "an Ipopt status name", f.At("ipopt_status"));
  }
  a.nominal_j = f.NumberOrNull("nominal_J_m2", kNaN);
  a.j_star = f.NumberOrNull("J_star_m2", kNaN);
  a.witness_saturated = f.Get<bool>("witness_saturated");
  try {
    a.o6 = ParseVerdict(f.Get<std::string>("O6"));
  } catch (const std::invalid_argument&) {
    f.Fail("O6", "a verdict name", f.At("O6"));
  }
  a.o6_reason = f.Get<std::string>("O6_reason");
  a.simulations = f.Get<long>("simulations");
  a.wall_seconds = f.Get<double>("wall_seconds");
  return a;
}

bool BudgetedAdversary::operator==(const BudgetedAdversary& o) const {
  return ran == o.ran && why_not == o.why_not && cap_seconds == o.cap_seconds && variables == o.variables &&
         nominal_j == o.nominal_j && j_star == o.j_star && witness_saturated == o.witness_saturated && o6 == o.o6 &&
         o6_reason == o.o6_reason && simulations == o.simulations && wall_seconds == o.wall_seconds &&
         max_iter == o.max_iter && iterations == o.iterations && ipopt_status == o.ipopt_status;
}

BudgetedAdversary RunBudgetedAdversary(const Scenario& sc, double cap_seconds, int max_iter) {
  BudgetedAdversary out;
  out.cap_seconds = cap_seconds;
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
  out.o6 = o6.verdict;
  out.o6_reason = o6.reason;
  out.simulations = rep.total_evaluations;
  out.wall_seconds = rep.wall_time;
  out.max_iter = max_iter;
  if (!rep.starts.empty()) {
    const optim::Result& r = rep.starts.front().result;
    out.iterations = r.iterations;
    out.ipopt_status = r.status;
  }
  return out;
}

}  // namespace auvform
