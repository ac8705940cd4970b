#pragma once
/// @file
/// Typed campaign results (docs/theory.md §8.10): one sample's result (a line of
/// samples.jsonl) with its verdicts keyed by CheckId, the manifest, and the campaign summary
/// that campaign.json holds, each with one ToJson/FromJson. The JSON keys of samples.jsonl,
/// manifest.json and campaign.json live here only: campaign/campaign.cpp writes through
/// these types and the report (reports/report_campaign.hpp) reads them, so renaming a key
/// is a compile error, not an empty table. FromJson throws std::invalid_argument naming a
/// missing or mistyped key ("campaign.json: \"counts.ok\" is missing").

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "campaign/campaign_config.hpp"
#include "common/verdict.hpp"
#include "optim/ipopt_adapter.hpp"

namespace auvform {
namespace campaign {

/// The analysis a sample verdict comes from: its key's prefix ("lyapunov.", "verify.",
/// "adversary.").
enum class CheckSource { kLyapunov, kVerify, kAdversary };

/// The id of one sample verdict: its source and its name there — "lyapunov.A0" (a sampled
/// check of the trajectory monitor), "verify.O3.u" (an obligation of the certificate),
/// "adversary.O6" (the budgeted adversary's O6). Ordered by its text, as the files list them.
struct CheckId {
  CheckSource source{CheckSource::kLyapunov};
  std::string name;  ///< after the prefix: "envelope", "A0", an obligation id, "O6"

  std::string Text() const;  ///< "lyapunov.A0"
  /// Rigorous for verify's obligations, sampled for lyapunov's checks and O6: the qualifier
  /// a verdict of this check is displayed with (common/verdict.hpp).
  Evidence evidence() const { return source == CheckSource::kVerify ? Evidence::kRigorous : Evidence::kSampled; }
  /// Inverse of Text; throws std::invalid_argument for an unknown prefix or an empty name.
  static CheckId Parse(const std::string& text);
  bool operator<(const CheckId& o) const { return Text() < o.Text(); }
  bool operator==(const CheckId& o) const { return source == o.source && name == o.name; }
};

/// The sampled checks of the trajectory monitor and the adversary's O6 (verify's ids come
/// from the certificate).
namespace check {
inline CheckId LyapunovEnvelope() { return {CheckSource::kLyapunov, "envelope"}; }  ///< attitude envelope
inline CheckId LyapunovA0() { return {CheckSource::kLyapunov, "A0"}; }              ///< assumption A0
inline CheckId LyapunovANN() { return {CheckSource::kLyapunov, "A_NN"}; }           ///< W* within W_M
inline CheckId LyapunovARho() { return {CheckSource::kLyapunov, "A_rho"}; }         ///< ρ needed within ρ_M
inline CheckId Verify(const std::string& obligation) { return {CheckSource::kVerify, obligation}; }
inline CheckId AdversaryO6() { return {CheckSource::kAdversary, "O6"}; }
}  // namespace check

using SampleVerdicts = std::map<CheckId, Verdict>;

/// The sample of a run that refutes A_NN with A_rho's budget for every W with ||W||_F <= W_M
/// (docs/theory.md §5.1; lyapunov::FleetVerdicts::budget, the line `auvform lyapunov` prints):
/// ||F_free||_2 > W_M sqrt(N_h+1) + rho_M at that sample, sampled evidence.
struct BudgetRefutation {
  std::string vehicle;          ///< the vehicle with the largest excess
  double t{0.0};                ///< the sample's time [s]
  double free_force_norm{0.0};  ///< ||F_free||_2 there [N]
  double nn_cover{0.0};         ///< W_M sqrt(N_h+1) [N]
  double rho_max{0.0};          ///< rho_M [N]
  double excess{0.0};           ///< free_force_norm - nn_cover - rho_max, > 0 [N]
  bool operator==(const BudgetRefutation& o) const;
};

struct SampleResult {
  int k{0};
  bool ok{false};                 ///< every analysis ran and the run reached t_final
  std::string error;              ///< the first error line when not ok
  std::vector<double> values;     ///< the drawn values
  double late_error{0.0};         ///< max over vehicles of max ‖e‖ over t ≥ t_final/2 [m] (NaN: none)
  double peak_tau[3]{0, 0, 0};    ///< max over vehicles of max |τ_c,k| [N, N·m, N·m]
  double saturated_time{0.0};     ///< Σ over vehicles and channels of the time |τ_c,k| > τ̄_k [s]
  /// Lyapunov's sampled checks (as `auvform lyapunov` gives them), the certificate's verdicts, O6.
  SampleVerdicts verdicts;
  /// Why, for each INCONCLUSIVE verdict (the reason the command that makes it prints).
  std::map<CheckId, std::string> reasons;
  /// The run's sample that refutes A_NN with A_rho's budget (also when the run stopped
  /// early: its samples are states of the configuration); nullopt when none does.
  std::optional<BudgetRefutation> budget_refutation;
  double j_star{0.0};             ///< budgeted adversary's J* [m²] (NaN when not run)
  /// Its Ipopt status (nullopt when not run); kWallTimeExceeded: the wall-time cap stopped
  /// it before its iteration budget, so that J* depends on the machine's load.
  std::optional<optim::Status> adversary_status;
  double seconds{0.0};            ///< wall time of the sample [s] (a timing: not compared)

