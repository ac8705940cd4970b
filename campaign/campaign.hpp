#pragma once
/// @file
/// Running a campaign (docs/theory.md §8.10, README "auvform campaign"): the samples of one
/// shard, in one process or handed out by MPI rank 0, each result appended to
/// DIR/samples.jsonl as it arrives (a killed campaign loses only the samples in flight);
/// then the merged DIR/samples.csv and DIR/campaign.json, sorted by sample, so that the
/// merged files (minus the "timing" object) are the same for any process layout and for
/// shards merged afterwards.

#include <functional>
#include <string>
#include <vector>

#include "campaign/campaign_config.hpp"
#include "campaign/sample.hpp"

namespace auvform {
namespace campaign {

/// --shard I/N: the samples k with k mod N = I.
struct Shard {
  int index{0};
  int count{1};
  bool Owns(int k) const { return k % count == index; }
  std::string Text() const { return std::to_string(index) + "/" + std::to_string(count); }
};
/// Parses "I/N" (0 ≤ I < N); throws std::invalid_argument with what was expected.
Shard ParseShard(const std::string& text);

struct RunSettings {
  std::string out_dir;
  Shard shard;
  bool resume{false};
  /// Called after each finished sample (done, total, the sample); may be empty.
  std::function<void(int done, int total, const SampleResult&)> progress;
};

struct RunOutcome {
  std::vector<SampleResult> samples;  ///< this shard's, sorted by k
  int resumed{0};                     ///< samples found in DIR and not run again
  bool interrupted{false};            ///< Ctrl-C: the files hold what finished ("partial")
  double wall_seconds{0.0};
  int ranks{1};
};

/// The work of one process layout: `run(ks, record)` computes the samples `ks` and calls
/// `record` (on the calling thread) with each result as it finishes. The default runs
/// them in order in this process; campaign/mpi_runner.cpp hands them to MPI ranks.
using Executor = std::function<void(const std::vector<int>& ks, const std::function<void(const SampleResult&)>& record)>;
Executor LocalExecutor(const CampaignConfig& config);

/// Runs the campaign's samples of `settings.shard` with `executor` (LocalExecutor when
/// empty). Writes DIR/manifest.json first (refusing a DIR of another campaign, or of
/// another shard, unless it is empty), appends to DIR/samples.jsonl, and at the end writes
/// DIR/samples.csv and DIR/campaign.json atomically. With `resume`, the samples already in
/// DIR/samples.jsonl are kept and not run again. Interrupted (Ctrl-C) is caught: the
/// outputs are written from what finished, marked "partial", and `interrupted` is set.
/// Throws std::runtime_error for a DIR that cannot be used (with the reason).
RunOutcome RunCampaign(const CampaignConfig& config, const RunSettings& settings, const Executor& executor = {},
                       int ranks = 1);

/// The summary of `samples` (sorted by k) that campaign.json holds: counts, statistics,
/// histograms, verdict counts, the worst samples with the command that re-runs each, the
/// failures; the timing is the only part that depends on the process layout.
CampaignSummary SummarizeCampaign(const CampaignConfig& config, const std::vector<SampleResult>& samples,
                                  const Shard& shard, bool partial, double wall_seconds, int ranks);
/// The budget test over `samples` (sorted by k): a sample counts as monitored when its
/// monitor gave verdicts, or, for a run that stopped early, a refutation; the first refuting
/// sample is kept with its numbers (campaign.json "budget_test").
BudgetRefutationSummary SummarizeBudgetTest(const std::vector<SampleResult>& samples);
/// campaign.json: SummarizeCampaign(...).ToJson().
nlohmann::ordered_json CampaignJson(const CampaignConfig& config, const std::vector<SampleResult>& samples,
                                    const Shard& shard, bool partial, double wall_seconds, int ranks);
/// samples.csv (sorted by k): k, status, the figures with units, the drawn values, the
/// verdicts, the error line.
std::string SamplesCsv(const CampaignConfig& config, const std::vector<SampleResult>& samples);

/// `auvform campaign-merge`: the shard directories `dirs` into `out_dir` (its samples.csv,
/// campaign.json, samples.jsonl and manifest.json as one unsharded run writes them).
/// Refuses (std::runtime_error, naming the directory and the shard) a missing, duplicated
/// or incomplete shard and shards of different campaigns.
void MergeShards(const CampaignConfig& config, const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace campaign
}  // namespace auvform
