#pragma once
/// @file
/// The description of a group of AUVs: per vehicle its name, parameters, actuator limits,
/// initial state and disturbance (theory §1).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/auv_params.hpp"
#include "model/auv_state.hpp"
#include "model/disturbance.hpp"

namespace auvform {

/// The model-uncertainty class of one vehicle (docs/theory.md §4.10): each plant parameter
/// p_k lies in p̂_k·[1 + lo_k, 1 + hi_k] around the controller's nominal value p̂_k.
struct UncertaintyClass {
  /// Relative lower ends lo_k ∈ (−1, 0], in the order of kAuvParams.
  std::array<double, kAuvParamCount> lo{};
  /// Relative upper ends hi_k ≥ 0, in the order of kAuvParams.
  std::array<double, kAuvParamCount> hi{};
  /// Whether any parameter has a non-zero width.
  bool Declared() const {
    for (int k = 0; k < kAuvParamCount; ++k) {
      if (lo[static_cast<std::size_t>(k)] != 0.0 || hi[static_cast<std::size_t>(k)] != 0.0) return true;
    }
    return false;
  }
};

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
  /// The plant's parameters may lie anywhere in this class around `nominal` (empty: known).
  UncertaintyClass uncertainty;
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
