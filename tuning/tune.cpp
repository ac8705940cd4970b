// auvform tune (tuning/tune.hpp): the certified-objective solve, its infeasibility
// argument and the tuned scenario text.
#include "tuning/tune.hpp"
#include "run/certificate_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "controller/gains.hpp"
#include "optim/ipopt_adapter.hpp"
#include "verification/inputs.hpp"

namespace auvform {
namespace tuning {
namespace {

const char* const kAxis[3] = {"x", "y", "z"};

bool SameGains(const VehicleControlConfig& a, const VehicleControlConfig& b) {
  return SameGainValues(a, b) && a.hidden == b.hidden && a.nn_enabled == b.nn_enabled &&
         a.robust_enabled == b.robust_enabled;
}

std::string Fmt(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

/// The hand-checkable part of an infeasibility: every sup|τ_c,k| increases with k_p, k_d,
/// ρ_M and W_M, so its least value is at the lower ends of their ranges, with ρ_M and W_M
/// raised to what A_ρ and the fitted ‖W*‖_F need.
std::string SaturationArgument(const Eigen::VectorXd& lower, const TuneConstants& k) {
  Eigen::VectorXd x = lower;
  x[var::kRhoMax] = std::max(x[var::kRhoMax], (1.0 + k.rho_margin) * k.d_f);
  x[var::kWMax] = std::max(x[var::kWMax], (1.0 + k.w_star_margin) * k.w_star);
  static const char* const kCh[3] = {"u", "q", "r"};
  std::string out;
  for (int ch = 0; ch < 3; ++ch) {
    const double least = TorqueSup(x, k, ch);
    const double allowed = (1.0 - k.saturation_margin) * k.tau_limit[ch];
    if (least > allowed) {
      out += std::string(out.empty() ? "" : "; ") + "the least achievable sup|tau_c," + kCh[ch] + "| is " +
             Fmt(least) + " (k_p = " + Fmt(x[var::kKp]) + ", k_d = " + Fmt(x[var::kKd]) + ", rho_M = " +
             Fmt(x[var::kRhoMax]) + " >= (1 + " + Fmt(k.rho_margin) + ") d_F = " +
             Fmt((1.0 + k.rho_margin) * k.d_f) + ", W_M = " + Fmt(x[var::kWMax]) + ", N_h = " +
             std::to_string(k.hidden) + ") against (1 - " + Fmt(k.saturation_margin) + ") tau_bar = " +
             Fmt(allowed) + ": tau_bar_" + kCh[ch] + " would have to be at least " +
             Fmt(least / (1.0 - k.saturation_margin));
    }
  }
  return out;
}

}  // namespace

double ParameterValue(const VehicleControlConfig& g, const std::string& name, int axis) {
  const GainSpec* gain = FindGain(name);
  if (gain == nullptr) throw std::invalid_argument("unknown design parameter '" + name + "'");
  return GainValue(g, *gain, axis);
}

std::vector<std::string> ConstraintNames() {
  std::vector<std::string> n = {"sat_u", "sat_q", "sat_r"};
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) n.push_back(std::string("crit_lambda_") + kAxis[a] + "_kp_" + kAxis[b]);
  }
  n.push_back("rho");
  for (int p = 0; p < TuneConstants::kStartPoints; ++p) n.push_back("nn_budget_start_" + std::to_string(p));
  n.push_back("w_star");
  for (int e = 0; e < 3; ++e) {
    for (int a = 0; a < 3; ++a) n.push_back(std::string("beta_e_") + kAxis[e] + "_lambda_" + kAxis[a]);
  }
  for (int a = 0; a < 3; ++a) n.push_back(std::string("kd_rate_") + kAxis[a]);
  n.push_back("adapt_w");
  n.push_back("adapt_v");
  n.push_back("adapt_rho");
  n.push_back("level");
  for (int a = 0; a < 3; ++a) n.push_back(std::string("epigraph_") + kAxis[a]);
  return n;
}

namespace {

/// F_free at t = 0 of every vehicle on the reference (O4.nn_budget's start points) with
/// every vehicle's λ set to `lambda` [N].
std::vector<Eigen::Vector3d> StartForcesAt(const Scenario& sc, const Eigen::Vector3d& lambda) {
  FormationConfig formation = sc.formation;
  for (auto& v : formation.vehicles) v.lambda = lambda;
  std::vector<Eigen::Vector3d> out;
  for (const auto& g : verification::MakeVerificationInputs(sc.fleet, formation, sc.integrator.theta_max).groups) {
    for (const auto& p : g.start_forces) out.push_back(p.value);
  }
  return out;
}

/// F_free at the start is affine in λ (docs/theory.md §3.6: λ enters through ½ṀΛs(e) and
/// MΛs′(e)ė only): its value extrapolated to λ = 0 and its change per unit λ_j, for the first
/// TuneConstants::kStartPoints start points.
void SetStartForces(const Scenario& sc, TuneConstants* k) {
  // The controller takes λ > 0 only: differences from λ = (1, 1, 1), then back to λ = 0.
  const Eigen::Vector3d ones = Eigen::Vector3d::Ones();
  const std::vector<Eigen::Vector3d> base = StartForcesAt(sc, ones);
  k->start_points = std::min<int>(static_cast<int>(base.size()), TuneConstants::kStartPoints);
  for (int p = 0; p < k->start_points; ++p) {
    for (int r = 0; r < 3; ++r) k->start_a[p][r] = base[static_cast<std::size_t>(p)][r];
  }
  for (int j = 0; j < 3; ++j) {
    const std::vector<Eigen::Vector3d> unit = StartForcesAt(sc, ones + Eigen::Vector3d::Unit(j));
    for (int p = 0; p < k->start_points; ++p) {
      for (int r = 0; r < 3; ++r) {
        const double slope = unit[static_cast<std::size_t>(p)][r] - base[static_cast<std::size_t>(p)][r];
        k->start_b[p][r][j] = slope;
        k->start_a[p][r] -= slope;
      }
    }
  }
}

}  // namespace

TuneConstants ConstantsOf(const Scenario& sc, double w_star_fitted) {
  if (sc.controller != ControllerKind::kFormation || sc.formation.vehicles.empty()) {
    throw std::invalid_argument("tune needs a formation scenario");
  }
  const VehicleControlConfig& g = sc.formation.vehicles[0];
  for (std::size_t i = 1; i < sc.formation.vehicles.size(); ++i) {
    if (!SameGains(g, sc.formation.vehicles[i])) {
      throw std::invalid_argument("tune needs one control configuration for every vehicle; " +
                                  sc.fleet[i].name + "'s differs from " + sc.fleet[0].name + "'s");
    }
    const auto& p = sc.fleet[i].params;
    const auto& l = sc.fleet[i].limits;
    if (p.m11 != sc.fleet[0].params.m11 || p.m55 != sc.fleet[0].params.m55 || p.m66 != sc.fleet[0].params.m66 ||
        l.tau_u != sc.fleet[0].limits.tau_u || l.tau_q != sc.fleet[0].limits.tau_q ||
        l.tau_r != sc.fleet[0].limits.tau_r) {
      throw std::invalid_argument("tune needs equal masses and torque limits for every vehicle; " +
                                  sc.fleet[i].name + "'s differ from " + sc.fleet[0].name + "'s");
    }
  }
  if (!g.nn_enabled || !g.robust_enabled) {
    throw std::invalid_argument("tune needs the NN and the robust term on (docs/theory.md §5 assumes both)");
  }
  TuneConstants k;
  k.theta_max = sc.integrator.theta_max;
  k.tau_limit[0] = sc.fleet[0].limits.tau_u;
  k.tau_limit[1] = sc.fleet[0].limits.tau_q;
  k.tau_limit[2] = sc.fleet[0].limits.tau_r;
  k.hidden = g.hidden;
  k.L = g.L;
  const auto& p = sc.fleet[0].params;
  const double l2 = g.L * g.L;
  k.m1 = std::min({p.m11, p.m66 / l2, p.m55 / l2});
  k.m2 = std::max({p.m11, p.m66 / l2, p.m55 / l2});
  const verification::VerificationInputs in =
      ScenarioVerificationInputs(sc);
  for (const auto& group : in.groups) k.d_f = std::max(k.d_f, group.f_dist_bound);
  k.w_star = w_star_fitted;
  SetStartForces(sc, &k);
  k.saturation_margin = sc.tune.saturation_margin;
  k.criterion_margin = sc.tune.criterion_margin;
  k.rho_margin = sc.tune.rho_margin;
  k.w_star_margin = sc.tune.w_star_margin;
  return k;
}

namespace {

/// The design variables' bounds and start (frozen ones fixed at the scenario's value), each
/// recorded as a parameter of `r`.
void SetDesignBounds(const VehicleControlConfig& g, const TuneConfig& cfg, optim::Problem* problem, TuneResult* r) {
  auto set = [&](int index, const std::string& name, int axis, double value) {
    const auto range = cfg.RangeOf(name);
    const bool frozen = cfg.IsFrozen(name);
    problem->lower[index] = frozen ? value : range[0];
    problem->upper[index] = frozen ? value : range[1];
    problem->x0[index] = std::clamp(value, problem->lower[index], problem->upper[index]);
    r->parameters.push_back({name, axis, value, value, frozen, range[0], range[1], index});
  };
  for (const GainSpec& gain : kGains) {
    if (!gain.Has(gain_use::kTuneVariable)) continue;
    const int first = TuneVariableIndex(gain);
    if (!gain.PerAxis()) set(first, gain.key, -1, GainValue(g, gain, -1));
    for (int a = 0; gain.PerAxis() && a < 3; ++a) set(first + a, gain.key, a, GainValue(g, gain, a));
  }
}

/// The level, the rate and the bound start where the start point's own values put them.
void SetAuxiliaryStart(int branch, optim::Problem* problem) {
  const double c0 = ConstantC(problem->x0);
  problem->lower[var::kLevel] = 1e-9;
  problem->upper[var::kLevel] = 1e9;
  problem->lower[var::kRate] = 1e-9;
  problem->upper[var::kRate] = 1e3;
  problem->lower[var::kBound] = 0.0;
  problem->upper[var::kBound] = 1e6;
  problem->x0[var::kRate] = std::min({problem->x0[var::kKappaW] * problem->x0[var::kGammaW],
                                      problem->x0[var::kKappaV] * problem->x0[var::kGammaV],
                                      problem->x0[var::kKappaRho] * problem->x0[var::kGammaRho]});
  problem->x0[var::kLevel] = std::max(1.0, 2.0 * c0 / problem->x0[var::kRate]);
  problem->x0[var::kBound] = branch == 0 ? 1e3 : 3.0;  // tanh t must not start saturated
}

/// Minimise t subject to EvalConstraints ≥ 0 (the saturation rows: ratios ≤ 1 − margin).
void SetObjectiveAndConstraints(const TuneConstants& k, optim::Problem* problem) {
  problem->objective = optim::MakeAutoDiffObjective(
      [](const auto& x) { return x[var::kBound]; });
  problem->constraints = optim::MakeAutoDiffConstraints(
      kConstraintCount, [k](const auto& x, auto* gx) { EvalConstraints(x, k, gx); });
  problem->g_lower = Eigen::VectorXd::Zero(kConstraintCount);
  problem->g_upper = Eigen::VectorXd::Constant(kConstraintCount, std::numeric_limits<double>::infinity());
  for (int ch = 0; ch < 3; ++ch) {
    problem->g_lower[ch] = -std::numeric_limits<double>::infinity();
    problem->g_upper[ch] = 1.0 - k.saturation_margin;
  }
}

/// Every constraint's slack at x and whether all hold within Ipopt's feasibility tolerance.
void RecordSlacks(const Eigen::VectorXd& x, const TuneConstants& k, TuneResult* r) {
  Eigen::VectorXd gx;
  EvalConstraints(x, k, &gx);
  const std::vector<std::string> names = ConstraintNames();
  r->feasible = true;
  // The nn_budget rows, found by name (their place is ConstraintNames' order).
  const int first_start = static_cast<int>(std::find(names.begin(), names.end(), "nn_budget_start_0") - names.begin());
  for (int i = 0; i < kConstraintCount; ++i) {
    if (i >= first_start + k.start_points && i < first_start + TuneConstants::kStartPoints) continue;  // unused
    const double slack = i < 3 ? (1.0 - k.saturation_margin) - gx[i] : gx[i];
    r->slacks.push_back({names[static_cast<std::size_t>(i)], slack});
    // Ipopt's feasibility tolerance, relative to the row's scale.
    if (slack < -1e-7 * std::max(1.0, std::fabs(gx[i]))) r->feasible = false;
  }
}

/// The scenario's control configurations with the tuned values of `parameters`.
std::vector<VehicleControlConfig> TunedConfigs(const Scenario& sc, const std::vector<TunedParameter>& parameters) {
  std::vector<VehicleControlConfig> tuned = sc.formation.vehicles;
  for (auto& v : tuned) {
    for (const auto& p : parameters) GainField(v, *FindGain(p.name), p.axis) = p.new_value;
  }
  return tuned;
}

/// One Ipopt end of a multi-start.
struct StartEnd {
  Eigen::VectorXd x;
  optim::Result res;
  bool ok{false};          ///< solved and feasible
  double violation{0.0};   ///< the sum of the normalised negative slacks (0 when ok)
};

/// The sum of the normalised negative slacks of `r` (the outer search's measure).
double Violation(const TuneResult& r) {
  double v = 0.0;
  for (const auto& s : r.slacks) v += std::max(0.0, -s.slack) / (1.0 + std::fabs(s.slack));
  return v;
}

/// Which starts a solve makes: `count` of them, the warm start first when there is one,
/// the scenario's own values unless `scenario` is false (a scan already solved from them).
struct StartPlan {
  int count{1};
  bool scenario{true};
  const TuneResult* warm{nullptr};
};

/// The starting points of the design variables: `plan.warm`'s tuned values clamped into the
/// bounds, the scenario's (problem.x0 as set), then a Kronecker sequence over the box (a
/// fixed irrational step per variable, geometric where the range is positive): deterministic.
std::vector<std::pair<std::string, Eigen::VectorXd>> InnerStarts(const optim::Problem& p, const StartPlan& plan) {
  std::vector<std::pair<std::string, Eigen::VectorXd>> out;
  if (plan.warm != nullptr) {
    Eigen::VectorXd x = p.x0;
    for (const auto& q : plan.warm->parameters) {
      if (q.variable >= 0) x[q.variable] = std::clamp(q.new_value, p.lower[q.variable], p.upper[q.variable]);
    }
    if (x != p.x0 || !plan.scenario) out.push_back({"warm", x});  // else it is the scenario's start
  }
  if (plan.scenario && static_cast<int>(out.size()) < plan.count) out.push_back({"scenario", p.x0});
  static const double kPrimes[var::kDesign] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67};
  for (int s = 1; static_cast<int>(out.size()) < plan.count; ++s) {
    Eigen::VectorXd x = p.x0;
    for (int i = 0; i < var::kDesign; ++i) {
      if (!(p.lower[i] < p.upper[i])) continue;  // frozen
      const double f = std::fmod(0.5 + s * std::sqrt(kPrimes[i]), 1.0);
      x[i] = p.lower[i] > 0.0 ? p.lower[i] * std::pow(p.upper[i] / p.lower[i], f)
                              : p.lower[i] + f * (p.upper[i] - p.lower[i]);
    }
    out.push_back({"spread_" + std::to_string(s), x});
  }
  return out;
}

/// Whether end `a` beats end `b`: feasible before infeasible, then the smaller t by more than
/// a relative 1e-9 (a tie keeps the earlier start), or the smaller violation when neither is.
bool BetterEnd(const StartEnd& a, const StartEnd& b) {
  if (a.ok != b.ok) return a.ok;
  if (a.ok) return a.x[var::kBound] < b.x[var::kBound] * (1.0 - 1e-9);
  return a.violation < b.violation;
}

/// The solve at the scenario's L with the epigraph of one e_∞ bound (tune_problem.hpp),
/// from each start of InnerStarts: the best feasible end (smallest t; the earlier start on a
/// tie), else the least violating one.
TuneResult SolveBranch(const Scenario& sc, const TuneConstants& constants, int branch, const StartPlan& plan) {
  TuneResult r;
  r.constants = constants;
  r.constants.branch = branch;
  const TuneConstants k = r.constants;
  const TuneConfig& cfg = sc.tune;

  optim::Problem problem;
  problem.lower.resize(var::kCount);
  problem.upper.resize(var::kCount);
  problem.x0.resize(var::kCount);
  SetDesignBounds(sc.formation.vehicles[0], cfg, &problem, &r);
  SetAuxiliaryStart(branch, &problem);
  SetObjectiveAndConstraints(k, &problem);
  optim::Options options;
  options.max_iter = cfg.max_iter;
  options.tol = 1e-10;
  options.constraint_tolerance = 1e-9;
  const auto starts = InnerStarts(problem, plan);
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<StartEnd> best;
  int best_start = -1;
  r.starts = static_cast<int>(starts.size());
  for (std::size_t s = 0; s < starts.size(); ++s) {
    problem.x0 = starts[s].second;
    SetAuxiliaryStart(branch, &problem);
    StartEnd end;
    end.res = optim::Solve(problem, options);
    end.x = end.res.x.size() == var::kCount ? end.res.x : problem.x0;
    TuneResult probe;
    RecordSlacks(end.x, k, &probe);
    end.ok = optim::IsSuccess(end.res.status) && probe.feasible;
    end.violation = Violation(probe);
    r.feasible_starts += end.ok ? 1 : 0;
    if (!best || BetterEnd(end, *best)) {
      best = std::move(end);
      best_start = static_cast<int>(s);
    }
  }
  const Eigen::VectorXd& x = best->x;
  r.ipopt_status = best->res.status_name;
  r.iterations = best->res.iterations;
  r.solved = optim::IsSuccess(best->res.status);
  r.winning_start = best->ok ? starts[static_cast<std::size_t>(best_start)].first : "none";
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  RecordSlacks(x, k, &r);
  for (auto& p : r.parameters) p.new_value = p.frozen ? p.old_value : x[p.variable];
  r.design_e_inf = x[var::kBound];
  r.level = x[var::kLevel];
  r.rate = x[var::kRate];
  r.c = ConstantC(x);
  if (!r.solved || !r.feasible) {
    Eigen::VectorXd lower = problem.lower;
    r.infeasibility = SaturationArgument(lower, k);
    if (r.infeasibility.empty()) {
      r.infeasibility = "Ipopt ended with " + r.ipopt_status +
                        " without a feasible point from any of its " + std::to_string(r.starts) +
                        " starts; the saturation argument does not rule one out "
                        "(widen the ranges or the limits, or raise max_iter or starts)";
    }
  }
  r.tuned = TunedConfigs(sc, r.parameters);
  return r;
}

}  // namespace

