// Obligation O6 (theory §6): the worst case found against the finite-time envelope of §5.
#include "adversary/o6.hpp"

#include <cmath>
#include <sstream>

#include "controller/closed_loop.hpp"
#include "controller/formation_controller.hpp"
#include "lyapunov/bounds.hpp"
#include "lyapunov/point_check.hpp"

namespace auvform {
namespace adversary {
namespace {


std::string Num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// V̄, α, c of vehicle i started as in the witness run, and sup ē over the window.
VehicleEnvelope CalcEnvelope(const AdversaryProblem& problem, const Fleet& fleet,
                             const lyapunov::PointEvaluator& points, const Eigen::VectorXd& y0,
                             int i) {
  const VehicleControlConfig& gains = problem.formation().vehicles[static_cast<std::size_t>(i)];
  const VehicleConfig& veh = fleet[static_cast<std::size_t>(i)];
  VehicleEnvelope env;
  env.name = veh.name;
  env.rho_max = gains.rho_max;
  env.v_e0 = points.CalcVe(i, 0.0, y0);
  const FormationController& c = points.controller();
  if (gains.nn_enabled) {
    const EstimateLayout l = c.Layout(i);
    env.vhat0_frobenius = y0.segment(points.layout().ControllerOffset(i) + l.v_offset(), l.v_size()).norm();
  }
  const lyapunov::BoundInputs<double> in = lyapunov::MakeBoundInputs<double>(gains, veh.params);
  const lyapunov::SemiGlobalBounds<double> sg =
      lyapunov::CalcSemiGlobalBounds<double>(in, env.v_e0, env.vhat0_frobenius);
  env.c = sg.c;
  env.threshold = sg.threshold;
  env.exists = sg.exists == Tribool::kTrue && sg.level_certified;
  if (!env.exists) return env;
  env.v_bar = sg.v_bar;
  env.alpha = sg.alpha;
  const double dt = problem.integrator().dt;
  for (long n = problem.window_first_step(); n <= problem.horizon_step(); ++n) {
    const double t = static_cast<double>(n) * dt;
    const double v_env = lyapunov::CalcEnvelope(sg.v_bar, sg.alpha, sg.c, t);
    for (int k = 0; k < 3; ++k) {
      env.sup_e_bar[k] =
          std::max(env.sup_e_bar[k], lyapunov::CalcEnvelopeErrorBound(v_env, in.kp[k]));
    }
  }
  return env;
}

}  // namespace

O6Result EvaluateO6(const AdversaryProblem& problem, const Eigen::VectorXd& p,
                    const WitnessRun& witness) {
  O6Result o;
  o.statement =
      "the worst case J* found by the search (docs/theory.md §7) does not exceed the bound "
      "sum_i sum_k sup_window e_bar_k,i(t)^2 that the finite-time envelope of §5 implies "
      "for the same horizon and window";
  o.J = witness.J;
  o.witness_saturated = witness.saturated;
  const Fleet fleet = problem.WitnessFleet(p);
  const lyapunov::PointEvaluator points(fleet, problem.formation());
  const Eigen::VectorXd y0 = points.system().InitialState();
  bool all_exist = true;
  std::ostringstream failing;
  for (int i = 0; i < static_cast<int>(fleet.size()); ++i) {
    VehicleEnvelope env = CalcEnvelope(problem, fleet, points, y0, i);
    if (!env.exists) {
      all_exist = false;
      failing << (failing.tellp() > 0 ? "; " : "") << env.name << ": c = " << Num(env.c)
              << (env.c >= env.threshold ? " >= " : " < ") << "min lambda * min k_p = "
              << Num(env.threshold)
              << (env.c >= env.threshold ? "" : " but the level V_bar is not certified");
    }
    const std::size_t idx = static_cast<std::size_t>(i);
    if (idx < witness.needed_rho_lower_bound.size() &&
        witness.needed_rho_lower_bound[idx] > env.rho_max) {
      o.witness_needs_rho_above_max = true;
    }
    o.bound += env.sup_e_bar.squaredNorm();
    o.vehicles.push_back(std::move(env));
  }
  if (!all_exist) {
    o.verdict = Verdict::kInconclusive;
    o.bound = 0.0;
    o.reason = "the semi-global condition of docs/theory.md §5 fails (O4 INCONCLUSIVE), so no "
               "finite-time envelope exists to compare with — " + failing.str();
    return o;
  }
  o.tightness = o.bound > 0 ? o.J / o.bound : std::numeric_limits<double>::infinity();
  o.margin = o.bound - o.J;
  if (o.J > o.bound) {
    o.verdict = Verdict::kRefuted;
    o.reason = "J* = " + Num(o.J) + " m^2 exceeds the envelope bound " + Num(o.bound) +
               " m^2; witness: worst_disturbance.csv";
    if (o.witness_saturated || o.witness_needs_rho_above_max) {
      o.reason += " (the witness run " +
                  std::string(o.witness_saturated ? "saturated, voiding H_sat" : "") +
                  (o.witness_saturated && o.witness_needs_rho_above_max ? " and " : "") +
                  (o.witness_needs_rho_above_max ? "needed rho > rho_M" : "") +
                  ": a hypothesis fails, not the algebra)";
    }
  } else {
    // A search below the bound proves nothing (docs/theory.md §6.6): NOT REFUTED, sampled.
    o.verdict = Verdict::kNotRefuted;
    o.reason = "J* = " + Num(o.J) + " m^2 <= bound " + Num(o.bound) +
               " m^2, tightness ratio " + Num(o.tightness) + " (sampled: the search found no "
               "counterexample, which is not a proof of the bound)";
  }
  return o;
}

nlohmann::ordered_json O6Json(const O6Result& o) {
  nlohmann::ordered_json vehicles = nlohmann::ordered_json::array();
  for (const VehicleEnvelope& v : o.vehicles) {
    vehicles.push_back({{"vehicle", v.name},
                        {"c", v.c},
                        {"threshold", v.threshold},
                        {"semi_global_condition", v.exists},
                        {"V_e0", v.v_e0},
                        {"vhat0_frobenius", v.vhat0_frobenius},
                        {"V_bar", v.exists ? nlohmann::ordered_json(v.v_bar) : nullptr},
                        {"alpha", v.exists ? nlohmann::ordered_json(v.alpha) : nullptr},
                        {"sup_e_bar", {v.sup_e_bar[0], v.sup_e_bar[1], v.sup_e_bar[2]}},
                        {"rho_max", v.rho_max}});
  }
  const bool has_bound = o.verdict != Verdict::kInconclusive;
  return {{"id", "O6"},
          {"verdict", VerdictName(o.verdict)},
          {"statement", o.statement},
          {"spec_section", "docs/theory.md §6.6 (O6), §5.8 envelope, §7 search"},
          {"arithmetic", o.arithmetic},
          {"hypothesis", o.hypothesis},
          {"reason", o.reason},
          {"numbers",
           {{"J_star", o.J},
            {"bound", has_bound ? nlohmann::ordered_json(o.bound) : nullptr},
            {"tightness_ratio", has_bound ? nlohmann::ordered_json(o.tightness) : nullptr},
            {"margin", has_bound ? nlohmann::ordered_json(o.margin) : nullptr},
            {"witness_saturated", o.witness_saturated},
            {"witness_needs_rho_above_rho_max", o.witness_needs_rho_above_max},
            {"vehicles", vehicles}}},
          {"units", {{"J_star", "m^2"}, {"bound", "m^2"}, {"margin", "m^2"}, {"c", "W"},
                     {"threshold", "W"}, {"V_e0", "J"}, {"V_bar", "J"}, {"alpha", "1/s"},
                     {"sup_e_bar", "m"}, {"rho_max", "N"}}}};
}

O6Result O6FromJson(const nlohmann::json& j) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto number = [nan](const nlohmann::json& x) { return x.is_number() ? x.get<double>() : nan; };
  O6Result o;
  o.verdict = ParseVerdict(j.at("verdict").get<std::string>());
  o.statement = j.at("statement").get<std::string>();
  o.reason = j.at("reason").get<std::string>();
  o.arithmetic = j.at("arithmetic").get<std::string>();
  o.hypothesis = j.at("hypothesis").get<std::string>();
  const nlohmann::json& n = j.at("numbers");
  o.J = number(n.at("J_star"));
  o.bound = number(n.at("bound"));
  o.tightness = number(n.at("tightness_ratio"));
  o.margin = number(n.at("margin"));
  o.witness_saturated = n.at("witness_saturated").get<bool>();
  o.witness_needs_rho_above_max = n.at("witness_needs_rho_above_rho_max").get<bool>();
  for (const nlohmann::json& v : n.at("vehicles")) {
    VehicleEnvelope e;
    e.name = v.at("vehicle").get<std::string>();
    e.c = number(v.at("c"));
    e.threshold = number(v.at("threshold"));
    e.exists = v.at("semi_global_condition").get<bool>();
    e.v_e0 = number(v.at("V_e0"));
    e.vhat0_frobenius = number(v.at("vhat0_frobenius"));
    e.v_bar = number(v.at("V_bar"));
    e.alpha = number(v.at("alpha"));
    const nlohmann::json& s = v.at("sup_e_bar");
    e.sup_e_bar = {number(s.at(0)), number(s.at(1)), number(s.at(2))};
    e.rho_max = number(v.at("rho_max"));
    o.vehicles.push_back(std::move(e));
  }
  return o;
}

}  // namespace adversary
}  // namespace auvform
