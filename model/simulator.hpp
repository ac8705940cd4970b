#pragma once
/// @file
/// Multi-vehicle simulator: fixed-step RK4 (templated, for the autodiff path) and, for
/// double, Boost.Odeint's error-controlled Dormand–Prince 5(4). Both stop with a
/// SimulationError on a non-finite state or when a vehicle reaches |θ| ≥ θ_max.
///
/// A System provides
///   int size() const;                                   // length of the stacked state y
///   int vehicle_count() const;
///   int PlantOffset(int i) const;                       // index of vehicle i's x in y
///   std::string StateName(int index) const;             // "vehicle 2 (auv2) state 'u'"
///   template <class T> void CalcDerivative(double t, const VecX<T>& y, VecX<T>* dy,
///                                          FleetProbe* probe) const;
///   void PostStep(Eigen::VectorXd* y) const;            // e.g. rescale NN estimates
/// CalcDerivative fills `probe` (torques, disturbances, controller signals) when non-null.

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/auv_state.hpp"

namespace auvform {

template <class T> using VecX = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// Signals of one vehicle at one instant, captured for output and statistics.
struct VehicleProbe {
  Torque<double> tau_c{Torque<double>::Zero()};  ///< commanded [N, N·m, N·m]
  Torque<double> tau_s{Torque<double>::Zero()};  ///< applied (saturated)
  DisturbanceVec<double> tau_w{DisturbanceVec<double>::Zero()};
  // Formation-controller signals (zero for the open-loop controller), SPEC.md §3–4.
  Vec3<double> zeta{Vec3<double>::Zero()};       ///< output point ζ [m]
  Vec3<double> zeta_d{Vec3<double>::Zero()};     ///< its target ζ_d [m]
  Vec3<double> error{Vec3<double>::Zero()};      ///< e = ζ − ζ_d [m]
  Vec3<double> filtered_error{Vec3<double>::Zero()};  ///< r [m/s]
  double w_norm{0.0}, v_norm{0.0}, rho_hat{0.0};      ///< ‖Ŵ‖_F, ‖V̂‖_F, ρ̂
};
using FleetProbe = std::vector<VehicleProbe>;

struct IntegratorSettings {
  enum class Method { kRk4, kAdaptive };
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
  SimulationError(const std::string& what, double time) : std::runtime_error(what), time_(time) {}
  double time() const { return time_; }

 private:
  double time_;
};

/// Called on every accepted step (t, y, probe at (t, y), whether t is an output sample).
using StepObserver =
    std::function<void(double t, const Eigen::VectorXd& y, const FleetProbe& probe, bool output)>;

struct SimulationStats {
  std::int64_t steps{0};
  std::int64_t rhs_evaluations{0};
  double t_end{0.0};
};

/// Checks finiteness and the pitch guard; throws SimulationError. Shared by both methods.
/// Throws Interrupted (common/interrupt.hpp) first when the user pressed Ctrl-C.
template <class System>
void CheckState(const System& sys, const Eigen::VectorXd& y, double t, double theta_max);

/// Completes one classical RK4 step of any scalar given k[0] = f(t, y) (SPEC.md §1
/// simulator; the adversary's autodiff path uses it too).
template <class System, class T>
void Rk4FinishStep(const System& sys, double t, double dt, VecX<T>* y, VecX<T> k[4],
                   VecX<T>* tmp) {
  const T h(dt), half(0.5 * dt), sixth(dt / 6.0);
  *tmp = *y + half * k[0];
  sys.CalcDerivative(t + 0.5 * dt, *tmp, &k[1], nullptr);
  *tmp = *y + half * k[1];
  sys.CalcDerivative(t + 0.5 * dt, *tmp, &k[2], nullptr);
  *tmp = *y + h * k[2];
  sys.CalcDerivative(t + dt, *tmp, &k[3], nullptr);
  *y += sixth * (k[0] + T(2.0) * k[1] + T(2.0) * k[2] + k[3]);
}

/// One classical RK4 step of any scalar.
template <class System, class T>
void Rk4Step(const System& sys, double t, double dt, VecX<T>* y, VecX<T> k[4], VecX<T>* tmp) {
  sys.CalcDerivative(t, *y, &k[0], nullptr);
  Rk4FinishStep(sys, t, dt, y, k, tmp);
}

/// Integrates y from 0 to settings.t_final, calling `observe` on every step.
template <class System>
SimulationStats Simulate(const System& sys, Eigen::VectorXd* y, const IntegratorSettings& settings,
                         const StepObserver& observe);

}  // namespace auvform

#include "model/simulator-inl.hpp"
