#pragma once
/// @file
/// The `adversary:` section of a scenario (theory §7 worst-case disturbance search; keys
/// in README.md and scenarios/paper_default.yaml), read with the checked NodeReader so
/// every problem is one line "FILE:LINE:COL: key 'adversary.horizon': ...".

#include <string>

#include "adversary/config.hpp"
#include "scenario/scenario_error.hpp"

namespace auvform {

class NodeReader;  // scenario/node_reader.hpp (yaml-cpp stays out of the files that include this one)

struct Scenario;

namespace scenario_detail {

/// Reads and validates the section against the scenario read so far (fleet, integrator).
/// Needs a formation scenario.
adversary::AdversaryConfig ReadAdversary(const NodeReader& node, const Scenario& scenario);

}  // namespace scenario_detail

/// The scenario's search settings: its section, or the defaults checked against it.
/// Throws ScenarioError naming the file when the defaults do not fit the scenario, or the
/// scenario is not a formation scenario.
adversary::AdversaryConfig AdversaryConfigOf(const Scenario& scenario);

/// For a scenario without an `adversary:` section, one line naming the defaults the search
/// then uses for what it searches ("FILE has no 'adversary:' section: the search uses the
/// defaults (channels u of every vehicle on [68, 80] s, ...)"; its budget each command
/// reports itself); empty when the scenario has the section.
std::string AdversaryDefaultsNote(const Scenario& scenario);

}  // namespace auvform
