// auvform tune: gains the proof covers (docs/theory.md §8.8, README "auvform tune").
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "common/atomic_file.hpp"
#include "lyapunov/trajectory_monitor.hpp"
#include "scenario/run_scenario.hpp"
#include "scenario/version.hpp"
#include "tuning/tune.hpp"
#include "verification/certificate.hpp"
#include "verification/inputs.hpp"
#include "verification/results.hpp"
#include "verification/run.hpp"

namespace auvform::cli {
namespace {

struct TuneArgs {
  std::string scenario;
  std::string out{"out/tune"};
  std::optional<std::uint64_t> seed;
  std::uint64_t seed_value{0};
  double budget{60.0};
};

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

nlohmann::ordered_json ResultJson(const tuning::TuneResult& r) {
  nlohmann::ordered_json params = nlohmann::ordered_json::array();
  for (const auto& p : r.parameters) {
    params.push_back({{"name", p.name}, {"axis", p.axis >= 0 ? nlohmann::ordered_json("xyz"[p.axis] + std::string()) : nullptr},
                      {"old", p.old_value}, {"new", p.new_value}, {"frozen", p.frozen}, {"range", {p.lo, p.hi}}});
  }
  nlohmann::ordered_json slacks = nlohmann::ordered_json::object();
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
          {"infeasibility", r.infeasibility.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.infeasibility)}};
}