namespace {

/// Both e_∞ branches from the starts of `plan`; the better feasible one wins (tune_problem.hpp).
TuneResult SolveBothBranches(const Scenario& sc, const TuneConstants& constants, const StartPlan& plan) {
  TuneResult level = SolveBranch(sc, constants, 0, plan);
  TuneResult filtered = SolveBranch(sc, constants, 1, plan);
  const bool a = level.solved && level.feasible, b = filtered.solved && filtered.feasible;
  const int feasible = level.feasible_starts + filtered.feasible_starts;
  const double seconds = level.seconds + filtered.seconds;
  TuneResult& won = (b && (!a || filtered.design_e_inf < level.design_e_inf)) ? filtered : level;
  won.feasible_starts = feasible;
  won.seconds = seconds;
  return std::move(won);
}

}  // namespace

TuneResult SolveAtL(const Scenario& sc, const TuneConstants& constants, const TuneResult* warm) {
  return SolveBothBranches(sc, constants, {std::max(1, sc.tune.starts), true, warm});
}

TuneResult SolveAtL(const Scenario& sc, double w_star_fitted, const TuneResult* warm) {
  return SolveAtL(sc, ConstantsOf(sc, w_star_fitted), warm);
}

std::string SaturationArgumentAt(const Scenario& sc, const TuneConstants& k) {
  const VehicleControlConfig& g = sc.formation.vehicles.at(0);
  Eigen::VectorXd lower = Eigen::VectorXd::Zero(var::kCount);
  auto low = [&](int index, const std::string& name, double value) {
    lower[index] = sc.tune.IsFrozen(name) ? value : sc.tune.RangeOf(name)[0];
  };
  for (const GainSpec& gain : kGains) {
    if (!gain.Has(gain_use::kTuneVariable)) continue;
    const int first = TuneVariableIndex(gain);
    for (int a = 0; a < gain.Width(); ++a) low(first + a, gain.key, GainValue(g, gain, a));
  }
  return SaturationArgument(lower, k);
}

