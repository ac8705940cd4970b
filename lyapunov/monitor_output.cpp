#include "lyapunov/monitor_output.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace auvform {
namespace lyapunov {
namespace {

using Json = nlohmann::ordered_json;

/// A finite number, or null.
Json Num(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json Vec(const Eigen::Vector3d& v) { return Json::array({Num(v[0]), Num(v[1]), Num(v[2])}); }

Json Channels(const Eigen::Vector3d& v) { return {{"u", Num(v[0])}, {"q", Num(v[1])}, {"r", Num(v[2])}}; }

Json State(const PlantState<double>& x) {
  Json j = Json::object();
  for (int k = 0; k < kPlantSize; ++k) j[plant::kNames[k]] = Num(x[k]);
  return j;
}

Json Record(const MaxRecord& r) { return {{"value", Num(r.value)}, {"t", r.t}}; }

/// A sampled measurement's verdict word (its record says "label": "sampled").
const char* Held(bool held) { return VerdictName(held ? Verdict::kNotRefuted : Verdict::kRefuted); }

Json IdentityJson(const IdentityCheck& c) {
  return {{"verdict", VerdictName(c.verdict)},
          {"max_relative_residual", Num(c.residual.value)},
          {"tolerance", kIdentityTolerance},
          {"t", c.residual.t},
          {"state", State(c.residual.state)},
          {"arithmetic", "floating point, every integrator step"}};
}

Json SemiGlobalJson(const SemiGlobalResult& sg) {
  const SemiGlobalBounds<double>& b = sg.bounds;
  const bool ok = sg.Holds();
  return {{"verdict", VerdictName(sg.verdict)},
          {"reason", sg.reason},
          {"c", b.c},
          {"threshold", b.threshold},
          {"threshold_formula", "min_k lambda_k * min_k k_pk"},
          {"V_bar0", b.v_bar0},
          {"V_bar_star", ok ? Num(b.v_bar_star) : Json(nullptr)},
          {"V_bar", ok ? Num(b.v_bar) : Json(nullptr)},
          {"alpha", ok ? Num(b.alpha) : Json(nullptr)},
          {"alpha_star", ok ? Num(b.alpha_star) : Json(nullptr)},
          {"e_inf_at_V_bar", ok ? Vec(b.e_inf_at_v_bar) : Json(nullptr)},
          {"e_bar", ok ? Num(b.e_bar) : Json(nullptr)},
          {"r_bar", ok ? Num(b.r_bar) : Json(nullptr)},
          {"arithmetic", "floating point (the rigorous interval version is obligation O4)"},
          {"conditional_on", Json::array({"H_sat", "NN approximation assumptions of docs/theory.md §5"})}};
}

Json EnvelopeJson(const VehicleResult& v) {
  const EnvelopeResult& e = v.envelope;
  Json voided = Json::array();
  if (v.saturation.any()) voided.push_back("H_sat (the run saturated)");
  if (!v.assumptions.rho_held) voided.push_back("rho <= rho_M (sampled)");
  if (v.assumptions.nn_fitted && !v.assumptions.w_held) voided.push_back("||W||_F <= W_M (sampled)");
  if (!v.assumptions.omega_held) voided.push_back("samples inside Omega_bar (sampled)");
  Json first = nullptr;
  if (e.violated) {
    first = {{"t", e.t_violation}, {"V_e", e.v_e_at}, {"V_env", e.v_env_at}, {"state", State(e.state_at)}};
  }
  const bool applies = e.verdict != Verdict::kInconclusive;
  return {{"verdict", VerdictName(e.verdict)},
          {"reason", e.reason},
          {"first_violation", first},
          {"max_ratio_V_e_over_V_env", applies ? Num(e.max_ratio) : Json(nullptr)},
          {"max_ratio_t", applies ? Json(e.max_ratio_t) : Json(nullptr)},
          {"arithmetic", "floating point, every integrator step"},
          {"conditional_on", Json::array({"H_sat", "NN approximation assumptions of docs/theory.md §5"})},
          {"hypotheses_not_met_on_this_run", voided},
          {"note", "a violation while a hypothesis is not met refutes the hypothesis on this run, "
                   "not the algebra of docs/theory.md §5"}};
}

Json A0Json(const A0Result& a) {
  return {{"verdict", Held(a.held)},
          {"label", "sampled"},
          {"max_abs_theta", Record(a.theta)},
          {"theta_margin_to_half_pi", Num(0.5 * M_PI - a.theta.value)},
          {"max_abs_v", Record(a.v)},
          {"max_abs_w", Record(a.w)},
          {"max_abs_psi", Record(a.psi)}};
}

Json SaturationJson(const SaturationResult& s) {
  Json events = {{"u", s.events[0]}, {"q", s.events[1]}, {"r", s.events[2]}};
  return {{"events", events},
          {"total_events", s.events.sum()},
          {"time", Channels(s.time)},
          {"total_time", s.time.sum()},
          {"peak_tau_c", Channels(s.peak)},
          {"limit", Channels(s.limit)},
          {"verdict", Held(!s.any())},
          {"label", "sampled"},
          {"H_sat", s.any() ? "REFUTED (sampled): a commanded torque beyond its limit; every conclusion of "
                              "docs/theory.md §5 is void on this run from the first saturation event on"
                            : "NOT REFUTED (sampled): no commanded torque beyond its limit on this run"}};
}

Json FitJson(const WeightFit& f) {
  return {{"W_frobenius", f.frobenius},
          {"eps_N_max_inf_norm", f.eps_n_inf},
          {"eps_N_max_2_norm", f.eps_n_2},
          {"rho_needed", f.rho_needed},
          {"rho_needed_t", f.rho_needed_time},
          {"rho_needed_late_window", f.rho_needed_late}};
}

Json AssumptionsJson(const AssumptionCheck& a) {
  Json w = nullptr, fits = nullptr;
  if (a.nn_fitted) {
    w = {{"verdict", Held(a.w_held)}, {"W_star_frobenius", a.w_star.frobenius}, {"W_M", a.w_max}};
    fits = {{"W_star", FitJson(a.w_star)},
            {"W_bounded", FitJson(a.w_bounded)},
            {"sigma_bar_condition_number", Num(a.condition_number)},
            {"sigma_bar_rank", a.rank}};
  }
  return {{"label", "sampled"},
          {"samples", a.samples},
          {"method", "least squares of F - F_hat with tau_w = 0 (F_hat: the nominal-model compensation, 0 without it) on sigma_bar(V_hat^T x_bar), V_hat frozen "
                     "at its final value, over the output samples (SVD): W_star the minimum-norm "
                     "fit, W_bounded the best fit with ||W||_F <= W_M"},
          {"fits", fits},
          {"W", w},
          {"eps_N", a.nn_fitted ? Json(a.w_star.eps_n_inf) : Json(nullptr)},
          {"V_hat_final_frobenius", a.nn_fitted ? Num(a.v_final_norm) : Json(nullptr)},
          {"V_M", a.v_max},
          {"rho", {{"verdict", Held(a.rho_held)},
                   {"needed", a.rho_needed},
                   {"needed_t", a.rho_needed_time},
                   {"needed_late_window", a.rho_needed_late},
                   {"rho_M", a.rho_max},
                   {"definition", "max over samples of ||F - F_hat - W^T sigma_bar||_inf with W = W_bounded "
                                  "(residual plus disturbance part, including the leader's "
                                  "through zeta_dd_d); NN off: max ||F - F_hat||_inf"}}},
          {"budget_test", {{"verdict", a.budget.refutes ? "REFUTED" : "NOT REFUTED"},
                           {"t", a.budget.t},
                           {"free_force_norm", a.budget.free_force_norm},
                           {"nn_cover", a.budget.nn_cover},
                           {"rho_M", a.budget.rho_max},
                           {"excess", a.budget.excess},
                           {"definition", "the sample with the largest ||F_free - F_hat||_2 - W_M sqrt(N_h+1) - rho_M; "
                                          "above 0 it refutes A_NN with A_rho's budget for every W with "
                                          "||W||_F <= W_M (rho_M - d_F <= rho_M)"}}},
          {"Omega_bar", {{"verdict", Held(a.omega_held)},
                         {"fraction_inside", a.omega_fraction},
                         {"e_bar", a.omega.e_bar},
                         {"r_bar", a.omega.r_bar},
                         {"box_of", a.omega.source}}}};
}

Json VehicleJson(const VehicleResult& v) {
  const bool ok = v.semi_global.Holds();
  const SemiGlobalBounds<double>& b = v.semi_global.bounds;
  const double ratio = ok ? TightnessRatio(v.late_abs_error, b.e_inf) : std::nan("");
  const double formal_ratio = TightnessRatio(v.late_abs_error, v.semi_global.formal_e_inf);
  Json late = v.late_window_reached ? Json(v.late_error_max) : Json(nullptr);
  return {{"name", v.name},
          {"F_residual_max", Num(v.f_check.residual.value)},
          {"dVdt_residual_max", Num(v.dvdt_check.residual.value)},
          {"F_check", IdentityJson(v.f_check)},
          {"dVdt_check", IdentityJson(v.dvdt_check)},
          {"semi_global", SemiGlobalJson(v.semi_global)},
          {"envelope", EnvelopeJson(v)},
          {"r_inf", ok ? Num(b.r_inf) : Json(nullptr)},
          {"e_inf", ok ? Vec(b.e_inf) : Json(nullptr)},
          {"late_window_start", v.late_window_start},
          {"late_error_max", late},
          {"late_abs_error_max", v.late_window_reached ? Vec(v.late_abs_error) : Json(nullptr)},
          {"tightness_ratio", v.late_window_reached ? Num(ratio) : Json(nullptr)},
          {"formal_bounds",
           {{"note", "alpha at the initial level V_bar0 and the r_inf, e_inf it would give; NOT "
                     "implied by the theorem unless semi_global is NOT REFUTED; for scale only"},
            {"alpha", Num(v.semi_global.formal_alpha)},
            {"r_inf", Num(v.semi_global.formal_r_inf)},
            {"e_inf", Vec(v.semi_global.formal_e_inf)},
            {"tightness_ratio", v.late_window_reached ? Num(formal_ratio) : Json(nullptr)}}},
          {"A0", A0Json(v.a0)},
          {"saturation", SaturationJson(v.saturation)},
          {"assumptions", AssumptionsJson(v.assumptions)}};
}

void AppendNumber(std::string* out, double x) {
  if (std::isnan(x)) return;  // empty cell
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  out->append(buf, res.ptr);
}

}  // namespace

double TightnessRatio(const Eigen::Vector3d& late, const Eigen::Vector3d& e_inf) {
  double ratio = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (!(e_inf[k] > 0.0) || !std::isfinite(e_inf[k])) return std::nan("");
    ratio = std::max(ratio, late[k] / e_inf[k]);
  }
  return ratio;
}

nlohmann::ordered_json MonitorJson(const MonitorResult& r) {
  bool saturated = false;
  Json vehicles = Json::array();
  for (const VehicleResult& v : r.vehicles) {
    saturated = saturated || v.saturation.any();
    vehicles.push_back(VehicleJson(v));
  }
  return {
      {"observer", "every integrator step for the identities, the envelope, A0, saturation and "
                   "the late error; output samples (output_dt) for the CSV rows and the fit"},
      {"definitions",
       {{"F_residual", "||F_model - F_sim||_2 / max(||F_model||_2, ||F_sim||_2, 1e-9 N); F_sim = "
                       "J^-T tau_s - M r_dot - M_dot r / 2 with r_dot, M_dot by forward-mode AD "
                       "along the closed-loop vector field plus the exact reference time part"},
        {"dVdt_residual", "|dV_e/dt(AD) - identity RHS| / max(|dV_e/dt(AD)|, sum of |RHS terms|, "
                          "1e-12 W); RHS of docs/theory.md §5 with F_model and the correct control law"},
        {"tightness_ratio", "max_k late |e_k| / e_inf,k over t >= t_final/2"},
        {"V_e", "r^T M r / 2 + sum_k k_pk ln cosh e_k"}}},
      {"steps_observed", r.steps},
      {"t_end", r.t_end},
      {"completed", r.completed},
      {"H_sat", {{"verdict", Held(!saturated)},
                 {"label", "sampled"},
                 {"note", saturated ? "at least one vehicle commanded torque beyond its limit: "
                                      "docs/theory.md §5 assumes tau_s = tau_c, so its conclusions "
                                      "are void on this run after the first event"
                                    : "no saturation on this run"}}},
      {"vehicles", vehicles},
      {"units", {{"V_e", "J"}, {"dVdt", "W"}, {"c", "W"}, {"threshold", "W"}, {"V_bar", "J"},
                 {"alpha", "1/s"}, {"e_bar", "m"}, {"r_bar", "m/s"}, {"r_inf", "m/s"},
                 {"e_inf", "m"}, {"late_error_max", "m"}, {"theta", "rad"}, {"v", "m/s"},
                 {"w", "m/s"}, {"psi", "rad"}, {"tau", "N, N*m, N*m"}, {"time", "s"},
                 {"W_frobenius", "1"}, {"eps_N", "N"}, {"rho", "N"}}}};
}

std::string MonitorCsv(const MonitorResult& r) {
  static const char* const kColumns[8] = {
      "V_e[J]", "dVdt_ad[W]", "dVdt_identity[W]", "V_env[J;empty=n/a]", "e_env_bound[m;empty=n/a]",
      "e_abs_max[m]", "F_residual[1]", "dVdt_residual[1]"};
  std::string out = "t[s]";
  for (const VehicleResult& v : r.vehicles) {
    for (const char* c : kColumns) out += "," + v.name + "." + c;
  }
  out += "\n";
  for (std::size_t n = 0; n < r.row_times.size(); ++n) {
    AppendNumber(&out, r.row_times[n]);
    for (const VehicleRow& row : r.rows[n]) {
      for (double x : {row.v_e, row.dvdt_ad, row.dvdt_identity, row.v_env, row.e_env_bound,
                       row.e_abs_max, row.f_residual, row.dvdt_residual}) {
        out += ",";
        AppendNumber(&out, x);
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace lyapunov
}  // namespace auvform
