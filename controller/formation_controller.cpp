#include "controller/formation_controller.hpp"
#include "controller/formation_controller-inl.hpp"
#include "common/arb_interval.hpp"

#include <random>
#include <sstream>
#include <stdexcept>

namespace auvform {
namespace {

void Require(bool ok, int vehicle, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument("vehicle " + std::to_string(vehicle) + ": " + what);
  }
}

void ValidateVehicle(const VehicleControlConfig& v, int i, int n) {
  Require(v.leader >= -1 && v.leader < n, i,
          "leader index " + std::to_string(v.leader) + " does not exist (vehicles 0.." +
              std::to_string(n - 1) + ")");
  Require(v.leader != i, i, "a vehicle cannot be its own leader");
  Require(v.L > 0, i, "L must be > 0 m");
  for (int k = 0; k < 3; ++k) {
    Require(v.kp[k] > 0 && v.kd[k] > 0 && v.lambda[k] > 0, i, "kp, kd and lambda must be > 0");
  }
  Require(v.epsilon > 0, i, "epsilon must be > 0");
  if (v.nn_enabled) {
    Require(v.hidden >= 1 && v.hidden <= kMaxHidden, i,
            "hidden must be in 1.." + std::to_string(kMaxHidden) + " when the NN is on");
    Require(v.gamma_w > 0 && v.gamma_v > 0 && v.w_max > 0 && v.v_max > 0, i,
            "gamma_w, gamma_v, w_max and v_max must be > 0");
    Require(v.kappa_w >= 0 && v.kappa_v >= 0, i, "kappa_w and kappa_v must be >= 0");
  }
  if (v.robust_enabled) {
    Require(v.gamma_rho > 0 && v.rho_max > 0 && v.kappa_rho >= 0, i,
            "gamma_rho and rho_max must be > 0, kappa_rho >= 0");
  }
}

/// Rejects a cycle in the leader graph, naming it.
void ValidateGraph(const std::vector<VehicleControlConfig>& vs) {
  const int n = static_cast<int>(vs.size());
  for (int start = 0; start < n; ++start) {
    std::vector<int> path{start};
    int cur = start;
    while (vs[static_cast<std::size_t>(cur)].leader >= 0) {
      cur = vs[static_cast<std::size_t>(cur)].leader;
      if (cur == start || static_cast<int>(path.size()) > n) {
        std::ostringstream s;
        s << "the formation graph has a cycle: ";
        for (int p : path) s << p << " -> ";
        s << cur;
        throw std::invalid_argument(s.str());
      }
      path.push_back(cur);
    }
  }
}

}  // namespace

FormationController::FormationController(FormationConfig config, const Fleet& fleet)
    : config_(std::move(config)) {
  const int n = static_cast<int>(config_.vehicles.size());
  if (n != static_cast<int>(fleet.size())) {
    throw std::invalid_argument("formation controller configured for " + std::to_string(n) +
                                " vehicles but the fleet has " + std::to_string(fleet.size()));
  }
  ValidateReference(config_.reference);
  for (int i = 0; i < n; ++i) ValidateVehicle(config_.vehicles[static_cast<std::size_t>(i)], i, n);
  ValidateGraph(config_.vehicles);
  for (const auto& v : config_.vehicles) {
    leader_L_.push_back(v.leader >= 0 ? config_.vehicles[static_cast<std::size_t>(v.leader)].L : 0.0);
  }
  for (const VehicleConfig& v : fleet) {
    nominal_.push_back(v.nominal ? *v.nominal : v.params);
    limits_.push_back(v.limits);
  }
}

void FormationController::InitState(int i, double* out) const {
  const EstimateLayout l = Layout(i);
  // Ŵ(0) = 0, V̂(0) ~ U[−0.5, 0.5] from the vehicle's seed, ρ̂(0) = 0 (theory §4.7).
  std::fill(out, out + l.size(), 0.0);
  if (l.nn) {
    std::mt19937_64 rng(vehicle(i).seed);
    std::uniform_real_distribution<double> uniform(-0.5, 0.5);
    double* V = out + l.v_offset();
    for (int k = 0; k < l.v_size(); ++k) V[k] = uniform(rng);
  }
}

std::string FormationController::StateName(int i, int k) const {
  const EstimateLayout l = Layout(i);
  std::ostringstream s;
  if (l.nn && k < l.v_offset()) {
    s << "W_hat[" << k % (l.hidden + 1) << "," << k / (l.hidden + 1) << "]";
  } else if (l.nn && k < l.v_offset() + l.v_size()) {
    const int j = k - l.v_offset();
    s << "V_hat[" << j % kNnInputs << "," << j / kNnInputs << "]";
  } else {
    s << "rho_hat";
  }
  return s.str();
}

// The law, compiled once per registered scalar (double, Interval, AutoDiff); every other
// translation unit sees only the declarations.
#define AUVFORM_INSTANTIATE_FORMATION_CONTROLLER(T)                                        \
  template void RescaleToBall<T>(T*, int, double);                                        \
  template Eigen::Matrix<T, kNnInputs, 1> BuildNnInput<T>(                                \
      const VehicleSignals<T>&, const PlantState<T>&, const Eigen::Vector3d&);            \
  template void FormationController::ProjectEstimates<T>(int, T*) const;                  \
  template AdaptiveTerms<T> FormationController::CalcAdaptiveTerms<T>(                    \
      int, const ReferenceSample&, const VecX<T>&, const FleetLayout&,                    \
      const VehicleSignals<T>&) const;                                                    \
  template FormationTarget<T> FormationController::CalcTarget<T>(                         \
      int, const ReferenceSample&, const VecX<T>&, const FleetLayout&) const;             \
  template VehicleSignals<T> FormationController::CalcSignals<T>(                         \
      int, const ReferenceSample&, const VecX<T>&, const FleetLayout&) const;             \
  template Vec3<T> FormationController::CalcCompensation<T>(                               \
      int, const ReferenceSample&, const VecX<T>&, const FleetLayout&,                    \
      const VehicleSignals<T>&, const Torque<T>&) const;                                  \
  template VehicleForward<T> FormationController::ForwardVehicle<T>(                      \
      int, const ReferenceSample&, const VecX<T>&, const FleetLayout&, T*) const;         \
  template Torque<T> FormationController::CalcVehicle<T>(                                 \
      int, double, const VecX<T>&, const FleetLayout&, VecX<T>*, VehicleProbe*) const;
AUVFORM_FOR_EACH_SCALAR(AUVFORM_INSTANTIATE_FORMATION_CONTROLLER)
#undef AUVFORM_INSTANTIATE_FORMATION_CONTROLLER

// The error signals in the checker's second arithmetic: V_e(0) in Arb (verification/inputs.cpp).
template VehicleSignals<ArbInterval> FormationController::CalcSignals<ArbInterval>(
    int, const ReferenceSample&, const VecX<ArbInterval>&, const FleetLayout&) const;

}  // namespace auvform
