// The JSON form of tune.json (tuning/tune_report.hpp): the one place that names its keys.
#include "tuning/tune_report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace auvform {
namespace tuning {

using nlohmann::ordered_json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- reading, with the key in every message ----

std::string Key(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }

std::string Item(const std::string& where, const char* key, std::size_t i) {
  return Key(where, key) + "[" + std::to_string(i) + "]";
}

[[noreturn]] void WrongType(const std::string& key, const char* expected, const ordered_json& v) {
  throw std::invalid_argument("tune.json: \"" + key + "\" must be " + expected + ", got " + v.dump());
}

const ordered_json& At(const ordered_json& j, const std::string& where, const char* key) {
  if (!j.is_object()) WrongType(where.empty() ? "(top level)" : where, "an object", j);
  const auto it = j.find(key);
  if (it == j.end()) throw std::invalid_argument("tune.json: missing key \"" + Key(where, key) + "\"");
  return *it;
}

/// A number; null (a NaN as nlohmann-json writes it) reads as NaN.
double Number(const ordered_json& j, const std::string& where, const char* key) {
  const ordered_json& v = At(j, where, key);
  if (v.is_null()) return kNaN;
  if (!v.is_number()) WrongType(Key(where, key), "a number or null", v);
  return v.get<double>();
}

template <class Int>
Int Integer(const ordered_json& j, const std::string& where, const char* key) {
  const ordered_json& v = At(j, where, key);
  if (!v.is_number_integer()) WrongType(Key(where, key), "an integer", v);
  if (std::is_unsigned<Int>::value && !v.is_number_unsigned()) WrongType(Key(where, key), "an integer >= 0", v);
  return v.get<Int>();
}

bool Bool(const ordered_json& j, const std::string& where, const char* key) {
  const ordered_json& v = At(j, where, key);
  if (!v.is_boolean()) WrongType(Key(where, key), "true or false", v);
  return v.get<bool>();
}

std::string String(const ordered_json& j, const std::string& where, const char* key) {
  const ordered_json& v = At(j, where, key);
  if (!v.is_string()) WrongType(Key(where, key), "a string", v);
  return v.get<std::string>();
}

std::optional<std::string> StringOrNull(const ordered_json& j, const std::string& where, const char* key) {
  const ordered_json& v = At(j, where, key);
  if (v.is_null()) return std::nullopt;
  if (!v.is_string()) WrongType(Key(where, key), "a string or null", v);
  return v.get<std::string>();
}

const ordered_json& Array(const ordered_json& j, const std::string& where, const char* key) {
  const ordered_json& v = At(j, where, key);
  if (!v.is_array()) WrongType(Key(where, key), "an array", v);
  return v;
}

const ordered_json& Object(const ordered_json& j, const std::string& where, const char* key) {
  const ordered_json& v = At(j, where, key);
  if (!v.is_object()) WrongType(Key(where, key), "an object", v);
  return v;
}

/// The numbers of an array at `key` (null as NaN).
std::vector<double> Numbers(const ordered_json& j, const std::string& where, const char* key, std::size_t n) {
  const ordered_json& a = Array(j, where, key);
  if (a.size() != n) WrongType(Key(where, key), ("an array of " + std::to_string(n) + " numbers").c_str(), a);
  std::vector<double> out;
  for (const auto& v : a) {
    if (!v.is_number() && !v.is_null()) WrongType(Key(where, key), "an array of numbers", a);
    out.push_back(v.is_null() ? kNaN : v.get<double>());
  }
  return out;
}

ordered_json StringOrNullJson(const std::optional<std::string>& s) { return s ? ordered_json(*s) : ordered_json(nullptr); }

// ---- the solve's constants and parameters ----

ordered_json ConstantsJson(const TuneConstants& k) {
  return {{"theta_max_rad", k.theta_max},
          {"tau_limit", {k.tau_limit[0], k.tau_limit[1], k.tau_limit[2]}},
          {"hidden", k.hidden}, {"L_m", k.L}, {"m1_kg", k.m1}, {"m2_kg", k.m2},
          {"d_F_N", k.d_f}, {"w_star_fitted", k.w_star},
          {"margins", {{"saturation", k.saturation_margin}, {"criterion", k.criterion_margin},
                       {"rho", k.rho_margin}, {"w_star", k.w_star_margin}}}};
}

TuneConstants ConstantsFrom(const ordered_json& j, const std::string& w) {
  TuneConstants k;
  k.theta_max = Number(j, w, "theta_max_rad");
  const std::vector<double> tau = Numbers(j, w, "tau_limit", 3);
  for (int i = 0; i < 3; ++i) k.tau_limit[i] = tau[static_cast<std::size_t>(i)];
  k.hidden = Integer<int>(j, w, "hidden");
  k.L = Number(j, w, "L_m");
  k.m1 = Number(j, w, "m1_kg");
  k.m2 = Number(j, w, "m2_kg");
  k.d_f = Number(j, w, "d_F_N");
  k.w_star = Number(j, w, "w_star_fitted");
  const std::string m = Key(w, "margins");
  const ordered_json& margins = Object(j, w, "margins");
  k.saturation_margin = Number(margins, m, "saturation");
  k.criterion_margin = Number(margins, m, "criterion");
  k.rho_margin = Number(margins, m, "rho");
  k.w_star_margin = Number(margins, m, "w_star");
  return k;
}

ordered_json ParameterJson(const TunedParameter& p) {
  return {{"name", p.name}, {"axis", p.axis >= 0 ? ordered_json("xyz"[p.axis] + std::string()) : nullptr},
          {"old", p.old_value}, {"new", p.new_value}, {"frozen", p.frozen}, {"range", {p.lo, p.hi}}};
}

TunedParameter ParameterFrom(const ordered_json& j, const std::string& w) {
  TunedParameter p;
  p.name = String(j, w, "name");
  const std::optional<std::string> axis = StringOrNull(j, w, "axis");
  if (axis) {
    if (*axis != "x" && *axis != "y" && *axis != "z") WrongType(Key(w, "axis"), "\"x\", \"y\", \"z\" or null", j.at("axis"));
    p.axis = (*axis)[0] - 'x';
  }
  p.old_value = Number(j, w, "old");
  p.new_value = Number(j, w, "new");
  p.frozen = Bool(j, w, "frozen");
  const std::vector<double> range = Numbers(j, w, "range", 2);
  p.lo = range[0];
  p.hi = range[1];
  return p;
}

// ---- the sweep's pieces ----

ordered_json OptimumJson(const SweepOptimum& o) {
  return {{"weight", o.weight}, {"status", o.status}, {"evaluations", o.evaluations}, {"seconds", o.seconds},
          {"point", o.point ? o.point->ToJson() : ordered_json(nullptr)}};
}

SweepOptimum OptimumFrom(const ordered_json& j, const std::string& w) {
  SweepOptimum o;
  o.weight = Number(j, w, "weight");
  o.status = String(j, w, "status");
  o.evaluations = Integer<int>(j, w, "evaluations");
  o.seconds = Number(j, w, "seconds");
  if (!At(j, w, "point").is_null()) o.point = CandidateReport::FromJson(j.at("point"), Key(w, "point"));
  return o;
}

ordered_json MarkJson(const ParetoMark& m) {
  return {{"label", m.label}, {"file", m.file}, {"e_inf_m", m.e_inf_m}, {"late_error_m", m.late_error_m}};
}

ParetoMark MarkFrom(const ordered_json& j, const std::string& w) {
  return {String(j, w, "label"), String(j, w, "file"), Number(j, w, "e_inf_m"), Number(j, w, "late_error_m")};
}

VerdictReport VerdictFrom(const ordered_json& j, const std::string& w) {
  VerdictReport v{String(j, w, "id"), String(j, w, "verdict"), String(j, w, "verdict_text"), {},
                  j.contains("reason") ? String(j, w, "reason") : ""};  // absent in earlier tune.json
  const ordered_json& hyps = Array(j, w, "hypotheses");
  for (std::size_t i = 0; i < hyps.size(); ++i) {
    const std::string h = Item(w, "hypotheses", i);
    v.hypotheses.emplace_back(String(hyps[i], h, "name"), String(hyps[i], h, "status"));
  }
  return v;
}

SearchStage SearchStageFrom(const ordered_json& j) {
  SearchStage s;
  s.solve_point = CandidateReport::FromJson(At(j, "", "solve_point"), "solve_point");
  if (j.contains("sweep")) s.sweep = SweepReport::FromJson(j.at("sweep"), "sweep");
  s.search = SearchReport::FromJson(At(j, "", "search"), "search");
  return s;
}

TunedStage TunedStageFrom(const ordered_json& j) {
  TunedStage t;
  t.chosen = CandidateReport::FromJson(At(j, "", "chosen"), "chosen");
  t.chosen_solve = SolveReport::FromJson(At(j, "", "chosen_solve"), "chosen_solve");
  t.tuned_yaml = String(j, "", "tuned_yaml");
  t.verify = VerifyReport::FromJson(At(j, "", "verify"), "verify");
  t.simulate = SimulateReport::FromJson(At(j, "", "simulate"), "simulate");
  t.adversary = AdversaryReport::FromJson(At(j, "", "adversary"), "adversary");
  t.goal = GoalReport::FromJson(At(j, "", "goal"), "goal");
  t.wall_seconds = Number(j, "", "wall_seconds");
  return t;
}

}  // namespace

