#pragma once
/// @file
/// Shared fixtures of the model tests: random plant states and inputs, smooth open-loop
/// runs (sinusoidal torques and disturbances, theory §1) and a trajectory recorder.

#include <rapidcheck.h>

#include <cmath>
#include <random>
#include <vector>

#include "controller/closed_loop.hpp"
#include "controller/open_loop.hpp"
#include "model/auv_dynamics.hpp"
#include "model/simulator.hpp"
#include "tests/common/rc_support.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace test {

using OpenLoopSystem = ClosedLoopSystem<OpenLoopController>;

/// Default parameters of theory §1 with the optional quadratic damping switched on.
inline AuvParams<double> QuadraticDampingParams() {
  AuvParams<double> p;
  p.d11q = 40.0; p.d22q = 120.0; p.d33q = 110.0; p.d55q = 30.0; p.d66q = 25.0;
  return p;
}

/// Lower and upper corners of the region random states are drawn from (SI units).
inline PlantState<double> StateLow() {
  PlantState<double> s;
  s << -50, -50, -20, -1.2, -M_PI, -2.0, -1.0, -1.0, -1.0, -1.0;
  return s;
}
inline PlantState<double> StateHigh() { return -StateLow() + PlantState<double>::Unit(plant::kU); }

inline PlantState<double> RandomState(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  PlantState<double> s;
  for (int k = 0; k < kPlantSize; ++k) s[k] = StateLow()[k] + (StateHigh()[k] - StateLow()[k]) * unit(*rng);
  return s;
}

/// RapidCheck generators of a state, a commanded torque (some beyond the default limits)
/// and a disturbance.
inline rc::Gen<PlantState<double>> GenState() {
  return rc::gen::map(rc::gen::container<std::vector<double>>(kPlantSize, Unit()),
                      [](const std::vector<double>& s) {
                        PlantState<double> x;
                        for (int k = 0; k < kPlantSize; ++k) {
                          x[k] = StateLow()[k] + (StateHigh()[k] - StateLow()[k]) * s[k];
                        }
                        return x;
                      });
}
inline rc::Gen<Torque<double>> GenTorque() {
  return rc::gen::map(rc::gen::container<std::vector<double>>(3, Uniform(-1.0, 1.0)),
                      [](const std::vector<double>& s) { return Torque<double>(400 * s[0], 200 * s[1], 200 * s[2]); });
}
inline rc::Gen<DisturbanceVec<double>> GenDisturbance() {
  return rc::gen::map(rc::gen::container<std::vector<double>>(5, Uniform(-50.0, 50.0)), [](const std::vector<double>& s) {
    return DisturbanceVec<double>(Eigen::Map<const DisturbanceVec<double>>(s.data()));
  });
}

inline SinusoidSignal Sine(double offset, double amplitude, double omega, double phase = 0.0) {
  SinusoidSignal s;
  s.offset = offset;
  s.terms.push_back({amplitude, omega, phase});
  return s;
}

/// Smooth sinusoidal disturbances (theory §1 wave class), `scale` times a base level.
inline VehicleDisturbance SineDisturbance(double scale, double horizon) {
  const SinusoidSignal channels[5] = {Sine(8 * scale, 6 * scale, 0.31), Sine(0, 10 * scale, 0.45, 0.2),
                                      Sine(-3 * scale, 7 * scale, 0.27, 1.0), Sine(0, 4 * scale, 0.6, 0.5),
                                      Sine(1 * scale, 3 * scale, 0.38, 2.0)};
  VehicleDisturbance d;
  for (int k = 0; k < 5; ++k) {
    d.bound[k] = 20.0 * std::max(scale, 1e-3);
    d.channel[k] = DisturbanceChannel(channels[k], d.bound[k], horizon);
  }
  return d;
}

/// Smooth torques well inside the default limits (no saturation).
inline OpenLoopController::Vehicle SineTorques(double scale) {
  OpenLoopController::Vehicle v;
  v.channel[0] = Sine(120 * scale, 80 * scale, 0.7);
  v.channel[1] = Sine(0, 15 * scale, 0.9, 0.3);
  v.channel[2] = Sine(5 * scale, 30 * scale, 0.5, 1.1);
  return v;
}

inline PlantState<double> MovingInitialState() {
  PlantState<double> s;
  s << 1.0, -2.0, 5.0, 0.3, 0.4, 1.5, 0.2, -0.1, 0.05, 0.1;
  return s;
}

/// `vehicles` AUVs (odd ones with quadratic damping) under sinusoidal torques and
/// disturbances scaled by `scale`; scale 0 is the free, undisturbed fleet.
inline OpenLoopSystem MakeOpenLoop(int vehicles, double scale, double horizon,
                                   const PlantState<double>& initial = MovingInitialState()) {
  Fleet fleet;
  OpenLoopController controller;
  for (int i = 0; i < vehicles; ++i) {
    VehicleConfig veh;
    veh.name = "auv" + std::to_string(i);
    if (i % 2 == 1) veh.params = QuadraticDampingParams();
    veh.initial = initial;
    veh.initial[plant::kY] += 10.0 * i;
    veh.disturbance = SineDisturbance(scale, horizon);
    fleet.push_back(veh);
    controller.vehicles.push_back(SineTorques(scale * (1.0 - 0.1 * i)));
  }
  return OpenLoopSystem(std::move(fleet), std::move(controller));
}

/// One observed step: time, stacked state and the probe at (t, y).
struct Sample {
  double t;
  Eigen::VectorXd y;
  FleetProbe probe;
};

/// Runs the system and returns every observed step (the final state included).
template <class System>
std::vector<Sample> Record(const System& sys, const IntegratorSettings& settings,
                           SimulationStats* stats = nullptr) {
  std::vector<Sample> samples;
  Eigen::VectorXd y = sys.InitialState();
  const SimulationStats s = Simulate(sys, &y, settings, [&](double t, const Eigen::VectorXd& yt,
                                                           const FleetProbe& probe, bool) {
    samples.push_back({t, yt, probe});
  });
  if (stats) *stats = s;
  return samples;
}

inline IntegratorSettings Rk4(double dt, double t_final) {
  IntegratorSettings st;
  st.method = IntegratorSettings::Method::kRk4;
  st.dt = dt;
  st.t_final = t_final;
  st.output_dt = t_final;
  return st;
}

}  // namespace test
}  // namespace auvform
