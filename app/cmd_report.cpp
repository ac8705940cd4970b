// auvform report [SCENARIO] [--out DIR] [--quick]: the stability report — runs
// the simulation, the ablation, the Lyapunov checks (O5), the interval verification
// (O1-O4, O7, O8) and a budgeted adversarial search (O6) in-process, then writes DIR/index.html,
// summary.md, certificate.json, the CSV traces and one SVG per figure (reports/).
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "app/commands.hpp"
#include "run/certificate_run.hpp"
#include "common/interrupt.hpp"
#include "common/task_farm.hpp"
#include "reports/report_stages.hpp"
#include "reports/report_writer.hpp"
#include "reports/staging_dir.hpp"
#include "tuning/tune_report.hpp"
#include "verification/inputs.hpp"
#include "verification/run.hpp"

namespace auvform::cli {
namespace {

struct ReportArgs {
  std::string scenario;
  std::string out{"out/report"};
  bool quick{false};
  std::string tune_dir;
  std::string campaign_dir;
};

/// DIR/FILE of an earlier run given with `flag` (--tune, --campaign): a JSON object holding
/// `key`, or a UsageError naming the file and how `command` writes it (`command args DIR`).
nlohmann::json ReadRunJson(const std::string& flag, const std::string& dir, const std::string& file,
                           const std::string& key, const std::string& command, const std::string& args) {
  const std::string path = dir + "/" + file;
  std::ifstream in(path);
  if (!in) throw UsageError(flag + ": cannot read " + path + " (write it with `" + command + " " + args + " " + dir + "`)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw UsageError(path + ": not valid JSON: " + e.what());
  }
  if (!j.is_object() || !j.contains(key)) {
    throw UsageError(path + ": not a " + file + " of `" + command + "` (no \"" + key + "\")");
  }
  return j;
}

int Report(const ReportArgs& args) {
  // Under mpirun rank 0 writes the report; the other ranks serve the vehicle groups of its
  // verification stage (common/task_farm.hpp) and write nothing.
  mpi::Session session;
  const Scenario sc = LoadScenarioArgument(args.scenario, std::nullopt);
  if (sc.controller != ControllerKind::kFormation) {
    throw UsageError("report needs a formation scenario; " + sc.display_path + " uses controller open_loop");
  }
  if (session.worker()) {
    const auto inputs = ScenarioVerificationInputs(sc);
    verification::VerifyOptions verify;
    verify.budget_seconds = report::MakeReportOptions(args.scenario, args.out, args.quick).verify_budget;
    session.ServeTasks(verification::VerifyTask(inputs, verify));
    return kExitOk;
  }
  { report::StagingDirectory probe(args.out); }  // an unwritable target fails now, not after the run
  report::ReportOptions options = report::MakeReportOptions(args.scenario, args.out, args.quick);
  options.verify_map = session.FarmMap();
  if (!args.tune_dir.empty()) {
    const nlohmann::json tune =
        ReadRunJson("--tune", args.tune_dir, "tune.json", "objective", "auvform tune", "--sweep N --out");
    try {
      options.tune = tuning::TuneReport::FromJson(tune);
    } catch (const std::invalid_argument& e) {
      throw UsageError(args.tune_dir + "/" + e.what());  // "DIR/tune.json: missing key ..."
    }
    options.tune_dir = args.tune_dir;
  }
  if (!args.campaign_dir.empty()) {
    const nlohmann::json campaign_json =
        ReadRunJson("--campaign", args.campaign_dir, "campaign.json", "campaign_sha256", "auvform campaign",
                    "FILE --out");
    try {
      options.campaign = campaign::CampaignSummary::FromJson(campaign_json);
    } catch (const std::invalid_argument& e) {
      throw UsageError(args.campaign_dir + "/" + e.what());  // "DIR/campaign.json: \"KEY\" is missing"
    }
    options.campaign_dir = args.campaign_dir;
  }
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
  cmd->add_option("--tune", args->tune_dir,
                  "Directory of an `auvform tune --sweep N` run: adds its table and Pareto figure (tune.json)");
  cmd->add_option("--campaign", args->campaign_dir,
                  "Directory of an `auvform campaign` run: adds its histograms, verdict counts and worst samples "
                  "(campaign.json)");
  cmd->callback([args] {
    const int code = Report(*args);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
