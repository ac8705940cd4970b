#pragma once
/// @file
/// Vector–Jacobian products of the closed loop of controller/closed_loop.hpp with the
/// formation controller, beside the right-hand side they transpose
/// (ClosedLoopSystem::CalcDerivative: controller → saturation → plant, for every vehicle)
/// and its after-step projection (ClosedLoopSystem::PostStep). Composed of the pieces'
/// own products (model/auv_dynamics_derivatives.hpp, controller/*_derivatives.hpp); the
/// worst-case search's adjoint sweeps RK4 over them (theory §7.3). Double only.

#include <vector>

#include "controller/closed_loop.hpp"
#include "controller/formation_controller.hpp"
#include "controller/transformation_derivatives.hpp"
#include "model/auv_dynamics_derivatives.hpp"

namespace auvform {

/// ȳ += (∂f/∂y)ᵀ k̄ for f = sys.CalcDerivative(t, ·) at y, and tau_w_bar[i] = (∂f/∂τ_w,i)ᵀ k̄,
/// the adjoint of vehicle i's disturbance (for a source whose τ_w depends on parameters).
/// The source's Params<double> must be the parameters f used.
template <class Source>
void AddClosedLoopVjp(const ClosedLoopSystem<FormationController, Source>& sys, double t,
                      const Eigen::VectorXd& y, const double* kbar, double* ybar,
                      std::vector<DisturbanceVec<double>>* tau_w_bar) {
  const FormationController& ctl = sys.controller();
  const FleetLayout& layout = sys.layout();
  const ReferenceSample ref = EvalReference(ctl.config().reference, t);
  tau_w_bar->assign(static_cast<std::size_t>(sys.vehicle_count()), DisturbanceVec<double>::Zero());
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    const VehicleConfig& veh = sys.fleet()[static_cast<std::size_t>(i)];
    const EstimateLayout l = ctl.Layout(i);
    const int po = layout.PlantOffset(i);
    const int co = l.size() > 0 ? layout.ControllerOffset(i) : 0;
    const VehicleForward<double> f = ctl.ForwardVehicle(i, ref, y, layout);
    // Plant (theory §1): x̄ and τ̄_s, τ̄_w from ḡ = k̄ of the plant states.
    double x_bar[kPlantSize] = {0};
    Torque<double> tau_s_bar = Torque<double>::Zero();
    const PlantState<double> x = y.segment<kPlantSize>(po);
    AddPlantDerivativeVjp(sys.source().template Params<double>(veh, i), x, TrigOfT1(f.s.T1),
                          kbar + po, x_bar, &tau_s_bar, &(*tau_w_bar)[static_cast<std::size_t>(i)]);
    const Torque<double> tau_c_bar = SaturateVjp(f.s.tau_c, veh.limits, tau_s_bar);
    ctl.AddVehicleVjp(i, f, y, layout, tau_c_bar, kbar + co, x_bar, ybar);
  }
}

/// The after-step projection's records of every vehicle at the state y it is applied to.
template <class Source>
void RecordClosedLoopProjection(const ClosedLoopSystem<FormationController, Source>& sys,
                                const Eigen::VectorXd& y, ProjectionRecord* rec) {
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    rec[i] = ProjectionRecord{};
    if (sys.controller().StateSize(i) == 0) continue;
    rec[i] = sys.controller().RecordProjection(i, y.data() + sys.layout().ControllerOffset(i));
  }
}

/// λ ← (∂P/∂y)ᵀ λ for the after-step projection P of every vehicle, given its records and
/// the state y after it.
template <class Source>
void AddClosedLoopProjectionVjp(const ClosedLoopSystem<FormationController, Source>& sys,
                                const ProjectionRecord* rec, const Eigen::VectorXd& y,
                                Eigen::VectorXd* lambda) {
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    if (sys.controller().StateSize(i) == 0) continue;
    const int co = sys.layout().ControllerOffset(i);
    sys.controller().AddProjectionVjp(i, rec[i], y.data() + co, lambda->data() + co);
  }
}

}  // namespace auvform
