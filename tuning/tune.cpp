// auvform tune (tuning/tune.hpp): the certified-objective solve, its infeasibility
// argument and the tuned scenario text.
#include "tuning/tune.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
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
      verification::MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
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

/// The solve at the scenario's L with the epigraph of one e_∞ bound (tune_problem.hpp).
TuneResult SolveBranch(const Scenario& sc, double w_star_fitted, int branch) {
  TuneResult r;
  r.constants = ConstantsOf(sc, w_star_fitted);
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
  const optim::Result res = optim::Solve(problem, options);
  r.ipopt_status = res.status_name;
  r.iterations = res.iterations;
  r.solved = optim::IsSuccess(res.status);
  const Eigen::VectorXd x = res.x.size() == var::kCount ? res.x : problem.x0;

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
                        " without a feasible point; the saturation argument does not rule one out "
                        "(widen the ranges or the limits, or raise max_iter)";
    }
  }
  r.tuned = TunedConfigs(sc, r.parameters);
  return r;
}

}  // namespace

TuneResult SolveAtL(const Scenario& sc, double w_star_fitted) {
  // e_∞ is the smaller of the two bounds: each branch is solved, the better feasible one wins.
  TuneResult level = SolveBranch(sc, w_star_fitted, 0);
  TuneResult filtered = SolveBranch(sc, w_star_fitted, 1);
  const bool a = level.solved && level.feasible, b = filtered.solved && filtered.feasible;
  if (b && (!a || filtered.design_e_inf < level.design_e_inf)) return filtered;
  return level;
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

TuneResult RunTune(const Scenario& sc, double w_star_fitted) {
  const auto start = std::chrono::steady_clock::now();
  const double l0 = sc.formation.vehicles.at(0).L;
  TuneResult best;
  if (sc.tune.IsFrozen("L")) {
    best = SolveAtL(sc, w_star_fitted);
  } else {
    // d_F(L) and Λ_M(L) come from the verification inputs, which have no derivative in L
    // here: L is scanned on a geometric grid over its range (and the scenario's own L), the
    // rest solved by Ipopt at each point; the best feasible point wins.
    const auto range = sc.tune.RangeOf("L");
    std::vector<double> grid = {l0};
    const int n = 16;
    for (int i = 0; i < n; ++i) grid.push_back(range[0] * std::pow(range[1] / range[0], i / (n - 1.0)));
    bool have = false;
    for (double L : grid) {
      Scenario at = sc;
      for (auto& v : at.formation.vehicles) v.L = L;
      TuneResult r = SolveAtL(at, w_star_fitted);
      const bool ok = r.solved && r.feasible;
      const bool best_ok = have && best.solved && best.feasible;
      if (!have || (ok && (!best_ok || r.design_e_inf < best.design_e_inf))) {
        best = std::move(r);
        have = true;
      }
    }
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