int Tune(const TuneArgs& args) {
  const Scenario sc = LoadScenarioArgument(args.scenario, args.seed);
  if (sc.controller != ControllerKind::kFormation) {
    throw UsageError("tune needs a formation scenario; " + sc.display_path + " uses controller open_loop");
  }
  EnsureWritableDirectory(args.out);
  std::cerr << "auvform tune: [1/4] fitting W* on a run of " << sc.display_path << "\n";
  bool failed = false;
  const lyapunov::MonitorResult before = MonitorRun(sc, &failed);
  // The minimum-norm fit W* of the run is the sampled check of A_NN. On the scenarios of
  // scenarios/ it is ill-conditioned (||W*||_F ~ 1e6..1e15, README "auvform tune"), so as a
  // floor of W_M it would rule out every configuration; the solve gets no floor and the
  // check is reported on the tuned run instead.
  const double w_star = failed ? NAN : FittedWStar(before);
  std::cerr << "auvform tune: [2/4] solving for the smallest certified e_inf (Ipopt, exact derivatives)\n";
  tuning::TuneResult r;
  try {
    r = tuning::RunTune(sc, 0.0);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  nlohmann::ordered_json out = {{"scenario", sc.name}, {"scenario_sha256", sc.hash},
                                {"objective", "certified"},
                                {"w_star_fitted_before", std::isnan(w_star) ? nlohmann::ordered_json(nullptr)
                                                                            : nlohmann::ordered_json(w_star)},
                                {"w_star_floor_in_solve", 0.0}};
  out["solve"] = ResultJson(r);
  if (!r.solved || !r.feasible) {
    out["tuned_yaml"] = nullptr;
    WriteFileAtomic(args.out + "/tune.json", out.dump(2) + "\n");
    std::printf("no configuration found: %s\nwrote %s/tune.json (no tuned.yaml)\n", r.infeasibility.c_str(),
                args.out.c_str());
    return kExitOk;
  }
  const std::string text = tuning::TunedScenarioText(sc, r);
  const std::string yaml_path = args.out + "/tuned.yaml";
  const Scenario tuned = LoadScenarioText(text, yaml_path, args.seed);  // validated like any scenario
  WriteFileAtomic(yaml_path, text);
  out["tuned_yaml"] = yaml_path;

  std::cerr << "auvform tune: [3/4] verify on " << yaml_path << "\n";
  const auto inputs = verification::MakeVerificationInputs(tuned.fleet, tuned.formation, tuned.integrator.theta_max);
  verification::VerifyOptions options;
  options.budget_seconds = args.budget;
  const verification::VerifyResult result = verification::RunAllObligations(inputs, options);
  const verification::CertificateMeta meta{tuned.name, tuned.hash, AuvformVersion(), verification::UtcTimestamp(),
                                           tuned.text};
  WriteFileAtomic(args.out + "/certificate.json", verification::MakeCertificate(result, meta).dump(1) + "\n");
  nlohmann::ordered_json verdicts = nlohmann::ordered_json::array();
  double certified_e_inf = NAN;
  for (const auto& o : result.obligations) {
    nlohmann::ordered_json hyps = nlohmann::ordered_json::array();
    for (const auto& h : o.hypotheses) hyps.push_back({{"name", h.name}, {"status", verification::HypothesisStatusName(h.status)}});
    verdicts.push_back({{"id", o.id}, {"verdict", VerdictName(o.verdict)},
                        {"verdict_text", verification::VerdictText(o.verdict, o.hypotheses)}, {"hypotheses", hyps}});
    if (o.recipe == verification::recipe::kO4UltimateBound) {
      const verification::O4Claims c = verification::O4Claims::FromJson(o.claims);
      if (c.e_inf) {
        for (const auto& e : *c.e_inf) certified_e_inf = std::isnan(certified_e_inf) ? e.hi : std::max(certified_e_inf, e.hi);
      }
    }
  }
  out["verify"] = {{"obligations", verdicts},
                   {"certified_e_inf_m", std::isnan(certified_e_inf) ? nlohmann::ordered_json(nullptr)
                                                                     : nlohmann::ordered_json(certified_e_inf)}};

  std::cerr << "auvform tune: [4/4] simulate with the Lyapunov monitor on " << yaml_path << "\n";
  bool tuned_failed = false;
  std::string tuned_error;
  const lyapunov::MonitorResult after = MonitorRun(tuned, &tuned_failed, &tuned_error);
  double late = 0.0;
  int saturation_events = 0;
  bool w_held = true, rho_held = true;
  for (const auto& v : after.vehicles) {
    late = std::max(late, v.late_error_max);
    saturation_events += v.saturation.events.sum();
    w_held = w_held && v.assumptions.w_held;
    rho_held = rho_held && v.assumptions.rho_held;
  }
  bool late_reached = true;
  for (const auto& v : after.vehicles) late_reached = late_reached && v.late_window_reached;
  out["simulate"] = {{"failed", tuned_failed},
                     {"error", tuned_failed ? nlohmann::ordered_json(tuned_error) : nlohmann::ordered_json(nullptr)},
                     {"late_error_max_m", late_reached ? nlohmann::ordered_json(late) : nlohmann::ordered_json(nullptr)},
                     {"saturation_events", saturation_events},
                     {"w_star_fitted", FittedWStar(after)},
                     {"w_star_within_W_M", w_held},
                     {"rho_needed_within_rho_M", rho_held}};
  out["adversary"] = {{"run", false}, {"why", "tune does not run the adversary yet; run `auvform adversary " +
                                                   yaml_path + "`"}};
  WriteFileAtomic(args.out + "/tune.json", out.dump(2) + "\n");

  std::printf("%-12s %6s %14s %14s\n", "parameter", "axis", "old", "tuned");
  for (const auto& p : r.parameters) {
    std::printf("%-12s %6s %14.6g %14.6g%s\n", p.name.c_str(), p.axis >= 0 ? std::string(1, "xyz"[p.axis]).c_str() : "",
                p.old_value, p.new_value, p.frozen ? "  (frozen)" : "");
  }
  std::printf("Ipopt: %s after %d iterations; design e_inf %.6g m\n", r.ipopt_status.c_str(), r.iterations,
              r.design_e_inf);
  std::printf("verify: certified e_inf %s m\n",
              std::isnan(certified_e_inf) ? "none" : std::to_string(certified_e_inf).c_str());
  if (tuned_failed) {
    std::printf("simulate: FAILED: %s\n", tuned_error.c_str());
  } else {
    std::printf("simulate: late error %.4g m, %d saturation events; sampled checks: W* %s W_M, "
                "rho_needed %s rho_M\n",
                late, saturation_events, w_held ? "within" : "ABOVE", rho_held ? "within" : "ABOVE");
  }
  std::printf("wrote %s/tuned.yaml, %s/certificate.json, %s/tune.json\n", args.out.c_str(), args.out.c_str(),
              args.out.c_str());
  return kExitOk;
}

}  // namespace

void RegisterTune(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Find the gains with the smallest certified ultimate error e_inf (docs/theory.md §8.8) and "
      "re-verify them; writes DIR/tuned.yaml, DIR/certificate.json and DIR/tune.json");
  auto args = std::make_shared<TuneArgs>();
  cmd->add_option("SCENARIO", args->scenario,
                  "Scenario file (YAML); default: the built-in scenarios/paper_default.yaml");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--budget", args->budget, "Wall-time budget of the verification of the tuned gains [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI::Option* seed = cmd->add_option("--seed", args->seed_value,
                                      "Override the scenario's top-level seed (integer >= 0)");
  cmd->callback([args, seed] {
    if (seed->count() > 0) args->seed = args->seed_value;
    const int code = Tune(*args);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
