// auvform campaign / campaign-merge (docs/theory.md §8.10, README "auvform campaign").
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "campaign/campaign.hpp"
#include "campaign/mpi_runner.hpp"
#include "common/atomic_file.hpp"
#include "common/interrupt.hpp"
#include "common/task_farm.hpp"
#include "reports/report_campaign.hpp"
#include "run/run_scenario.hpp"

namespace auvform::cli {
namespace {

struct CampaignArgs {
  std::string file;
  std::string out{"out/campaign"};
  std::string shard{"0/1"};
  bool resume{false};
  int sample{-1};
};

/// A progress line: "\r" on a terminal, else every 5 % of the shard.
std::function<void(int, int, const campaign::SampleResult&)> Progress(double* start) {
  const bool tty = ::isatty(2) != 0;
  return [tty, start](int done, int total, const campaign::SampleResult& r) {
    const int step = std::max(1, total / 20);
    if (!tty && done % step != 0 && done != total) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count() - *start;
    const double eta = done > 0 ? elapsed / done * (total - done) : 0.0;
    std::fprintf(stderr, "%sauvform campaign: %d/%d samples (%s k = %d), %.1f s, about %.0f s left%s", tty ? "\r\033[K" : "",
                 done, total, r.ok ? "last" : "FAILED", r.k, elapsed, eta, tty ? "" : "\n");
  };
}

/// DIR/index.html with its histograms (reports/report_campaign.hpp); a page that cannot be
/// written is a warning, never a lost campaign.
std::string WritePage(const std::string& dir) {
  try {
    return report::WriteCampaignPage(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "auvform campaign: warning: no %s/index.html: %s\n", dir.c_str(), e.what());
    return "(no index.html)";
  }
}

/// One line per check: its verdicts in the words every command prints, with their counts,
/// and for an INCONCLUSIVE the reason of its first such sample.
void PrintVerdictCounts(const campaign::CampaignSummary& s) {
  for (const auto& [id, per] : s.verdict_counts) {
    std::string line;
    const auto why = s.inconclusive_reasons.find(id);
    for (const auto& [verdict, n] : per) {
      line += (line.empty() ? "" : ", ") + VerdictDisplay(verdict, id.evidence()) + " " + std::to_string(n);
      if (verdict == Verdict::kInconclusive && why != s.inconclusive_reasons.end()) {
        line += " (sample " + std::to_string(why->second.k) + ": " + why->second.reason + ")";
      }
    }
    std::printf("  %s: %s\n", id.Text().c_str(), line.c_str());
  }
}

/// --sample K: that sample alone, with its trajectory (DIR/trajectory.csv, summary.json).
int RunOneSample(const campaign::CampaignConfig& c, const CampaignArgs& args) {
  if (args.sample >= c.samples) {
    throw UsageError("--sample " + std::to_string(args.sample) + ": the campaign has samples 0.." +
                     std::to_string(c.samples - 1));
  }
  EnsureWritableDirectory(args.out);
  std::vector<double> values;
  Scenario sc;
  try {
    sc = campaign::SampleScenario(c, args.sample, &values);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("sample ") + std::to_string(args.sample) + ": " + e.what());
  }
  RunOptions options;
  options.progress = true;
  const RunResult run = RunScenario(sc, options);
  WriteRunOutputs(args.out, sc, run);
  const campaign::SampleResult r = campaign::RunSample(c, args.sample);
  WriteFileAtomic(args.out + "/sample.json", r.ToJson().dump(2) + "\n");
  const std::vector<std::string> names = c.ValueNames();
  std::printf("sample %d of %s: %s\n", args.sample, c.display_path.c_str(), r.ok ? "ok" : ("FAILED: " + r.error).c_str());
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) std::printf("  %s = %.10g\n", names[i].c_str(), values[i]);
  std::printf("late error %.6g m, peak |tau_c| %.6g N, %.6g N*m, %.6g N*m, saturated %.6g s\n", r.late_error,
              r.peak_tau[0], r.peak_tau[1], r.peak_tau[2], r.saturated_time);
  if (r.budget_refutation) std::printf("%s\n", campaign::SummarizeBudgetTest({r}).Line().c_str());
  PrintVerdictCounts(campaign::SummarizeCampaign(c, {r}, campaign::Shard{}, false, 0.0, 1));
  std::printf("wrote %s/trajectory.csv, %s/summary.json, %s/sample.json\n", args.out.c_str(), args.out.c_str(),
              args.out.c_str());
  return r.ok ? kExitOk : kExitSimulationFailed;
}

