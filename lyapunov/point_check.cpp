#include "lyapunov/point_check.hpp"

#include <algorithm>
#include <cmath>

#include "model/auv_dynamics.hpp"

namespace auvform {
namespace lyapunov {
namespace {

/// A directional-derivative AutoDiff scalar: value v, derivative d in direction 0.
AutoDiff Directional(double v, double d) {
  AutoDiff a(v);
  a.derivatives()[0] = d;
  return a;
}

double Derivative(const AutoDiff& a) { return a.derivatives()[0]; }

}  // namespace

double IdentityTerms::AbsSum() const {
  return std::fabs(error_decay) + std::fabs(damping) + std::fabs(nn) + std::fabs(model) +
         std::fabs(robust) + std::fabs(saturation) + std::fabs(compensation);
}

PointEvaluator::PointEvaluator(const Fleet& fleet, const FormationConfig& config,
                               SecondOrderModelFn model)
    : system_(fleet, FormationController(config, fleet)), model_(model) {}

PlantState<double> PointEvaluator::PlantDerivative(int j, const Eigen::VectorXd& y,
                                                   const VehicleProbe& p,
                                                   bool with_disturbance) const {
  const VehicleConfig& veh = system_.fleet()[static_cast<std::size_t>(j)];
  const PlantState<double> x = y.segment<kPlantSize>(layout().PlantOffset(j));
  const DisturbanceVec<double> tau_w =
      with_disturbance ? p.tau_w : DisturbanceVec<double>::Zero().eval();
  return CalcPlantDerivative(veh.params, x, p.tau_s, tau_w);
}

InstantInputs PointEvaluator::Prepare(double t, const Eigen::VectorXd& y,
                                      const FleetProbe& probe) const {
  InstantInputs in;
  in.t = t;
  in.ref = EvalReference(controller().config().reference, t);
  in.y = &y;
  in.probe = &probe;
  in.y_dot = Eigen::VectorXd::Zero(y.size());
  in.y_dot_free = Eigen::VectorXd::Zero(y.size());
  for (int j = 0; j < system_.vehicle_count(); ++j) {
    const VehicleProbe& p = probe[static_cast<std::size_t>(j)];
    const int off = layout().PlantOffset(j);
    in.y_dot.segment<kPlantSize>(off) = PlantDerivative(j, y, p, true);
    in.y_dot_free.segment<kPlantSize>(off) = PlantDerivative(j, y, p, false);
  }
  // r and V_e depend on plant states only, so the controller slots carry no direction.
  in.y_ad.resize(y.size());
  for (Eigen::Index k = 0; k < y.size(); ++k) in.y_ad[k] = Directional(y[k], in.y_dot[k]);
  return in;
}

void PointEvaluator::EvaluateAutoDiff(int i, const InstantInputs& in, PointCheck* out) const {
  const VehicleControlConfig& cfg = controller().vehicle(i);
  const VehicleConfig& veh = system_.fleet()[static_cast<std::size_t>(i)];
  const VehicleSignals<AutoDiff> sa =
      controller().CalcSignals<AutoDiff>(i, in.ref, in.y_ad, layout());
  // Explicit time dependence through the reference (a vehicle following ζ_r):
  // ∂e/∂t = −ζ̇_r, ∂r/∂t = −ζ̈_r − Λ s′(e) ζ̇_r.
  Vec3<AutoDiff> e = sa.e, r = sa.r;
  if (cfg.leader < 0) {
    for (int k = 0; k < 3; ++k) {
      const double ds = 1.0 - math::Square(std::tanh(sa.e[k].value()));
      e[k].derivatives()[0] -= in.ref.velocity[k];
      r[k].derivatives()[0] -= in.ref.acceleration[k] + cfg.lambda[k] * ds * in.ref.velocity[k];
    }
  }
  const Eigen::Vector3d lm = CalcLambdaM<double>(veh.params, cfg.L);
  const Vec3<AutoDiff> lambda_m = lm.cast<AutoDiff>();
  const Mat3<AutoDiff> M = CalcInertiaM(sa.T1, lambda_m);
  Eigen::Matrix3d m_val, m_dot;
  Eigen::Vector3d r_val, r_dot;
  for (int a = 0; a < 3; ++a) {
    r_val[a] = r[a].value();
    r_dot[a] = Derivative(r[a]);
    for (int b = 0; b < 3; ++b) {
      m_val(a, b) = M(a, b).value();
      m_dot(a, b) = Derivative(M(a, b));
    }
  }
  // F_sim = τ_ζ − Mṙ − ½Ṁr with τ_ζ = J⁻ᵀτ_s, the applied torque (theory §3).
  const VehicleProbe& p = (*in.probe)[static_cast<std::size_t>(i)];
  const Eigen::Vector3d tau_zeta = CalcOutputForce(out->signals.T1, p.tau_s, cfg.L);
  out->f_sim = tau_zeta - m_val * r_dot - 0.5 * m_dot * r_val;
  // dV_e/dt along f, V_e = ½rᵀMr + Σ k_pk ln cosh e_k (theory §5).
  AutoDiff v_e(0.0);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      const AutoDiff term = AutoDiff(0.5) * r[a] * M(a, b) * r[b];
      v_e += term;
    }
    const AutoDiff potential = AutoDiff(cfg.kp[a]) * math::LogCosh(e[a]);
    v_e += potential;
  }
  out->dvdt_ad = Derivative(v_e);
}