std::string GoalNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

// ---- the solve ----

SolveReport SolveReport::Of(const TuneResult& r) {
  SolveReport s;
  s.ipopt_status = r.ipopt_status;
  s.iterations = r.iterations;
  s.solved = r.solved;
  s.feasible = r.feasible;
  s.solve_seconds = r.seconds;
  s.design_e_inf_m = r.design_e_inf;
  s.design_level_J = r.level;
  s.design_rate_per_s = r.rate;
  s.c_W = r.c;
  s.constants = r.constants;
  s.parameters = r.parameters;
  s.constraint_slacks = r.slacks;
  s.infeasibility = r.infeasibility;
  s.inner_starts = r.starts;
  s.inner_feasible_ends = r.feasible_starts;
  s.inner_winning_start = r.winning_start;
  return s;
}

ordered_json SolveReport::ToJson() const {
  ordered_json params = ordered_json::array();
  for (const auto& p : parameters) params.push_back(ParameterJson(p));
  ordered_json slacks = ordered_json::object();
  for (const auto& s : constraint_slacks) slacks[s.name] = s.slack;
  ordered_json j = {{"ipopt_status", ipopt_status},
                    {"iterations", iterations},
                    {"solved", solved},
                    {"feasible", feasible},
                    {"solve_seconds", solve_seconds},
                    {"design_e_inf_m", design_e_inf_m},
                    {"design_level_J", design_level_J},
                    {"design_rate_per_s", design_rate_per_s},
                    {"c_W", c_W},
                    {"inner_starts", inner_starts},
                    {"inner_feasible_ends", inner_feasible_ends},
                    {"inner_winning_start", inner_winning_start},
                    {"constants", ConstantsJson(constants)},
                    {"parameters", params},
                    {"constraint_slacks", slacks},
                    {"infeasibility", infeasibility.empty() ? ordered_json(nullptr) : ordered_json(infeasibility)}};
  if (rho_margin_left_for_eps_N_N) j["rho_margin_left_for_eps_N_N"] = *rho_margin_left_for_eps_N_N;
  return j;
}

