#pragma once
/// @file
/// A scenario file (YAML, schema in README.md) turned into the model's and the
/// controllers' configuration structs, with every key validated.

#include <cstdint>
#include <optional>
#include <string>

#include "scenario/scenario_error.hpp"
#include "controller/formation_config.hpp"
#include "controller/open_loop.hpp"
#include "scenario/scenario_tune.hpp"
#include "model/fleet.hpp"
#include "model/simulator.hpp"
#include "adversary/config.hpp"

namespace auvform {

enum class ControllerKind { kOpenLoop, kFormation };

/// "open_loop" / "formation".
const char* ControllerKindName(ControllerKind kind);

struct Scenario {
  std::string name;          ///< the scenario's `name:`
  std::string display_path;  ///< file name as shown in errors ("built-in:..." for embedded)
  std::string text;          ///< the raw YAML text
  std::string hash;          ///< SHA-256 of the file bytes, lower-case hex
  std::uint64_t seed{1};     ///< top-level seed (after any --seed override)
  IntegratorSettings integrator;
  Fleet fleet;
  ControllerKind controller{ControllerKind::kOpenLoop};
  OpenLoopController open_loop;  ///< one entry per vehicle when controller is open_loop
  FormationConfig formation;     ///< one entry per vehicle when controller is formation
  /// The `adversary:` section (theory §7, scenario/scenario_adversary.cpp), if present.
  bool has_adversary_section{false};
  adversary::AdversaryConfig adversary;
  /// The `tune:` section (scenario/scenario_tune.hpp); defaults when absent.
  TuneConfig tune;
};

/// Reads and validates a scenario file. `seed_override` replaces the top-level `seed:`
/// before any derived seed (disturbance, V̂(0)) is computed. Throws ScenarioError (one
/// line, "FILE:LINE:COL: ...") on any problem, including an unreadable file.
Scenario LoadScenarioFile(const std::string& path,
                          std::optional<std::uint64_t> seed_override = std::nullopt);

/// Same, from text; `display_name` is used in error messages and as display_path.
Scenario LoadScenarioText(const std::string& text, const std::string& display_name,
                          std::optional<std::uint64_t> seed_override = std::nullopt);

/// The built-in default scenario (scenarios/paper_default.yaml, embedded at build time).
Scenario LoadBuiltinScenario(std::optional<std::uint64_t> seed_override = std::nullopt);

/// Seed of item (a, b) derived from a base seed by SplitMix64 (a: vehicle index,
/// b: channel or purpose), so every random part of a scenario changes with `seed:`.
std::uint64_t DeriveSeed(std::uint64_t base, std::uint64_t a, std::uint64_t b);

}  // namespace auvform
