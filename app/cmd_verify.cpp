// auvform verify [SCENARIO] [--out DIR] [--budget SECONDS]: the proof obligations O1–O4, O7
// of theory §6 in rigorous interval arithmetic; writes DIR/certificate.json.
#include <cstdio>
#include <memory>

#include "app/commands.hpp"
#include "scenario/version.hpp"
#include "common/atomic_file.hpp"
#include "common/interrupt.hpp"
#include "verification/certificate.hpp"

namespace auvform::cli {
namespace {

struct VerifyArgs {
  std::string scenario;
  std::string out{"out/verify"};
  double budget{60.0};
};

void PrintTable(const verification::VerifyResult& result) {
  std::printf("%-22s %-13s %14s  %-28s %8s\n", "obligation", "verdict", "margin", "unit", "time[s]");
  for (const auto& o : result.obligations) {
    std::printf("%-22s %-13s %14.6g  %-28.28s %8.3f\n", o.id.c_str(), VerdictName(o.verdict), o.margin,
                o.margin_unit.c_str(), o.seconds);
  }
}

void PrintFigures(const verification::VerifyResult& result) {
  for (const auto& o : result.obligations) {
    if (o.recipe == "O3.box" || o.recipe == "O3.joint") {
      std::printf("%-22s sup|tau_c| %s %.6g (certified: %s), attained %.6g, limit %.6g\n", o.id.c_str(),
                  o.details.value("sup_certified", false) ? "<=" : "~", o.details.at("certified_sup").get<double>(),
                  o.details.value("sup_certified", false) ? "yes" : "no", o.details.at("attained").get<double>(),
                  o.details.at("tau_limit").get<double>());
    } else if (o.recipe == "O4.ultimate_bound") {
      const auto& c = o.claims;
      std::printf("%-22s c in [%.6g, %.6g], min lambda*min kp in [%.6g, %.6g]", o.id.c_str(),
                  c.at("c")[0].get<double>(), c.at("c")[1].get<double>(), c.at("threshold")[0].get<double>(),
                  c.at("threshold")[1].get<double>());
      if (c.contains("r_inf")) {
        std::printf(", V_bar %.6g, alpha >= %.6g, r_inf <= %.6g, e_inf <= %.6g", c.at("v_bar").get<double>(),
                    c.at("alpha")[0].get<double>(), c.at("r_inf")[1].get<double>(),
                    c.at("e_inf")[0][1].get<double>());
      }
      std::printf("\n");
    } else if (o.recipe == "O7.core") {
      for (const char* part : {"m2", "m1"}) {
        const auto& c = o.claims.at(part);
        std::printf("%-22s [%s] level %.6g (box %.6g), |e| <= %.6g m, certified: %s\n", o.id.c_str(), part,
                    c.at("level").get<double>(), c.at("level_box").get<double>(),
                    c.at("error_bound").get<double>(), c.at("certified").get<bool>() ? "yes" : "no");
      }
    }
  }
}

int Verify(const VerifyArgs& args) {
  const Scenario sc = LoadScenarioArgument(args.scenario, std::nullopt);
  if (sc.controller != ControllerKind::kFormation) {
    throw UsageError("verify needs a formation scenario; " + sc.display_path + " uses controller open_loop");
  }
  EnsureWritableDirectory(args.out);
  const auto inputs = verification::MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  verification::VerifyOptions options;
  options.budget_seconds = args.budget;
  const verification::VerifyResult result = verification::RunAllObligations(inputs, options);
  verification::CertificateMeta meta{sc.name, sc.hash, AuvformVersion(), verification::UtcTimestamp()};
  const std::string path = args.out + "/certificate.json";
  nlohmann::json certificate = verification::MakeCertificate(result, meta);
  // Ctrl-C ends every search like its budget: what was decided is kept, the rest is
  // INCONCLUSIVE ("not evaluated (interrupted)") and the file says so (issue 8).
  const bool interrupted = InterruptRequested();
  certificate["partial"] = interrupted;
  certificate["interrupted"] = interrupted;
  WriteFileAtomic(path, certificate.dump(1) + "\n");
  PrintTable(result);
  PrintFigures(result);
  std::printf("wrote %s\n", path.c_str());
  std::fprintf(stderr, "auvform verify: %s, %zu obligations in %.2f s\n", sc.name.c_str(),
               result.obligations.size(), result.seconds);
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
      "verify", "Check the proof obligations O1-O4, O7 (docs/theory.md §6) rigorously; writes DIR/certificate.json");
  auto args = std::make_shared<VerifyArgs>();
  cmd->add_option("SCENARIO", args->scenario,
                  "Scenario file (YAML); default: the built-in scenarios/paper_default.yaml");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--budget", args->budget, "Wall-time budget of the searches [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([args] {
    const int code = Verify(*args);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