SolveReport SolveReport::FromJson(const ordered_json& j, const std::string& w) {
  SolveReport s;
  s.ipopt_status = String(j, w, "ipopt_status");
  s.iterations = Integer<int>(j, w, "iterations");
  s.solved = Bool(j, w, "solved");
  s.feasible = Bool(j, w, "feasible");
  s.solve_seconds = Number(j, w, "solve_seconds");
  s.design_e_inf_m = Number(j, w, "design_e_inf_m");
  s.design_level_J = Number(j, w, "design_level_J");
  s.design_rate_per_s = Number(j, w, "design_rate_per_s");
  s.c_W = Number(j, w, "c_W");
  s.inner_starts = Integer<int>(j, w, "inner_starts");
  s.inner_feasible_ends = Integer<int>(j, w, "inner_feasible_ends");
  s.inner_winning_start = String(j, w, "inner_winning_start");
  s.constants = ConstantsFrom(Object(j, w, "constants"), Key(w, "constants"));
  const ordered_json& params = Array(j, w, "parameters");
  for (std::size_t i = 0; i < params.size(); ++i) s.parameters.push_back(ParameterFrom(params[i], Item(w, "parameters", i)));
  const ordered_json& slacks = Object(j, w, "constraint_slacks");
  for (const auto& [name, value] : slacks.items()) {
    s.constraint_slacks.push_back({name, Number(slacks, Key(w, "constraint_slacks"), name.c_str())});
  }
  s.infeasibility = StringOrNull(j, w, "infeasibility").value_or("");
  if (j.contains("rho_margin_left_for_eps_N_N")) s.rho_margin_left_for_eps_N_N = Number(j, w, "rho_margin_left_for_eps_N_N");
  return s;
}

