// The outer search of auvform tune (tuning/search.hpp, docs/theory.md §8.9).
#include "tuning/search.hpp"
#include "run/certificate_run.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <random>
#include <stdexcept>

#include "common/interrupt.hpp"
#include "controller/gains.hpp"
#include "optim/nlopt_result.hpp"
#include "run/run_scenario.hpp"
#include "verification/inputs.hpp"
#include "verification/obligations.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace tuning {
namespace {

// The penalties: every counted point has |objective| far below these (ln of metres).
constexpr double kFailedRun = 1e3;       // + 1 / (1 + t_fail [s])
constexpr double kNotCertified = 2e3;    // + the normalised violation (capped at 1e3)

struct MinimiseContext {
  OuterSearch* search;
  double weight;
  int remaining;
  int best;
  std::exception_ptr error;
};

}  // namespace

double CertifiedEInf(const Scenario& sc) {
  return CertifiedEInf(ScenarioVerificationInputs(sc));
}

double CertifiedEInf(const verification::VerificationInputs& in) {
  double e = std::numeric_limits<double>::quiet_NaN();
  for (const auto& group : in.groups) {
    const verification::Obligation o = verification::RunO4(group, false);
    const verification::O4Claims claims = verification::O4Claims::FromJson(o.claims);
    if (!claims.e_inf) return std::numeric_limits<double>::quiet_NaN();
    for (const auto& x : *claims.e_inf) e = std::isnan(e) ? x.hi : std::max(e, x.hi);
  }
  return e;
}

double NnBudgetExcess(const verification::VerificationInputs& in) {
  double excess = 0.0;
  for (const auto& group : in.groups) {
    const verification::Obligation o = verification::RunNnBudget(group);
    if (o.verdict == Verdict::kRefuted) excess = std::max(excess, -o.margin);
  }
  return excess;
}

SaturationRefutation RefutedSaturation(const verification::VerificationInputs& in) {
  SaturationRefutation worst;
  verification::BnbOptions bnb;
  bnb.threads = 1;
  bnb.time_budget = 1.0;  // the verdict rests on the attained point; the search only proves
  for (const auto& group : in.groups) {
    for (const verification::Obligation& o : verification::RunO3(in, group, bnb)) {
      // The joint bound is at most the box bound, channel by channel, so a REFUTED joint
      // channel refutes that channel in both variants: neither can prove H_sat.
      if (o.recipe != verification::recipe::kO3Joint || o.verdict != Verdict::kRefuted) continue;
      if (-o.margin > worst.excess) worst = {-o.margin, o.id, o.margin_unit};
    }
  }
  return worst;
}

double WeightedObjective(const Candidate& c, double weight) {
  if (!c.certified) return kNotCertified + std::min(c.violation, 1e3);
  if (!c.counts()) return kFailedRun + 1.0 / (1.0 + c.fail_time);  // a later failure is better
  return weight * std::log(c.certified_e_inf) + (1.0 - weight) * std::log(c.late_error);
}

std::vector<int> ParetoFront(const std::vector<Candidate>& cs) {
  std::vector<int> idx;
  for (int i = 0; i < static_cast<int>(cs.size()); ++i) {
    if (cs[static_cast<std::size_t>(i)].counts()) idx.push_back(i);
  }
  std::vector<int> front;
  for (int i : idx) {
    const Candidate& a = cs[static_cast<std::size_t>(i)];
    bool dominated = false;
    for (int j : idx) {
      const Candidate& b = cs[static_cast<std::size_t>(j)];
      const bool no_worse = b.certified_e_inf <= a.certified_e_inf && b.late_error <= a.late_error;
      const bool better = b.certified_e_inf < a.certified_e_inf || b.late_error < a.late_error;
      if (no_worse && better) {
        dominated = true;
        break;
      }
    }
    // Equal points (the same values from different z) keep the first.
    for (int k : front) {
      const Candidate& b = cs[static_cast<std::size_t>(k)];
      if (b.certified_e_inf == a.certified_e_inf && b.late_error == a.late_error) dominated = true;
    }
    if (!dominated) front.push_back(i);
  }
  std::sort(front.begin(), front.end(), [&](int a, int b) {
    return cs[static_cast<std::size_t>(a)].certified_e_inf < cs[static_cast<std::size_t>(b)].certified_e_inf;
  });
  return front;
}

