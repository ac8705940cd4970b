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

/// A progress line every 5 % of the budget.
void ReportEvery(Tally* tally, const char* phase, long done, long budget) {
  const long step = std::max<long>(1, budget / 20);
  if (done % step != 0) return;
  tally->Report(phase, 0, 0,
                static_cast<double>(budget - done + tally->later_simulations()) * tally->SimulationTime());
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

}  // namespace

void RunRandomSearch(Tally* tally, long budget, MethodResult* out) {
  std::mt19937_64 rng = Generator(tally->settings().seed, 1);
  for (long s = 0; s < budget; ++s) {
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
  if (c.remaining < n + 2) {  // its first simplex alone takes n + 1 simulations
    out->status = "NOT_RUN: the first simplex needs n + 1 = " + std::to_string(n + 1) +
                  " simulations, more than the budget of " + std::to_string(budget);
    return;
  }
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
  nlopt::opt opt(nlopt::GN_CRS2_LM, static_cast<unsigned>(problem.size()));
  SetBounds(&opt, problem);
  NloptContext c{tally, out, "crs2", budget, budget, nullptr};
  out->status = RunNlopt(&opt, &c, x0);
  out->iterations = 1;
}

void RunGlobalEvolution(Tally* tally, Optimizer o, long budget, const Eigen::VectorXd& x0, MethodResult* out) {
  const AdversaryProblem& problem = tally->problem();
  nlopt::srand(static_cast<unsigned long>(tally->settings().seed));
  nlopt::opt opt(o == Optimizer::kEsch ? nlopt::GN_ESCH : nlopt::GN_ISRES, static_cast<unsigned>(problem.size()));
  SetBounds(&opt, problem);
  NloptContext c{tally, out, OptimizerName(o), budget, budget, nullptr};
  out->status = RunNlopt(&opt, &c, x0);
  out->iterations = 1;
}

}  // namespace detail
}  // namespace adversary
}  // namespace auvform
