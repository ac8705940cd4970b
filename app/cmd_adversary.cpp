// auvform adversary [SCENARIO] [--out DIR] [--starts N] [--max-iter N] [--time-limit SECONDS]
//                   [--objective mean|terminal|peak|late] [--optimizer ipopt|random|neldermead|crs2|esch|isres|LIST|all]
// The worst-case disturbance search of theory §7 and obligation O6.
#include <unistd.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <iostream>

#include "app/commands.hpp"
#include "scenario/scenario_adversary.hpp"
#include "common/verdict.hpp"
#include "common/atomic_file.hpp"
#include "common/interrupt.hpp"
#include "adversary/report.hpp"
#include "run/adversary_run.hpp"

namespace auvform::cli {
namespace {

using namespace auvform::adversary;

struct AdversaryArgs {
  std::string scenario;
  std::string out{"out/adversary"};
  std::optional<int> starts;
  std::optional<int> max_iter;
  std::optional<double> time_limit;
  std::optional<std::uint64_t> seed;
  std::string objective;
  std::string optimizer{"all"};
  bool no_gradient_check{false};
};

std::vector<Optimizer> ParseOptimizers(const std::string& text) {
  if (text == "all") return SearchSettings{}.optimizers;
  std::vector<Optimizer> out;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t end = std::min(text.find(',', at), text.size());
    const std::string name = text.substr(at, end - at);
    bool known = false;
    for (Optimizer o : {Optimizer::kIpopt, Optimizer::kRandom, Optimizer::kNelderMead, Optimizer::kCrs2,
                        Optimizer::kEsch, Optimizer::kIsres}) {
      if (name == OptimizerName(o)) {
        if (std::find(out.begin(), out.end(), o) == out.end()) out.push_back(o);
        known = true;
      }
    }
    if (!known) {
      throw UsageError("--optimizer: '" + name + "' — expected ipopt, random, neldermead, crs2, esch, isres, a "
                       "comma-separated list of them, or all");
    }
    at = end + 1;
  }
  return out;
}

void PrintSummary(const AdversaryProblem& problem, const SearchReport& r, const WitnessRun& w, const O6Result& o6) {
  std::printf("%s", FormatComparisonTable(r).c_str());
  std::printf("%s", FormatStartNotes(problem, r, w.J).c_str());
  for (const MethodResult& m : r.methods) {  // a baseline its budget could not start
    if (m.ran && m.status.rfind("NOT_RUN", 0) == 0) {
      std::printf("%s: %s\n", OptimizerName(m.optimizer), m.status.c_str());
    }
  }
  for (const IpoptStart& start : r.starts) {  // a start Ipopt ended without success
    if (optim::IsSuccess(start.result.status)) continue;
    std::printf("ipopt start %d/%zu: %s after %d iterations, dual infeasibility %.2g (tol %.0e; its best point, "
                "J = %.6g m^2, is kept)\n",
                start.index + 1, r.starts.size(), start.result.status_name.c_str(), start.result.iterations,
                start.result.dual_infeasibility, kIpoptTol, start.best_J);
  }
  char check[160] = "(not run)";
  if (r.check.ran) {
    const int n = static_cast<int>(r.check.compared_components.size());
    const int switched = static_cast<int>(r.check.switch_components.size());
    if (switched == n) {
      std::snprintf(check, sizeof check, "not comparable: all %d components have a switch within +-h "
                    "(%.3g there)", n, r.check.max_rel_error_at_switches);
    } else if (switched > 0) {
      std::snprintf(check, sizeof check, "%.3g (%d of %d components set apart: a switch within +-h, "
                    "%.3g there)", r.check.max_rel_error, switched, n, r.check.max_rel_error_at_switches);
    } else {
      std::snprintf(check, sizeof check, "%.3g", r.check.max_rel_error);
    }
  }
  char method[160];
  if (r.gradient_method == GradientMethod::kAdjoint) {
    std::snprintf(method, sizeof method, "hand-derived adjoint, %ld stretch(es) of %ld steps",
                  r.adjoint.blocks, r.adjoint.steps_per_block);
  } else if (r.gradient_method == GradientMethod::kReverse) {
    std::snprintf(method, sizeof method, "reverse mode, %ld tape(s) of %ld steps", r.reverse.blocks,
                  r.reverse.steps_per_block);
  } else {
    std::snprintf(method, sizeof method, "forward mode, %d AutoDiff pass(es) of 8 directions",
                  r.autodiff_passes);
  }
  char versus[64] = "";
  if (r.check.ran && std::isfinite(r.check.reverse_vs_forward)) {
    std::snprintf(versus, sizeof versus, ", reverse vs forward %.3g", r.check.reverse_vs_forward);
  }
  std::printf("gradient: %s, %.1f simulations per gradient (measured), check max rel error %s%s; "
              "peak memory %.0f MB\n", method, r.gradient_cost, check, versus, r.peak_memory_mb);
  std::printf("worst case: J* = %.10g m^2 by %s; witness run %s\n", w.J,
              OptimizerName(r.best_method), w.saturated ? "saturated (H_sat void)" : "unsaturated");
  std::printf("O6 %s: %s\n", VerdictDisplay(o6.verdict, Evidence::kSampled).c_str(), o6.reason.c_str());
}

/// Ctrl-C stopped the search: the partial outputs (run/adversary_run.hpp) and the message.
int WriteInterrupted(const AdversaryArgs& args, const Scenario& sc, const AdversaryProblem& problem,
                     const SearchSettings& settings, const SearchReport& report) {
  WriteInterruptedAdversary(args.out, sc, problem, settings, report);
  std::fprintf(stderr, "auvform: interrupted by %s after %.1f s: partial %s/adversary.json written "
               "(\"partial\": true)%s\n", InterruptSignalName(), report.wall_time, args.out.c_str(),
               std::isfinite(report.best_J) ? ", with the best disturbance so far in worst_disturbance.csv" : "");
  return kExitInterrupted;
}

int Adversary(const AdversaryArgs& args) {
  const Scenario sc = LoadScenarioArgument(args.scenario, std::nullopt);
  AdversaryConfig config = AdversaryConfigOf(sc);
  if (const std::string note = AdversaryDefaultsNote(sc); !note.empty()) {
    std::fprintf(stderr, "auvform adversary: %s\n", note.c_str());
  }
  if (args.starts) config.starts = *args.starts;
  if (args.max_iter) config.max_iter = *args.max_iter;
  if (args.time_limit) config.budget = *args.time_limit;
  if (args.seed) config.seed = *args.seed;
  if (!args.objective.empty()) config.objective = *ParseObjective(args.objective);
  SearchSettings settings =
      AdversarySettings(config, ParseOptimizers(args.optimizer), !args.no_gradient_check, args.out);
  EnsureWritableDirectory(args.out);
  const AdversaryProblem problem(sc.fleet, sc.formation, sc.integrator, config);
  AdversaryProgressPrinter printer(::isatty(2));
  settings.progress = [&printer](const Progress& p) { printer(p); };
  const SearchReport report = RunSearch(problem, settings);
  printer.Finish();
  if (report.interrupted) return WriteInterrupted(args, sc, problem, settings, report);
  const AdversaryOutcome outcome = FinishAdversary(args.out, sc, problem, settings, report);
  const WitnessRun& witness = outcome.witness;
  const O6Result& o6 = outcome.o6;
  PrintSummary(problem, report, witness, o6);
  const WindowBoundMeeting& wb = outcome.window;
  if (wb.has_bound) {
    std::printf("window bound: max_i |e_i| over [%g, %g] s: found %.4g m, O4's e_bound_window %.4g m (bound/found %.3g, "
                "O4's derivation %s; verify decides its hypotheses)%s\n",
                wb.window_start, wb.horizon, wb.found, wb.bound, wb.found > 0.0 ? wb.bound / wb.found : NAN,
                wb.derivation_proved ? "PROVED" : "INCONCLUSIVE", wb.found > wb.bound ? " — BEYOND THE BOUND" : "");
  } else {
    std::printf("window bound: max_i |e_i| over [%g, %g] s: found %.4g m; no O4 window bound (%s)\n", wb.window_start,
                wb.horizon, wb.found, wb.reason.c_str());
  }
  std::printf("wrote %s/adversary.json, %s/worst_disturbance.csv (+ .json sidecar)%s\n",
              args.out.c_str(), args.out.c_str(),
              report.ipopt_log.empty() ? "" : (", " + args.out + "/ipopt.log").c_str());
  std::fprintf(stderr, "auvform adversary: %s, %d variables, %ld simulations + %ld gradients "
               "in %.1f s wall\n", sc.name.c_str(), problem.size(), report.total_evaluations,
               report.total_gradients, report.wall_time);
  return kExitOk;
}

}  // namespace

