// auvform report [SCENARIO] [--out DIR] [--quick]: the stability report of issue 7 — runs
// the simulation, the ablation, the Lyapunov checks (O5), the interval verification
// (O1-O4, O7) and a budgeted adversarial search (O6) in-process, then writes DIR/index.html,
// summary.md, certificate.json, the CSV traces and one SVG per figure (reports/).
#include <cstdio>
#include <memory>

#include "app/commands.hpp"
#include "common/interrupt.hpp"
#include "reports/report_stages.hpp"
#include "reports/report_writer.hpp"
#include "reports/staging_dir.hpp"

namespace auvform::cli {
namespace {

struct ReportArgs {
  std::string scenario;
  std::string out{"out/report"};
  bool quick{false};
};

int Report(const ReportArgs& args) {
  const Scenario sc = LoadScenarioArgument(args.scenario, std::nullopt);
  if (sc.controller != ControllerKind::kFormation) {
    throw UsageError("report needs a formation scenario; " + sc.display_path + " uses controller open_loop");
  }
  { report::StagingDirectory probe(args.out); }  // an unwritable target fails now, not after the run
  const report::ReportOptions options = report::MakeReportOptions(args.scenario, args.out, args.quick);
  const report::ReportData data = report::RunReportStages(sc, options);
  const report::WrittenReport written = report::WriteReport(data);
  std::fputs(written.terminal_summary.c_str(), stdout);
  std::fflush(stdout);
  if (data.interrupted || InterruptRequested()) {
    std::fprintf(stderr, "auvform: interrupted: partial report written to %s (report.json \"partial\": true; "
                 "no figures)\n", written.directory.c_str());
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void RegisterReport(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Stability report: simulation, ablation, Lyapunov checks, verification and adversarial search; "
      "writes DIR/index.html, summary.md, certificate.json, CSV traces and SVG figures");
  auto args = std::make_shared<ReportArgs>();
  cmd->add_option("SCENARIO", args->scenario,
                  "Scenario file (YAML); default: the built-in scenarios/paper_default.yaml");
  cmd->add_option("--out", args->out, "Report directory (replaced as a whole when the report is complete)")
      ->capture_default_str();
  cmd->add_flag("--quick", args->quick, "Shorter horizon (at most 100 s) and search budgets, for a fast look");
  cmd->callback([args] {
    const int code = Report(*args);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
