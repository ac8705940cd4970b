#pragma once
/// @file
/// Scenario.get / Scenario.set of the Python module: a value of the scenario's YAML read or
/// replaced by its key path ("defaults.control.kp", "vehicles[1].initial.psi"), the text
/// then loaded again by the scenario loader, so every edit passes the loader's checks.

#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "scenario/scenario.hpp"

namespace auvform::python {

/// The node at `key_path` of the scenario's YAML; throws std::out_of_range naming the first
/// key that is missing (with the nearest present key) or the index out of range.
YAML::Node FindScenarioNode(const Scenario& scenario, const std::string& key_path);

/// One edit: the key path and its new value.
using ScenarioEdit = std::pair<std::string, YAML::Node>;

/// `scenario` with the value at each key path replaced (a missing last key of a mapping is
/// added), all at once, then loaded again from the edited text (display path "... (edited)"),
/// so values that must agree (integrator.t_final and adversary.horizon) change together;
/// ScenarioError when the loader refuses it, std::out_of_range as FindScenarioNode.
Scenario EditScenario(const Scenario& scenario, const std::vector<ScenarioEdit>& edits);

}  // namespace auvform::python
