#pragma once
/// @file
/// Scenario.get / Scenario.set of the Python module: a value of the scenario's YAML read or
/// replaced by its key path ("defaults.control.kp", "vehicles[1].initial.psi"), the text
/// then loaded again by the scenario loader, so every edit passes the loader's checks.

#include <string>

#include <yaml-cpp/yaml.h>

#include "scenario/scenario.hpp"

namespace auvform::python {

/// The node at `key_path` of the scenario's YAML; throws std::out_of_range naming the first
/// key that is missing (with the nearest present key) or the index out of range.
YAML::Node FindScenarioNode(const Scenario& scenario, const std::string& key_path);

/// `scenario` with the value at `key_path` replaced by `value` (a missing last key of a
/// mapping is added), loaded again from the edited text (display path "... (edited)");
/// ScenarioError when the loader refuses it, std::out_of_range as FindScenarioNode.
Scenario EditScenario(const Scenario& scenario, const std::string& key_path, const YAML::Node& value);

}  // namespace auvform::python
