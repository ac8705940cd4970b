// The derivative-free baselines of the search (theory §7): uniform random search, NLopt's
// Nelder–Mead (restarted while budget is left), CRS2, and the evolutionary ESCH and ISRES,
// each within the same budget of simulations as Ipopt.
#include <nlopt.hpp>

#include <algorithm>
#include <exception>
#include <vector>

#include "adversary/search_detail.hpp"
#include "optim/nlopt_result.hpp"

namespace auvform {
namespace adversary {
namespace detail {
namespace {

/// A progress line every 5 % of the budget, its ETA at the rate measured in this stage.
void ReportEvery(Tally* tally, const char* phase, long done, long budget) {
  const long step = std::max<long>(1, budget / 20);
  if (done % step != 0) return;
  tally->Report(phase, 0, 0,
                RemainingTime(static_cast<double>(done), static_cast<double>(budget), tally->stage_elapsed(),
                              static_cast<double>(tally->later_simulations())));
}

/// The method's start: one counted simulation of x0 (a failed run is counted and scores nothing).
void EvaluateStart(Tally* tally, const Eigen::VectorXd& x0, MethodResult* out) {
  try {
    tally->Evaluate(x0, out);
  } catch (const SimulationError&) {
  }
}

/// What NLopt's callback needs; a failed simulation scores −1e300 (worse than any J).
struct NloptContext {
  Tally* tally;
  MethodResult* out;
  const char* phase;
  long budget;
  long remaining;
  std::exception_ptr error;
};

double NloptObjective(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto* c = static_cast<NloptContext*>(data);
  if (c->remaining <= 0) throw nlopt::forced_stop();
  c->remaining--;
  double J = -1e300;
  try {
    // With a rate limit the methods search the box and are scored at its repair, which
    // respects d̄ and the limit (AdversaryProblem::Repair); without one, Repair is the identity.
    const Eigen::VectorXd p = Eigen::Map<const Eigen::VectorXd>(x.data(), x.size());
    J = c->tally->Evaluate(c->tally->problem().HasRateLimit() ? c->tally->problem().Repair(p) : p, c->out);
  } catch (const SimulationError&) {
  } catch (...) {
    c->error = std::current_exception();
    throw nlopt::forced_stop();
  }
  ReportEvery(c->tally, c->phase, c->budget - c->remaining, c->budget);
  return J;
}

std::vector<double> ToStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

/// Runs `opt` from x0 within the context's remaining budget; returns NLopt's result.
std::string RunNlopt(nlopt::opt* opt, NloptContext* c, const Eigen::VectorXd& x0) {
  std::vector<double> x = ToStd(x0);
  double value = 0.0;
  opt->set_max_objective(NloptObjective, c);
  opt->set_maxeval(static_cast<int>(std::min<long>(c->remaining, 1L << 30)));
  std::string status;
  try {
    status = optim::NloptResultName(opt->optimize(x, value));
  } catch (const nlopt::roundoff_limited&) {
    status = "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    status = "MAXEVAL_REACHED";
  } catch (const std::runtime_error&) {
    if (!c->error) throw;
    status = "FORCED_STOP";
  }
  if (c->error) std::rethrow_exception(c->error);
  return status;
}

void SetBounds(nlopt::opt* opt, const AdversaryProblem& problem) {
  opt->set_lower_bounds(ToStd(problem.Lower()));
  opt->set_upper_bounds(ToStd(problem.Upper()));
}

/// A population method: its start x0 (one simulation), then `opt` from x0 with the rest of
/// the budget; `initial_sample` counts the start and the initial population.
void RunFromStart(nlopt::opt* opt, Tally* tally, MethodResult* out, const char* phase, long budget,
                  const Eigen::VectorXd& x0, long initial_sample) {
  out->initial_sample = initial_sample;
  out->iterations = 1;
  if (budget < 1) {
    out->status = "NOT_RUN: a budget of " + std::to_string(budget) + " simulations";
    return;
  }
  EvaluateStart(tally, x0, out);
  NloptContext c{tally, out, phase, budget, budget - 1, nullptr};
  out->status = c.remaining > 0 ? RunNlopt(opt, &c, x0) : "MAXEVAL_REACHED";
}

}  // namespace

void RunRandomSearch(Tally* tally, long budget, const Eigen::VectorXd& x0, MethodResult* out) {
  std::mt19937_64 rng = Generator(tally->settings().seed, 1);
  out->initial_sample = 1;
  if (budget > 0) EvaluateStart(tally, x0, out);
  for (long s = 1; s < budget; ++s) {
    const Eigen::VectorXd p = tally->RandomPoint(&rng);
    try {
      tally->Evaluate(p, out);
    } catch (const SimulationError&) {
    }
    ReportEvery(tally, "random", s + 1, budget);
  }
  out->status = "MAXEVAL_REACHED";
}

void RunNelderMead(Tally* tally, long budget, const Eigen::VectorXd& x0, MethodResult* out) {
  const AdversaryProblem& problem = tally->problem();
  const int n = problem.size();
  std::mt19937_64 rng = Generator(tally->settings().seed, 2);
  NloptContext c{tally, out, "neldermead", budget, budget, nullptr};
  Eigen::VectorXd start = x0;
  if (c.remaining < NelderMeadMinimum(n)) {  // its start, then a first simplex of n + 1 simulations
    out->status = "NOT_RUN: its start and first simplex need 1 + (n + 1) = " + std::to_string(n + 2) +
                  " simulations, more than the budget of " + std::to_string(budget);
    return;
  }
  out->initial_sample = 1 + (n + 1);
  EvaluateStart(tally, x0, out);
  c.remaining--;
  // Restart from a new seeded point whenever the simplex converges with budget left.
  while (c.remaining >= n + 2) {
    nlopt::opt opt(nlopt::LN_NELDERMEAD, static_cast<unsigned>(n));
    SetBounds(&opt, problem);
    opt.set_initial_step(ToStd(0.25 * (problem.Upper() - problem.Lower())));
    opt.set_xtol_rel(1e-6);
    opt.set_ftol_rel(1e-10);
    out->status = RunNlopt(&opt, &c, start);
    out->iterations++;  // restarts
    start = tally->RandomPoint(&rng);
  }
}

void RunCrs2(Tally* tally, long budget, const Eigen::VectorXd& x0, MethodResult* out) {
  const AdversaryProblem& problem = tally->problem();
  nlopt::srand(static_cast<unsigned long>(tally->settings().seed));
  const unsigned n = static_cast<unsigned>(problem.size());
  nlopt::opt opt(nlopt::GN_CRS2_LM, n);
  SetBounds(&opt, problem);
  opt.set_population(10 * (n + 1));  // NLopt's default, set so that the start is known
  RunFromStart(&opt, tally, out, "crs2", budget, x0, 1 + 10 * (static_cast<long>(n) + 1));
}

void RunGlobalEvolution(Tally* tally, Optimizer o, long budget, const Eigen::VectorXd& x0, MethodResult* out) {
  const AdversaryProblem& problem = tally->problem();
  nlopt::srand(static_cast<unsigned long>(tally->settings().seed));
  const unsigned n = static_cast<unsigned>(problem.size());
  nlopt::opt opt(o == Optimizer::kEsch ? nlopt::GN_ESCH : nlopt::GN_ISRES, n);
  SetBounds(&opt, problem);
  long initial = 1;  // ESCH: its start (its own initial population is not documented)
  if (o == Optimizer::kIsres) {
    opt.set_population(20 * (n + 1));  // NLopt's default, set so that the start is known
    initial += 20 * (static_cast<long>(n) + 1);
  }
  RunFromStart(&opt, tally, out, OptimizerName(o), budget, x0, initial);
}

}  // namespace detail
}  // namespace adversary
}  // namespace auvform