void RegisterAdversary(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "adversary",
      "Worst-case disturbance search (docs/theory.md §7, O6): Ipopt with exact gradients vs random "
      "search, Nelder-Mead, CRS2 and ESCH at equal budget; writes DIR/adversary.json and "
      "DIR/worst_disturbance.csv");
  auto args = std::make_shared<AdversaryArgs>();
  cmd->add_option("SCENARIO", args->scenario,
                  "Scenario file (YAML) with an adversary section; default: the built-in "
                  "scenarios/paper_default.yaml");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--starts", args->starts, "Ipopt multi-start count (overrides adversary.starts)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--max-iter", args->max_iter,
                  "Ipopt iterations per start, the search's budget (overrides adversary.max_iter); each "
                  "baseline then gets Ipopt's simulations")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--time-limit", args->time_limit,
                  "Wall-time safety cap of all Ipopt starts in s (overrides adversary.budget); a start it "
                  "stops ends Wall_Time_Exceeded")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "Search seed (overrides adversary.seed)");
  cmd->add_option("--objective", args->objective, "J of docs/theory.md §7 (overrides adversary.objective)")
      ->check(CLI::IsMember({"mean", "terminal", "peak", "late"}));
  cmd->add_option("--optimizer", args->optimizer,
                  "Which searches to run: ipopt, random, neldermead, crs2, esch, isres, a comma-separated "
                  "list (ipopt,esch) or all (ipopt, random, neldermead, crs2, esch)")
      ->capture_default_str();
  cmd->add_flag("--no-gradient-check", args->no_gradient_check,
                "Skip the gradient check against central differences (2n simulations, or 32 above 64 "
                "variables) and, in adjoint or reverse mode, against forward AutoDiff");
  cmd->callback([args] {
    RefuseSeveralRanks("adversary");
    const int code = Adversary(*args);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