namespace {

/// The multi-start at the scan's best L: `starts` − 1 more starts (the scan's end as the warm
/// start, then the spread; the scenario's values were the scan's start), the better end kept.
TuneResult PolishAtBestL(const Scenario& sc, double w_star_fitted, TuneResult scanned) {
  const int starts = std::max(1, sc.tune.starts);
  if (starts == 1) return scanned;
  Scenario at = sc;
  for (auto& v : at.formation.vehicles) v.L = scanned.constants.L;
  TuneResult more = SolveBothBranches(at, ConstantsOf(at, w_star_fitted), {starts - 1, false, &scanned});
  const bool scanned_ok = scanned.solved && scanned.feasible, more_ok = more.solved && more.feasible;
  const int feasible = scanned.feasible_starts + more.feasible_starts;
  const double seconds = scanned.seconds + more.seconds;
  TuneResult& won =
      more_ok && (!scanned_ok || more.design_e_inf < scanned.design_e_inf * (1.0 - 1e-9)) ? more : scanned;
  won.starts = starts;
  won.feasible_starts = feasible;
  won.seconds = seconds;
  return std::move(won);
}

}  // namespace

TuneResult RunTune(const Scenario& sc, double w_star_fitted) {
  const auto start = std::chrono::steady_clock::now();
  const double l0 = sc.formation.vehicles.at(0).L;
  TuneResult best;
  if (sc.tune.IsFrozen("L")) {
    best = SolveAtL(sc, w_star_fitted);
  } else {
    // d_F(L) and Λ_M(L) come from the verification inputs, which have no derivative in L
    // here: L is scanned on a geometric grid over its range (and the scenario's own L), the
    // rest solved by Ipopt at each point from the scenario's values; the best feasible point
    // wins and gets the other starts of the multi-start.
    const auto range = sc.tune.RangeOf("L");
    std::vector<double> grid = {l0};
    const int n = 16;
    for (int i = 0; i < n; ++i) grid.push_back(range[0] * std::pow(range[1] / range[0], i / (n - 1.0)));
    bool have = false;
    for (double L : grid) {
      Scenario at = sc;
      for (auto& v : at.formation.vehicles) v.L = L;
      TuneResult r = SolveBothBranches(at, ConstantsOf(at, w_star_fitted), {1, true, nullptr});
      const bool ok = r.solved && r.feasible;
      const bool best_ok = have && best.solved && best.feasible;
      if (!have || (ok && (!best_ok || r.design_e_inf < best.design_e_inf))) {
        best = std::move(r);
        have = true;
      }
    }
    best = PolishAtBestL(sc, w_star_fitted, std::move(best));
  }
  best.parameters.insert(best.parameters.begin(),
                         {"L", -1, l0, best.constants.L, sc.tune.IsFrozen("L"), sc.tune.RangeOf("L")[0],
                          sc.tune.RangeOf("L")[1], -1});
  best.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return best;
}

