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
  /// Value before `time` [N or N·m].
  double before{0.0};
  /// Value from `time` on [N or N·m].
  double after{0.0};
};

/// Linear interpolation in a table of (time, value) pairs, held constant outside.
struct TableSignal {
  std::vector<double> times;   ///< strictly increasing [s]
  /// Value at each time [N or N·m], as many as times.
  std::vector<double> values;
};

/// The commanded signal of one torque channel, one of the classes above.
using TorqueSignal = std::variant<ConstantSignal, StepSignal, SinusoidSignal, TableSignal>;

/// The value of `signal` at time t [s], in its channel's unit (N or N·m); 0 for an empty table.
double EvalTorqueSignal(const TorqueSignal& signal, double t);

/// Commanded torques of every vehicle: channel signals for τ_u, τ_q, τ_r. Satisfies the
/// controller concept of controller/closed_loop.hpp (it has no state of its own).
struct OpenLoopController {
  /// The signals of one vehicle.
  struct Vehicle {
    /// Signals of τ_u [N], τ_q [N·m], τ_r [N·m], in Torque order.
    TorqueSignal channel[3];
  };
  /// One entry per vehicle, in fleet order.
  std::vector<Vehicle> vehicles;

  /// No controller states: 0.
  int StateSize(int) const { return 0; }
  /// Nothing to initialise.
  void InitState(int, double*) const {}
  /// Nothing to do after a step.
  void PostStep(int, double*) const {}
  /// Never called (no states); "?".
  std::string StateName(int, int) const { return "?"; }

  /// τ_c of vehicle i at time t [s]: its three channel signals (N, N·m, N·m).
  template <class T>
  Torque<T> CalcVehicle(int i, double t, const VecX<T>&, const FleetLayout&, VecX<T>*,
                        VehicleProbe*) const {
    const Vehicle& v = vehicles[static_cast<std::size_t>(i)];
    return Torque<T>(T(EvalTorqueSignal(v.channel[0], t)), T(EvalTorqueSignal(v.channel[1], t)),
                     T(EvalTorqueSignal(v.channel[2], t)));
  }
};

}  // namespace auvform
