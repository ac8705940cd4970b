// auvform verify [SCENARIO] [--out DIR] [--budget SECONDS]: the proof obligations O1–O4, O7
// of theory §6 in rigorous interval arithmetic; writes DIR/certificate.json.
#include <cmath>
#include <cstdio>
#include <memory>

#include "app/commands.hpp"
#include "common/atomic_file.hpp"
#include "common/interrupt.hpp"
#include "common/task_farm.hpp"
#include "run/certificate_run.hpp"
#include "verification/inputs.hpp"
#include "verification/results.hpp"

namespace auvform::cli {
namespace {

struct VerifyArgs {
  std::string scenario;
  std::string out{"out/verify"};
  double budget{60.0};
  int threads{2};
};

void PrintTable(const verification::VerifyResult& result) {
  std::printf("%-22s %-13s %14s  %-28s %8s  %s\n", "obligation", "verdict", "margin", "unit", "time[s]",
              "reason (why not PROVED: the hypotheses a PROVED derivation rests on that are not decided, or the obligation's own)");
  for (const auto& o : result.obligations) {
    // "PROVED given A_NN, A0": the verdict word, then what it assumes (docs/theory.md §6.9).
    std::printf("%-22s %-13s %14.6g  %-28.28s %8.3f  %s\n", o.id.c_str(), VerdictName(o.verdict), o.margin,
                o.margin_unit.c_str(), o.seconds, verification::VerdictReason(o).c_str());
  }
}

void PrintFigures(const verification::VerifyResult& result) {
  namespace recipe = verification::recipe;
  for (const auto& obligation : result.obligations) {
    const verification::StoredObligation o =
        verification::StoredObligationFrom(verification::ToJson(obligation, 0));
    if (o.IsO3()) {
      const verification::O3Details d = o.o3_details();
      std::printf("%-22s sup|tau_c| %s %.6g (certified: %s), attained %.6g, limit %.6g\n", o.id.c_str(),
                  d.sup_certified ? "<=" : "~", d.certified_sup, d.sup_certified ? "yes" : "no",
                  d.attained, d.tau_limit);
    } else if (o.recipe == recipe::kO4UltimateBound) {
      const verification::O4Claims c = o.o4_claims();
      std::printf("%-22s c in [%.6g, %.6g], min lambda*min kp in [%.6g, %.6g]", o.id.c_str(), c.c.lo,
                  c.c.hi, c.threshold.lo, c.threshold.hi);
      if (c.HasUltimateBounds()) {
        std::printf(", V_bar %.6g, alpha >= %.6g; ultimate: V_bar* %.6g, alpha* >= %.6g, r_inf <= %.6g m/s, "
                    "e_inf <= %.6g m (%.6g m from alpha(V_bar))",
                    c.v_bar.value_or(NAN), c.alpha ? c.alpha->lo : NAN, c.v_bar_star.value_or(NAN),
                    c.alpha_star ? c.alpha_star->lo : NAN, c.r_inf->hi, (*c.e_inf)[0].hi,
                    c.e_inf_at_v_bar ? (*c.e_inf_at_v_bar)[0].hi : NAN);
      }
      if (c.e_bound_window) {
        std::printf("; adversary window from t = %.6g s: max_i |e_i| <= %.6g m (e_bound_window)",
                    obligation.inputs.contains("window_start") && obligation.inputs.at("window_start").is_number()
                        ? obligation.inputs.at("window_start").get<double>()
                        : NAN,
                    c.e_bound_window->hi);
      }
      std::printf("\n");
    } else if (o.recipe == recipe::kO7Core) {
      const verification::O7Claims claims = o.o7_claims();
      for (const char* part : {"m2", "m1"}) {
        const verification::O7Level& c = claims.Of(part);
        std::printf("%-22s [%s] level %.6g (box %.6g), |e| <= %.6g m, certified: %s\n", o.id.c_str(), part,
                    c.level, c.level_box, c.error_bound, c.certified ? "yes" : "no");
      }
    }
  }
}

int Verify(const VerifyArgs& args) {
  // Under mpirun every rank reads the scenario; rank 0 hands the vehicle groups out and
  // writes the certificate, the others serve groups (common/task_farm.hpp).
  mpi::Session session;
  const Scenario sc = LoadScenarioArgument(args.scenario, std::nullopt);
  if (sc.controller != ControllerKind::kFormation) {
    throw UsageError("verify needs a formation scenario; " + sc.display_path + " uses controller open_loop");
  }
  if (const std::string why = verification::UncoveredBy(sc.fleet, sc.formation); !why.empty()) {
    throw UsageError("verify: " + why);
  }
  if (!session.worker()) EnsureWritableDirectory(args.out);
  const auto inputs = ScenarioVerificationInputs(sc);
  verification::VerifyOptions options;
  options.budget_seconds = args.budget;
  options.threads = args.threads;
  if (session.worker()) {
    session.ServeTasks(verification::VerifyTask(inputs, options));
    return kExitOk;
  }
  options.map = session.FarmMap();
  const verification::VerifyResult result = verification::RunAllObligations(inputs, options);
  const std::string path = args.out + "/certificate.json";
  // Ctrl-C ends every search like its budget: what was decided is kept, the rest is
  // INCONCLUSIVE ("not evaluated (interrupted)"), and MakeCertificate marks the file partial
  // (also when a group was not reached, which only an interruption leaves).
  const nlohmann::json certificate = ScenarioCertificate(sc, result);
  const bool interrupted = result.interrupted;
  WriteFileAtomic(path, certificate.dump(1) + "\n");
  PrintTable(result);
  PrintFigures(result);
  std::printf("wrote %s\n", path.c_str());
  std::fprintf(stderr, "auvform verify: %s, %zu obligations (%zu vehicle groups) in %.2f s on %d rank%s\n",
               sc.name.c_str(), result.obligations.size(), inputs.groups.size(), result.seconds, session.size(),
               session.size() == 1 ? "" : "s");
  if (interrupted) {
    std::string skipped;
    if (!result.groups_not_evaluated.empty()) {
      skipped = "; " + std::to_string(result.groups_not_evaluated.size()) +
                " vehicle groups not evaluated, listed in \"groups_not_evaluated\"";
    }
    std::fprintf(stderr, "auvform: interrupted by %s: partial certificate written to %s (\"partial\": true; "
                 "searches cut short are INCONCLUSIVE%s)\n", InterruptSignalName(), path.c_str(),
                 skipped.c_str());
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void RegisterVerify(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "verify", "Check the proof obligations O1-O4, O7, O8 (docs/theory.md §6) rigorously; writes DIR/certificate.json");
  auto args = std::make_shared<VerifyArgs>();
  cmd->add_option("SCENARIO", args->scenario,
                  "Scenario file (YAML); default: the built-in scenarios/paper_default.yaml");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--budget", args->budget, "Wall-time budget of the searches [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--threads", args->threads,
                  "Threads of each branch-and-bound search (per rank under mpirun; the certificate does not "
                  "depend on it)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->callback([args] {
    const int code = Verify(*args);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