std::string TunedScenarioText(const Scenario& sc, const TuneResult& r) {
  // Find "defaults:" then its "control:" block; rewrite the tuned keys' lines there.
  std::istringstream in(sc.text);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  auto indent = [](const std::string& s) { return s.find_first_not_of(' '); };
  auto key_of = [&](const std::string& s) {
    const auto b = indent(s);
    if (b == std::string::npos || s[b] == '#') return std::string();
    const auto colon = s.find(':', b);
    return colon == std::string::npos ? std::string() : s.substr(b, colon - b);
  };
  std::size_t defaults = lines.size(), control = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (indent(lines[i]) == 0 && key_of(lines[i]) == "defaults") defaults = i;
    if (defaults < i && control == lines.size() && key_of(lines[i]) == "control" &&
        indent(lines[i]) > 0) {
      control = i;
      break;
    }
    if (defaults < i && indent(lines[i]) == 0 && !key_of(lines[i]).empty()) break;
  }
  if (control == lines.size()) {
    throw std::invalid_argument(sc.display_path + ": no 'defaults: control:' block to write the tuned gains into");
  }
  const std::size_t block_indent = indent(lines[control]);
  std::size_t end = control + 1;
  std::size_t child_indent = block_indent + 2;
  for (; end < lines.size(); ++end) {
    const auto ind = indent(lines[end]);
    if (ind == std::string::npos) continue;
    if (ind <= block_indent && !key_of(lines[end]).empty()) break;
    if (!key_of(lines[end]).empty()) child_indent = ind;
  }
  std::vector<std::string> names;
  for (const auto& p : r.parameters) {
    if (!p.frozen && std::find(names.begin(), names.end(), p.name) == names.end()) names.push_back(p.name);
  }
  // The tuned value in full (17 digits, exact round trip), the old one as people read it.
  auto text_of = [&](const std::string& name, bool old) {
    std::string s;
    int count = 0;
    for (const auto& p : r.parameters) {
      if (p.name != name) continue;
      char buf[40];
      std::snprintf(buf, sizeof(buf), "%.17g", p.new_value);
      s += (count++ ? ", " : "") + (old ? Fmt(p.old_value) : std::string(buf));
    }
    return count == 3 ? "[" + s + "]" : s;
  };
  std::vector<std::string> out(lines.begin(), lines.begin() + static_cast<long>(control) + 1);
  std::vector<std::string> seen;
  for (std::size_t i = control + 1; i < end; ++i) {
    const std::string key = key_of(lines[i]);
    if (std::find(names.begin(), names.end(), key) != names.end()) {
      out.push_back(std::string(indent(lines[i]), ' ') + key + ": " + text_of(key, false) +
                    "  # tuned by auvform tune, was " + text_of(key, true));
      seen.push_back(key);
    } else {
      out.push_back(lines[i]);
    }
  }
  for (const auto& name : names) {  // keys the block left at their defaults
    if (std::find(seen.begin(), seen.end(), name) == seen.end()) {
      out.insert(out.begin() + static_cast<long>(control) + 1,
                 std::string(child_indent, ' ') + name + ": " + text_of(name, false) +
                     "  # tuned by auvform tune, was " + text_of(name, true) + " (the default)");
    }
  }
  out.insert(out.end(), lines.begin() + static_cast<long>(end), lines.end());
  std::string text = "# Written by `auvform tune` from " + sc.display_path + " (scenario " + sc.name +
                     "): the gains of the\n# control block below are tuned; everything else is unchanged.\n";
  for (const auto& l : out) text += l + "\n";
  return text;
}

}  // namespace tuning
}  // namespace auvform
