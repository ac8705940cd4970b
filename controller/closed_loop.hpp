#pragma once
/// @file
/// The closed loop of a fleet and a controller, as a System for model/simulator.hpp.
///
/// A Controller provides, per vehicle i:
/// @code
///   int StateSize(int i) const;  void InitState(int i, double* out) const;
///   void PostStep(int i, double* state) const;       // e.g. rescale the NN estimates
///   std::string StateName(int i, int k) const;
///   template <class T> Torque<T> CalcVehicle(int i, double t, const VecX<T>& y,
///       const FleetLayout& layout, VecX<T>* dy, VehicleProbe* probe) const;
/// @endcode
/// CalcVehicle returns the commanded torque τ_c and writes the controller-state
/// derivatives of vehicle i into dy (when dy is non-null).
///
/// A DisturbanceSource provides, per vehicle i with configuration `veh`:
/// @code
///   template <class T> DisturbanceVec<T> Eval(const VehicleConfig& veh, int i, double t) const;
///   template <class T> <AuvParams<T> or const AuvParams<double>&>
///       Params(const VehicleConfig& veh, int i) const;
/// @endcode
/// The default reads the fleet's own disturbances and parameters in double; the adversary
/// of theory §7 supplies disturbances (and parameters) that depend on its decision vector.

#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "model/auv_dynamics.hpp"
#include "model/fleet.hpp"
#include "model/fleet_layout.hpp"
#include "model/simulator.hpp"

namespace auvform {

/// The default DisturbanceSource: each vehicle's scenario disturbance τ_w(t) (evaluated in
/// double, a constant for every other scalar) and its nominal parameters.
struct FleetDisturbanceSource {
  /// τ_w(t) of the vehicle's scenario disturbance, cast to T [N, N, N, N·m, N·m].
  template <class T>
  DisturbanceVec<T> Eval(const VehicleConfig& veh, int, double t) const {
    return veh.disturbance.Eval(t).template cast<T>();
  }
  /// The vehicle's nominal parameters (double, whatever T).
  template <class T>
  const AuvParams<double>& Params(const VehicleConfig& veh, int) const {
    return veh.params;
  }
};

/// Fleet plus controller plus disturbance source as one System (model/simulator.hpp): the
/// stacked state y holds every plant state, then every controller state (FleetLayout).
template <class Controller, class DisturbanceSource = FleetDisturbanceSource>
class ClosedLoopSystem {
 public:
  /// Takes the vehicles, the controller and the disturbance source; lays out y.
  ClosedLoopSystem(Fleet fleet, Controller controller, DisturbanceSource source = {})
      : fleet_(std::move(fleet)), controller_(std::move(controller)), source_(std::move(source)) {
    std::vector<int> sizes;
    for (int i = 0; i < vehicle_count(); ++i) sizes.push_back(controller_.StateSize(i));
    layout_ = FleetLayout::Make(sizes);
    // Vehicles under bit for bit the same scenario disturbance (the default: one sea for
    // the whole fleet) share one evaluation of τ_w(t) per derivative: the same value,
    // computed once instead of per vehicle (sin is 7.5% of the default run otherwise).
    for (int i = 0; i < vehicle_count(); ++i) {
      int same = i;
      if constexpr (std::is_same_v<DisturbanceSource, FleetDisturbanceSource>) {
        for (int j = 0; j < i; ++j) {
          if (fleet_[static_cast<std::size_t>(j)].disturbance.SameSignals(
                  fleet_[static_cast<std::size_t>(i)].disturbance)) {
            same = disturbance_of_[static_cast<std::size_t>(j)];
            break;
          }
        }
      }
      disturbance_of_.push_back(same);
    }
  }

  /// Length of the stacked state y.
  int size() const { return layout_.total; }
  /// Number of vehicles.
  int vehicle_count() const { return static_cast<int>(fleet_.size()); }
  /// Index in y of vehicle i's plant state x.
  int PlantOffset(int i) const { return layout_.PlantOffset(i); }
  /// Where each vehicle's states sit in y.
  const FleetLayout& layout() const { return layout_; }
  /// The vehicles.
  const Fleet& fleet() const { return fleet_; }
  /// The controller.
  const Controller& controller() const { return controller_; }
  /// The disturbance source.
  const DisturbanceSource& source() const { return source_; }
  /// The vehicle whose τ_w(t) vehicle i's derivative reuses (i itself when it has its own).
  int DisturbanceOf(int i) const { return disturbance_of_[static_cast<std::size_t>(i)]; }

