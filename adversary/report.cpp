// adversary.json and the terminal table of the worst-case disturbance search.
#include "adversary/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace auvform {
namespace adversary {
namespace {

using Json = nlohmann::ordered_json;

/// x when the check ran and x is finite, else null.
Json FiniteOrNull(bool ran, double x) { return ran && std::isfinite(x) ? Json(x) : Json(nullptr); }

/// The larger of the central-difference and the reverse-versus-forward errors (null when
/// neither was measured).
Json CheckError(const GradientCheck& c) {
  if (!c.ran) return nullptr;
  double worst = -1.0;
  for (double e : {c.max_rel_error, c.reverse_vs_forward}) {
    if (std::isfinite(e)) worst = std::max(worst, e);
  }
  return worst >= 0 ? Json(worst) : Json(nullptr);
}

Json OrNull(const MethodResult* m) {
  return m && std::isfinite(m->best_J) ? Json(m->best_J) : Json(nullptr);
}

Json ConfigJson(const AdversaryProblem& problem, const SearchSettings& settings) {
  const AdversaryConfig& c = problem.config();
  Json vehicles = Json::array(), channels = Json::array();
  for (int v : c.SelectedVehicles(static_cast<int>(problem.fleet().size()))) {
    vehicles.push_back(problem.fleet()[static_cast<std::size_t>(v)].name);
  }
  for (int k : c.channels) channels.push_back(kDisturbanceNames[k]);
  Json optimizers = Json::array();
  for (Optimizer o : settings.optimizers) optimizers.push_back(OptimizerName(o));
  return {{"start", c.start}, {"horizon", c.horizon}, {"knot_dt", c.knot_dt},
          {"window", c.window}, {"knots_per_channel", c.KnotCount()}, {"vehicles", vehicles},
          {"channels", channels}, {"objective", ObjectiveName(c.objective)},
          {"peak_exponent", c.peak_exponent}, {"starts", settings.starts},
          {"budget_seconds", settings.budget_seconds}, {"max_iter", settings.max_iter},
          {"seed", settings.seed}, {"initial_offset", c.initial_offset},
          {"parameter_perturbation", c.parameter_perturbation}, {"optimizers", optimizers},
          {"gradient_method", GradientMethodName(c.gradient_method)},
          {"checkpoint_steps", c.checkpoint_steps},
          {"decision_variables", problem.size()},
          {"prefix_cached", !problem.SearchesFromZero()},
          {"rate_limit", c.rate_limit.empty() ? Json(nullptr) : Json(c.rate_limit)},
          {"rate_limit_unit", "N/s, N/s, N/s, N*m/s, N*m/s (u, v, w, q, r)"}};
}

/// "leader.u": the vehicle and channel of channels()[c].
std::string ChannelLabel(const AdversaryProblem& problem, int c) {
  const SelectedChannel& ch = problem.channels()[static_cast<std::size_t>(c)];
  return problem.fleet()[static_cast<std::size_t>(ch.vehicle)].name + "." + kDisturbanceNames[ch.channel];
}

/// adversary.json's "nominal": the scenario's own disturbance and the start it gives every method.
Json NominalJson(const AdversaryProblem& problem, const SearchReport& r) {
  const AdversaryProblem::NominalFit& f = r.nominal_fit;
  return {{"J", r.nominal_J},
          {"J_at_knots", std::isfinite(r.nominal_point_J) ? Json(r.nominal_point_J) : Json(nullptr)},
          {"in_search_class", f.InClass()},
          {"max_deviation", f.deviation},
          {"max_deviation_over_d_bar", f.max_deviation},
          {"channel", f.channel >= 0 ? Json(ChannelLabel(problem, f.channel)) : Json(nullptr)},
          {"repaired_into_rate_limit", f.repaired},
          {"note", "every method starts from the scenario's own disturbance at the knots (its first "
                   "simulation), so each best_J >= J_at_knots; J_at_knots = J when the disturbance is "
                   "piecewise linear on the knots (in_search_class); the deviation is measured at the "
                   "half steps of [start, horizon]"}};
}

Json MethodJson(const MethodResult& m, double random_best) {
  return {{"optimizer", OptimizerName(m.optimizer)},
          {"best_J", m.best_J},
          {"J_over_random", random_best > 0 ? Json(m.best_J / random_best) : Json(nullptr)},
          {"simulations", m.simulations},
          {"evaluations", m.evaluations},
          {"gradients", m.gradients},
          {"iterations", m.iterations},
          {"failures", m.failures},
          {"wall_time", m.wall_time},
          {"status", m.status},
          {"start_J", std::isfinite(m.start_best_J) ? Json(m.start_best_J) : Json(nullptr)},
          {"initial_sample", m.initial_sample},
          {"best_at_simulation", m.best_evaluation},
          {"improved_on_start", m.ImprovedOnStart()}};
}

Json StartsJson(const SearchReport& r) {
  Json starts = Json::array();
  for (const IpoptStart& s : r.starts) {
    starts.push_back({{"start", s.index + 1},
                      {"status", s.result.status_name},
                      {"success", optim::IsSuccess(s.result.status)},
                      {"best_J", s.best_J},
                      {"iterations", s.result.iterations},
                      {"final_dual_infeasibility", FiniteOrNull(true, s.result.dual_infeasibility)},
                      {"final_barrier_mu", FiniteOrNull(true, s.result.barrier_mu)},
                      {"objective_evaluations", s.result.objective_evaluations},
                      {"gradient_evaluations", s.result.gradient_evaluations},
                      {"failed_evaluations", s.result.failed_evaluations},
                      {"wall_time", s.result.wall_time}});
  }
  return starts;
}

Json WitnessJson(const AdversaryProblem& problem, const SearchReport& r, const WitnessRun& w,
                 const ReportContext& c) {
  Json per_vehicle = Json::array();
  for (std::size_t i = 0; i < problem.fleet().size() && i < w.saturated_steps.size(); ++i) {
    per_vehicle.push_back({{"vehicle", problem.fleet()[i].name},
                           {"saturated_steps", w.saturated_steps[i]},
                           {"max_rho_hat", w.max_rho_hat[i]},
                           {"needed_rho_lower_bound", w.needed_rho_lower_bound[i]}});
  }
  return {{"optimizer", OptimizerName(r.best_method)},
          {"J", w.J},
          {"J_search", r.best_J},
          {"csv", c.witness_csv},
          {"sidecar", c.witness_json},
          {"saturated", w.saturated},
          {"max_abs_theta", w.max_abs_theta},
          {"window_max_error", w.window_max_error},
          {"max_bound_ratio", w.max_bound_ratio},
          {"bounds_respected", w.max_bound_ratio <= 1.0},
          {"vehicles", per_vehicle},
          {"note", "diagnostics over the whole run [0, T_h] sampled at every RK4 step; "
                   "needed_rho_lower_bound = max ||disturbance part of F||_inf: F_dist "
                   "(docs/theory.md §3) for the leader, F_dist,i - M_i M_j^-1 F_dist,j for a "
                   "follower i of j"}};
}

/// adversary.json's "ipopt_options": the options every start runs with (docs/theory.md §7.4).
Json IpoptOptionsJson() {
  return {
      {"hessian_approximation", std::string("limited-memory, ") + kIpoptHessianUpdate + " updates"},
      {"mu_strategy", kIpoptMuStrategy},
      {"tol", kIpoptTol},
      {"note", "converged means Solve_Succeeded (the scaled KKT error, dual infeasibility "
               "included, below tol) or Solved_To_Acceptable_Level; final_dual_infeasibility "
               "of each start says how far it stopped from that (docs/theory.md §7.4)"}};
}

/// adversary.json's "gradient": how the gradients were taken, what they cost and the check.
Json GradientJson(const SearchReport& r) {
  return {
      {"method", r.gradient_method == GradientMethod::kAdjoint
                     ? "adjoint: the hand-derived discrete adjoint of the fixed-step RK4 closed "
                       "loop, stored stage states swept backwards (docs/theory.md §7.3)"
                 : r.gradient_method == GradientMethod::kReverse
                     ? "reverse mode: the discrete adjoint of the fixed-step RK4 closed loop, "
                       "ADOL-C tapes of checkpoint blocks swept backwards (docs/theory.md §7.3)"
                     : "forward-mode AutoDiff (Eigen AutoDiffScalar, fixed 8-direction chunks) "
                       "through the fixed-step RK4 closed loop"},
      {"autodiff_passes", r.gradient_method == GradientMethod::kForward ? Json(r.autodiff_passes) : Json(0)},
      {"reverse", {{"tapes_per_gradient", r.reverse.blocks},
                   {"steps_per_tape", r.reverse.steps_per_block},
                   {"max_tape_operations", r.reverse.max_tape_operations},
                   {"tape_memory_mb", r.reverse.tape_memory_mb}}},
      {"adjoint", {{"stretches_per_gradient", r.adjoint.blocks},
                   {"steps_per_stretch", r.adjoint.steps_per_block},
                   {"stored_mb", r.adjoint.stored_mb}}},
      {"simulation_time", r.simulation_time},
      {"gradient_time", r.gradient_time},
      {"cost_in_simulations", r.gradient_cost},
      {"cost_definition", "mean thread CPU time of a gradient / mean thread CPU time of a "
                          "simulation, measured in this run (simulation_time and "
                          "gradient_time are mean wall times)"},
      {"switches", "saturation clip, projection, estimate rescale and rho_hat clamp are "
                   "differentiated along the branch taken at p (one-sided at a switch)"},
      {"check", {{"ran", r.check.ran},
                 {"definition", "max_j |AD_j - CD_j| / ||AD||_inf over the compared components, "
                                "central differences with h_j = relative_step * d_bar_j; with "
                                "adjoint or reverse mode also the forward-AutoDiff comparison "
                                "(reverse_vs_forward); max_rel_error_overall is the larger"},
                 {"compared_components", r.check.compared_components},
                 {"reverse_vs_forward", FiniteOrNull(r.check.ran, r.check.reverse_vs_forward)},
                 {"reverse_vs_forward_definition",
                  "up to 64 variables max_j |rev_j - fwd_j| / ||fwd||_inf; above, one forward pass "
                  "of 8 directions v (4 unit vectors of the largest components, 4 seeded +-1 "
                  "vectors): max |rev.v - fwd.v| / sum_j |rev_j v_j|"},
                 {"max_rel_error_overall", CheckError(r.check)},
                 {"relative_step", r.check.relative_step},
                 {"max_rel_error", r.check.ran && std::isfinite(r.check.max_rel_error)
                                       ? Json(r.check.max_rel_error) : Json(nullptr)},
                 {"components_with_switch_within_h", r.check.switch_components},
                 {"max_rel_error_at_switches", r.check.max_rel_error_at_switches},
                 {"switch_rule", "a component is set apart when the runs at p + h_j or p - h_j take "
                                 "other branches than at p (saturation, ||W|| >= W_M, ||V|| >= V_M, "
                                 "rho_hat clamp, at a step start) or p_j +- h_j leaves |p_j| <= d_bar_j"},
                 {"wall_time", r.check.wall_time}}}};
}

}  // namespace

nlohmann::ordered_json AdversaryJson(const AdversaryProblem& problem, const SearchSettings& settings,
                                     const SearchReport& r, const WitnessRun& witness,
                                     const O6Result& o6, const ReportContext& context) {
  const MethodResult* random = r.Find(Optimizer::kRandom);
  const double random_best = random ? random->best_J : 0.0;
  Json table = Json::array();
  for (const MethodResult& m : r.methods) table.push_back(MethodJson(m, random_best));
  table.push_back({{"optimizer", "nominal"}, {"best_J", r.nominal_J}, {"simulations", 1}});
  const MethodResult* ipopt = r.Find(Optimizer::kIpopt);
  long simulations = r.total_evaluations;
  Json j = {{"scenario", context.scenario},
            {"scenario_file", context.scenario_file},
            {"scenario_hash", context.scenario_hash},
            {"version", context.version},
            {"spec", "docs/theory.md §7 (reconstruction [R] of Shojaei 2016 after eq. 6), O6 of §6"},
            {"config", ConfigJson(problem, settings)},
            {"ipopt_best_J", OrNull(ipopt)},
            {"random_best_J", OrNull(random)},
            {"neldermead_best_J", OrNull(r.Find(Optimizer::kNelderMead))},
            {"crs2_best_J", OrNull(r.Find(Optimizer::kCrs2))},
            {"esch_best_J", OrNull(r.Find(Optimizer::kEsch))},
            {"isres_best_J", OrNull(r.Find(Optimizer::kIsres))},
            {"nominal_J", r.nominal_J},
            {"nominal", NominalJson(problem, r)},
            {"budget_simulations", r.budget_simulations},
            {"n_variables", problem.size()},
            {"gradient_method", GradientMethodName(r.gradient_method)},
            {"gradient_check_max_rel_error", CheckError(r.check)},
            {"gradient_check_reverse_vs_forward", FiniteOrNull(r.check.ran, r.check.reverse_vs_forward)},
            {"gradient_check_vs_central", FiniteOrNull(r.check.ran, r.check.max_rel_error)},
            {"gradient_cost_in_simulations", r.gradient_cost},
            {"peak_memory_mb", r.peak_memory_mb},
            {"wall_time", r.wall_time},
            {"iterations", ipopt ? ipopt->iterations : 0},
            {"simulations", simulations},
            {"gradients", r.total_gradients},
            {"comparison", table}};
  j["ipopt_starts"] = StartsJson(r);
  j["ipopt_options"] = IpoptOptionsJson();
  j["gradient"] = GradientJson(r);
  j["witness"] = WitnessJson(problem, r, witness, context);
  j["O6"] = O6Json(o6);
  j["units"] = {{"J", "m^2 (sum over vehicles of |e_i|^2, e = zeta - zeta_d)"},
                {"wall_time", "s"}, {"budget", "simulations: double evaluations of J; one "
                                               "gradient counts as gradient_cost_in_simulations"}};
  return j;
}

std::string FormatComparisonTable(const SearchReport& r) {
  const MethodResult* random = r.Find(Optimizer::kRandom);
  // J over the random search's best, or "-" when random search did not run (--optimizer).
  const auto ratio = [random](double J) {
    char text[32] = "-";
    if (random && random->best_J > 0) std::snprintf(text, sizeof text, "%.3f", J / random->best_J);
    return std::string(text);
  };
  std::string out;
  char line[200];
  std::snprintf(line, sizeof line, "%-11s %14s %10s %12s %8s %8s %9s\n", "optimizer", "best J [m^2]",
                "J/random", "simulations", "evals", "grads", "wall [s]");
  out += line;
  for (const MethodResult& m : r.methods) {
    if (!m.ran) continue;
    // A method that evaluated nothing (Nelder–Mead below n + 2 simulations) has no best J.
    char best[32] = "-";
    if (std::isfinite(m.best_J)) std::snprintf(best, sizeof best, "%.6g", m.best_J);
    std::snprintf(line, sizeof line, "%-11s %14s %10s %12.1f %8ld %8ld %9.2f\n",
                  OptimizerName(m.optimizer), best,
                  std::isfinite(m.best_J) ? ratio(m.best_J).c_str() : "-", m.simulations,
                  m.evaluations, m.gradients, m.wall_time);
    out += line;
  }
  std::snprintf(line, sizeof line, "%-11s %14.6g %10s %12d %8d %8d %9s\n", "nominal", r.nominal_J,
                ratio(r.nominal_J).c_str(), 1, 1, 0, "-");
  out += line;
  return out;
}

namespace {

/// "isres: did not improve on its start ..." for a method whose best is its start's.
std::string NotImprovedLine(const MethodResult& m) {
  char line[400];
  const char* name = OptimizerName(m.optimizer);
  if (m.optimizer == Optimizer::kIpopt) {
    std::snprintf(line, sizeof line, "%s: did not improve on its start points (best J = %.6g m^2 at a start)\n",
                  name, m.best_J);
  } else if (m.optimizer == Optimizer::kRandom) {
    std::snprintf(line, sizeof line, "%s: no random point beat its start, the scenario's own disturbance "
                  "(J = %.6g m^2)\n", name, m.best_J);
  } else if (m.evaluations <= m.initial_sample) {
    std::snprintf(line, sizeof line, "%s: did not improve on its start: its %ld simulations end inside its "
                  "initial sample of %ld (the scenario's disturbance and its first population or simplex), so "
                  "its best J = %.6g m^2 is a sample's, not a search result\n",
                  name, m.evaluations, m.initial_sample, m.best_J);
  } else {
    std::snprintf(line, sizeof line, "%s: did not improve on its start: its best J = %.6g m^2 is that of its "
                  "initial sample (simulation %ld of %ld)\n", name, m.best_J, m.best_evaluation, m.initial_sample);
  }
  return line;
}

}  // namespace

std::string FormatStartNotes(const AdversaryProblem& problem, const SearchReport& r, double witness_J) {
  std::string out;
  for (const MethodResult& m : r.methods) {
    if (m.ran && std::isfinite(m.best_J) && !m.ImprovedOnStart()) out += NotImprovedLine(m);
  }
  const AdversaryProblem::NominalFit& f = r.nominal_fit;
  char line[400];
  if (!f.InClass() && f.channel >= 0) {
    std::snprintf(line, sizeof line, "the scenario's own disturbance is not in the search's class (piecewise "
                  "linear, knots every %g s): every method starts from its values at the knots%s, J = %.6g m^2 "
                  "against its own J = %.6g m^2 (largest deviation %.3g %s on %s, %.3g %% of d_bar)\n",
                  problem.config().knot_dt, f.repaired ? " repaired into the rate limit" : "", r.nominal_point_J,
                  r.nominal_J, f.deviation, kDisturbanceUnits[problem.channels()[static_cast<std::size_t>(f.channel)].channel],
                  ChannelLabel(problem, f.channel).c_str(), 100.0 * f.max_deviation);
    out += line;
  }
  if (witness_J < r.nominal_J) {
    std::snprintf(line, sizeof line, "the worst case found, J* = %.6g m^2, is below the scenario's own J = %.6g "
                  "m^2: that disturbance lies outside the search's class, and no method found more inside it\n",
                  witness_J, r.nominal_J);
    out += line;
  }
  return out;
}

}  // namespace adversary
}  // namespace auvform
