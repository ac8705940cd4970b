// auvform tune: gains the proof covers (docs/theory.md §8.8–8.9, README "auvform tune"). The
// pipeline is tuning/tune_pipeline.hpp; here are its options, its summary and its exit code.
#include <cmath>
#include <cstdio>
#include <memory>

#include "app/commands.hpp"
#include "common/verdict.hpp"
#include "reports/figure.hpp"
#include "reports/figures_tune.hpp"
#include "tuning/tune_pipeline.hpp"
#include "verification/inputs.hpp"

namespace auvform::cli {
namespace {

struct TuneArgs {
  std::string scenario;
  std::string out{"out/tune"};
  std::string objective{"certified"};
  int sweep{0};
  int evaluations{60};
  int inner_starts{0};  ///< 0: the scenario's tune: starts (default 3)
  std::vector<std::string> marks;
  std::optional<std::uint64_t> seed;
  std::uint64_t seed_value{0};
  double budget{60.0};
  double adversary_budget{20.0};
  int adversary_iterations{10};
  bool w_star_floor{false};
};

tuning::TuneRequest RequestOf(const TuneArgs& args) {
  tuning::TuneRequest rq;
  rq.scenario = LoadScenarioArgument(args.scenario, args.seed);
  if (const std::string why = tuning::TuneUncoveredBy(rq.scenario); !why.empty()) {
    throw UsageError("tune: " + why);  // before any stage: every candidate is certified
  }
  rq.seed = args.seed;
  rq.out_dir = args.out;
  rq.objective = args.objective;
  rq.sweep = args.sweep;
  rq.evaluations = args.evaluations;
  if (args.inner_starts > 0) rq.scenario.tune.starts = args.inner_starts;
  rq.marks = args.marks;
  rq.verify_budget = args.budget;
  rq.adversary_budget = args.adversary_budget;
  rq.adversary_iterations = args.adversary_iterations;
  rq.w_star_floor = args.w_star_floor;
  rq.draw_pareto = report::ParetoDrawer(args.out);
  return rq;
}

/// "every obligation PROVED", or which are not, each with its verdict word.
std::string VerifyWords(const tuning::VerifyReport& v) {
  if (v.all_proved) return "every obligation PROVED";
  std::string out;
  for (const tuning::VerdictReport& o : v.obligations) {
    if (o.verdict != VerdictName(Verdict::kProved)) out += (out.empty() ? "" : ", ") + o.id + " " + o.verdict;
  }
  return "not every obligation PROVED (" + out + ")";
}

/// One indented line per INCONCLUSIVE obligation: its reason, as `auvform verify` prints it.
void PrintInconclusiveReasons(const tuning::VerifyReport& v) {
  for (const tuning::VerdictReport& o : v.obligations) {
    if (o.verdict == VerdictName(Verdict::kInconclusive)) std::printf("  %s INCONCLUSIVE: %s\n", o.id.c_str(), o.reason.c_str());
  }
}

/// The tuned parameters, the solve, the verdicts, the run, the adversary and the goal.
void PrintTuned(const TuneArgs& args, const tuning::TuneReport& report) {
  const tuning::TunedStage& t = *report.tuned;
  std::printf("%-12s %6s %14s %14s\n", "parameter", "axis", "old", "tuned");
  for (const auto& p : t.chosen_solve.parameters) {
    std::printf("%-12s %6s %14.6g %14.6g%s\n", p.name.c_str(), p.axis >= 0 ? std::string(1, "xyz"[p.axis]).c_str() : "",
                p.old_value, p.new_value, p.frozen ? "  (frozen)" : "");
  }
  std::printf("objective %s: certified solve %s (e_inf %.6g m at the solve's point, best of %d starts per branch: %s); %s\n",
              args.objective.c_str(), report.solve.ipopt_status.c_str(), report.solve.design_e_inf_m,
              report.solve.inner_starts, report.solve.inner_winning_start.c_str(),
              report.searched->solve_point.counts()
                  ? "its run keeps the attitude envelope"
                  : "its run leaves the attitude envelope (A0), so the outer search chose another point");
  const double e_inf = t.verify.certified_e_inf_m;
  const double conditional = t.verify.conditional_e_inf_m;
  std::printf("verify: %s, certified e_inf %s%s\n", VerifyWords(t.verify).c_str(),
              std::isnan(e_inf) ? "none" : (std::to_string(e_inf) + " m").c_str(),
              std::isnan(conditional)
                  ? ""
                  : (" (O4 is INCONCLUSIVE: its derivation gives e_inf " + std::to_string(conditional) +
                     " m only if the hypotheses it rests on are true, and one is REFUTED or undecided: see below)")
                        .c_str());
  PrintInconclusiveReasons(t.verify);
  const tuning::SimulateReport& s = t.simulate;
  if (s.failed) {
    std::printf("simulate: FAILED: %s\n", s.error.value_or("").c_str());
  } else {
    auto sampled = [](bool held) {
      return VerdictDisplay(held ? Verdict::kNotRefuted : Verdict::kRefuted, Evidence::kSampled);
    };
    std::printf("simulate: late error %.4g m, %d saturation events; A_NN %s (W* %s W_M), A_rho %s (rho_needed %s "
                "rho_M)\n",
                s.late_error_max_m, s.saturation_events, sampled(s.w_star_within_W_M).c_str(),
                s.w_star_within_W_M ? "within" : "above", sampled(s.rho_needed_within_rho_M).c_str(),
                s.rho_needed_within_rho_M ? "within" : "above");
    if (s.bound && s.bound->bound_contradicted_by_run) {
      std::printf("simulate: the late error is %.3g times sqrt(3) e_inf: the run contradicts the %s bound, "
                  "so a hypothesis it rests on fails on this run (the sampled checks above)\n",
                  s.bound->late_error_over_sqrt3_e_inf, std::isnan(e_inf) ? "conditional" : "certified");
    }
  }
  const tuning::AdversaryReport& a = t.adversary;
  if (a.run) {
    const std::string o6 = VerdictDisplay(ParseVerdict(a.O6), Evidence::kSampled) +
                           (a.O6 == VerdictName(Verdict::kInconclusive) ? " (" + a.O6_reason + ")" : "");
    std::printf("adversary (budgeted): J* = %.6g m^2 (nominal %.6g m^2), O6 %s; Ipopt %s after %d of %d iterations%s\n",
                a.J_star_m2, a.nominal_J_m2, o6.c_str(),
                a.ipopt_status.c_str(), a.iterations, a.max_iter,
                a.stopped_by_wall_time_cap
                    ? " (stopped by the wall-time cap: J* depends on the machine's load; raise --adversary-time-limit)"
                    : "");
  }
  const tuning::TuneGoal& goal = tuning::kTuneGoal;
  std::printf("goal (e_inf <= %s m, late <= %s m, no refuted or failed assumption): %s; %.1f s\n",
              tuning::GoalNumber(goal.e_inf_max_m).c_str(), tuning::GoalNumber(goal.late_error_max_m).c_str(),
              t.goal.met ? "MET" : "not met", t.wall_seconds);
  std::printf("wrote %s/tuned.yaml, %s/certificate.json, %s/tune.json%s\n", args.out.c_str(), args.out.c_str(),
              args.out.c_str(), args.sweep > 0 ? (", " + args.out + "/pareto.svg").c_str() : "");
}

int Tune(const TuneArgs& args) {
  tuning::TuneReport report;
  try {
    report = tuning::RunTunePipeline(RequestOf(args));
  } catch (const tuning::TuneInputError& e) {
    throw UsageError(e.what());
  }
  if (!report.tuned) {
    const std::string& why = report.searched ? report.searched->infeasibility : report.solve.infeasibility;
    std::printf("no configuration found: %s\nwrote %s/tune.json (no tuned.yaml)\n", why.c_str(), args.out.c_str());
    return kExitOk;
  }
  PrintTuned(args, report);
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
  cmd->add_option("--inner-starts", args->inner_starts,
                  "Starting points of each certified solve (Ipopt): the scenario's values, the previous solve's "
                  "point, then a fixed spread over the ranges; the best feasible end wins (default: the "
                  "scenario's tune: starts, 3)")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--budget", args->budget, "Wall-time budget of the verification of the tuned gains [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--adversary-time-limit", args->adversary_budget,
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
    RefuseSeveralRanks("tune");
    if (seed->count() > 0) args->seed = args->seed_value;
    const int code = Tune(*args);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
