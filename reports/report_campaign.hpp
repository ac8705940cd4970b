#pragma once
/// @file
/// The campaign part of the report format (docs/theory.md §8.10): from a campaign.json of
/// `auvform campaign` or `campaign-merge`, histograms of the late error, the peak commanded
/// torques (limits drawn) and the saturated time; the table of verdict counts per
/// obligation; the worst samples with the command that re-runs each alone; failures; and
/// the throughput. `campaign` writes it as DIR/index.html; `report --campaign DIR` adds it to
/// the stability report.

#include <string>
#include <vector>

#include "campaign/campaign_results.hpp"
#include "reports/figure.hpp"

namespace auvform {
namespace report {

/// The three histograms of a campaign.json (read with CampaignSummary::FromJson): ids "campaign-late-error",
/// "campaign-peak-torque" (one panel per channel, its limit drawn) and
/// "campaign-saturated-time". Throws std::invalid_argument when the file has no sample
/// with a finite value (nothing to draw).
std::vector<Figure> MakeCampaignFigures(const campaign::CampaignSummary& campaign);

/// The section's HTML (without figures): what was sampled, the summaries, the verdict
/// counts, the worst samples with their re-run commands, the failures and the throughput.
std::string CampaignTablesHtml(const campaign::CampaignSummary& campaign);

/// DIR/index.html and DIR/figures/ID.svg (+ .gp, .dat) for the campaign.json in DIR: the
/// tables and the figures on one self-contained page in the report's style. A figure
/// gnuplot cannot draw is replaced by its reason. Returns the page's path.
std::string WriteCampaignPage(const std::string& dir);

}  // namespace report
}  // namespace auvform