OuterSearch::OuterSearch(const Scenario& sc, double w_star_fitted) : scenario_(sc), w_star_(w_star_fitted) {
  (void)ConstantsOf(sc, w_star_fitted);  // the same checks as the certified solve
  const VehicleControlConfig& g = sc.formation.vehicles[0];
  for (const GainSpec& gain : kGains) {
    if (!gain.Has(gain_use::kOuterSearch)) continue;
    const char* name = gain.key;
    if (sc.tune.IsFrozen(name)) continue;
    const auto range = sc.tune.RangeOf(name);
    std::array<double, 2> r = range;
    if (gain.PerAxis()) {  // a scale factor: every axis stays inside [lo, hi]
      r = {0.0, std::numeric_limits<double>::infinity()};
      for (int a = 0; a < 3; ++a) {
        const double base = (g.*gain.axes)[a];
        if (!(base > 0.0)) throw std::invalid_argument(std::string("tune: ") + name + " must be positive to be scaled");
        r[0] = std::max(r[0], range[0] / base);
        r[1] = std::min(r[1], range[1] / base);
      }
    }
    if (!(r[0] > 0.0) || !(r[0] < r[1])) {
      throw std::invalid_argument(std::string("tune: the range of ") + name +
                                  " leaves no positive interval for the outer search");
    }
    names_.push_back(name);
    ranges_.push_back(r);
  }
}

std::vector<double> OuterSearch::ScenarioPoint() const {
  const VehicleControlConfig& g = scenario_.formation.vehicles[0];
  std::vector<double> z;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const GainSpec& gain = *FindGain(names_[i]);
    const double v = gain.PerAxis() ? 1.0 : GainValue(g, gain, -1);
    z.push_back(std::clamp(v, ranges_[i][0], ranges_[i][1]));
  }
  return z;
}

std::vector<double> OuterSearch::PointOf(const TuneResult& r) const {
  const VehicleControlConfig& g = scenario_.formation.vehicles[0];
  const VehicleControlConfig& t = r.tuned.at(0);
  std::vector<double> z;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const GainSpec& gain = *FindGain(names_[i]);
    double v = gain.PerAxis() ? 0.0 : GainValue(t, gain, -1);
    if (gain.PerAxis()) {  // the geometric mean of the axis ratios
      double log_sum = 0.0;
      for (int a = 0; a < 3; ++a) log_sum += std::log((t.*gain.axes)[a] / (g.*gain.axes)[a]);
      v = std::exp(log_sum / 3.0);
    }
    z.push_back(std::clamp(v, ranges_[i][0], ranges_[i][1]));
  }
  return z;
}

Scenario OuterSearch::ScenarioAt(const std::vector<double>& z) const {
  Scenario at = scenario_;
  const VehicleControlConfig& g = scenario_.formation.vehicles[0];
  for (std::size_t i = 0; i < names_.size(); ++i) {
    const GainSpec& gain = *FindGain(names_[i]);
    for (auto& v : at.formation.vehicles) {
      if (!gain.PerAxis()) v.*gain.scalar = z[i];
      if (gain.PerAxis()) v.*gain.axes = (g.*gain.axes) * z[i];
    }
    if (!at.tune.IsFrozen(names_[i])) at.tune.freeze.push_back(names_[i]);
  }
  return at;
}

Scenario OuterSearch::TunedScenario(const Candidate& c) const {
  Scenario at = ScenarioAt(c.z);
  at.formation.vehicles = c.solve.tuned;
  return at;
}

TuneResult OuterSearch::ResultOf(const Candidate& c) const {
  TuneResult r = c.solve;
  const VehicleControlConfig& g = scenario_.formation.vehicles[0];
  for (auto& p : r.parameters) {
    p.old_value = ParameterValue(g, p.name, p.axis);
    p.frozen = scenario_.tune.IsFrozen(p.name);
    p.lo = scenario_.tune.RangeOf(p.name)[0];
    p.hi = scenario_.tune.RangeOf(p.name)[1];
    if (p.frozen) p.new_value = p.old_value;
  }
  const auto range = scenario_.tune.RangeOf("L");
  r.parameters.insert(r.parameters.begin(), {"L", -1, g.L, c.solve.tuned.at(0).L, scenario_.tune.IsFrozen("L"),
                                             range[0], range[1], -1});
  return r;
}

