#pragma once
/// @file
/// The description of a group of AUVs: per vehicle its name, parameters, actuator limits,
/// initial state and disturbance (theory §1).

#include <optional>
#include <string>
#include <vector>

#include "model/auv_params.hpp"
#include "model/auv_state.hpp"
#include "model/disturbance.hpp"

namespace auvform {

/// One vehicle of the fleet as the scenario describes it (docs/theory.md §1, §8).
struct VehicleConfig {
  /// Name used in messages and outputs (e.g. "auv1").
  std::string name;
  /// Masses, damping and restoring coefficient (SI units) of the plant that is simulated.
  AuvParams<double> params;
  /// The controller's nominal model of the vehicle (its nominal-model compensation,
  /// docs/theory.md §4.10) when it differs from the plant; empty: the plant's `params`. A
  /// campaign's parameter samples change the plant and keep the scenario's values here.
  std::optional<AuvParams<double>> nominal;
  /// Saturation limits τ̄ of the commanded torques.
  ActuatorLimits limits;
  /// Plant state x(0) (m, rad, m/s, rad/s; layout plant::Index).
  PlantState<double> initial{PlantState<double>::Zero()};
  /// Environmental disturbance τ_w(t) with its bounds d̄.
  VehicleDisturbance disturbance;
};

/// The vehicles of a scenario, in index order (vehicle i is fleet[i]).
using Fleet = std::vector<VehicleConfig>;

}  // namespace auvform
