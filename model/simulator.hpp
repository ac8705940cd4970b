#pragma once
/// @file
/// Multi-vehicle simulator, its plain types and declarations: fixed-step RK4
/// (model/rk4.hpp) and, for double, Boost.Odeint's error-controlled Dormand–Prince 5(4).
/// Both stop with a SimulationError on a non-finite state or when a vehicle reaches
/// |θ| ≥ θ_max. This header does not include Odeint: the definitions of Simulate and
/// CheckState are in model/simulate.hpp.
///
/// A System provides
/// @code
///   int size() const;                                   // length of the stacked state y
///   int vehicle_count() const;
///   int PlantOffset(int i) const;                       // index of vehicle i's x in y
///   std::string StateName(int index) const;             // "vehicle 2 (auv2) state 'u'"
///   template <class T> void CalcDerivative(double t, const VecX<T>& y, VecX<T>* dy,
///                                          FleetProbe* probe) const;
///   void PostStep(Eigen::VectorXd* y) const;            // e.g. rescale NN estimates
/// @endcode
/// CalcDerivative fills `probe` (torques, disturbances, controller signals) when non-null.

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/auv_state.hpp"

namespace auvform {

/// Dynamic column vector of scalar T (the stacked state y of all vehicles).
template <class T> using VecX = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// Signals of one vehicle at one instant, captured for output and statistics.
struct VehicleProbe {
  Torque<double> tau_c{Torque<double>::Zero()};  ///< commanded [N, N·m, N·m]
  Torque<double> tau_s{Torque<double>::Zero()};  ///< applied (saturated)
  /// Disturbance τ_w [N, N, N, N·m, N·m].
  DisturbanceVec<double> tau_w{DisturbanceVec<double>::Zero()};
  // Formation-controller signals (zero for the open-loop controller), theory §3–4.
  Vec3<double> zeta{Vec3<double>::Zero()};       ///< output point ζ [m]
  Vec3<double> zeta_d{Vec3<double>::Zero()};     ///< its target ζ_d [m]
  Vec3<double> error{Vec3<double>::Zero()};      ///< e = ζ − ζ_d [m]
  Vec3<double> filtered_error{Vec3<double>::Zero()};  ///< r [m/s]
  /// @var w_norm
  /// ‖Ŵ‖_F, Frobenius norm of the output-layer estimate (0 without NN).
  /// @var v_norm
  /// ‖V̂‖_F, Frobenius norm of the input-layer estimate (0 without NN).
  double w_norm{0.0}, v_norm{0.0}, rho_hat{0.0};      ///< ‖Ŵ‖_F, ‖V̂‖_F, ρ̂
};
/// One VehicleProbe per vehicle, in fleet order.
using FleetProbe = std::vector<VehicleProbe>;

/// Integration method, step, horizon, tolerances and pitch guard of a simulation.
struct IntegratorSettings {
  /// kRk4: fixed-step classical RK4; kAdaptive: Dormand–Prince 5(4) with error control.
  enum class Method { kRk4, kAdaptive };
  /// The integration method.
  Method method{Method::kRk4};
  double dt{0.01};          ///< RK4 step; initial step of the adaptive method [s]
  double t_final{10.0};     ///< [s]
  double output_dt{0.1};    ///< trajectory sample interval, a multiple of dt for RK4 [s]
  double rtol{1e-8};        ///< adaptive: relative tolerance
  double atol{1e-8};        ///< adaptive: absolute tolerance
  double theta_max{1.4};    ///< pitch guard [rad]
};

/// A run that had to stop: names the vehicle, the time and the state.
class SimulationError : public std::runtime_error {
 public:
  /// `what`: the message; `time`: simulation time at which the run stopped [s].
  SimulationError(const std::string& what, double time) : std::runtime_error(what), time_(time) {}
  /// Simulation time at which the run stopped [s].
  double time() const { return time_; }

 private:
  double time_;
};

/// Called on every accepted step (t, y, probe at (t, y), whether t is an output sample).
using StepObserver =
    std::function<void(double t, const Eigen::VectorXd& y, const FleetProbe& probe, bool output)>;

/// Counts of a finished simulation.
struct SimulationStats {
  /// Accepted integration steps.
  std::int64_t steps{0};
  /// Evaluations of ẏ = f(t, y) by the integrator.
  std::int64_t rhs_evaluations{0};
  /// Time reached [s].
  double t_end{0.0};
};

/// Checks finiteness and the pitch guard; throws SimulationError. Shared by both methods.
/// Throws Interrupted (common/interrupt.hpp) first when the user pressed Ctrl-C.
template <class System>
void CheckState(const System& sys, const Eigen::VectorXd& y, double t, double theta_max);

/// The pitch guard alone, for any scalar (its values): throws SimulationError when a
/// vehicle's |θ| ≥ θ_max in y. CheckState applies it at step ends; both integrators and the
/// adversary apply it at every stage too (`where` = "an RK stage", "a Dormand-Prince
/// stage"), so the law is never evaluated outside the attitude envelope O2 and O3 assume
/// (docs/theory.md §1.8); the run then stops with y at the last accepted step.
template <class System, class T>
void CheckPitch(const System& sys, const VecX<T>& y, double t, double theta_max, const char* where);

/// Integrates y from 0 to settings.t_final, calling `observe` on every step. Defined in
/// model/simulate.hpp (Boost.Odeint), which only the code that runs a simulation includes.
template <class System>
SimulationStats Simulate(const System& sys, Eigen::VectorXd* y, const IntegratorSettings& settings,
                         const StepObserver& observe);

}  // namespace auvform