namespace {

/// The formula-only checks of a feasible solve's gains, on one set of verification inputs:
/// O4 must certify e_∞ and O4.nn_budget (A_NN at a start state) must not be REFUTED.
void CheckSolve(const verification::VerificationInputs& in, Candidate* c) {
  c->certified_e_inf = CertifiedEInf(in);
  if (!std::isfinite(c->certified_e_inf)) {  // O4 does not confirm the solve: it does not count
    c->certified = false;
    c->violation = 1e-6;
  } else if (const double excess = NnBudgetExcess(in); excess > 0.0) {
    // A start state refutes A_NN for these gains (O4.nn_budget): O4 cannot be PROVED.
    c->certified = false;
    c->nn_budget_excess = excess;
    c->violation = std::max(1e-6, excess / (1.0 + excess));
  }
}

/// O3 on a candidate that would count (its branch and bound costs about a second, so it
/// runs only on these): a REFUTED H_sat un-certifies it, as O4 cannot be PROVED then.
void CheckSaturation(const verification::VerificationInputs& in, Candidate* c) {
  const SaturationRefutation sat = RefutedSaturation(in);
  if (sat.excess <= 0.0) return;
  c->certified = false;
  c->saturation = sat;
  c->violation = std::max(1e-6, sat.excess / (1.0 + sat.excess));
}

/// The one simulation of a certified candidate: the late error, or when and why it failed.
void RunCandidate(const Scenario& at, Candidate* c) {
  Scenario run = at;
  run.formation.vehicles = c->solve.tuned;
  const RunResult rr = RunScenario(run);
  if (rr.interrupted) throw Interrupted(rr.error);
  c->ran = true;
  c->run_failed = rr.failed;
  c->run_error = rr.error;
  c->fail_time = rr.failed ? rr.recorder->last_time() : 0.0;
  if (!rr.failed) {
    const std::optional<double> late = rr.recorder->FleetLateErrorMax();
    if (late) {
      c->late_error = *late;
    } else {
      c->run_failed = true;
      c->run_error = "no late window";
    }
  }
}

}  // namespace

int OuterSearch::Evaluate(const std::vector<double>& z) {
  for (std::size_t i = 0; i < evaluated_.size(); ++i) {
    if (evaluated_[i].z == z) return static_cast<int>(i);
  }
  const auto start = std::chrono::steady_clock::now();
  Candidate c;
  c.z = z;
  const Scenario at = ScenarioAt(z);
  // One start per candidate: the last feasible candidate's solve (warm), else the scenario's
  // values; the outer search itself spreads the points (its own starts and Sbplx).
  Scenario one = at;
  one.tune.starts = 1;
  c.solve = SolveAtL(one, w_star_, warm_ >= 0 ? &evaluated_[static_cast<std::size_t>(warm_)].solve : nullptr);
  c.certified = c.solve.solved && c.solve.feasible;
  const bool feasible_solve = c.certified;
  if (!c.certified) {
    for (const auto& s : c.solve.slacks) c.violation += std::max(0.0, -s.slack) / (1.0 + std::fabs(s.slack));
    c.violation = std::max(c.violation, 1e-6);
  } else {
    Scenario tuned = at;
    tuned.formation.vehicles = c.solve.tuned;
    // One set of verification inputs for O4's e_inf, O4.nn_budget's start states and O3.
    const auto in = ScenarioVerificationInputs(tuned);
    CheckSolve(in, &c);
    if (c.certified) RunCandidate(at, &c);
    if (c.counts()) CheckSaturation(in, &c);
  }
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  evaluated_.push_back(std::move(c));
  const int index = static_cast<int>(evaluated_.size()) - 1;
  if (feasible_solve) warm_ = index;
  if (progress) progress(evaluated_.back(), index + 1);
  return index;
}