// ---- the outer search ----

ordered_json CandidateReport::ToJson() const {
  ordered_json zj = ordered_json::object();
  for (const auto& [name, value] : z) zj[name] = value;
  return {{"z", zj},
          {"certified", certified},
          {"certified_e_inf_m", certified_e_inf_m},
          {"ran", ran},
          {"run_failed", run_failed},
          {"fail_time_s", fail_time_s},
          {"run_error", StringOrNullJson(run_error)},
          {"late_error_m", late_error_m},
          {"seconds", seconds}};
}

CandidateReport CandidateReport::FromJson(const ordered_json& j, const std::string& w) {
  CandidateReport c;
  const ordered_json& zj = Object(j, w, "z");
  for (const auto& [name, value] : zj.items()) c.z.emplace_back(name, Number(zj, Key(w, "z"), name.c_str()));
  c.certified = Bool(j, w, "certified");
  c.certified_e_inf_m = Number(j, w, "certified_e_inf_m");
  c.ran = Bool(j, w, "ran");
  c.run_failed = Bool(j, w, "run_failed");
  c.fail_time_s = Number(j, w, "fail_time_s");
  c.run_error = StringOrNull(j, w, "run_error");
  c.late_error_m = Number(j, w, "late_error_m");
  c.seconds = Number(j, w, "seconds");
  return c;
}

ordered_json SearchReport::ToJson() const {
  ordered_json j = {{"outer_variables", outer_variables}, {"weight", weight}, {"status", status},
                    {"evaluations", evaluations}};
  if (seconds) j["seconds"] = *seconds;
  if (chosen_over) j["chosen_over"] = *chosen_over;
  return j;
}

SearchReport SearchReport::FromJson(const ordered_json& j, const std::string& w) {
  SearchReport s;
  const ordered_json& names = Array(j, w, "outer_variables");
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!names[i].is_string()) WrongType(Item(w, "outer_variables", i), "a string", names[i]);
    s.outer_variables.push_back(names[i].get<std::string>());
  }
  s.weight = Number(j, w, "weight");
  s.status = String(j, w, "status");
  s.evaluations = Integer<int>(j, w, "evaluations");
  if (j.contains("seconds")) s.seconds = Number(j, w, "seconds");
  if (j.contains("chosen_over")) s.chosen_over = String(j, w, "chosen_over");
  return s;
}

ordered_json SweepReport::ToJson() const {
  ordered_json oj = ordered_json::array(), fj = ordered_json::array(), ej = ordered_json::array(),
               mj = ordered_json::array();
  for (const auto& o : optima) oj.push_back(OptimumJson(o));
  for (const auto& c : front) fj.push_back(c.ToJson());
  for (const auto& p : evaluated) ej.push_back({{"e_inf_m", p.e_inf_m}, {"late_error_m", p.late_error_m}});
  for (const auto& m : marks) mj.push_back(MarkJson(m));
  ordered_json j = {{"weights_from_certified_to_tracking", weights_from_certified_to_tracking},
                    {"evaluations", evaluations}, {"optima", oj}, {"front", fj}, {"evaluated", ej}, {"marks", mj}};
  if (figure) {
    j["figure"] = StringOrNullJson(figure->path);
    if (!figure->path) j["figure_error"] = figure->error;
  }
  return j;
}

