#pragma once
/// @file
/// The description of a group of AUVs: per vehicle its name, parameters, actuator limits,
/// initial state and disturbance (theory §1).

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
  /// Masses, damping and restoring coefficient (SI units).
  AuvParams<double> params;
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
