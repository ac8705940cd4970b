#pragma once
/// @file
/// Everything the stability report shows, as produced by its stages: the runs of
/// the ablation (the first is the full controller, observed by the Lyapunov monitor), the
/// monitor's O5 result, the certificate of O1–O4 and O7, and the adversarial search (O6).
/// A stage that did not run leaves its part empty and says why and which command makes it.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "adversary/o6_result.hpp"
#include "campaign/campaign_results.hpp"
#include "common/task_farm.hpp"
#include "run/ablation.hpp"
#include "scenario/scenario.hpp"
#include "tuning/tune_report.hpp"
#include "lyapunov/trajectory_monitor.hpp"

namespace auvform {
namespace report {

struct ReportOptions {
  std::string scenario_argument;  ///< as given on the command line; "" = the built-in default
  std::string out_dir{"out/report"};
  bool quick{false};              ///< shorter horizon and search budgets
  double verify_budget{60.0};     ///< wall time of the interval searches [s]
  /// Caps on the scenario's adversary.budget (the safety cap on Ipopt's wall time [s]),
  /// adversary.starts and adversary.max_iter (Ipopt iterations per start, the budget that
  /// makes the result the same on a busy or an idle machine; 0: the scenario's).
  double adversary_budget{40.0};
  int adversary_starts{4};
  int adversary_max_iter{0};
  /// tune.json of `auvform tune --sweep N` (--tune DIR): the report's tuning section and its
  /// Pareto figure (docs/theory.md §8.9); empty: the section says how to make it.
  std::optional<tuning::TuneReport> tune;
  std::string tune_dir;  ///< DIR as given
  /// campaign.json of `auvform campaign` (--campaign DIR): the report's campaign section and
  /// its histograms (reports/report_campaign.hpp); empty: the section says how to make one.
  std::optional<auvform::campaign::CampaignSummary> campaign;
  std::string campaign_dir;  ///< DIR as given
  /// How the verification stage runs its tasks (verification::VerifyOptions::map): empty in
  /// one process, mpi::Session::FarmMap() under mpirun.
  mpi::TaskMap verify_map;
};

/// Why a part of the report is empty: the command that produces it and the reason.
struct Absence {
  std::string command;  ///< e.g. "auvform adversary"
  std::string reason;   ///< e.g. "the scenario has no formation controller"
};

/// The worst-case disturbance search of theory §7 and its O6 verdict.
struct AdversarySection {
  nlohmann::json result;             ///< the search result (adversary.json body)
  adversary::O6Result o6;            ///< its O6 verdict and numbers
  std::string witness_csv;           ///< worst_disturbance.csv
  std::string witness_file{"worst_disturbance.csv"};
  std::string witness_sidecar;       ///< worst_disturbance.json (needed by `auvform replay`)
  std::string witness_sidecar_file{"worst_disturbance.json"};
  /// Time series of the nominal and the worst case over [0, T_h] for the figure.
  std::vector<double> t;                         ///< [s]
  /// gnuplot enhanced text per searched channel, e.g. "leader τ_{w,u} [N]"
  std::vector<std::string> channel_labels;
  std::vector<std::vector<double>> nominal_channel, worst_channel;  ///< [channel][sample]
  std::vector<double> channel_bounds;            ///< d̄ per searched channel
  std::vector<int> channel_kinds;                ///< its channel 0..4 = u, v, w, q, r
  std::vector<double> nominal_error, worst_error;  ///< Σ_i ‖e_i‖² [m²]
  double window_start{0.0}, horizon{0.0}, attack_start{0.0};  ///< [s]
  /// max_i ‖e_i(t)‖ of the worst case found over the window's steps [T_h − T_w, T_h]
  /// (WitnessRun::window_max_error, as adversary.json's; what O4's e_bound_window bounds) [m].
  double worst_window_max_error{0.0};
};

struct StageTiming {
  std::string name;
  double seconds{0.0};
  std::string status;  ///< "ok", "failed: ...", "skipped: ..."
};

struct ReportData {
  Scenario scenario;  ///< as run (the --quick horizon applied)
  ReportOptions options;
  double original_t_final{0.0};  ///< the scenario file's horizon [s]
  std::string reproduce_command;  ///< the exact `auvform report ...` command line
  std::string gnuplot_version;

  std::vector<AblationVariant> runs;  ///< [0] full controller; then NN off, NN+robust off
  std::optional<lyapunov::MonitorResult> monitor;
  Absence monitor_absence;
  std::optional<nlohmann::json> certificate;  ///< certificate.json (O1–O4, O7)
  /// Why each certificate obligation is not PROVED, in the words `auvform verify` prints
  /// (verification::VerdictReason), in the certificate's order; empty: read from the JSON.
  std::vector<std::string> verify_reasons;
  Absence certificate_absence;
  std::optional<AdversarySection> adversary;
  Absence adversary_absence;
  std::vector<StageTiming> timings;
  /// Ctrl-C cut the stages short (common/interrupt.hpp): the report is written from what
  /// the stages have, marked "partial" and "interrupted", without its figures.
  bool interrupted{false};
};

}  // namespace report
}  // namespace auvform