SweepReport SweepReport::FromJson(const ordered_json& j, const std::string& w) {
  SweepReport s;
  s.weights_from_certified_to_tracking = Integer<int>(j, w, "weights_from_certified_to_tracking");
  s.evaluations = Integer<std::int64_t>(j, w, "evaluations");
  const ordered_json& optima = Array(j, w, "optima");
  for (std::size_t i = 0; i < optima.size(); ++i) s.optima.push_back(OptimumFrom(optima[i], Item(w, "optima", i)));
  const ordered_json& front = Array(j, w, "front");
  for (std::size_t i = 0; i < front.size(); ++i) s.front.push_back(CandidateReport::FromJson(front[i], Item(w, "front", i)));
  const ordered_json& evaluated = Array(j, w, "evaluated");
  for (std::size_t i = 0; i < evaluated.size(); ++i) {
    const std::string e = Item(w, "evaluated", i);
    s.evaluated.push_back({Number(evaluated[i], e, "e_inf_m"), Number(evaluated[i], e, "late_error_m")});
  }
  const ordered_json& marks = Array(j, w, "marks");
  for (std::size_t i = 0; i < marks.size(); ++i) s.marks.push_back(MarkFrom(marks[i], Item(w, "marks", i)));
  if (j.contains("figure")) {
    FigureOutcome f;
    f.path = StringOrNull(j, w, "figure");
    if (!f.path) f.error = String(j, w, "figure_error");
    s.figure = f;
  }
  return s;
}

// ---- the re-verification ----

ordered_json VerifyReport::ToJson() const {
  ordered_json verdicts = ordered_json::array();
  for (const auto& o : obligations) {
    ordered_json hyps = ordered_json::array();
    for (const auto& [name, status] : o.hypotheses) hyps.push_back({{"name", name}, {"status", status}});
    verdicts.push_back({{"id", o.id}, {"verdict", o.verdict}, {"verdict_text", o.verdict_text}, {"hypotheses", hyps}});
    if (!o.reason.empty()) verdicts.back()["reason"] = o.reason;
  }
  return {{"obligations", verdicts}, {"all_proved", all_proved}, {"any_refuted_hypothesis", any_refuted_hypothesis},
          {"certified_e_inf_m", certified_e_inf_m}, {"conditional_e_inf_m", conditional_e_inf_m}};
}

VerifyReport VerifyReport::FromJson(const ordered_json& j, const std::string& w) {
  VerifyReport v;
  const ordered_json& obligations = Array(j, w, "obligations");
  for (std::size_t i = 0; i < obligations.size(); ++i) {
    v.obligations.push_back(VerdictFrom(obligations[i], Item(w, "obligations", i)));
  }
  v.all_proved = Bool(j, w, "all_proved");
  v.any_refuted_hypothesis = Bool(j, w, "any_refuted_hypothesis");
  v.certified_e_inf_m = Number(j, w, "certified_e_inf_m");
  v.conditional_e_inf_m = Number(j, w, "conditional_e_inf_m");
  return v;
}

ordered_json SimulateReport::ToJson() const {
  ordered_json j = {{"failed", failed},
                    {"error", StringOrNullJson(error)},
                    {"late_error_max_m", late_error_max_m},
                    {"saturation_events", saturation_events},
                    {"w_star_fitted", w_star_fitted},
                    {"w_star_within_W_M", w_star_within_W_M},
                    {"rho_needed_N", rho_needed_N},
                    {"rho_needed_within_rho_M", rho_needed_within_rho_M},
                    {"envelope_violated", envelope_violated},
                    {"envelope_first_violation_s", envelope_first_violation_s},
                    {"envelope_max_ratio", envelope_max_ratio}};
  if (bound) {
    j["late_error_over_sqrt3_e_inf"] = bound->late_error_over_sqrt3_e_inf;
    j["bound_contradicted_by_run"] = bound->bound_contradicted_by_run;
  }
  return j;
}

