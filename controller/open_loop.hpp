#pragma once
/// @file
/// Open-loop torque controller: constant, step, sinusoidal or tabulated torques per
/// vehicle and channel, so the plant can be checked against other implementations.

#include <string>
#include <variant>
#include <vector>

#include "model/auv_state.hpp"
#include "model/disturbance.hpp"
#include "model/fleet_layout.hpp"
#include "model/simulator.hpp"

namespace auvform {

/// τ(t) = before for t < time, after for t ≥ time.
struct StepSignal {
  double time{0.0};   ///< [s]
  double before{0.0};
  double after{0.0};
};

/// Linear interpolation in a table of (time, value) pairs, held constant outside.
struct TableSignal {
  std::vector<double> times;   ///< strictly increasing [s]
  std::vector<double> values;
};

using TorqueSignal = std::variant<ConstantSignal, StepSignal, SinusoidSignal, TableSignal>;

double EvalTorqueSignal(const TorqueSignal& signal, double t);

/// Commanded torques of every vehicle: channel signals for τ_u, τ_q, τ_r. Satisfies the
/// controller concept of controller/closed_loop.hpp (it has no state of its own).
struct OpenLoopController {
  struct Vehicle {
    TorqueSignal channel[3];
  };
  std::vector<Vehicle> vehicles;

  int StateSize(int) const { return 0; }
  void InitState(int, double*) const {}
  void PostStep(int, double*) const {}
  std::string StateName(int, int) const { return "?"; }

  template <class T>
  Torque<T> CalcVehicle(int i, double t, const VecX<T>&, const FleetLayout&, VecX<T>*,
                        VehicleProbe*) const {
    const Vehicle& v = vehicles[static_cast<std::size_t>(i)];
    return Torque<T>(T(EvalTorqueSignal(v.channel[0], t)), T(EvalTorqueSignal(v.channel[1], t)),
                     T(EvalTorqueSignal(v.channel[2], t)));
  }
};

}  // namespace auvform
