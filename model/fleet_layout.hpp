#pragma once
/// @file
/// Where each vehicle's plant and controller states sit in the stacked simulation state y:
/// all plant states first (10 per vehicle), then each vehicle's controller states.

#include <vector>

#include "model/auv_state.hpp"

namespace auvform {

/// Offsets of every vehicle's plant and controller states in the stacked state y.
struct FleetLayout {
  std::vector<int> controller_offset;  ///< start of vehicle i's controller states
  /// Number of controller states of vehicle i (0 for the open-loop controller).
  std::vector<int> controller_size;
  /// Length of y: 10 plant states per vehicle plus all controller states.
  int total{0};

  /// Number of vehicles.
  int vehicle_count() const { return static_cast<int>(controller_offset.size()); }
  /// Index in y of vehicle i's plant state x (kPlantSize · i).
  int PlantOffset(int i) const { return kPlantSize * i; }
  /// Index in y of vehicle i's first controller state.
  int ControllerOffset(int i) const { return controller_offset[static_cast<std::size_t>(i)]; }

  /// The layout for vehicles with these controller-state sizes (plant states first).
  static FleetLayout Make(const std::vector<int>& controller_sizes) {
    FleetLayout l;
    const int n = static_cast<int>(controller_sizes.size());
    int off = kPlantSize * n;
    for (int s : controller_sizes) {
      l.controller_offset.push_back(off);
      l.controller_size.push_back(s);
      off += s;
    }
    l.total = off;
    return l;
  }
};

}  // namespace auvform
