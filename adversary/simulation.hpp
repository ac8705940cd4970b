#pragma once
/// @file
/// The pieces of the adversary's differentiable simulation (theory §7), templated over the
/// scalar of the decision vector (double for values, AutoDiff for exact gradients):
///  * AdversarySource — the DisturbanceSource of controller/closed_loop.hpp that replaces
///    the selected channels by piecewise-linear control points from `start` on, and may
///    carry perturbed plant parameters;
///  * PostStepAll — the controller's own after-step projection of Ŵ, V̂ and ρ̂
///    (theory §4) for every vehicle, in any scalar;
///  * WindowObjective — J of §7 accumulated on the steps of the window.

#include <array>
#include <cmath>
#include <functional>
#include <type_traits>
#include <vector>

#include "common/math.hpp"
#include "controller/closed_loop.hpp"
#include "controller/formation_controller.hpp"
#include "model/disturbance.hpp"
#include "adversary/config.hpp"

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


/// FormationController::ProjectEstimates (the after-step projection of theory §4) for
/// every vehicle, in any scalar; AutoDiff differentiates the branch taken.
template <class T>
void PostStepAll(const FormationController& c, const FleetLayout& layout, VecX<T>* y) {
  for (int i = 0; i < layout.vehicle_count(); ++i) {
    if (c.StateSize(i) > 0) c.ProjectEstimates(i, y->data() + layout.ControllerOffset(i));
  }
}

/// J of theory §7 over the window steps n_first..n_last (E_n = Σ_i ‖e_i(t_n)‖² [m²]):
///   mean:     (1/T_w) Σ_n w_n E_n dt, trapezoid weights (½ at both ends);
///   terminal: E at n_last;
///   peak:     ((1/N) Σ_n E_n^p)^{1/p}, a smooth lower bound of max_n E_n (N samples);
///   late:     ((1/(N n_v)) Σ_n Σ_i E_{i,n}^p)^{1/p} with E_{i,n} = ‖e_i(t_n)‖², a smooth lower
///             bound of max_i max_n ‖e_i‖² (n_v vehicles; AddVehicle per vehicle).
template <class T>
class WindowObjective {
 public:
  WindowObjective(ObjectiveKind kind, int exponent, long n_first, long n_last, double dt)
      : kind_(kind), exponent_(exponent), first_(n_first), last_(n_last), dt_(dt) {}

  bool InWindow(long n) const { return n >= first_ && n <= last_; }

  /// kLate: one vehicle's ‖e_i(t_n)‖² (the other kinds take the fleet's sum through Add).
  void AddVehicle(long n, const T& e2) {
    if (!InWindow(n)) return;
    if (!scaled_) {
      scale_ = math::Value(e2) > 0 ? math::Value(e2) : 1.0;
      scaled_ = true;
    }
    AddPower(e2);
    ++terms_;
  }

  bool PerVehicle() const { return kind_ == ObjectiveKind::kLate; }

  /// Peak and late: use `scale` instead of the first sample's value (the reverse-mode tape
  /// of a later block, adversary/reverse.cpp, takes it from the whole run).
  void FixScale(double scale) {
    scale_ = scale;
    scaled_ = true;
  }
  /// The accumulated sum (Σ w E, E at the end, or Σ (E/s)^p) and the scale s.
  const T& Sum() const { return sum_; }
  double Scale() const { return scale_; }
  /// dJ/d(Sum) at the end of the run, for a final J (the reverse sweep's seed).
  double ResultDerivative(double J) const {
    if (kind_ == ObjectiveKind::kMean) return 1.0 / (dt_ * static_cast<double>(last_ - first_));
    if (kind_ == ObjectiveKind::kTerminal) return 1.0;
    const double sum = math::Value(sum_);
    return sum > 0 ? J / (static_cast<double>(exponent_) * sum) : 0.0;
  }

  /// dJ/dE of window step n's term E = e2 (of the fleet, or of one vehicle for kLate),
  /// given sum_weight = ResultDerivative(J) of the finished run (the adjoint's seed).
  double TermDerivative(long n, double e2, double sum_weight) const {
    if (!InWindow(n)) return 0.0;
    if (kind_ == ObjectiveKind::kMean) return sum_weight * MeanWeight(n);
    if (kind_ == ObjectiveKind::kTerminal) return n == last_ ? sum_weight : 0.0;
    const double ratio = e2 / scale_;  // d/dE of (E/s)^p
    double power = 1.0;
    for (int k = 1; k < exponent_; ++k) power *= ratio;
    return sum_weight * static_cast<double>(exponent_) * power / scale_;
  }
  void Add(long n, const T& e2) {
    if (!InWindow(n)) return;
    if (kind_ == ObjectiveKind::kMean) {
      sum_ += T(MeanWeight(n)) * e2;
    } else if (kind_ == ObjectiveKind::kTerminal) {
      if (n == last_) sum_ = e2;
    } else {
      if (n == first_ && !scaled_) {
        scale_ = math::Value(e2) > 0 ? math::Value(e2) : 1.0;
        scaled_ = true;
      }
      AddPower(e2);
    }
  }

  T Result() const {
    const double count = kind_ == ObjectiveKind::kLate ? static_cast<double>(terms_)
                                                       : static_cast<double>(last_ - first_ + 1);
    if (kind_ == ObjectiveKind::kMean) return sum_ / T(dt_ * static_cast<double>(last_ - first_));
    if (kind_ == ObjectiveKind::kTerminal) return sum_;
    const T mean = sum_ / T(count);
    if (math::Value(mean) <= 0) return T(0.0);
    return T(scale_) * math::exp(math::log(mean) / T(static_cast<double>(exponent_)));
  }

 private:
  /// The trapezoid weight of step n (½ dt at both ends of the window).
  double MeanWeight(long n) const { return (n == first_ || n == last_) ? 0.5 * dt_ : dt_; }
  // Scaled by the first sample's value s (a constant): J = s ((1/N) Σ (E/s)^p)^{1/p}.
  void AddPower(const T& e2) {
    const T ratio = e2 / T(scale_);
    T power = ratio;
    for (int k = 1; k < exponent_; ++k) power = power * ratio;
    sum_ += power;
  }

  ObjectiveKind kind_;
  int exponent_;
  long first_, last_;
  double dt_;
  double scale_{1.0};
  bool scaled_{false};
  long terms_{0};
  T sum_{0.0};
};

/// Observers of the double run of J(p) at each step n (AdversaryProblem::IntegrateObserved;
/// the adjoint's first pass and its block recomputation store what they see): y_n before
/// the step, each later RK4 stage state Y_2, Y_3, Y_4 before f is evaluated there, and the
/// step's result before the after-step projection. Empty members are skipped.
struct StepHooks {
  std::function<void(long n, const Eigen::VectorXd& y)> before_step;
  std::function<void(long n, int stage, const Eigen::VectorXd& Y)> stage;
  std::function<void(long n, const Eigen::VectorXd& y)> before_projection;
};

/// ‖e_i‖² at (t, y) of each vehicle of the formation [m²].
template <class T, class System>
std::vector<T> CalcSquaredVehicleErrors(const System& sys, double t, const VecX<T>& y) {
  std::vector<T> out;
  const ReferenceSample ref = EvalReference(sys.controller().config().reference, t);
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    out.push_back(sys.controller().CalcSignals(i, ref, y, sys.layout()).e.squaredNorm());
  }
  return out;
}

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
