#pragma once
/// @file
/// The one classical RK4 step of the project, for every scalar: the simulator (double),
/// the adversary's exact gradients (AutoDiff) and the tests all call Rk4Step. The
/// coefficients are plain doubles; the vector updates go through math::Axpy and
/// math::Rk4Combine (common/math.hpp), which for AutoDiff update values and derivatives
/// separately (no product rule on a constant coefficient) with the same arithmetic on
/// the values as for double.

#include "common/math.hpp"
#include "model/simulator.hpp"

namespace auvform {

/// The stage check of an RK4 step that checks nothing.
struct NoStageCheck {
  /// Accepts every stage state.
  template <class T>
  void operator()(double, const VecX<T>&) const {}
};

/// Completes one classical RK4 step of any scalar given k[0] = f(t, y) (the simulator of
/// model/simulate.hpp evaluates k[0] itself to record its probe). `check(t_s, y_s)` sees
/// every stage state before the vector field is evaluated there (the pitch guard, CheckPitch).
template <class System, class T, class StageCheck = NoStageCheck>
void Rk4FinishStep(const System& sys, double t, double dt, VecX<T>* y, VecX<T> k[4],
                   VecX<T>* tmp, const StageCheck& check = StageCheck()) {
  math::Axpy(*y, 0.5 * dt, k[0], tmp);
  check(t + 0.5 * dt, *tmp);
  sys.CalcDerivative(t + 0.5 * dt, *tmp, &k[1], nullptr);
  math::Axpy(*y, 0.5 * dt, k[1], tmp);
  check(t + 0.5 * dt, *tmp);
  sys.CalcDerivative(t + 0.5 * dt, *tmp, &k[2], nullptr);
  math::Axpy(*y, dt, k[2], tmp);
  check(t + dt, *tmp);
  sys.CalcDerivative(t + dt, *tmp, &k[3], nullptr);
  math::Rk4Combine(dt / 6.0, k, y);
}

/// One classical RK4 step of any scalar: y ← y + dt/6 (k₁ + 2k₂ + 2k₃ + k₄).
template <class System, class T, class StageCheck = NoStageCheck>
void Rk4Step(const System& sys, double t, double dt, VecX<T>* y, VecX<T> k[4], VecX<T>* tmp,
             const StageCheck& check = StageCheck()) {
  sys.CalcDerivative(t, *y, &k[0], nullptr);
  Rk4FinishStep(sys, t, dt, y, k, tmp, check);
}

}  // namespace auvform
