#pragma once
/// @file
/// The pieces of the adversary's differentiable simulation (SPEC.md §7), templated over the
/// scalar of the decision vector (double for values, AutoDiff for exact gradients):
///  * AdversarySource — the DisturbanceSource of controller/closed_loop.hpp that replaces
///    the selected channels by piecewise-linear control points from `start` on, and may
///    carry perturbed plant parameters;
///  * PostStepAll — the controller's after-step rescaling of Ŵ, V̂ and clamp of ρ̂
///    (SPEC.md §4) for any scalar; AutoDiff differentiates the branch taken;
///  * Rk4StepAutoDiff — classical RK4 with double coefficients on AutoDiff states (the same
///    arithmetic on the values as model/simulator.hpp's Rk4Step, no product rule on the
///    constant coefficients);
///  * WindowObjective — J of §7 accumulated on the steps of the window.

#include <array>
#include <cmath>
#include <type_traits>
#include <vector>

#include "common/math.hpp"
#include "controller/closed_loop.hpp"
#include "controller/formation_controller.hpp"
#include "model/disturbance.hpp"
#include "verification/adversary_config.hpp"

namespace auvform {
namespace adversary {

/// Disturbance and parameters of every vehicle for one decision vector.
template <class TP>
struct AdversarySource {
  double start{0.0};                               ///< the signals act for t ≥ start [s]
  std::vector<std::array<int, 5>> slot;            ///< [vehicle][channel] → signal, or −1
  std::vector<PiecewiseLinearSignal<TP>> signals;  ///< knot times relative to start
  std::vector<AuvParams<TP>> params;               ///< per vehicle (nominal unless perturbed)

  template <class T>
  DisturbanceVec<T> Eval(const VehicleConfig& veh, int i, double t) const {
    static_assert(std::is_same<T, TP>::value, "evaluate the source in its own scalar");
    DisturbanceVec<T> d;
    const std::array<int, 5>& s = slot[static_cast<std::size_t>(i)];
    for (int k = 0; k < 5; ++k) {
      if (s[static_cast<std::size_t>(k)] >= 0 && t >= start) {
        d[k] = signals[static_cast<std::size_t>(s[static_cast<std::size_t>(k)])].Eval(t - start);
      } else {
        d[k] = T(veh.disturbance.channel[k].Eval(t));
      }
    }
    return d;
  }