  /// y(0): each vehicle's initial plant state and its controller's initial state.
  Eigen::VectorXd InitialState() const {
    Eigen::VectorXd y(size());
    for (int i = 0; i < vehicle_count(); ++i) {
      y.segment<kPlantSize>(PlantOffset(i)) = fleet_[static_cast<std::size_t>(i)].initial;
      if (layout_.controller_size[static_cast<std::size_t>(i)] > 0) {
        controller_.InitState(i, y.data() + layout_.ControllerOffset(i));
      }
    }
    return y;
  }

  /// "vehicle 2 (auv2) state 'u'" for a flat index into y.
  std::string StateName(int index) const {
    std::ostringstream s;
    if (index < kPlantSize * vehicle_count()) {
      const int v = index / kPlantSize;
      s << VehicleName(v) << " state '" << plant::kNames[index % kPlantSize] << "'";
      return s.str();
    }
    for (int v = vehicle_count() - 1; v >= 0; --v) {
      if (index >= layout_.ControllerOffset(v)) {
        s << VehicleName(v) << " controller state '"
          << controller_.StateName(v, index - layout_.ControllerOffset(v)) << "'";
        return s.str();
      }
    }
    return "state " + std::to_string(index);
  }

  /// "vehicle 2 (auv2)": index and name of vehicle v, for messages.
  std::string VehicleName(int v) const {
    return "vehicle " + std::to_string(v) + " (" + fleet_[static_cast<std::size_t>(v)].name + ")";
  }

  /// ẏ = f(t, y): controller → saturation → plant, for every vehicle (theory §1, §4).
  template <class T>
  void CalcDerivative(double t, const VecX<T>& y, VecX<T>* dy, FleetProbe* probe) const {
    if (dy->size() != y.size()) dy->resize(y.size());
    DisturbanceVec<T> tau_w = DisturbanceVec<T>::Zero();
    int tau_w_of = -1;  // the vehicle whose τ_w(t) tau_w holds
    for (int i = 0; i < vehicle_count(); ++i) {
      const VehicleConfig& veh = fleet_[static_cast<std::size_t>(i)];
      VehicleProbe* vp = probe ? &(*probe)[static_cast<std::size_t>(i)] : nullptr;
      const Torque<T> tau_c = controller_.CalcVehicle(i, t, y, layout_, dy, vp);
      const Torque<T> tau_s = Saturate(tau_c, veh.limits);
      if (disturbance_of_[static_cast<std::size_t>(i)] != tau_w_of) {
        tau_w = source_.template Eval<T>(veh, i, t);
        tau_w_of = disturbance_of_[static_cast<std::size_t>(i)];
      }
      const PlantState<T> x = y.template segment<kPlantSize>(PlantOffset(i));
      dy->template segment<kPlantSize>(PlantOffset(i)) =
          CalcPlantDerivative(source_.template Params<T>(veh, i), x, tau_s, tau_w);
      if (vp) {
        for (int k = 0; k < 3; ++k) {
          vp->tau_c[k] = math::Value(tau_c[k]);
          vp->tau_s[k] = math::Value(tau_s[k]);
        }
        for (int k = 0; k < 5; ++k) vp->tau_w[k] = math::Value(tau_w[k]);
      }
    }
  }

  /// After each accepted step: the controller's PostStep on every vehicle's controller
  /// states (e.g. the projection of the NN estimates, docs/theory.md §4).
  void PostStep(Eigen::VectorXd* y) const {
    for (int i = 0; i < vehicle_count(); ++i) {
      if (layout_.controller_size[static_cast<std::size_t>(i)] > 0) {
        controller_.PostStep(i, y->data() + layout_.ControllerOffset(i));
      }
    }
  }

 private:
  Fleet fleet_;
  Controller controller_;
  DisturbanceSource source_;
  FleetLayout layout_;
  /// For each vehicle, the first vehicle with bit for bit the same disturbance (itself if
  /// none; always itself for a source other than FleetDisturbanceSource).
  std::vector<int> disturbance_of_;
};

}  // namespace auvform
