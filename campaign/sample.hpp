#pragma once
/// @file
/// One sample of a campaign (docs/theory.md §8.10): its scenario, drawn from a seed that
/// depends on (campaign seed, k) alone, and the compact result of its analyses, as one JSON
/// line that every process layout writes the same way.

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

#include "campaign/campaign_config.hpp"

namespace auvform {
namespace campaign {

/// Sample k's scenario and the values it drew (CampaignConfig::ValueNames order).
/// Throws std::invalid_argument when a drawn disturbance exceeds its channel's bound.
Scenario SampleScenario(const CampaignConfig& config, int k, std::vector<double>* values);

struct SampleResult {
  int k{0};
  bool ok{false};                 ///< every analysis ran and the run reached t_final
  std::string error;              ///< the first error line when not ok
  std::vector<double> values;     ///< the drawn values
  double late_error{0.0};         ///< max over vehicles of max ‖e‖ over t ≥ t_final/2 [m] (NaN: none)
  double peak_tau[3]{0, 0, 0};    ///< max over vehicles of max |τ_c,k| [N, N·m, N·m]
  double saturated_time{0.0};     ///< Σ over vehicles and channels of the time |τ_c,k| > τ̄_k [s]
  /// Verdicts: "lyapunov.envelope", "lyapunov.A0", "lyapunov.A_NN", "lyapunov.A_rho" (sampled
  /// checks: NOT REFUTED / REFUTED), "verify.<id>" (the certificate's verdicts), "adversary.O6".
  std::map<std::string, std::string> verdicts;
  double j_star{0.0};             ///< budgeted adversary's J* [m²] (NaN when not run)
  /// Its Ipopt status ("" when not run); Wall_Time_Exceeded: the wall-time cap stopped it
  /// before its iteration budget, so that J* depends on the machine's load.
  std::string adversary_status;
  double seconds{0.0};            ///< wall time of the sample [s] (a timing: not compared)

  nlohmann::json ToJson() const;  ///< one line of samples.jsonl
  static SampleResult FromJson(const nlohmann::json& j);  ///< throws std::exception on a bad line
};

/// Runs every analysis of `config` on sample k. A SimulationError, an analysis that throws
/// or a drawn disturbance out of its bound is recorded (ok = false, error) and never thrown;
/// Interrupted (Ctrl-C) is thrown.
SampleResult RunSample(const CampaignConfig& config, int k);

/// The command that re-runs sample k alone.
std::string RerunCommand(const CampaignConfig& config, int k);

}  // namespace campaign
}  // namespace auvform