  template <class T>
  const AuvParams<TP>& Params(const VehicleConfig&, int i) const {
    return params[static_cast<std::size_t>(i)];
  }
};

template <class TP>
using AdversarialSystem = ClosedLoopSystem<FormationController, AdversarySource<TP>>;

/// a ← a · min(1, max/‖a‖) (SPEC.md §4 rescale after a step).
template <class T>
void RescaleToBall(T* a, int n, double max) {
  T norm2(0.0);
  for (int k = 0; k < n; ++k) norm2 += a[k] * a[k];
  if (math::Value(norm2) <= max * max) return;
  const T factor = T(max) / math::sqrt(norm2);
  for (int k = 0; k < n; ++k) a[k] = a[k] * factor;
}

/// FormationController::PostStep for every vehicle, in any scalar (SPEC.md §4).
template <class T>
void PostStepAll(const FormationController& c, const FleetLayout& layout, VecX<T>* y) {
  for (int i = 0; i < layout.vehicle_count(); ++i) {
    if (c.StateSize(i) == 0) continue;
    T* state = y->data() + layout.ControllerOffset(i);
    const VehicleControlConfig& v = c.vehicle(i);
    if (v.nn_enabled) {
      RescaleToBall(state + c.WOffset(i), 3 * (v.hidden + 1), v.w_max);
      RescaleToBall(state + c.VOffset(i), kNnInputs * v.hidden, v.v_max);
    }
    if (v.robust_enabled) {
      T& rho = state[c.RhoOffset(i)];
      rho = math::Clamp(rho, 0.0, v.rho_max);
    }
  }
}

/// out = y + a k, value and derivatives separately.
inline void AxpyAutoDiff(const VecX<AutoDiff>& y, double a, const VecX<AutoDiff>& k,
                         VecX<AutoDiff>* out) {
  out->resize(y.size());
  for (Eigen::Index j = 0; j < y.size(); ++j) {
    (*out)[j].value() = y[j].value() + a * k[j].value();
    (*out)[j].derivatives() = y[j].derivatives() + a * k[j].derivatives();
  }
}

/// One classical RK4 step on AutoDiff states.
template <class System>
void Rk4StepAutoDiff(const System& sys, double t, double dt, VecX<AutoDiff>* y,
                     VecX<AutoDiff> k[4], VecX<AutoDiff>* tmp) {
  sys.CalcDerivative(t, *y, &k[0], nullptr);
  AxpyAutoDiff(*y, 0.5 * dt, k[0], tmp);
  sys.CalcDerivative(t + 0.5 * dt, *tmp, &k[1], nullptr);
  AxpyAutoDiff(*y, 0.5 * dt, k[1], tmp);
  sys.CalcDerivative(t + 0.5 * dt, *tmp, &k[2], nullptr);
  AxpyAutoDiff(*y, dt, k[2], tmp);
  sys.CalcDerivative(t + dt, *tmp, &k[3], nullptr);
  const double sixth = dt / 6.0;
  for (Eigen::Index j = 0; j < y->size(); ++j) {
    (*y)[j].value() += sixth * (k[0][j].value() + 2.0 * k[1][j].value() +
                                2.0 * k[2][j].value() + k[3][j].value());
    (*y)[j].derivatives() += sixth * (k[0][j].derivatives() + 2.0 * k[1][j].derivatives() +
                                      2.0 * k[2][j].derivatives() + k[3][j].derivatives());
  }
}

/// J of SPEC.md §7 over the window steps n_first..n_last (E_n = Σ_i ‖e_i(t_n)‖² [m²]):
///   mean:     (1/T_w) Σ_n w_n E_n dt, trapezoid weights (½ at both ends);
///   terminal: E at n_last;
///   peak:     ((1/N) Σ_n E_n^p)^{1/p}, a smooth lower bound of max_n E_n (N samples).
template <class T>
class WindowObjective {
 public:
  WindowObjective(ObjectiveKind kind, int exponent, long n_first, long n_last, double dt)
      : kind_(kind), exponent_(exponent), first_(n_first), last_(n_last), dt_(dt) {}

  bool InWindow(long n) const { return n >= first_ && n <= last_; }

  void Add(long n, const T& e2) {
    if (!InWindow(n)) return;
    if (kind_ == ObjectiveKind::kMean) {
      const double w = (n == first_ || n == last_) ? 0.5 * dt_ : dt_;
      sum_ += T(w) * e2;
    } else if (kind_ == ObjectiveKind::kTerminal) {
      if (n == last_) sum_ = e2;
    } else {
      // Scaled by the first sample's value s (a constant): J = s ((1/N) Σ (E/s)^p)^{1/p}.
      if (n == first_) scale_ = math::Value(e2) > 0 ? math::Value(e2) : 1.0;
      const T ratio = e2 / T(scale_);
      T power = ratio;
      for (int k = 1; k < exponent_; ++k) power = power * ratio;
      sum_ += power;
    }
  }

  T Result() const {
    const double count = static_cast<double>(last_ - first_ + 1);
    if (kind_ == ObjectiveKind::kMean) return sum_ / T(dt_ * static_cast<double>(last_ - first_));
    if (kind_ == ObjectiveKind::kTerminal) return sum_;
    const T mean = sum_ / T(count);
    if (math::Value(mean) <= 0) return T(0.0);
    return T(scale_) * math::exp(math::log(mean) / T(static_cast<double>(exponent_)));
  }

 private:
  ObjectiveKind kind_;
  int exponent_;
  long first_, last_;
  double dt_;
  double scale_{1.0};
  T sum_{0.0};
};

/// E = Σ_i ‖e_i‖² at (t, y) over every vehicle of the formation [m²].
template <class T, class System>
T CalcSquaredFormationError(const System& sys, double t, const VecX<T>& y) {
  T e2(0.0);
  const ReferenceSample ref = EvalReference(sys.controller().config().reference, t);
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    const VehicleSignals<T> s = sys.controller().CalcSignals(i, ref, y, sys.layout());
    e2 += s.e.squaredNorm();
  }
  return e2;
}

}  // namespace adversary
}  // namespace auvform