int Campaign(const CampaignArgs& args) {
  mpi::Session session;
  const int size = session.size();
  const campaign::CampaignConfig c = campaign::LoadCampaignFile(args.file);
  if (args.sample >= 0) {
    if (size > 1) throw UsageError("--sample runs one sample: start it without mpirun");
    return RunOneSample(c, args);
  }
  campaign::Shard shard;
  try {
    shard = campaign::ParseShard(args.shard);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (session.worker()) {  // a worker: no files, no output
    campaign::mpi::ServeWorker(c, session);
    return kExitOk;
  }
  double start = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  campaign::RunSettings settings;
  settings.out_dir = args.out;
  settings.shard = shard;
  settings.resume = args.resume;
  settings.progress = Progress(&start);
  std::fprintf(stderr, "auvform campaign: %s, %d samples (shard %s), analyses", c.name.c_str(), c.samples,
               shard.Text().c_str());
  for (auto a : c.analyses) std::fprintf(stderr, " %s", campaign::AnalysisName(a));
  std::fprintf(stderr, ", %d rank%s\n", size, size == 1 ? "" : "s");
  campaign::RunOutcome o;
  try {
    o = campaign::RunCampaign(c, settings, size > 1 ? campaign::mpi::MasterExecutor(c, session) : campaign::Executor{},
                              size);
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const Interrupted*>(&e) != nullptr) throw;
    throw UsageError(e.what());
  }
  int ok = 0;
  for (const auto& r : o.samples) ok += r.ok ? 1 : 0;
  std::printf("campaign %s: %zu samples (%d ok, %zu failed; %d from a previous run), %.1f s on %d rank%s, %.3g samples/s\n",
              c.name.c_str(), o.samples.size(), ok, o.samples.size() - ok, o.resumed, o.wall_seconds, size,
              size == 1 ? "" : "s", o.wall_seconds > 0 ? (o.samples.size() - o.resumed) / o.wall_seconds : 0.0);
  if (c.Has(campaign::Analysis::kLyapunov)) std::printf("%s\n", campaign::SummarizeBudgetTest(o.samples).Line().c_str());
  PrintVerdictCounts(campaign::SummarizeCampaign(c, o.samples, shard, o.interrupted, o.wall_seconds, size));
  std::printf("wrote %s/campaign.json, %s/samples.csv, %s/samples.jsonl, %s\n", args.out.c_str(), args.out.c_str(),
              args.out.c_str(), WritePage(args.out).c_str());
  if (o.interrupted) {
    std::fprintf(stderr, "auvform: interrupted: %s holds the %zu samples that finished (\"partial\": true); "
                 "--resume continues it\n", args.out.c_str(), o.samples.size());
    return kExitInterrupted;
  }
  return kExitOk;
}

struct MergeArgs {
  std::string file;
  std::vector<std::string> dirs;
  std::string out{"out/campaign"};
};

int Merge(const MergeArgs& args) {
  const campaign::CampaignConfig c = campaign::LoadCampaignFile(args.file);
  try {
    campaign::MergeShards(c, args.dirs, args.out);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  std::printf("merged %zu shards of %s into %s (campaign.json, samples.csv, samples.jsonl, %s)\n", args.dirs.size(),
              c.display_path.c_str(), args.out.c_str(), WritePage(args.out).c_str());
  return kExitOk;
}

}  // namespace

void RegisterCampaign(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "campaign",
      "Monte Carlo campaign over a scenario (docs/theory.md §8.10): the samples a campaign file describes, "
      "in one process, one shard (--shard I/N) or on MPI ranks (mpirun -np N auvform campaign ...); writes "
      "DIR/campaign.json, DIR/samples.csv and DIR/samples.jsonl");
  auto args = std::make_shared<CampaignArgs>();
  cmd->add_option("CAMPAIGN", args->file, "Campaign file (YAML), e.g. scenarios/campaign_default.yaml")->required();
  cmd->add_option("--out", args->out, "Output directory (created if missing)")->capture_default_str();
  cmd->add_option("--shard", args->shard, "Run only the samples k with k mod N = I (I/N, 0 <= I < N)")
      ->capture_default_str();
  cmd->add_flag("--resume", args->resume, "Continue the campaign in DIR: the samples already there are kept");
  cmd->add_option("--sample", args->sample, "Re-run sample K alone with its trajectory (DIR/trajectory.csv)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args] {
    const int code = Campaign(*args);
    if (code != kExitOk) Exit(code);
  });

  CLI::App* merge = app.add_subcommand(
      "campaign-merge",
      "Merge the shard directories of one campaign (auvform campaign --shard I/N) into one result, the same "
      "as an unsharded run's; refuses a missing, duplicated or incomplete shard");
  auto margs = std::make_shared<MergeArgs>();
  merge->add_option("CAMPAIGN", margs->file, "The campaign file the shards ran")->required();
  merge->add_option("DIRS", margs->dirs, "The shard directories")->required();
  merge->add_option("--out", margs->out, "Output directory (created if missing)")->capture_default_str();
  merge->callback([margs] {
    RefuseSeveralRanks("campaign-merge");
    const int code = Merge(*margs);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
