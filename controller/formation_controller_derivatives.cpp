// Vector–Jacobian products of the formation law (controller/formation_controller.hpp,
// theory §§2–4), beside the forwards they transpose: each piece in reverse order of
// FormationController::ForwardVehicle — τ_c = Jᵀτ_ζ,c → robust term and ρ̂ law → NN term
// and the Ŵ, V̂ laws → NN input x̄ → PD term and error signals → output point and velocity
// of the vehicle and of its leader — and the after-step projection. Double only; the
// branches are those the forward took, read from its record. Checked against forward
// AutoDiff of each forward (tests/controller/law_derivatives_test.cpp) and, composed, by
// the worst-case search's adjoint against ADOL-C's tape (tests/adversary/adjoint_test.cpp).
#include <algorithm>
#include <cmath>
#include <vector>

#include "common/scalar.hpp"
#include "controller/formation_controller.hpp"
#include "controller/nn_term_derivatives.hpp"
#include "controller/robust_term_derivatives.hpp"
#include "controller/transformation_derivatives.hpp"

namespace auvform {

void AddNnInputVjp(const NnInput<double>& xbar_bar, SignalsBar* s_bar, double* x_bar) {
  // x̄ = [1; s(e); ė; ζ̇_d; a_ff; sθ; cθ; sψ; cψ; u; v; w; q; r] (BuildNnInput).
  for (int k = 0; k < 3; ++k) {
    s_bar->tanh_e[k] += xbar_bar[1 + k];
    s_bar->e_dot[k] += xbar_bar[4 + k];
    s_bar->target_velocity[k] += xbar_bar[7 + k];
  }
  s_bar->T1(2, 0) -= xbar_bar[13];  // sθ = −T₁(2,0)
  s_bar->T1(2, 2) += xbar_bar[14];  // cθ = T₁(2,2)
  s_bar->T1(0, 1) -= xbar_bar[15];  // sψ = −T₁(0,1)
  s_bar->T1(1, 1) += xbar_bar[16];  // cψ = T₁(1,1)
  for (int k = 0; k < 5; ++k) x_bar[plant::kU + k] += xbar_bar[17 + k];
}

void FormationController::AddVehicleVjp(int i, const VehicleForward<double>& f,
                                        const VecX<double>& y, const FleetLayout& layout,
                                        const Torque<double>& tau_c_bar,
                                        const double* dstate_bar, double* x_bar,
                                        double* ybar) const {
  const VehicleControlConfig& cfg = vehicle(i);
  const EstimateLayout l = Layout(i);
  const int po = layout.PlantOffset(i);
  const int co = l.size() > 0 ? layout.ControllerOffset(i) : 0;
  const VehicleSignals<double>& s = f.s;
  // τ_c = Jᵀτ_ζ,c with τ_ζ,c = PD + NN − ρ̂ tanh(r/ϵ): each term sees τ̄_ζ,c.
  SignalsBar bar;
  Eigen::Vector3d tz_bar;
  BodyTorqueVjp(s.T1, s.tau_zeta_c, cfg.L, tau_c_bar, &tz_bar, &bar.T1);
  if (l.robust) {
    AddRobustTermVjp(cfg, f.robust, s.r, tz_bar, dstate_bar[l.rho_offset()], &bar.r,
                     &ybar[co + l.rho_offset()]);
  }
  if (l.nn) {
    NnInput<double> xbar_bar = NnInput<double>::Zero();
    auto nn = [&](const auto& term) {
      AddNnTermVjp(cfg, term, f.adaptive.xbar, s.r, tz_bar, dstate_bar + l.w_offset(),
                   dstate_bar + l.v_offset(), ybar + co + l.w_offset(),
                   ybar + co + l.v_offset(), &xbar_bar, &bar.r);
    };
    if (f.nn10) nn(*f.nn10);
    if (f.nnd) nn(*f.nnd);
    AddNnInputVjp(xbar_bar, &bar, x_bar);
  }
  if (cfg.compensation) AddCompensationVjp(i, f, y, layout, tz_bar, x_bar, ybar);
  bar.tau_zeta_pd = tz_bar;
  for (int k = 0; k < kPlantSize; ++k) ybar[po + k] += x_bar[k];
  AddSignalsVjp(i, y, layout, s, bar, ybar);
}

namespace {

/// ȳ += the adjoint of e = ζ − ζ_d, ė = ζ̇ − ζ̇_d given ē, ė̄, an extra adjoint of ζ̇_d and
/// of T₁: onto the plant of vehicle i (its ζ, ζ̇) and, through the target, of its leader.
void AddErrorSignalsVjp(const FormationController& ctl, int i, const VecX<double>& y,
                        const FleetLayout& layout, const VehicleSignals<double>& s,
                        const Eigen::Vector3d& ebar, const Eigen::Vector3d& edot_bar,
                        const Eigen::Vector3d& tvel_extra, const Eigen::Matrix3d& T1bar,
                        double* ybar) {
  const VehicleControlConfig& cfg = ctl.vehicle(i);
  const int po = layout.PlantOffset(i);
  const PlantState<double> x = y.segment<kPlantSize>(po);
  AddOutputVjp(x, s.T1, cfg.L, ebar, edot_bar, T1bar, ybar + po);
  if (cfg.leader < 0) return;  // ζ_d, ζ̇_d from the reference: constants
  ctl.AddTargetVjp(i, y, layout, -ebar, tvel_extra - edot_bar, ybar);
}

}  // namespace

void FormationController::AddSignalsVjp(int i, const VecX<double>& y,
                                        const FleetLayout& layout,
                                        const VehicleSignals<double>& s, const SignalsBar& bar,
                                        double* ybar) const {
  const VehicleControlConfig& cfg = vehicle(i);
  Eigen::Vector3d tanh_e_bar = bar.tanh_e, tanh_r_bar = bar.tanh_r, r_bar = bar.r;
  Eigen::Vector3d edot_bar = bar.e_dot;
  // τ_ζ,c's PD part −K_p tanh e − K_d tanh r, r = ė + Λ tanh e.
  for (int k = 0; k < 3; ++k) {
    tanh_e_bar[k] -= cfg.kp[k] * bar.tau_zeta_pd[k];
    tanh_r_bar[k] -= cfg.kd[k] * bar.tau_zeta_pd[k];
    r_bar[k] += tanh_r_bar[k] * (1.0 - s.tanh_r[k] * s.tanh_r[k]);
    edot_bar[k] += r_bar[k];
    tanh_e_bar[k] += cfg.lambda[k] * r_bar[k];
  }
  Eigen::Vector3d ebar;
  for (int k = 0; k < 3; ++k) ebar[k] = tanh_e_bar[k] * (1.0 - s.tanh_e[k] * s.tanh_e[k]);
  AddErrorSignalsVjp(*this, i, y, layout, s, ebar, edot_bar, bar.target_velocity, bar.T1, ybar);
}

void FormationController::AddErrorVjp(int i, const VecX<double>& y, const FleetLayout& layout,
                                      const VehicleSignals<double>& s,
                                      const Eigen::Vector3d& e_bar, double* ybar) const {
  AddErrorSignalsVjp(*this, i, y, layout, s, e_bar, Eigen::Vector3d::Zero(),
                     Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero(), ybar);
}

void FormationController::AddTargetVjp(int i, const VecX<double>& y, const FleetLayout& layout,
                                       const Eigen::Vector3d& position_bar,
                                       const Eigen::Vector3d& velocity_bar,
                                       double* ybar) const {
  const VehicleControlConfig& cfg = vehicle(i);
  if (cfg.leader < 0) return;  // the reference's target: no state enters
  const int pj = layout.PlantOffset(cfg.leader);
  const PlantState<double> xj = y.segment<kPlantSize>(pj);
  const double Lj = leader_L_[static_cast<std::size_t>(i)];
  const Eigen::Matrix3d T1j = CalcRotationT1(xj[plant::kTheta], xj[plant::kPsi]);
  Eigen::Matrix3d T1j_bar = Eigen::Matrix3d::Zero();
  if (cfg.rotating_offset) {
    // Δ = R_z(ψ_j) Δᵇ with cψ = T₁(1,1), sψ = −T₁(0,1); Δ̇ = (r_j / cθ_j) [−Δ₂, Δ₁, 0].
    const double cp = T1j(1, 1), sp = -T1j(0, 1), cth = T1j(2, 2);
    const Eigen::Vector3d& d = cfg.offset;
    const Eigen::Vector3d rot(cp * d[0] - sp * d[1], sp * d[0] + cp * d[1], d[2]);
    const double yaw_rate = xj[plant::kR] / cth;
    Eigen::Vector3d rot_bar = position_bar;
    rot_bar[1] -= velocity_bar[0] * yaw_rate;
    rot_bar[0] += velocity_bar[1] * yaw_rate;
    const double yaw_bar = -velocity_bar[0] * rot[1] + velocity_bar[1] * rot[0];
    ybar[pj + plant::kR] += yaw_bar / cth;
    T1j_bar(2, 2) -= yaw_bar * xj[plant::kR] / (cth * cth);
    const double cp_bar = rot_bar[0] * d[0] + rot_bar[1] * d[1];
    const double sp_bar = -rot_bar[0] * d[1] + rot_bar[1] * d[0];
    T1j_bar(1, 1) += cp_bar;
    T1j_bar(0, 1) -= sp_bar;
  }
  AddOutputVjp(xj, T1j, Lj, position_bar, velocity_bar, T1j_bar, ybar + pj);
}

void FormationController::AddCompensationVjp(int i, const VehicleForward<double>& f,
                                             const VecX<double>& y, const FleetLayout& layout,
                                             const Eigen::Vector3d& compensation_bar,
                                             double* x_bar, double* ybar) const {
  const VehicleControlConfig& cfg = vehicle(i);
  const int po = layout.PlantOffset(i);
  const bool follower = cfg.leader >= 0;
  const int pj = follower ? layout.PlantOffset(cfg.leader) : -1;
  // F̂ reads vehicle i's plant state, and a follower's also its leader's plant state and
  // applied torque: 10 or 23 inputs, differentiated forward in chunks of kAutoDiffChunk
  // directions (F̂ is a few hundred operations; its Jacobian is 3 × 23 at most).
  const int inputs = follower ? 2 * kPlantSize + 3 : kPlantSize;
  double grad[2 * kPlantSize + 3] = {};
  VecX<AutoDiff> y_ad = y.cast<AutoDiff>();
  for (int start = 0; start < inputs; start += kAutoDiffChunk) {
    for (int k = 0; k < kPlantSize; ++k) {
      y_ad[po + k].derivatives().setZero();
      if (follower) y_ad[pj + k].derivatives().setZero();
    }
    Torque<AutoDiff> tau_ad;
    for (int k = 0; k < 3; ++k) {
      tau_ad[k] = AutoDiff(f.leader_tau_applied[k]);
      tau_ad[k].derivatives().setZero();
    }
    for (int d = 0; d < kAutoDiffChunk && start + d < inputs; ++d) {
      const int n = start + d;
      if (n < kPlantSize) {
        y_ad[po + n].derivatives()[d] = 1.0;
      } else if (n < 2 * kPlantSize) {
        y_ad[pj + n - kPlantSize].derivatives()[d] = 1.0;
      } else {
        tau_ad[n - 2 * kPlantSize].derivatives()[d] = 1.0;
      }
    }
    const VehicleSignals<AutoDiff> s = CalcSignals<AutoDiff>(i, f.ref, y_ad, layout);
    const Vec3<AutoDiff> F = CalcCompensation<AutoDiff>(i, f.ref, y_ad, layout, s, tau_ad);
    for (int d = 0; d < kAutoDiffChunk && start + d < inputs; ++d) {
      for (int k = 0; k < 3; ++k) grad[start + d] += compensation_bar[k] * F[k].derivatives()[d];
    }
  }
  for (int k = 0; k < kPlantSize; ++k) x_bar[k] += grad[k];
  if (!follower) return;
  for (int k = 0; k < kPlantSize; ++k) ybar[pj + k] += grad[kPlantSize + k];
  // τ_s,j = sat(τ_c,j): the branch the forward took (math::Clamp passes τ_c at the limits).
  const int j = cfg.leader;
  const Eigen::Vector3d lim = limits(j).AsVector();
  Torque<double> tau_c_bar = Torque<double>::Zero();
  for (int k = 0; k < 3; ++k) {
    const double tc = f.leader->s.tau_c[k];
    if (tc <= lim[k] && tc >= -lim[k]) tau_c_bar[k] = grad[2 * kPlantSize + k];
  }
  // The leader's law at the same (ref, y), its estimates' rates unread here.
  std::vector<double> no_rates(static_cast<std::size_t>(std::max(1, StateSize(j))), 0.0);
  double leader_x_bar[kPlantSize] = {};
  AddVehicleVjp(j, *f.leader, y, layout, tau_c_bar, no_rates.data(), leader_x_bar, ybar);
}

ProjectionRecord FormationController::RecordProjection(int i, const double* state) const {
  const EstimateLayout l = Layout(i);
  const VehicleControlConfig& cfg = vehicle(i);
  ProjectionRecord r;
  // RescaleToBall's and Clamp's tests.
  auto factor = [](const double* a, int n, double max) {
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 1>> v(a, n);
    const double norm2 = v.squaredNorm();
    return norm2 <= max * max ? 0.0 : max / std::sqrt(norm2);
  };
  if (l.nn) {
    r.w_factor = factor(state + l.w_offset(), l.w_size(), cfg.w_max);
    r.v_factor = factor(state + l.v_offset(), l.v_size(), cfg.v_max);
  }
  if (l.robust) {
    const double rho = state[l.rho_offset()];
    r.rho_clamped = rho > cfg.rho_max || rho < 0.0;
  }
  return r;
}

void FormationController::AddProjectionVjp(int i, const ProjectionRecord& rec,
                                           const double* state_after, double* lambda) const {
  const EstimateLayout l = Layout(i);
  // a_out = s a_in with s = M/‖a_in‖: ā_in = s (ā_out − (a_outᵀā_out / ‖a_out‖²) a_out).
  auto rescale = [&](int off, int n, double s) {
    if (s == 0.0) return;
    const Eigen::Map<const Eigen::VectorXd> a(state_after + off, n);
    Eigen::Map<Eigen::VectorXd> abar(lambda + off, n);
    const double f = a.dot(abar) / a.squaredNorm();
    abar = s * (abar - f * a);
  };
  if (l.nn) {
    rescale(l.w_offset(), l.w_size(), rec.w_factor);
    rescale(l.v_offset(), l.v_size(), rec.v_factor);
  }
  if (l.robust && rec.rho_clamped) lambda[l.rho_offset()] = 0.0;
}

}  // namespace auvform
