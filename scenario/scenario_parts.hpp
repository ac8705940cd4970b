#pragma once
/// @file
/// Internal pieces of the scenario loader (scenario/scenario.cpp): one reader per section.
/// Not a public API.

#include <optional>
#include <string>
#include <vector>

#include "scenario/node_reader.hpp"
#include "controller/formation_config.hpp"
#include "controller/open_loop.hpp"
#include "model/fleet.hpp"

namespace auvform::scenario_detail {

/// A vehicle section seen through two layers: the vehicle's own map, then the same
/// section under `defaults:`. A key set on the vehicle overrides the default.
class Layered {
 public:
  Layered(std::optional<NodeReader> own, std::optional<NodeReader> fallback)
      : own_(std::move(own)), fallback_(std::move(fallback)) {}
  /// Both layers of section `key` of a vehicle and of `defaults:`.
  static Layered Of(const NodeReader& vehicle, const std::optional<NodeReader>& defaults,
                    const std::string& key);

  bool Empty() const { return !own_ && !fallback_; }
  std::optional<NodeReader> Find(const std::string& key) const;
  void CheckKeys(const std::vector<std::string>& allowed) const;
  /// The layer to blame for a missing key (the vehicle's own section if it has one).
  const NodeReader& Primary() const { return own_ ? *own_ : *fallback_; }

 private:
  std::optional<NodeReader> own_, fallback_;
};

/// Reads `key` as a number under `rule`, or returns `fallback` if absent.
double NumberOr(const Layered& s, const std::string& key, const NumberRule& rule, double fallback);
double NumberOr(const NodeReader& s, const std::string& key, const NumberRule& rule,
                double fallback);

AuvParams<double> ReadParams(const Layered& section);
/// The model-uncertainty class of `uncertainty:` (relative [lo, hi] per parameter, or one
/// half-width δ for [−δ, δ]); empty: every width 0.
UncertaintyClass ReadUncertainty(const Layered& section);
/// The simulated plant of `plant:`: `nominal` with the listed parameters replaced, each
/// required to lie in nominal·[1 + lo, 1 + hi] of the class (else a ScenarioError there).
AuvParams<double> ReadPlant(const Layered& section, const AuvParams<double>& nominal,
                            const UncertaintyClass& uncertainty);
ActuatorLimits ReadLimits(const Layered& section);
/// Channels u, v, w, q, r with their bound d̄; Gauss–Markov seeds default to
/// DeriveSeed(seed, vehicle, channel). `horizon` = t_final [s].
VehicleDisturbance ReadDisturbance(const Layered& section, double horizon, std::uint64_t seed,
                                   int vehicle);
OpenLoopController::Vehicle ReadOpenLoop(const Layered& section);

ReferenceConfig ReadReference(const NodeReader& node);
/// Per-vehicle controller settings; `leader_node` receives the node of `leader:` if given.
VehicleControlConfig ReadControl(const Layered& section, int index, int vehicle_count,
                                 std::uint64_t seed, std::optional<NodeReader>* leader_node);

/// Rejects a formation graph with a cycle (naming it); `leader_nodes[i]` is where vehicle
/// i's leader was set (or the vehicle's node when defaulted).
void CheckFormationGraph(const std::vector<VehicleControlConfig>& control,
                         const std::vector<NodeReader>& leader_nodes, const Fleet& fleet);

}  // namespace auvform::scenario_detail
