#pragma once
/// @file
/// The description of a group of AUVs: per vehicle its name, parameters, actuator limits,
/// initial state and disturbance (SPEC.md §1).

#include <string>
#include <vector>

#include "model/auv_params.hpp"
#include "model/auv_state.hpp"
#include "model/disturbance.hpp"

namespace auvform {

struct VehicleConfig {
  std::string name;
  AuvParams<double> params;
  ActuatorLimits limits;
  PlantState<double> initial{PlantState<double>::Zero()};
  VehicleDisturbance disturbance;
};

using Fleet = std::vector<VehicleConfig>;

}  // namespace auvform
