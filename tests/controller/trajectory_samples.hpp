#pragma once
/// @file
/// States of the default closed loop (theory §8) at chosen times, and short RK4 moves
/// along the closed-loop vector field from such a state, for the finite-difference tests
/// of the transformation (theory §2) and the cross-scalar tests of the controller.

#include <cmath>
#include <vector>

#include "tests/controller/default_scenario.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace test {

/// One state y(t) of a closed-loop run.
struct StateSample {
  double t;
  Eigen::VectorXd y;
};

/// Runs `sys` with RK4, dt = 0.01 s, up to the last of `times` (ascending, multiples of
/// dt) and returns y at each of them.
inline std::vector<StateSample> SampleTrajectory(const FormationSystem& sys,
                                                 const std::vector<double>& times) {
  std::vector<StateSample> out;
  Eigen::VectorXd y = sys.InitialState();
  std::size_t next = 0;
  Simulate(sys, &y, DefaultIntegrator(times.back()),
           [&](double t, const Eigen::VectorXd& yt, const FleetProbe&, bool) {
             if (next < times.size() && std::fabs(t - times[next]) < 1e-7) {
               out.push_back({t, yt});
               ++next;
             }
           });
  return out;
}

/// y(t + h) from y(t) by one classical RK4 step of length h (h < 0 integrates
/// backwards); with |h| ≤ 1e-3 s its local error O(h⁵) is far below rounding.
inline Eigen::VectorXd Advance(const FormationSystem& sys, double t, const Eigen::VectorXd& y,
                               double h) {
  Eigen::VectorXd out = y, k[4], tmp;
  for (auto& ki : k) ki.resize(y.size());
  tmp.resize(y.size());
  Rk4Step(sys, t, h, &out, k, &tmp);
  return out;
}

/// Plant state of vehicle i inside the stacked state y.
inline PlantState<double> PlantOf(const FormationSystem& sys, const Eigen::VectorXd& y, int i) {
  return y.segment<kPlantSize>(sys.PlantOffset(i));
}

}  // namespace test
}  // namespace auvform
