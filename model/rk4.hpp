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

/// Completes one classical RK4 step of any scalar given k[0] = f(t, y) (the simulator of
/// model/simulate.hpp evaluates k[0] itself to record its probe).
template <class System, class T>
void Rk4FinishStep(const System& sys, double t, double dt, VecX<T>* y, VecX<T> k[4],
                   VecX<T>* tmp) {
  math::Axpy(*y, 0.5 * dt, k[0], tmp);
  sys.CalcDerivative(t + 0.5 * dt, *tmp, &k[1], nullptr);
  math::Axpy(*y, 0.5 * dt, k[1], tmp);
  sys.CalcDerivative(t + 0.5 * dt, *tmp, &k[2], nullptr);
  math::Axpy(*y, dt, k[2], tmp);
  sys.CalcDerivative(t + dt, *tmp, &k[3], nullptr);
  math::Rk4Combine(dt / 6.0, k, y);
}

/// One classical RK4 step of any scalar: y ← y + dt/6 (k₁ + 2k₂ + 2k₃ + k₄).
template <class System, class T>
void Rk4Step(const System& sys, double t, double dt, VecX<T>* y, VecX<T> k[4], VecX<T>* tmp) {
  sys.CalcDerivative(t, *y, &k[0], nullptr);
  Rk4FinishStep(sys, t, dt, y, k, tmp);
}

}  // namespace auvform
