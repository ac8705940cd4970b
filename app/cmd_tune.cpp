// auvform tune: gains the proof covers (docs/theory.md §8.8–8.9, README "auvform tune").
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "common/atomic_file.hpp"
#include "lyapunov/trajectory_monitor.hpp"
#include "reports/figure.hpp"
#include "reports/figures_tune.hpp"
#include "scenario/run_scenario.hpp"
#include "scenario/budgeted_adversary.hpp"
#include "scenario/version.hpp"
#include "tuning/search.hpp"
#include "tuning/tune.hpp"
#include "verification/certificate.hpp"
#include "verification/inputs.hpp"
#include "verification/obligations.hpp"
#include "verification/results.hpp"
#include "verification/run.hpp"

namespace auvform::cli {
namespace {

using nlohmann::ordered_json;

struct TuneArgs {
  std::string scenario;
  std::string out{"out/tune"};
  std::string objective{"certified"};
  int sweep{0};
  int evaluations{60};
  std::vector<std::string> marks;
  std::optional<std::uint64_t> seed;
  std::uint64_t seed_value{0};
  double budget{60.0};
  double adversary_budget{20.0};
  int adversary_iterations{10};
  bool w_star_floor{false};
};

ordered_json NumberOrNull(double x) { return std::isfinite(x) ? ordered_json(x) : ordered_json(nullptr); }

/// The Lyapunov monitor along a run of `sc` (as `auvform lyapunov`).
lyapunov::MonitorResult MonitorRun(const Scenario& sc, bool* failed, std::string* error = nullptr) {
  lyapunov::TrajectoryMonitor monitor(sc.fleet, sc.formation, sc.integrator);
  RunOptions options;
  options.progress = true;
  options.extra_observer = monitor.AsObserver();
  const RunResult run = RunScenario(sc, options);
  *failed = run.failed;
  if (error != nullptr) *error = run.error;
  return monitor.Finish(!run.failed);
}

double FittedWStar(const lyapunov::MonitorResult& mr) {
  double w = 0.0;
  for (const auto& v : mr.vehicles) {
    if (v.assumptions.nn_fitted) w = std::max(w, v.assumptions.w_star.frobenius);
  }
  return w;
}

ordered_json ResultJson(const tuning::TuneResult& r) {
  ordered_json params = ordered_json::array();
  for (const auto& p : r.parameters) {
    params.push_back({{"name", p.name}, {"axis", p.axis >= 0 ? ordered_json("xyz"[p.axis] + std::string()) : nullptr},
                      {"old", p.old_value}, {"new", p.new_value}, {"frozen", p.frozen}, {"range", {p.lo, p.hi}}});
  }
  ordered_json slacks = ordered_json::object();
  for (const auto& s : r.slacks) slacks[s.name] = s.slack;
  const auto& k = r.constants;
  return {{"ipopt_status", r.ipopt_status},
          {"iterations", r.iterations},
          {"solved", r.solved},
          {"feasible", r.feasible},
          {"solve_seconds", r.seconds},
          {"design_e_inf_m", r.design_e_inf},
          {"design_level_J", r.level},
          {"design_rate_per_s", r.rate},
          {"c_W", r.c},
          {"constants", {{"theta_max_rad", k.theta_max},
                         {"tau_limit", {k.tau_limit[0], k.tau_limit[1], k.tau_limit[2]}},
                         {"hidden", k.hidden}, {"L_m", k.L}, {"m1_kg", k.m1}, {"m2_kg", k.m2},
                         {"d_F_N", k.d_f}, {"w_star_fitted", k.w_star},
                         {"margins", {{"saturation", k.saturation_margin}, {"criterion", k.criterion_margin},
                                      {"rho", k.rho_margin}, {"w_star", k.w_star_margin}}}}},
          {"parameters", params},
          {"constraint_slacks", slacks},
          {"infeasibility", r.infeasibility.empty() ? ordered_json(nullptr) : ordered_json(r.infeasibility)}};
}

ordered_json CandidateJson(const tuning::OuterSearch& search, const tuning::Candidate& c) {
  ordered_json z = ordered_json::object();
  for (std::size_t i = 0; i < search.names().size(); ++i) {
    z[search.names()[i] == "L" || search.names()[i] == "epsilon" ? search.names()[i]
                                                                 : search.names()[i] + "_scale"] = c.z[i];
  }
  return {{"z", z},
          {"certified", c.certified},
          {"certified_e_inf_m", c.certified ? ordered_json(c.certified_e_inf) : ordered_json(nullptr)},
          {"ran", c.ran},
          {"run_failed", c.run_failed},
          {"fail_time_s", c.run_failed ? ordered_json(c.fail_time) : ordered_json(nullptr)},
          {"run_error", c.run_failed ? ordered_json(c.run_error) : ordered_json(nullptr)},
          {"late_error_m", c.counts() ? ordered_json(c.late_error) : ordered_json(nullptr)},
          {"seconds", c.seconds}};
}

/// Late error of a plain run (NaN when the run fails or ends before its late window).
double LateError(const Scenario& sc) {
  const RunResult rr = RunScenario(sc);
  if (rr.failed) return NAN;
  return rr.recorder->FleetLateErrorMax().value_or(NAN);
}

/// Progress of the outer search: a "\r" line on a terminal, else every 10th evaluation.
std::function<void(const tuning::Candidate&, int)> SearchProgress(const char* phase) {
  const bool tty = ::isatty(2) != 0;
  return [tty, phase](const tuning::Candidate& c, int count) {
    if (!tty && count % 10 != 0) return;
    char line[200];
    if (c.counts()) {
      std::snprintf(line, sizeof line, "auvform tune: %s evaluation %d: certified e_inf %.4g m, late error %.4g m",
                    phase, count, c.certified_e_inf, c.late_error);
    } else {
      std::snprintf(line, sizeof line, "auvform tune: %s evaluation %d: %s", phase, count,
                    !c.certified ? "no certified configuration" : "run left the envelope (A0)");
    }
    std::cerr << (tty ? "\r\033[K" : "") << line << (tty ? "" : "\n") << std::flush;
  };
}

void EndProgressLine() {
  if (::isatty(2)) std::cerr << "\n";
}

/// A budgeted Ipopt-only search for the worst-case disturbance on `sc` (theory §7).
ordered_json AdversaryJson(const Scenario& sc, double budget, int max_iter) {
  return RunBudgetedAdversary(sc, budget, max_iter).ToJson();
}

int Tune(const TuneArgs& args) {
  const auto t_start = std::chrono::steady_clock::now();
  const Scenario sc = LoadScenarioArgument(args.scenario, args.seed);
  if (sc.controller != ControllerKind::kFormation) {
    throw UsageError("tune needs a formation scenario; " + sc.display_path + " uses controller open_loop");
  }
  const bool tracking = args.objective == "tracking";
  EnsureWritableDirectory(args.out);
  std::cerr << "auvform tune: [1/6] fitting W* on a run of " << sc.display_path << "\n";
  bool failed = false;
  const lyapunov::MonitorResult before = MonitorRun(sc, &failed);
  // The minimum-norm fit W* of the run is the sampled check of A_NN. On the scenarios of
  // scenarios/ it is ill-conditioned (||W*||_F ~ 1e6..1e15, docs/theory.md §8.8), so as a
  // floor of W_M it rules out every configuration (the argument below says by how much);
  // by default the solve gets no floor and the check is reported on the tuned run instead.
  const double w_star = failed ? NAN : FittedWStar(before);
  if (args.w_star_floor && !std::isfinite(w_star)) {
    throw UsageError("--w-star-floor: the run of " + sc.display_path + " failed, so there is no fitted W*");
  }
  const double floor = args.w_star_floor ? w_star : 0.0;
  std::cerr << "auvform tune: [2/6] the certified solve over every parameter (Ipopt, exact derivatives)\n";
  tuning::TuneResult full;
  std::unique_ptr<tuning::OuterSearch> search;
  try {
    full = tuning::RunTune(sc, floor);
    search = std::make_unique<tuning::OuterSearch>(sc, floor);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  ordered_json out = {{"scenario", sc.name}, {"scenario_sha256", sc.hash}, {"objective", args.objective},
                      {"seed", sc.seed},
                      {"w_star_fitted_before", NumberOrNull(w_star)}, {"w_star_floor_in_solve", floor}};
  if (std::isfinite(w_star) && w_star > 0.0) {
    tuning::TuneConstants k = full.constants;
    k.w_star = w_star;
    out["w_star_floor_argument"] = tuning::SaturationArgumentAt(sc, k);
  }
  out["solve"] = ResultJson(full);
  if (!full.solved || !full.feasible) {
    out["tuned_yaml"] = nullptr;
    WriteFileAtomic(args.out + "/tune.json", out.dump(2) + "\n");
    std::printf("no configuration found: %s\nwrote %s/tune.json (no tuned.yaml)\n", full.infeasibility.c_str(),
                args.out.c_str());
    return kExitOk;
  }

  // [3/6] the envelope A0 and the objective: the outer search (docs/theory.md §8.9).
  std::cerr << "auvform tune: [3/6] simulating the solve's gains (A0) and the " << args.objective << " search\n";
  search->progress = SearchProgress("[3/6]");
  const std::vector<double> z_full = search->PointOf(full);
  const int start = search->Evaluate(z_full);
  out["solve_point"] = CandidateJson(*search, search->evaluated()[static_cast<std::size_t>(start)]);
  const double weight = tracking ? 0.0 : 1.0;
  int chosen = -1;
  ordered_json search_json = {{"outer_variables", search->names()}, {"weight", weight}};
  // The solve's point is the certified optimum: when its run stays in the envelope, the
  // certified objective has nothing left to search.
  if (!tracking && search->evaluated()[static_cast<std::size_t>(start)].counts()) {
    chosen = start;
    search_json["status"] = "the solve's point keeps A0: no search needed";
    search_json["evaluations"] = 1;
  } else {
    const tuning::SearchOutcome o =
        search->Minimise(weight, {z_full, search->ScenarioPoint()}, 8, sc.seed, args.evaluations);
    chosen = o.best;
    search_json["status"] = o.status;
    search_json["evaluations"] = o.evaluations + 1;
    search_json["seconds"] = o.seconds;
  }
  EndProgressLine();
  if (args.sweep > 0) {
    std::cerr << "auvform tune: sweep of " << args.sweep << " weightings\n";
    search->progress = SearchProgress("[sweep]");
    ordered_json optima = ordered_json::array();
    std::vector<double> from = z_full;
    for (int i = 0; i < args.sweep; ++i) {
      const double w = args.sweep == 1 ? 1.0 : 1.0 - static_cast<double>(i) / (args.sweep - 1);
      const tuning::SearchOutcome o =
          search->Minimise(w, {from}, i == 0 ? 8 : 0, sc.seed + static_cast<std::uint64_t>(i), args.evaluations / 2);
      ordered_json entry = {{"weight", w}, {"status", o.status}, {"evaluations", o.evaluations}, {"seconds", o.seconds}};
      if (o.best >= 0 && search->evaluated()[static_cast<std::size_t>(o.best)].counts()) {
        const auto& c = search->evaluated()[static_cast<std::size_t>(o.best)];
        entry["point"] = CandidateJson(*search, c);
        from = c.z;
      } else {
        entry["point"] = nullptr;
      }
      optima.push_back(entry);
    }
    EndProgressLine();
    ordered_json evaluated = ordered_json::array(), front = ordered_json::array();
    for (const auto& c : search->evaluated()) {
      if (c.counts()) evaluated.push_back({{"e_inf_m", c.certified_e_inf}, {"late_error_m", c.late_error}});
    }
    for (int i : tuning::ParetoFront(search->evaluated())) {
      front.push_back(CandidateJson(*search, search->evaluated()[static_cast<std::size_t>(i)]));
    }
    ordered_json marks = ordered_json::array();
    std::vector<std::string> files = args.marks;
    for (const auto& file : files) {
      std::cerr << "auvform tune: marking " << file << "\n";
      const Scenario m = LoadScenarioArgument(file, std::nullopt);
      marks.push_back({{"label", m.name}, {"file", file}, {"e_inf_m", NumberOrNull(tuning::CertifiedEInf(m))},
                       {"late_error_m", NumberOrNull(LateError(m))}});
    }
    out["sweep"] = {{"weights_from_certified_to_tracking", args.sweep},
                    {"evaluations", search->evaluated().size()},
                    {"optima", optima}, {"front", front}, {"evaluated", evaluated}, {"marks", marks}};
  }
  if (args.sweep > 0) {  // the sweep's evaluations are part of the search: the best of all for the objective
    for (int i = 0; i < static_cast<int>(search->evaluated().size()); ++i) {
      if (chosen < 0 || tuning::WeightedObjective(search->evaluated()[static_cast<std::size_t>(i)], weight) <
                            tuning::WeightedObjective(search->evaluated()[static_cast<std::size_t>(chosen)], weight)) {
        chosen = i;
      }
    }
    search_json["chosen_over"] = "every evaluation of the search and the sweep";
  }
  out["search"] = search_json;
  if (chosen < 0 || !search->evaluated()[static_cast<std::size_t>(chosen)].counts()) {
    out["tuned_yaml"] = nullptr;
    out["infeasibility"] =
        "every configuration the certified solve allows, of the " + std::to_string(search->evaluated().size()) +
        " evaluated, either has no certified solve or leaves the attitude envelope on the run (A0)";
    WriteFileAtomic(args.out + "/tune.json", out.dump(2) + "\n");
    std::printf("no configuration found: %s\nwrote %s/tune.json (no tuned.yaml)\n",
                out["infeasibility"].get<std::string>().c_str(), args.out.c_str());
    return kExitOk;
  }
  const tuning::Candidate& pick = search->evaluated()[static_cast<std::size_t>(chosen)];
  out["chosen"] = CandidateJson(*search, pick);
  const tuning::TuneResult r = search->ResultOf(pick);
  out["chosen_solve"] = ResultJson(r);
  // A_ρ's margin: what ρ_M leaves for the NN's approximation error ε_N once the certified
  // disturbance part d_F is covered (docs/theory.md §6.4).
  for (const auto& p : r.parameters) {
    if (p.name == "rho_max") out["chosen_solve"]["rho_margin_left_for_eps_N_N"] = p.new_value - r.constants.d_f;
  }
  const std::string text = tuning::TunedScenarioText(sc, r);
  const std::string yaml_path = args.out + "/tuned.yaml";
  const Scenario tuned = LoadScenarioText(text, yaml_path, args.seed);  // validated like any scenario
  WriteFileAtomic(yaml_path, text);
  out["tuned_yaml"] = yaml_path;

  std::cerr << "auvform tune: [4/6] verify on " << yaml_path << "\n";
  const auto inputs = verification::MakeVerificationInputs(tuned.fleet, tuned.formation, tuned.integrator.theta_max);
  verification::VerifyOptions options;
  options.budget_seconds = args.budget;
  const verification::VerifyResult result = verification::RunAllObligations(inputs, options);
  const verification::CertificateMeta meta{tuned.name, tuned.hash, AuvformVersion(), verification::UtcTimestamp(),
                                           tuned.text};
  WriteFileAtomic(args.out + "/certificate.json", verification::MakeCertificate(result, meta).dump(1) + "\n");
  ordered_json verdicts = ordered_json::array();
  double certified_e_inf = NAN;
  bool any_refuted_hypothesis = false, all_proved = true;
  for (const auto& o : result.obligations) {
    ordered_json hyps = ordered_json::array();
    for (const auto& h : o.hypotheses) {
      hyps.push_back({{"name", h.name}, {"status", verification::HypothesisStatusName(h.status)}});
      any_refuted_hypothesis = any_refuted_hypothesis || h.status == verification::HypothesisStatus::kRefuted;
    }
    all_proved = all_proved && o.verdict == Verdict::kProved;
    verdicts.push_back({{"id", o.id}, {"verdict", VerdictName(o.verdict)},
                        {"verdict_text", verification::VerdictText(o.verdict, o.hypotheses)}, {"hypotheses", hyps}});
    if (o.recipe == verification::recipe::kO4UltimateBound) {
      const verification::O4Claims c = verification::O4Claims::FromJson(o.claims);
      if (c.e_inf) {
        for (const auto& e : *c.e_inf) certified_e_inf = std::isnan(certified_e_inf) ? e.hi : std::max(certified_e_inf, e.hi);
      }
    }
  }
  out["verify"] = {{"obligations", verdicts}, {"all_proved", all_proved},
                   {"any_refuted_hypothesis", any_refuted_hypothesis},
                   {"certified_e_inf_m", NumberOrNull(certified_e_inf)}};

  std::cerr << "auvform tune: [5/6] simulate with the Lyapunov monitor on " << yaml_path << "\n";
  bool tuned_failed = false;
  std::string tuned_error;
  const lyapunov::MonitorResult after = MonitorRun(tuned, &tuned_failed, &tuned_error);
  double late = 0.0, rho_needed = 0.0;
  int saturation_events = 0;
  bool w_held = true, rho_held = true, late_reached = true, envelope_violated = false;
  double envelope_ratio = 0.0, envelope_t = NAN;
  for (const auto& v : after.vehicles) {
    if (v.envelope.violated && !envelope_violated) envelope_t = v.envelope.t_violation;
    envelope_violated = envelope_violated || v.envelope.violated;
    envelope_ratio = std::max(envelope_ratio, v.envelope.max_ratio);
    late = std::max(late, v.late_error_max);
    saturation_events += v.saturation.events.sum();
    w_held = w_held && v.assumptions.w_held;
    rho_held = rho_held && v.assumptions.rho_held;
    rho_needed = std::max(rho_needed, v.assumptions.rho_needed);
    late_reached = late_reached && v.late_window_reached;
  }
  out["simulate"] = {{"failed", tuned_failed},
                     {"error", tuned_failed ? ordered_json(tuned_error) : ordered_json(nullptr)},
                     {"late_error_max_m", late_reached && !tuned_failed ? ordered_json(late) : ordered_json(nullptr)},
                     {"saturation_events", saturation_events},
                     {"w_star_fitted", FittedWStar(after)},
                     {"w_star_within_W_M", w_held},
                     {"rho_needed_N", rho_needed},
                     {"rho_needed_within_rho_M", rho_held},
                     {"envelope_violated", envelope_violated},
                     {"envelope_first_violation_s", NumberOrNull(envelope_t)},
                     {"envelope_max_ratio", envelope_ratio}};
  // ‖e‖ ≤ √3 max_k |e_k|: the late error against the bound it would have under the hypotheses.
  if (std::isfinite(certified_e_inf) && !tuned_failed && late_reached) {
    const double bound = std::sqrt(3.0) * certified_e_inf;
    out["simulate"]["late_error_over_sqrt3_e_inf"] = late / bound;
    out["simulate"]["bound_contradicted_by_run"] = late > bound;
  }

  std::cerr << "auvform tune: [6/6] budgeted adversary on " << yaml_path << "\n";
  out["adversary"] = AdversaryJson(tuned, args.adversary_budget, args.adversary_iterations);
  const bool sampled_ok = !tuned_failed && w_held && rho_held;
  const bool e_ok = std::isfinite(certified_e_inf) && certified_e_inf <= 1.0;
  const bool late_ok = !tuned_failed && late_reached && late <= 0.3;
  out["goal"] = {{"statement", "every obligation PROVED or PROVED given ASSUMED hypotheses, none REFUTED, no failed "
                               "sampled assumption, certified e_inf <= 1 m, late error <= 0.3 m (docs/theory.md §8.9)"},
                 {"no_refuted_hypothesis", !any_refuted_hypothesis},
                 {"every_obligation_proved", all_proved},
                 {"sampled_assumptions_hold", sampled_ok},
                 {"certified_e_inf_le_1m", e_ok},
                 {"late_error_le_0_3m", late_ok},
                 {"met", !any_refuted_hypothesis && all_proved && sampled_ok && e_ok && late_ok}};
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  out["wall_seconds"] = wall;
  if (args.sweep > 0) {
    out["sweep"]["marks"].push_back({{"label", "tuned (" + args.objective + ")"}, {"file", yaml_path},
                                     {"e_inf_m", NumberOrNull(certified_e_inf)},
                                     {"late_error_m", NumberOrNull(tuned_failed ? NAN : late)}});
    try {
      report::RenderFigure(report::MakeParetoFigure(nlohmann::json::parse(out.dump())), args.out);
      out["sweep"]["figure"] = args.out + "/pareto.svg";
    } catch (const std::exception& e) {
      out["sweep"]["figure"] = nullptr;
      out["sweep"]["figure_error"] = e.what();
      std::fprintf(stderr, "auvform tune: the Pareto figure was not drawn: %s\n", e.what());
    }
  }
  WriteFileAtomic(args.out + "/tune.json", out.dump(2) + "\n");

  std::printf("%-12s %6s %14s %14s\n", "parameter", "axis", "old", "tuned");
  for (const auto& p : r.parameters) {
    std::printf("%-12s %6s %14.6g %14.6g%s\n", p.name.c_str(), p.axis >= 0 ? std::string(1, "xyz"[p.axis]).c_str() : "",
                p.old_value, p.new_value, p.frozen ? "  (frozen)" : "");
  }
  std::printf("objective %s: certified solve %s (e_inf %.6g m at the solve's point); %s\n", args.objective.c_str(),
              full.ipopt_status.c_str(), full.design_e_inf,
              search->evaluated()[static_cast<std::size_t>(start)].counts()
                  ? "its run keeps the attitude envelope"
                  : "its run leaves the attitude envelope (A0), so the outer search chose another point");
  std::printf("verify: %s, certified e_inf %s m\n",
              all_proved ? "every obligation PROVED (some given ASSUMED hypotheses)" : "not every obligation PROVED",
              std::isnan(certified_e_inf) ? "none" : std::to_string(certified_e_inf).c_str());
  if (tuned_failed) {
    std::printf("simulate: FAILED: %s\n", tuned_error.c_str());
  } else {
    std::printf("simulate: late error %.4g m, %d saturation events; sampled checks: W* %s W_M, "
                "rho_needed %s rho_M\n",
                late, saturation_events, w_held ? "within" : "ABOVE", rho_held ? "within" : "ABOVE");
    if (out["simulate"].value("bound_contradicted_by_run", false)) {
      std::printf("simulate: the late error is %.3g times sqrt(3) e_inf: the run does not obey the certified bound, "
                  "so a hypothesis it rests on fails on this run (the sampled checks above)\n",
                  out["simulate"]["late_error_over_sqrt3_e_inf"].get<double>());
    }
  }
  if (out["adversary"].value("run", false)) {
    const ordered_json& a = out["adversary"];
    std::printf("adversary (budgeted): J* = %.6g m^2 (nominal %.6g m^2), O6 %s; Ipopt %s after %d of %d iterations%s\n",
                a["J_star_m2"].get<double>(), a["nominal_J_m2"].get<double>(), a["O6"].get<std::string>().c_str(),
                a["ipopt_status"].get<std::string>().c_str(), a["iterations"].get<int>(), a["max_iter"].get<int>(),
                a["stopped_by_wall_time_cap"].get<bool>()
                    ? " (stopped by the wall-time cap: J* depends on the machine's load; raise --adversary-budget)"
                    : "");
  }
  std::printf("goal (e_inf <= 1 m, late <= 0.3 m, no refuted or failed assumption): %s; %.1f s\n",
              out["goal"]["met"].get<bool>() ? "MET" : "not met", wall);
  std::printf("wrote %s/tuned.yaml, %s/certificate.json, %s/tune.json%s\n", args.out.c_str(), args.out.c_str(),
              args.out.c_str(), args.sweep > 0 ? (", " + args.out + "/pareto.svg").c_str() : "");
  return kExitOk;
}

}  // namespace

void RegisterTune(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Find gains the proof covers (docs/theory.md §8.8-8.9): the smallest certified ultimate error "
      "e_inf, or the smallest simulated late error under the same certified constraints, with the run "
      "kept in the attitude envelope; re-verifies them and writes DIR/tuned.yaml, DIR/certificate.json "
      "and DIR/tune.json (with --sweep also DIR/pareto.svg)");
  auto args = std::make_shared<TuneArgs>();
  cmd->add_option("SCENARIO", args->scenario,
                  "Scenario file (YAML); default: the built-in scenarios/paper_default.yaml");
  cmd->add_option("--objective", args->objective,
                  "certified: minimise the certified e_inf [m]; tracking: minimise the simulated late error "
                  "[m] subject to the same certified constraints")
      ->capture_default_str()
      ->check(CLI::IsMember({"certified", "tracking"}));
  cmd->add_option("--sweep", args->sweep,
                  "Also trace the Pareto front of certified e_inf against late error over N weightings "
                  "(DIR/pareto.svg, the report's tuning section)")
      ->check(CLI::Range(0, 100));
  cmd->add_option("--mark", args->marks,
                  "Scenario files to mark on the Pareto figure with their certified e_inf and late error "
                  "(repeatable; with --sweep)");
  cmd->add_option("--evaluations", args->evaluations,
                  "Outer-search evaluations per minimisation (each: one certified solve and one simulation; "
                  "half of it per weighting of --sweep)")
      ->capture_default_str()
      ->check(CLI::Range(4, 100000));
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--budget", args->budget, "Wall-time budget of the verification of the tuned gains [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--adversary-budget", args->adversary_budget,
                  "Wall-time safety cap of the budgeted worst-case search on the tuned gains [s]; 0: skip it")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--adversary-iterations", args->adversary_iterations,
                  "Ipopt iterations of that search (its budget: the same J* on a busy or an idle machine)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--w-star-floor", args->w_star_floor,
               "Impose W_M >= (1 + w_star_margin) times the fitted ||W*||_F of the scenario's run (the sampled "
               "check of A_NN) as a constraint; off by default, since on the shipped scenarios no configuration "
               "then exists (docs/theory.md §8.8)");
  CLI::Option* seed = cmd->add_option("--seed", args->seed_value,
                                      "Override the scenario's top-level seed (integer >= 0)");
  cmd->callback([args, seed] {
    if (seed->count() > 0) args->seed = args->seed_value;
    const int code = Tune(*args);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