  nlohmann::json ToJson() const;  ///< one line of samples.jsonl
  static SampleResult FromJson(const nlohmann::json& j);  ///< throws std::exception on a bad line
  /// Field by field, NaN equal to NaN (what a JSON null reads back as).
  bool operator==(const SampleResult& o) const;
};

/// DIR/manifest.json, and the head of campaign.json: which campaign, scenario and shard.
struct CampaignManifest {
  std::string campaign;         ///< the campaign's name
  std::string campaign_file;    ///< as given
  std::string campaign_sha256;
  std::string scenario;         ///< the base scenario's name
  std::string scenario_sha256;
  int samples{0};
  std::uint64_t seed{0};
  std::string shard;            ///< "I/N"

  nlohmann::ordered_json ToJson() const;
  static CampaignManifest FromJson(const nlohmann::json& j, const std::string& doc = "manifest.json");
  bool operator==(const CampaignManifest& o) const;
};

/// A 20-bin histogram over [min, max] of a summary's finite values.
struct Histogram {
  double lo{0.0};
  double bin_width{0.0};
  std::vector<int> counts;
  bool operator==(const Histogram& o) const;
};

/// Statistics of one figure over the samples' finite values; min … histogram only when
/// count > 0.
struct ValueSummary {
  std::string unit;
  std::size_t count{0};
  double min{0.0}, median{0.0}, p95{0.0}, max{0.0}, mean{0.0};
  Histogram histogram;
  bool operator==(const ValueSummary& o) const;
};

/// One varied field of the campaign file.
struct VaryEntry {
  std::string field;         ///< "initial.x"
  std::string distribution;  ///< Distribution::Text()
  std::string unit;
  bool shared{false};
  std::size_t vehicles{0};
  bool operator==(const VaryEntry& o) const;
};

struct SampleCounts {
  std::size_t samples{0};
  int ok{0};
  int failed{0};
  bool operator==(const SampleCounts& o) const;
};

/// How the budgeted adversary ran per sample (when the campaign has the adversary analysis).
struct AdversarySearchSummary {
  int iterations_per_sample{0};
  double wall_time_cap_s{0.0};
  int stopped_by_wall_time_cap{0};  ///< samples whose search the cap stopped
  bool operator==(const AdversarySearchSummary& o) const;
};

/// The base scenario's tightest torque limits [N, N·m, N·m] (NaN: not finite).
struct TorqueLimits {
  double tau_u{0.0}, tau_q{0.0}, tau_r{0.0};
  bool operator==(const TorqueLimits& o) const;
};

/// A sample listed with the command that re-runs it: the worst late errors, the failures.
struct WorstSample {
  int k{0};
  double late_error_m{0.0};
  std::string rerun;
  bool operator==(const WorstSample& o) const;
};
struct FailedSample {
  int k{0};
  std::string error;
  std::string rerun;
  bool operator==(const FailedSample& o) const;
};

/// How many samples' runs refute A_NN with A_rho's budget (campaign.json "budget_test",
/// with the lyapunov analysis), and the first of them with its numbers.
struct BudgetRefutationSummary {
  int monitored{0};  ///< samples whose run the Lyapunov monitor observed
  int refuting{0};   ///< of those, the samples with a BudgetRefutation
  int first_k{-1};   ///< the first refuting sample, -1 when none
  BudgetRefutation first;
  /// "A_NN with A_rho's budget REFUTED by the run on N of M samples (sampled): first sample
  /// k at t = ... s VEHICLE has ||F_free|| = ... N > W_M sqrt(N_h+1) + rho_M = ... N + ... N",
  /// or "... NOT REFUTED (sampled) by the runs of M samples" when no sample refutes it.
  std::string Line() const;
  bool operator==(const BudgetRefutationSummary& o) const;
};

/// Why a check is INCONCLUSIVE on a campaign's first sample that has it so (campaign.json
/// "inconclusive_reasons").
struct InconclusiveReason {
  int k{0};
  std::string reason;
  bool operator==(const InconclusiveReason& o) const { return k == o.k && reason == o.reason; }
};

/// The only part of campaign.json that depends on the process layout and the machine.
struct CampaignTiming {
  double wall_seconds{0.0};
  int ranks{1};
  double samples_per_second{0.0};
  nlohmann::ordered_json ToJson() const;
  static CampaignTiming FromJson(const nlohmann::json& j, const std::string& doc = "campaign.json");
  bool operator==(const CampaignTiming& o) const;
};

/// campaign.json: counts, statistics, histograms, verdict counts, the worst samples with
/// the command that re-runs each, the failures, the timing.
struct CampaignSummary {
  CampaignManifest manifest;
  std::vector<Analysis> analyses;
  std::vector<VaryEntry> vary;
  bool partial{false};
  SampleCounts counts;
  ValueSummary late_error, peak_tau_u, peak_tau_q, peak_tau_r, saturated_time;
  std::optional<ValueSummary> j_star;                    ///< with the adversary analysis
  std::optional<AdversarySearchSummary> adversary_search;  ///< with the adversary analysis
  std::optional<TorqueLimits> torque_limits;             ///< when the base has vehicles
  std::optional<BudgetRefutationSummary> budget_test;    ///< with the lyapunov analysis
  std::map<CheckId, std::map<Verdict, int>> verdict_counts;
  /// For each check with an INCONCLUSIVE sample: the first such sample and its reason.
  std::map<CheckId, InconclusiveReason> inconclusive_reasons;
  std::vector<WorstSample> worst_late_error;
  std::vector<FailedSample> failures;
  CampaignTiming timing;

  nlohmann::ordered_json ToJson() const;
  /// Inverse of ToJson; throws std::invalid_argument naming a missing or mistyped key.
  static CampaignSummary FromJson(const nlohmann::json& j);
  bool operator==(const CampaignSummary& o) const;
};

}  // namespace campaign
}  // namespace auvform