SimulateReport SimulateReport::FromJson(const ordered_json& j, const std::string& w) {
  SimulateReport s;
  s.failed = Bool(j, w, "failed");
  s.error = StringOrNull(j, w, "error");
  s.late_error_max_m = Number(j, w, "late_error_max_m");
  s.saturation_events = Integer<int>(j, w, "saturation_events");
  s.w_star_fitted = Number(j, w, "w_star_fitted");
  s.w_star_within_W_M = Bool(j, w, "w_star_within_W_M");
  s.rho_needed_N = Number(j, w, "rho_needed_N");
  s.rho_needed_within_rho_M = Bool(j, w, "rho_needed_within_rho_M");
  s.envelope_violated = Bool(j, w, "envelope_violated");
  s.envelope_first_violation_s = Number(j, w, "envelope_first_violation_s");
  s.envelope_max_ratio = Number(j, w, "envelope_max_ratio");
  if (j.contains("late_error_over_sqrt3_e_inf")) {
    s.bound = BoundCheck{Number(j, w, "late_error_over_sqrt3_e_inf"), Bool(j, w, "bound_contradicted_by_run")};
  }
  return s;
}

ordered_json AdversaryReport::ToJson() const {
  if (!run) return {{"run", false}, {"why", why}};
  return {{"run", true},
          {"variables", variables},
          {"budget_s", budget_s},
          {"max_iter", max_iter},
          {"iterations", iterations},
          {"ipopt_status", ipopt_status},
          {"stopped_by_wall_time_cap", stopped_by_wall_time_cap},
          {"nominal_J_m2", nominal_J_m2},
          {"J_star_m2", J_star_m2},
          {"witness_saturated", witness_saturated},
          {"O6", O6},
          {"O6_reason", O6_reason},
          {"simulations", simulations},
          {"wall_seconds", wall_seconds},
          {"how", how}};
}

AdversaryReport AdversaryReport::FromJson(const ordered_json& j, const std::string& w) {
  AdversaryReport a;
  a.run = Bool(j, w, "run");
  if (!a.run) {
    a.why = String(j, w, "why");
    return a;
  }
  a.variables = Integer<int>(j, w, "variables");
  a.budget_s = Number(j, w, "budget_s");
  a.max_iter = Integer<int>(j, w, "max_iter");
  a.iterations = Integer<int>(j, w, "iterations");
  a.ipopt_status = String(j, w, "ipopt_status");
  a.stopped_by_wall_time_cap = Bool(j, w, "stopped_by_wall_time_cap");
  a.nominal_J_m2 = Number(j, w, "nominal_J_m2");
  a.J_star_m2 = Number(j, w, "J_star_m2");
  a.witness_saturated = Bool(j, w, "witness_saturated");
  a.O6 = String(j, w, "O6");
  a.O6_reason = String(j, w, "O6_reason");
  a.simulations = Integer<long>(j, w, "simulations");
  a.wall_seconds = Number(j, w, "wall_seconds");
  a.how = String(j, w, "how");
  return a;
}

GoalReport GoalReport::Of(const TuneGoal& goal, const VerifyReport& verify, const SimulateReport& simulate) {
  GoalReport g;
  g.statement = "every obligation PROVED (O4 with every hypothesis it rests on PROVED), none REFUTED, no failed sampled "
                "assumption, certified e_inf <= " + GoalNumber(goal.e_inf_max_m) + " m, late error <= " +
                GoalNumber(goal.late_error_max_m) + " m (docs/theory.md §8.9)";
  g.no_refuted_hypothesis = !verify.any_refuted_hypothesis;
  g.every_obligation_proved = verify.all_proved;
  g.sampled_assumptions_hold = !simulate.failed && simulate.w_star_within_W_M && simulate.rho_needed_within_rho_M;
  g.certified_e_inf_le_1m = std::isfinite(verify.certified_e_inf_m) && verify.certified_e_inf_m <= goal.e_inf_max_m;
  // late_error_max_m is NaN when the run failed or did not reach its late window.
  g.late_error_le_0_3m = !simulate.failed && simulate.late_error_max_m <= goal.late_error_max_m;
  g.met = g.no_refuted_hypothesis && g.every_obligation_proved && g.sampled_assumptions_hold &&
          g.certified_e_inf_le_1m && g.late_error_le_0_3m;
  return g;
}

