#pragma once
/// @file
/// One sample of a campaign (docs/theory.md §8.10): its scenario, drawn from a seed that
/// depends on (campaign seed, k) alone, and the compact result of its analyses, as one JSON
/// line that every process layout writes the same way (SampleResult, campaign/campaign_results.hpp).

#include <string>
#include <vector>

#include "campaign/campaign_config.hpp"
#include "campaign/campaign_results.hpp"

namespace auvform {
namespace campaign {

/// Sample k's scenario and the values it drew (CampaignConfig::ValueNames order).
/// Throws std::invalid_argument when a drawn disturbance exceeds its channel's bound.
Scenario SampleScenario(const CampaignConfig& config, int k, std::vector<double>* values);

/// Runs every analysis of `config` on sample k. A SimulationError, an analysis that throws
/// or a drawn disturbance out of its bound is recorded (ok = false, error) and never thrown;
/// Interrupted (Ctrl-C) is thrown.
SampleResult RunSample(const CampaignConfig& config, int k);

/// The command that re-runs sample k alone.
std::string RerunCommand(const CampaignConfig& config, int k);

}  // namespace campaign
}  // namespace auvform