IdentityTerms PointEvaluator::CalcIdentity(int i, const InstantInputs& in,
                                           const PointCheck& pc) const {
  const VehicleControlConfig& cfg = controller().vehicle(i);
  const VehicleSignals<double>& s = pc.signals;
  const VehicleProbe& p = (*in.probe)[static_cast<std::size_t>(i)];
  IdentityTerms terms;
  for (int k = 0; k < 3; ++k) {
    terms.error_decay -= cfg.kp[k] * cfg.lambda[k] * s.tanh_e[k] * s.tanh_e[k];
    terms.damping -= s.r[k] * cfg.kd[k] * s.tanh_r[k];
    terms.robust -= pc.adaptive.rho_hat * s.r[k] * std::tanh(s.r[k] / cfg.epsilon);
  }
  terms.nn = s.r.dot(pc.adaptive.nn_output);
  terms.model = -s.r.dot(pc.f_model);
  const Torque<double> excess = p.tau_s - p.tau_c;
  terms.saturation = s.r.dot(CalcOutputForce(s.T1, excess, cfg.L));
  terms.compensation = s.r.dot(pc.compensation);
  return terms;
}

PointCheck PointEvaluator::Evaluate(int i, const InstantInputs& in) const {
  const VehicleControlConfig& cfg = controller().vehicle(i);
  const VehicleConfig& veh = system_.fleet()[static_cast<std::size_t>(i)];
  const Eigen::VectorXd& y = *in.y;
  PointCheck pc;
  pc.signals = controller().CalcSignals<double>(i, in.ref, y, layout());
  pc.adaptive = EvalAdaptiveTerms(controller(), i, in.ref, pc.signals, y, layout());
  const int off = layout().PlantOffset(i);
  const PlantState<double> x = y.segment<kPlantSize>(off);
  const VehicleProbe& p = (*in.probe)[static_cast<std::size_t>(i)];
  const SecondOrderModel model = model_(
      veh.params, cfg, pc.signals, x, in.y_dot.segment<kPlantSize>(off), p.tau_w,
      CalcTargetAcceleration(controller(), i, in.ref, y, in.y_dot, layout()));
  const SecondOrderModel model_free = model_(
      veh.params, cfg, pc.signals, x, in.y_dot_free.segment<kPlantSize>(off),
      DisturbanceVec<double>::Zero(),
      CalcTargetAcceleration(controller(), i, in.ref, y, in.y_dot_free, layout()));
  pc.M = model.M;
  pc.f_model = model.F;
  pc.f_free = model_free.F;
  if (cfg.compensation) {
    // F̂ as the law computed it: a follower's reads its leader's applied torque, which the
    // probe holds (the same sat(τ_c,j) the law recomputes).
    const Torque<double> leader_tau =
        cfg.leader >= 0 ? (*in.probe)[static_cast<std::size_t>(cfg.leader)].tau_s
                        : Torque<double>::Zero().eval();
    pc.compensation = controller().CalcCompensation<double>(i, in.ref, y, layout(), pc.signals,
                                                            leader_tau);
  }
  EvaluateAutoDiff(i, in, &pc);
  pc.f_residual = (pc.f_model - pc.f_sim).norm() /
                  std::max({pc.f_model.norm(), pc.f_sim.norm(), kForceFloor});
  pc.v_e = 0.5 * pc.signals.r.dot(pc.M * pc.signals.r);
  for (int k = 0; k < 3; ++k) pc.v_e += cfg.kp[k] * math::LogCosh(pc.signals.e[k]);
  pc.identity = CalcIdentity(i, in, pc);
  pc.dvdt_residual = std::fabs(pc.dvdt_ad - pc.identity.Sum()) /
                     std::max({std::fabs(pc.dvdt_ad), pc.identity.AbsSum(), kPowerFloor});
  return pc;
}

double PointEvaluator::CalcVe(int i, double t, const Eigen::VectorXd& y) const {
  const VehicleControlConfig& cfg = controller().vehicle(i);
  const VehicleSignals<double> s = controller().CalcSignals<double>(i, t, y, layout());
  const Eigen::Vector3d lm = CalcLambdaM<double>(system_.fleet()[static_cast<std::size_t>(i)].params, cfg.L);
  double v = 0.5 * s.r.dot(CalcInertiaM(s.T1, lm) * s.r);
  for (int k = 0; k < 3; ++k) v += cfg.kp[k] * math::LogCosh(s.e[k]);
  return v;
}

}  // namespace lyapunov
}  // namespace auvform