ordered_json GoalReport::ToJson() const {
  return {{"statement", statement},
          {"no_refuted_hypothesis", no_refuted_hypothesis},
          {"every_obligation_proved", every_obligation_proved},
          {"sampled_assumptions_hold", sampled_assumptions_hold},
          {"certified_e_inf_le_1m", certified_e_inf_le_1m},
          {"late_error_le_0_3m", late_error_le_0_3m},
          {"met", met}};
}

GoalReport GoalReport::FromJson(const ordered_json& j, const std::string& w) {
  GoalReport g;
  g.statement = String(j, w, "statement");
  g.no_refuted_hypothesis = Bool(j, w, "no_refuted_hypothesis");
  g.every_obligation_proved = Bool(j, w, "every_obligation_proved");
  g.sampled_assumptions_hold = Bool(j, w, "sampled_assumptions_hold");
  g.certified_e_inf_le_1m = Bool(j, w, "certified_e_inf_le_1m");
  g.late_error_le_0_3m = Bool(j, w, "late_error_le_0_3m");
  g.met = Bool(j, w, "met");
  return g;
}

// ---- the file ----

ordered_json TuneReport::ToJson() const {
  ordered_json j = {{"scenario", scenario}, {"scenario_sha256", scenario_sha256}, {"objective", objective},
                    {"seed", seed}, {"w_star_fitted_before", w_star_fitted_before},
                    {"w_star_floor_in_solve", w_star_floor_in_solve}};
  if (w_star_floor_argument) j["w_star_floor_argument"] = *w_star_floor_argument;
  j["solve"] = solve.ToJson();
  if (!searched) {
    j["tuned_yaml"] = nullptr;
    return j;
  }
  j["solve_point"] = searched->solve_point.ToJson();
  if (searched->sweep) j["sweep"] = searched->sweep->ToJson();
  j["search"] = searched->search.ToJson();
  if (!tuned) {
    j["tuned_yaml"] = nullptr;
    j["infeasibility"] = searched->infeasibility;
    return j;
  }
  j["chosen"] = tuned->chosen.ToJson();
  j["chosen_solve"] = tuned->chosen_solve.ToJson();
  j["tuned_yaml"] = tuned->tuned_yaml;
  j["verify"] = tuned->verify.ToJson();
  j["simulate"] = tuned->simulate.ToJson();
  j["adversary"] = tuned->adversary.ToJson();
  j["goal"] = tuned->goal.ToJson();
  j["wall_seconds"] = tuned->wall_seconds;
  return j;
}

TuneReport TuneReport::FromJson(const ordered_json& j) {
  TuneReport r;
  r.scenario = String(j, "", "scenario");
  r.scenario_sha256 = String(j, "", "scenario_sha256");
  r.objective = String(j, "", "objective");
  r.seed = Integer<std::uint64_t>(j, "", "seed");
  r.w_star_fitted_before = Number(j, "", "w_star_fitted_before");
  r.w_star_floor_in_solve = Number(j, "", "w_star_floor_in_solve");
  if (j.contains("w_star_floor_argument")) r.w_star_floor_argument = String(j, "", "w_star_floor_argument");
  r.solve = SolveReport::FromJson(At(j, "", "solve"), "solve");
  if (!j.contains("solve_point")) {
    if (!At(j, "", "tuned_yaml").is_null()) WrongType("tuned_yaml", "null when there is no solve_point", j.at("tuned_yaml"));
    return r;
  }
  r.searched = SearchStageFrom(j);
  if (!j.contains("chosen")) {
    if (!At(j, "", "tuned_yaml").is_null()) WrongType("tuned_yaml", "null when there is no chosen point", j.at("tuned_yaml"));
    r.searched->infeasibility = String(j, "", "infeasibility");
    return r;
  }
  r.tuned = TunedStageFrom(j);
  return r;
}

TuneReport TuneReport::FromJson(const nlohmann::json& j) { return FromJson(ordered_json(j)); }

}  // namespace tuning
}  // namespace auvform