namespace {

/// The best evaluation for `weight` over everything evaluated (the cache is shared by the
/// weights), the starts and `samples` seeded uniform points in log coordinates, these at
/// most `max_evaluations` new evaluations.
int BestStart(OuterSearch* search, double weight, const std::vector<std::vector<double>>& starts, int samples,
              std::uint64_t seed, int max_evaluations) {
  const std::size_t before = search->evaluated().size();
  auto better = [&](int a, int b) {
    return b < 0 || WeightedObjective(search->evaluated()[static_cast<std::size_t>(a)], weight) <
                        WeightedObjective(search->evaluated()[static_cast<std::size_t>(b)], weight);
  };
  int best = -1;
  for (int i = 0; i < static_cast<int>(search->evaluated().size()); ++i) {
    if (better(i, best)) best = i;
  }
  for (const auto& z : starts) {
    const int i = search->Evaluate(z);
    if (better(i, best)) best = i;
  }
  std::mt19937_64 gen(seed * 0x9E3779B97F4A7C15ULL + 0x5EED);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::size_t n = search->names().size();
  for (int s = 0; s < samples && static_cast<int>(search->evaluated().size() - before) < max_evaluations; ++s) {
    std::vector<double> z(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double lo = std::log(search->ranges()[i][0]), hi = std::log(search->ranges()[i][1]);
      z[i] = std::exp(lo + (hi - lo) * unit(gen));
    }
    const int i = search->Evaluate(z);
    if (better(i, best)) best = i;
  }
  return best;
}

/// NLopt's objective for Sbplx: the weighted objective at z = exp(u), counting the new
/// evaluations against the budget and keeping the best; errors are carried out of NLopt.
double SbplxObjective(const std::vector<double>& u, std::vector<double>& /*grad*/, void* data) {
  auto* c = static_cast<MinimiseContext*>(data);
  if (c->remaining <= 0) throw nlopt::forced_stop();
  std::vector<double> z(u.size());
  for (std::size_t i = 0; i < u.size(); ++i) z[i] = std::exp(u[i]);
  try {
    const std::size_t size = c->search->evaluated().size();
    const int i = c->search->Evaluate(z);
    if (c->search->evaluated().size() > size) c->remaining--;
    const double f = WeightedObjective(c->search->evaluated()[static_cast<std::size_t>(i)], c->weight);
    if (f < WeightedObjective(c->search->evaluated()[static_cast<std::size_t>(c->best)], c->weight)) {
      c->best = i;
    }
    return f;
  } catch (...) {
    c->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

/// NLopt Sbplx in log coordinates from evaluation *best, at most `budget` new evaluations;
/// *best becomes the best it found. Returns the status name.
std::string RunSbplx(OuterSearch* search, double weight, int budget, int* best) {
  const std::size_t n = search->names().size();
  nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n));
  std::vector<double> lo(n), hi(n), x(n);
  for (std::size_t i = 0; i < n; ++i) {
    lo[i] = std::log(search->ranges()[i][0]);
    hi[i] = std::log(search->ranges()[i][1]);
    x[i] = std::clamp(std::log(search->evaluated()[static_cast<std::size_t>(*best)].z[i]), lo[i], hi[i]);
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  std::vector<double> step(n);
  for (std::size_t i = 0; i < n; ++i) step[i] = 0.15 * (hi[i] - lo[i]);
  opt.set_initial_step(step);
  opt.set_xtol_abs(1e-3);  // 0.1 % in every value
  opt.set_ftol_abs(1e-4);
  MinimiseContext ctx{search, weight, budget, *best, nullptr};
  opt.set_min_objective(SbplxObjective, &ctx);
  double f = 0.0;
  nlopt::result result = nlopt::FAILURE;
  try {
    result = opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
    result = nlopt::FORCED_STOP;
  } catch (const std::exception&) {
    result = nlopt::FAILURE;
  }
  if (ctx.error) std::rethrow_exception(ctx.error);
  *best = ctx.best;
  return ctx.remaining <= 0 ? "MAXEVAL_REACHED" : optim::NloptResultName(result);
}

}  // namespace

SearchOutcome OuterSearch::Minimise(double weight, const std::vector<std::vector<double>>& starts, int samples,
                                    std::uint64_t seed, int max_evaluations) {
  const auto t0 = std::chrono::steady_clock::now();
  SearchOutcome out;
  out.weight = weight;
  const std::size_t before = evaluated_.size();
  const std::size_t n = names_.size();
  int best = BestStart(this, weight, starts, samples, seed, max_evaluations);
  const int used = static_cast<int>(evaluated_.size() - before);
  if (n > 0 && best >= 0 && used < max_evaluations) {
    out.status = RunSbplx(this, weight, max_evaluations - used, &best);
  } else {
    out.status = n == 0 ? "no outer variables" : "no start point";
  }
  out.best = best;
  out.evaluations = static_cast<int>(evaluated_.size() - before);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tuning
}  // namespace auvform
