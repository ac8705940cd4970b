#pragma once
/// @file
/// The contract the scenario fuzzer checks (fuzz/scenario_fuzzer.cpp), shared with the
/// regression test of tests/reliability that replays the saved inputs.
///
/// Any byte string either loads or is rejected with a ScenarioError whose message is ONE
/// line starting with "FILE:LINE:COL: " (README.md "Scenario files"). Any other exception
/// or a multi-line message is a finding. An accepted scenario must also be usable: its
/// controller is built and the closed loop evaluated once at t = 0 (the first thing
/// `simulate` does), so a value the loader lets through but the model cannot take is
/// caught too.

#include <Eigen/Core>

#include <cctype>
#include <exception>
#include <optional>
#include <string>
#include <string_view>

#include "scenario/scenario.hpp"
#include "controller/closed_loop.hpp"
#include "controller/formation_controller.hpp"

namespace auvform::fuzz {

/// The display name the inputs are loaded under.
inline constexpr const char* kScenarioName = "fuzz.yaml";

namespace scenario_detail {

/// "fuzz.yaml:LINE:COL: " with LINE, COL ≥ 1.
inline bool HasLocationPrefix(const std::string& message) {
  const std::string head = std::string(kScenarioName) + ":";
  if (message.compare(0, head.size(), head) != 0) return false;
  std::size_t i = head.size();
  for (int field = 0; field < 2; ++field) {
    const std::size_t digits = i;
    while (i < message.size() && std::isdigit(static_cast<unsigned char>(message[i]))) ++i;
    if (i == digits || i >= message.size() || message[i] != ':') return false;
    ++i;
  }
  return i < message.size() && message[i] == ' ';
}

template <class Controller>
void EvaluateOnce(const Scenario& sc, Controller controller) {
  const ClosedLoopSystem<Controller> system(sc.fleet, std::move(controller));
  const Eigen::VectorXd y = system.InitialState();
  Eigen::VectorXd dy(y.size());
  FleetProbe probe(static_cast<std::size_t>(system.vehicle_count()));
  system.CalcDerivative(0.0, y, &dy, &probe);
}

inline std::optional<std::string> CheckAccepted(const Scenario& sc) {
  if (sc.fleet.empty()) return "accepted a scenario without vehicles";
  const IntegratorSettings& in = sc.integrator;
  if (!(in.dt > 0) || !(in.t_final > 0) || !(in.output_dt > 0) || !(in.theta_max > 0) ||
      !(in.theta_max < 1.5707963267948966)) {
    return "accepted integrator settings outside their documented ranges";
  }
  try {
    if (sc.controller == ControllerKind::kFormation) {
      EvaluateOnce(sc, FormationController(sc.formation, sc.fleet));
    } else {
      EvaluateOnce(sc, sc.open_loop);
    }
  } catch (const std::exception& e) {
    return std::string("an accepted scenario cannot be evaluated: ") + e.what();
  }
  return std::nullopt;
}

}  // namespace scenario_detail

/// What is wrong with how the loader treated `text`, or nullopt when the contract holds;
/// *accepted (if given) tells whether the loader accepted the scenario.
inline std::optional<std::string> CheckScenarioInput(std::string_view text, bool* accepted = nullptr) {
  if (accepted) *accepted = false;
  Scenario sc;
  try {
    sc = LoadScenarioText(std::string(text), kScenarioName);
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    if (message.find_first_of("\r\n") != std::string::npos) {
      return "ScenarioError message is not one line: " + message;
    }
    if (!scenario_detail::HasLocationPrefix(message)) {
      return "ScenarioError message does not start with FILE:LINE:COL: " + message;
    }
    return std::nullopt;
  } catch (const std::exception& e) {
    return std::string("LoadScenarioText threw a non-ScenarioError: ") + e.what();
  }
  if (accepted) *accepted = true;
  return scenario_detail::CheckAccepted(sc);
}

}  // namespace auvform::fuzz
