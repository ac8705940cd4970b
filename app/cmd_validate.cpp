// auvform validate FILE: checks a scenario or a campaign file without running it.
#include <yaml-cpp/yaml.h>

#include <iostream>
#include <sstream>
#include <stdexcept>

#include "app/commands.hpp"
#include "campaign/campaign_config.hpp"
#include "tuning/search.hpp"
#include "tuning/tune_pipeline.hpp"

namespace auvform::cli {
namespace {

/// Whether the file is a campaign file (a mapping with the key `campaign`); a file that does
/// not parse is left to the scenario loader, which says where and why.
bool IsCampaignFile(const std::string& path) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    return root.IsMap() && root["campaign"];
  } catch (const YAML::Exception&) {
    return false;
  }
}

/// "4 vehicles, controller formation, t_final 400 s" and what beyond the paper it uses.
std::string ScenarioSummary(const Scenario& sc) {
  std::size_t compensated = 0, classes = 0;
  for (const auto& v : sc.formation.vehicles) compensated += v.compensation ? 1 : 0;
  for (const auto& v : sc.fleet) classes += v.uncertainty.Declared() ? 1 : 0;
  std::ostringstream s;
  s << sc.fleet.size() << (sc.fleet.size() == 1 ? " vehicle" : " vehicles") << ", controller "
    << ControllerKindName(sc.controller) << ", t_final " << sc.integrator.t_final << " s";
  // What beyond the paper the file uses (docs/theory.md §4.10), and that verify refuses a class.
  if (compensated > 0) s << ", compensation on " << compensated;
  if (classes > 0) s << ", uncertainty class on " << classes << " (verify refuses a class)";
  return s.str();
}

/// A `tune:` section gets the checks `auvform tune` makes before its first stage (no
/// uncertainty class or compensation, one control configuration, the outer search's ranges);
/// its summary.
std::string TuneSummary(const Scenario& sc) {
  if (const std::string why = tuning::TuneUncoveredBy(sc); !why.empty()) {
    throw UsageError(sc.display_path + ": tune: " + why);
  }
  try {
    const tuning::OuterSearch search(sc, 0.0);
    std::string free;
    for (const std::string& name : search.names()) free += (free.empty() ? "" : " ") + name;
    return "; tune: " + std::to_string(sc.tune.freeze.size()) + " frozen, outer search over " +
           (free.empty() ? "nothing" : free) + ", " + std::to_string(sc.tune.starts) + " starts, max_iter " +
           std::to_string(sc.tune.max_iter);
  } catch (const std::invalid_argument& e) {
    throw UsageError(sc.display_path + ": " + e.what());  // "tune: ..." or "tune needs ..."
  }
}

void ValidateScenario(const std::string& path) {
  const Scenario sc = LoadScenarioFile(path);
  const std::string tune = YAML::Load(sc.text)["tune"].IsDefined() ? TuneSummary(sc) : "";  // may refuse it
  std::cout << "OK: " << sc.display_path << ": " << ScenarioSummary(sc) << tune << "\n";
}

/// What `auvform campaign` would run: loads everything it loads (the base scenario too) and
/// runs nothing.
void ValidateCampaign(const std::string& path) {
  const campaign::CampaignConfig c = campaign::LoadCampaignFile(path);
  std::cout << "OK: " << c.display_path << ": campaign " << c.name << ", " << c.samples
            << (c.samples == 1 ? " sample" : " samples") << " (seed " << c.seed << ") of "
            << (c.scenario_ref == "builtin" ? "the built-in scenario" : c.scenario_ref) << " ("
            << ScenarioSummary(c.base) << "), " << c.vary.size() << " varied fields (" << c.ValueNames().size()
            << " draws per sample), analyses";
  for (auto a : c.analyses) std::cout << " " << campaign::AnalysisName(a);
  if (c.Has(campaign::Analysis::kVerify)) std::cout << "; verify budget " << c.verify_budget << " s per sample";
  if (c.Has(campaign::Analysis::kAdversary)) {
    std::cout << "; adversary " << c.adversary_iterations << " Ipopt iterations (cap " << c.adversary_budget
              << " s) per sample";
  }
  std::cout << "\n";
}

}  // namespace

void RegisterValidate(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "validate", "Check a scenario file (with its tune: section) or a campaign file without running it");
  auto path = std::make_shared<std::string>();
  cmd->add_option("FILE", *path, "Scenario or campaign file (YAML)")->required();
  cmd->callback([path] {
    if (!OnRankZeroOnly("validate")) return;
    if (IsCampaignFile(*path)) {
      ValidateCampaign(*path);
    } else {
      ValidateScenario(*path);
    }
  });
}

}  // namespace auvform::cli
