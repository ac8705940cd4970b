#pragma once
/// @file
/// Where each vehicle's plant and controller states sit in the stacked simulation state y:
/// all plant states first (10 per vehicle), then each vehicle's controller states.

#include <vector>

#include "model/auv_state.hpp"

namespace auvform {

struct FleetLayout {
  std::vector<int> controller_offset;  ///< start of vehicle i's controller states
  std::vector<int> controller_size;
  int total{0};

  int vehicle_count() const { return static_cast<int>(controller_offset.size()); }
  int PlantOffset(int i) const { return kPlantSize * i; }
  int ControllerOffset(int i) const { return controller_offset[static_cast<std::size_t>(i)]; }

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
