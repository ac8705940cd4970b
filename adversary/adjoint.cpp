// The hand-derived discrete adjoint of J(p) (docs/theory.md §7.3): the exact gradient of
// the RK4-discretised objective, swept backwards step by step through the transposed
// Jacobian of every stage of every step.
//
// One vector–Jacobian product of the closed loop's right-hand side per RK4 stage,
// ȳ += (∂f/∂y)ᵀ k̄ and p̄ += (∂f/∂p)ᵀ k̄, written by hand for each piece of theory §§1–4 in
// reverse order: plant → saturation → τ_c = Jᵀτ_ζ,c → robust term and ρ̂ law → the NN
// output and the Ŵ, V̂ tuning laws with their projection → NN input x̄ → the error
// signals → the output point ζ and velocity ζ̇ of the vehicle and of its leader. Branches
// (saturation, ball scales, projection, clamps, the ρ̂ law's blocking) are those the double
// run takes: each piece is recomputed at the stored stage state with the same code, so the
// same decisions. The after-step projection (rescale to the balls, clamp of ρ̂) has its own
// adjoint between steps. The stage states come from a first double run (all of them when
// they fit the memory cap, otherwise block by block from stored block-start states).
// Checked against ADOL-C's tape and forward AutoDiff in tests/adversary/adjoint_test.cpp.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "adversary/adjoint.hpp"
#include "adversary/problem-inl.hpp"
#include "adversary/problem.hpp"
#include "adversary/simulation.hpp"
#include "controller/transformation.hpp"

namespace auvform {
namespace adversary {

namespace {

using NnVector = Eigen::Matrix<double, kNnInputs, 1>;
using DoubleSystem = AdversarialSystem<double>;

/// ∂T₁/∂θ and ∂T₁/∂ψ contracted with T̄₁: adds to θ̄ and ψ̄ (T₁ = R_z(ψ) R_y(θ); its
/// entries hold cθ, sθ, cψ, sψ, so no trigonometric function is evaluated again).
void RotationAdjoint(const Eigen::Matrix3d& T1, const Eigen::Matrix3d& T1bar, double* theta_bar,
                     double* psi_bar) {
  const double ct = T1(2, 2), st = -T1(2, 0);
  const double cp = T1(1, 1), sp = -T1(0, 1);
  // T₁ = [[cp ct, −sp, st cp], [sp ct, cp, st sp], [−st, 0, ct]].
  *theta_bar += T1bar(0, 0) * (-cp * st) + T1bar(0, 2) * (ct * cp) + T1bar(1, 0) * (-sp * st) +
                T1bar(1, 2) * (ct * sp) + T1bar(2, 0) * (-ct) + T1bar(2, 2) * (-st);
  *psi_bar += T1bar(0, 0) * (-sp * ct) + T1bar(0, 1) * (-cp) + T1bar(0, 2) * (-st * sp) +
              T1bar(1, 0) * (cp * ct) + T1bar(1, 1) * (-sp) + T1bar(1, 2) * (st * cp);
}

/// Adjoint of ζ = η₁ + L T₁e₁ and ζ̇ = T₁ g, g = [u, v + L r, w − L q] (theory §2), plus
/// whatever T̄₁ already holds: adds to the plant adjoint x̄ of the vehicle.
void OutputAdjoint(const PlantState<double>& x, const Eigen::Matrix3d& T1, double L, const Eigen::Vector3d& zeta_bar,
                   const Eigen::Vector3d& zeta_dot_bar, Eigen::Matrix3d T1bar, double* xbar) {
  using namespace plant;
  const Eigen::Vector3d g = CalcOutputBodyVelocity(x, L);
  for (int k = 0; k < 3; ++k) {
    xbar[kX + k] += zeta_bar[k];
    T1bar(k, 0) += L * zeta_bar[k];
  }
  T1bar += zeta_dot_bar * g.transpose();
  const Eigen::Vector3d gbar = T1.transpose() * zeta_dot_bar;
  xbar[kU] += gbar[0];
  xbar[kV] += gbar[1];
  xbar[kR] += L * gbar[1];
  xbar[kW] += gbar[2];
  xbar[kQ] -= L * gbar[2];
  RotationAdjoint(T1, T1bar, &xbar[kTheta], &xbar[kPsi]);
}

/// The NN term and tuning laws of one vehicle (FormationController::CalcNnTermSized),
/// recomputed at a stage state with the same expressions, and their adjoint.
template <int NH>
class NnAdjoint {
 public:
  static constexpr int kRowsW = NH == Eigen::Dynamic ? Eigen::Dynamic : NH + 1;
  static constexpr int kMaxRowsW = NH == Eigen::Dynamic ? kMaxHidden + 1 : NH + 1;
  static constexpr int kMaxNh = NH == Eigen::Dynamic ? kMaxHidden : NH;
  using HiddenVec = Eigen::Matrix<double, NH, 1, 0, kMaxNh, 1>;
  using HiddenBarVec = Eigen::Matrix<double, kRowsW, 1, 0, kMaxRowsW, 1>;
  using WMat = Eigen::Matrix<double, kRowsW, 3, 0, kMaxRowsW, 3>;
  using VMat = Eigen::Matrix<double, kNnInputs, NH, 0, kNnInputs, kMaxNh>;
  using WMap = Eigen::Map<const Eigen::Matrix<double, kRowsW, 3>>;
  using VMap = Eigen::Map<const Eigen::Matrix<double, kNnInputs, NH>>;

  /// The forward pass at the estimates `state`: returns sw Ŵᵀσ̄, as the law computes it.
  NnAdjoint(const VehicleControlConfig& cfg, const EstimateLayout& l, const double* state,
            const NnVector& xbar, const Eigen::Vector3d& r)
      : cfg_(cfg),
        l_(l),
        nh_(cfg.hidden),
        W_(state + l.w_offset(), nh_ + 1, 3),
        V_(state + l.v_offset(), kNnInputs, nh_),
        xbar_(xbar),
        r_(r) {
    w2_ = W_.squaredNorm();
    v2_ = V_.squaredNorm();
    sw_ = BallScale(w2_, cfg.w_max);
    sv_ = BallScale(v2_, cfg.v_max);
    z_.resize(nh_);
    ds_.resize(nh_);
    sb_.resize(nh_ + 1);
    EvalHiddenLayer(V_, sv_, xbar_, &z_, &sb_, &ds_);
    out_ = sw_ * (W_.transpose() * sb_);
  }
  const Eigen::Vector3d& output() const { return out_; }

  /// Given ō (adjoint of the output) and the adjoints of Ŵ̇, V̂̇ (dstate_bar, the law's
  /// projected rates): adds to the estimates' adjoint state_bar, to x̄'s and to r's.
  void Reverse(const Eigen::Vector3d& out_bar, const double* dstate_bar, double* state_bar, NnVector* xbar_bar,
               Eigen::Vector3d* r_bar) const {
    const int nh = nh_;
    const double gw = -cfg_.gamma_w, gv = -cfg_.gamma_v;
    // Forward of the laws, as CalcNnTermSized writes them.
    HiddenBarVec a(nh + 1);
    a[0] = 1.0;
    a.tail(nh) = sb_.tail(nh) - ds_.cwiseProduct(z_);
    const HiddenVec c = W_.bottomRows(nh) * r_;
    const HiddenVec b = sw_ * c.cwiseProduct(ds_);
    WMat dW(nh + 1, 3);
    VMat dV(kNnInputs, nh);
    dW = (-cfg_.gamma_w * cfg_.kappa_w * sw_) * W_;
    dW.noalias() += (gw * a) * r_.transpose();
    dV = (-cfg_.gamma_v * cfg_.kappa_v * sv_) * V_;
    dV.noalias() += xbar_ * (gv * b).transpose();

    WMat Wbar = WMat::Zero(nh + 1, 3);
    VMat Vbar = VMat::Zero(kNnInputs, nh);
    double w2bar = 0.0, v2bar = 0.0, swbar = 0.0, svbar = 0.0;
    WMat dWbar = Eigen::Map<const Eigen::Matrix<double, kRowsW, 3>>(dstate_bar + l_.w_offset(), nh + 1, 3);
    VMat dVbar = Eigen::Map<const Eigen::Matrix<double, kNnInputs, NH>>(dstate_bar + l_.v_offset(), kNnInputs, nh);
    // Projection Y − (tr(ÂᵀY)/‖Â‖²) Â on or past the boundary with tr > 0 (theory §4).
    auto project = [](const auto& A, const auto& dA, double norm2, double max, auto* Abar,
                      auto* dAbar, double* norm2bar) {
      if (!(norm2 >= max * max)) return;
      const double tr = A.cwiseProduct(dA).sum();
      if (!(tr > 0.0)) return;
      const double f = tr / norm2;
      const double fbar = -A.cwiseProduct(*dAbar).sum();
      *Abar -= f * *dAbar;
      const double trbar = fbar / norm2;
      *norm2bar -= fbar * f / norm2;
      *Abar += trbar * dA;
      *dAbar += trbar * A;
    };
    project(W_, dW, w2_, cfg_.w_max, &Wbar, &dWbar, &w2bar);
    project(V_, dV, v2_, cfg_.v_max, &Vbar, &dVbar, &v2bar);
    // dŴ = −γκ sw Ŵ + (−γ a) rᵀ;  dV̂ = −γκ sv V̂ + x̄ (−γ b)ᵀ.
    Wbar += (-cfg_.gamma_w * cfg_.kappa_w * sw_) * dWbar;
    swbar += -cfg_.gamma_w * cfg_.kappa_w * W_.cwiseProduct(dWbar).sum();
    const HiddenBarVec abar = gw * (dWbar * r_);
    *r_bar += gw * (dWbar.transpose() * a);
    Vbar += (-cfg_.gamma_v * cfg_.kappa_v * sv_) * dVbar;
    svbar += -cfg_.gamma_v * cfg_.kappa_v * V_.cwiseProduct(dVbar).sum();
    *xbar_bar += dVbar * (gv * b);
    const HiddenVec bbar = gv * (dVbar.transpose() * xbar_);
    // b = sw c∘σ′, c = Ŵ₁: r.
    swbar += bbar.cwiseProduct(c).cwiseProduct(ds_).sum();
    const HiddenVec cbar = sw_ * bbar.cwiseProduct(ds_);
    HiddenVec dsbar = sw_ * bbar.cwiseProduct(c);
    Wbar.bottomRows(nh) += cbar * r_.transpose();
    *r_bar += W_.bottomRows(nh).transpose() * cbar;
    // a₁: = σ − σ′∘z.
    HiddenVec sigbar = abar.tail(nh);
    dsbar -= abar.tail(nh).cwiseProduct(z_);
    HiddenVec zbar = -abar.tail(nh).cwiseProduct(ds_);
    // out = sw Ŵᵀσ̄.
    swbar += out_bar.dot(W_.transpose() * sb_);
    Wbar += sw_ * sb_ * out_bar.transpose();
    sigbar += (sw_ * (W_ * out_bar)).tail(nh);
    // σ′ = σ(1 − σ), σ = sigmoid(z), z = sv V̂ᵀx̄.
    sigbar += dsbar.cwiseProduct((1.0 - 2.0 * sb_.tail(nh).array()).matrix());
    zbar += sigbar.cwiseProduct(ds_);
    const HiddenVec zpre = V_.transpose() * xbar_;
    svbar += zbar.dot(zpre);
    const HiddenVec zprebar = sv_ * zbar;
    Vbar += xbar_ * zprebar.transpose();
    *xbar_bar += V_ * zprebar;
    // Ball scales min(1, M/√n): −½ s/n on the branch n > M².
    if (w2_ > cfg_.w_max * cfg_.w_max) w2bar += swbar * (-0.5 * sw_ / w2_);
    if (v2_ > cfg_.v_max * cfg_.v_max) v2bar += svbar * (-0.5 * sv_ / v2_);
    Wbar += (2.0 * w2bar) * W_;
    Vbar += (2.0 * v2bar) * V_;
    Eigen::Map<Eigen::Matrix<double, kRowsW, 3>>(state_bar + l_.w_offset(), nh + 1, 3) += Wbar;
    Eigen::Map<Eigen::Matrix<double, kNnInputs, NH>>(state_bar + l_.v_offset(), kNnInputs, nh) += Vbar;
  }

 private:
  const VehicleControlConfig& cfg_;
  EstimateLayout l_;
  int nh_;
  WMap W_;
  VMap V_;
  const NnVector& xbar_;
  const Eigen::Vector3d& r_;
  double w2_{0.0}, v2_{0.0}, sw_{1.0}, sv_{1.0};
  HiddenVec z_, ds_;
  HiddenBarVec sb_;
  Eigen::Vector3d out_;
};

/// The vector–Jacobian products of the closed loop's right-hand side.
class RhsAdjoint {
 public:
  RhsAdjoint(const DoubleSystem& sys, const std::vector<SelectedChannel>& channels,
             const AdversaryConfig& config)
      : sys_(sys), channels_(channels), config_(config) {}

  /// ȳ += (∂f/∂y)ᵀ k̄ at (t, Y), and p̄ += (∂f/∂p)ᵀ k̄ for the selected channels' knots.
  void Apply(double t, const Eigen::VectorXd& Y, const Eigen::VectorXd& kbar, double* ybar,
             double* pbar) const {
    const ReferenceSample ref = EvalReference(sys_.controller().config().reference, t);
    for (int i = 0; i < sys_.vehicle_count(); ++i) {
      const DisturbanceVec<double> wbar = Vehicle(i, ref, Y, kbar.data(), ybar);
      AddKnotAdjoint(i, t, wbar, pbar);
    }
  }

  /// ȳ += ēᵀ ∂e_i/∂y for vehicle i's error e_i = ζ_i − ζ_d,i at y (s: its signals there).
  void ErrorAdjoint(int i, const VehicleSignals<double>& s, const Eigen::VectorXd& y,
                    const Eigen::Vector3d& ebar, double* ybar) const {
    SignalsAdjoint(i, y, s, ebar, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                   Eigen::Matrix3d::Zero(), ybar);
  }

 private:
  /// Vehicle i's part: ȳ (plant of i and of its leader, estimates of i); returns τ̄_w.
  DisturbanceVec<double> Vehicle(int i, const ReferenceSample& ref, const Eigen::VectorXd& Y,
                                 const double* kbar, double* ybar) const {
    using namespace plant;
    const FormationController& ctl = sys_.controller();
    const FleetLayout& layout = sys_.layout();
    const VehicleControlConfig& cfg = ctl.vehicle(i);
    const VehicleConfig& veh = sys_.fleet()[static_cast<std::size_t>(i)];
    const EstimateLayout l = ctl.Layout(i);
    const int po = layout.PlantOffset(i);
    const int co = l.size() > 0 ? layout.ControllerOffset(i) : 0;
    const PlantState<double> x = Y.segment<kPlantSize>(po);
    const double* state = Y.data() + co;

    // Forward, as FormationController::CalcVehicle computes it.
    const VehicleSignals<double> s = ctl.CalcSignals(i, ref, Y, layout);
    NnVector xbar = NnVector::Zero();
    Eigen::Vector3d tz = s.tau_zeta_c;
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    std::optional<NnAdjoint<10>> nn10;  // N_h = 10 with fixed sizes, as the law
    std::optional<NnAdjoint<Eigen::Dynamic>> nnd;
    if (l.nn) {
      xbar = BuildNnInput(s, x, ref.acceleration);
      if (cfg.hidden == 10) {
        nn10.emplace(cfg, l, state, xbar, s.r);
        out = nn10->output();
      } else {
        nnd.emplace(cfg, l, state, xbar, s.r);
        out = nnd->output();
      }
      tz += out;
    }
    double rho_hat = 0.0, rho_raw = 0.0;
    Eigen::Vector3d te = Eigen::Vector3d::Zero();
    if (l.robust) {
      rho_raw = state[l.rho_offset()];
      rho_hat = math::Clamp(rho_raw, 0.0, cfg.rho_max);
      for (int k = 0; k < 3; ++k) te[k] = std::tanh(s.r[k] / cfg.epsilon);
      for (int k = 0; k < 3; ++k) tz[k] -= rho_hat * te[k];
    }
    const Torque<double> tau_c = CalcBodyTorque(s.T1, tz, cfg.L);

    // Plant (theory §1): x̄ and τ̄_s, τ̄_w from ḡ = k̄ of the plant states.
    const double* gb = kbar + po;
    const AuvParams<double>& p = sys_.source().Params<double>(veh, i);
    double xb[kPlantSize] = {0};
    Torque<double> ts_bar = Torque<double>::Zero();
    DisturbanceVec<double> w_bar = DisturbanceVec<double>::Zero();
    {
      const double u = x[kU], v = x[kV], w = x[kW], q = x[kQ], r = x[kR];
      // cθ, sθ, cψ, sψ: the entries of T₁ (CalcRotationT1 evaluates the same functions).
      const double cth = s.T1(2, 2), sth = -s.T1(2, 0), cps = s.T1(1, 1), sps = -s.T1(0, 1);
      xb[kU] += gb[kX] * cps * cth + gb[kY] * sps * cth - gb[kZ] * sth;
      xb[kV] += -gb[kX] * sps + gb[kY] * cps;
      xb[kW] += gb[kX] * sth * cps + gb[kY] * sth * sps + gb[kZ] * cth;
      xb[kTheta] += gb[kX] * (-cps * sth * u + cth * cps * w) +
                    gb[kY] * (-sps * sth * u + cth * sps * w) + gb[kZ] * (-cth * u - sth * w);
      xb[kPsi] += gb[kX] * (-sps * cth * u - cps * v - sth * sps * w) +
                  gb[kY] * (cps * cth * u - sps * v + sth * cps * w);
      xb[kQ] += gb[kTheta];
      xb[kR] += gb[kPsi] / cth;
      xb[kTheta] += gb[kPsi] * r * sth / (cth * cth);
      auto slope = [](double d, double dq, double z) { return d + 2.0 * dq * std::fabs(z); };
      const double g5 = gb[kU] / p.m11, g6 = gb[kV] / p.m22, g7 = gb[kW] / p.m33;
      const double g8 = gb[kQ] / p.m55, g9 = gb[kR] / p.m66;
      xb[kV] += g5 * p.m22 * r;
      xb[kR] += g5 * p.m22 * v;
      xb[kW] -= g5 * p.m33 * q;
      xb[kQ] -= g5 * p.m33 * w;
      xb[kU] -= g5 * slope(p.d11, p.d11q, u);
      ts_bar[0] += g5;
      w_bar[0] -= g5;
      xb[kU] -= g6 * p.m11 * r;
      xb[kR] -= g6 * p.m11 * u;
      xb[kV] -= g6 * slope(p.d22, p.d22q, v);
      w_bar[1] -= g6;
      xb[kU] += g7 * p.m11 * q;
      xb[kQ] += g7 * p.m11 * u;
      xb[kW] -= g7 * slope(p.d33, p.d33q, w);
      w_bar[2] -= g7;
      xb[kU] += g8 * (p.m33 - p.m11) * w;
      xb[kW] += g8 * (p.m33 - p.m11) * u;
      xb[kQ] -= g8 * slope(p.d55, p.d55q, q);
      xb[kTheta] -= g8 * p.rho_g_nabla_gml * cth;
      ts_bar[1] += g8;
      w_bar[3] -= g8;
      xb[kU] += g9 * (p.m11 - p.m22) * v;
      xb[kV] += g9 * (p.m11 - p.m22) * u;
      xb[kR] -= g9 * slope(p.d66, p.d66q, r);
      ts_bar[2] += g9;
      w_bar[4] -= g9;
    }
    // Saturation: τ̄_c = τ̄_s where the clip passes τ_c through (math::Clamp's branches).
    const Eigen::Vector3d lim = veh.limits.AsVector();
    Torque<double> tc_bar;
    for (int k = 0; k < 3; ++k) {
      const bool passes = !(tau_c[k] > lim[k]) && !(tau_c[k] < -lim[k]);
      tc_bar[k] = passes ? ts_bar[k] : 0.0;
    }
    // τ_c = [a₁, −L a₃, L a₂], a = T₁ᵀ τ_ζ,c.
    const Eigen::Vector3d abar(tc_bar[0], cfg.L * tc_bar[2], -cfg.L * tc_bar[1]);
    const Eigen::Vector3d tz_bar = s.T1 * abar;
    Eigen::Matrix3d T1bar = tz * abar.transpose();
    Eigen::Vector3d r_bar = Eigen::Vector3d::Zero();
    Eigen::Vector3d tanh_e_bar = Eigen::Vector3d::Zero(), tanh_r_bar = Eigen::Vector3d::Zero(), edot_bar = Eigen::Vector3d::Zero();
    Eigen::Vector3d tvel_bar = Eigen::Vector3d::Zero();
    // Robust term −ρ̂ tanh(r/ϵ) and the ρ̂ law.
    if (l.robust) {
      double rho_hat_bar = -tz_bar.dot(te);
      Eigen::Vector3d te_bar = -rho_hat * tz_bar;
      const double drho_bar = kbar[co + l.rho_offset()];
      const double rate = cfg.gamma_rho * (s.r.dot(te) - cfg.kappa_rho * rho_hat);
      const bool up_blocked = rho_raw >= cfg.rho_max && rate > 0.0;
      const bool down_blocked = 0.0 >= rho_raw && 0.0 > rate;
      if (!up_blocked && !down_blocked) {
        r_bar += cfg.gamma_rho * drho_bar * te;
        te_bar += cfg.gamma_rho * drho_bar * s.r;
        rho_hat_bar -= cfg.gamma_rho * cfg.kappa_rho * drho_bar;
      }
      for (int k = 0; k < 3; ++k) r_bar[k] += te_bar[k] * (1.0 - te[k] * te[k]) / cfg.epsilon;
      if (!(rho_raw > cfg.rho_max) && !(rho_raw < 0.0)) ybar[co + l.rho_offset()] += rho_hat_bar;
    }
    // NN term and the Ŵ, V̂ laws; then x̄ back onto the signals and the plant state.
    if (l.nn) {
      NnVector xbar_bar = NnVector::Zero();
      if (nn10) {
        nn10->Reverse(tz_bar, kbar + co, ybar + co, &xbar_bar, &r_bar);
      } else {
        nnd->Reverse(tz_bar, kbar + co, ybar + co, &xbar_bar, &r_bar);
      }
      for (int k = 0; k < 3; ++k) {
        tanh_e_bar[k] += xbar_bar[1 + k];
        edot_bar[k] += xbar_bar[4 + k];
        tvel_bar[k] += xbar_bar[7 + k];
      }
      T1bar(2, 0) -= xbar_bar[13];
      T1bar(2, 2) += xbar_bar[14];
      T1bar(0, 1) -= xbar_bar[15];
      T1bar(1, 1) += xbar_bar[16];
      for (int k = 0; k < 5; ++k) xb[kU + k] += xbar_bar[17 + k];
    }
    // τ_ζ,c's PD part −K_p tanh e − K_d tanh r, r = ė + Λ tanh e.
    for (int k = 0; k < 3; ++k) {
      tanh_e_bar[k] -= cfg.kp[k] * tz_bar[k];
      tanh_r_bar[k] -= cfg.kd[k] * tz_bar[k];
      r_bar[k] += tanh_r_bar[k] * (1.0 - s.tanh_r[k] * s.tanh_r[k]);
      edot_bar[k] += r_bar[k];
      tanh_e_bar[k] += cfg.lambda[k] * r_bar[k];
    }
    Eigen::Vector3d ebar;
    for (int k = 0; k < 3; ++k) ebar[k] = tanh_e_bar[k] * (1.0 - s.tanh_e[k] * s.tanh_e[k]);
    for (int k = 0; k < kPlantSize; ++k) ybar[po + k] += xb[k];
    SignalsAdjoint(i, Y, s, ebar, edot_bar, tvel_bar, T1bar, ybar);
    return w_bar;
  }

  /// e = ζ − ζ_d, ė = ζ̇ − ζ̇_d with ē, ē_dot given, an extra adjoint of ζ̇_d (from x̄) and
  /// of T₁: onto the plant of vehicle i and of its leader.
  void SignalsAdjoint(int i, const Eigen::VectorXd& Y, const VehicleSignals<double>& s,
                      const Eigen::Vector3d& ebar, const Eigen::Vector3d& edot_bar, const Eigen::Vector3d& tvel_extra,
                      const Eigen::Matrix3d& T1bar, double* ybar) const {
    const FormationController& ctl = sys_.controller();
    const FleetLayout& layout = sys_.layout();
    const VehicleControlConfig& cfg = ctl.vehicle(i);
    const int po = layout.PlantOffset(i);
    const PlantState<double> x = Y.segment<kPlantSize>(po);
    OutputAdjoint(x, s.T1, cfg.L, ebar, edot_bar, T1bar, ybar + po);
    if (cfg.leader < 0) return;  // ζ_d, ζ̇_d from the reference: constants
    Eigen::Vector3d tpos_bar = -ebar;
    Eigen::Vector3d tvel_bar = tvel_extra - edot_bar;
    const int pj = layout.PlantOffset(cfg.leader);
    const PlantState<double> xj = Y.segment<kPlantSize>(pj);
    const double Lj = ctl.vehicle(cfg.leader).L;
    const Eigen::Matrix3d T1j = CalcRotationT1(xj[plant::kTheta], xj[plant::kPsi]);
    Eigen::Matrix3d T1j_bar = Eigen::Matrix3d::Zero();
    if (cfg.rotating_offset) {
      // Δ = R_z(ψ_j) Δᵇ with cψ = T₁(1,1), sψ = −T₁(0,1); Δ̇ = (r_j / cθ_j) [−Δ₂, Δ₁, 0].
      const double cp = T1j(1, 1), sp = -T1j(0, 1), cth = T1j(2, 2);
      const Eigen::Vector3d& d = cfg.offset;
      const Eigen::Vector3d rot(cp * d[0] - sp * d[1], sp * d[0] + cp * d[1], d[2]);
      const double yaw_rate = xj[plant::kR] / cth;
      Eigen::Vector3d rot_bar = tpos_bar;
      rot_bar[1] -= tvel_bar[0] * yaw_rate;
      rot_bar[0] += tvel_bar[1] * yaw_rate;
      const double yaw_bar = -tvel_bar[0] * rot[1] + tvel_bar[1] * rot[0];
      ybar[pj + plant::kR] += yaw_bar / cth;
      T1j_bar(2, 2) -= yaw_bar * xj[plant::kR] / (cth * cth);
      const double cp_bar = rot_bar[0] * d[0] + rot_bar[1] * d[1];
      const double sp_bar = -rot_bar[0] * d[1] + rot_bar[1] * d[0];
      T1j_bar(1, 1) += cp_bar;
      T1j_bar(0, 1) -= sp_bar;
    }
    OutputAdjoint(xj, T1j, Lj, tpos_bar, tvel_bar, T1j_bar, ybar + pj);
  }

  /// p̄ of the knots of vehicle i's selected channels from τ̄_w at stage time t
  /// (PiecewiseLinearSignal::Eval's weights; AdversarySource's switch at `start`).
  void AddKnotAdjoint(int i, double t, const DisturbanceVec<double>& wbar, double* pbar) const {
    if (!(t >= config_.start)) return;
    const int knots = config_.KnotCount();
    for (const SelectedChannel& c : channels_) {
      if (c.vehicle != i) continue;
      const double g = wbar[c.channel];
      const double tt = t - config_.start;
      if (tt <= 0.0) {
        pbar[c.offset] += g;
        continue;
      }
      const double s = tt / config_.knot_dt;
      const auto k = static_cast<std::size_t>(s);
      if (k + 1 >= static_cast<std::size_t>(knots)) {
        pbar[c.offset + knots - 1] += g;
        continue;
      }
      const double frac = s - static_cast<double>(k);
      pbar[c.offset + static_cast<int>(k)] += (1.0 - frac) * g;
      pbar[c.offset + static_cast<int>(k) + 1] += frac * g;
    }
  }

  const DoubleSystem& sys_;
  const std::vector<SelectedChannel>& channels_;
  const AdversaryConfig& config_;
};

/// What the after-step projection did to vehicle i's estimates at one step.
struct PostStepRecord {
  double w_factor{0.0};  ///< M/‖Ŵ‖ when Ŵ was rescaled onto its ball, else 0
  double v_factor{0.0};  ///< the same for V̂
  bool rho_clamped{false};
};

/// Records what ProjectEstimates is about to do at y (RescaleToBall's and Clamp's tests).
void RecordPostStep(const DoubleSystem& sys, const Eigen::VectorXd& y, PostStepRecord* out) {
  const FormationController& ctl = sys.controller();
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    const EstimateLayout l = ctl.Layout(i);
    PostStepRecord& r = out[i];
    r = PostStepRecord{};
    if (l.size() == 0) continue;
    const double* state = y.data() + sys.layout().ControllerOffset(i);
    const VehicleControlConfig& cfg = ctl.vehicle(i);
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
  }
}

/// λ ← (∂ projection/∂y)ᵀ λ at the step whose result (after the projection) is y.
void PostStepAdjoint(const DoubleSystem& sys, const PostStepRecord* rec, const Eigen::VectorXd& y,
                     Eigen::VectorXd* lambda) {
  const FormationController& ctl = sys.controller();
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    const EstimateLayout l = ctl.Layout(i);
    if (l.size() == 0) continue;
    const int co = sys.layout().ControllerOffset(i);
    // a_out = s a_in with s = M/‖a_in‖: ā_in = s (ā_out − (a_outᵀā_out / ‖a_out‖²) a_out).
    auto rescale = [&](int off, int n, double s) {
      if (s == 0.0) return;
      const Eigen::Map<const Eigen::VectorXd> a(y.data() + co + off, n);
      Eigen::Map<Eigen::VectorXd> abar(lambda->data() + co + off, n);
      const double f = a.dot(abar) / a.squaredNorm();
      abar = s * (abar - f * a);
    };
    if (l.nn) {
      rescale(l.w_offset(), l.w_size(), rec[i].w_factor);
      rescale(l.v_offset(), l.v_size(), rec[i].v_factor);
    }
    if (l.robust && rec[i].rho_clamped) (*lambda)[co + l.rho_offset()] = 0.0;
  }
}

constexpr double kStoreCapMb = 512.0;  ///< stage states kept at once, at most [MB]

}  // namespace

void AddRhsAdjoint(const DoubleSystem& sys, const std::vector<SelectedChannel>& channels,
                   const AdversaryConfig& config, double t, const Eigen::VectorXd& y,
                   const Eigen::VectorXd& kbar, Eigen::VectorXd* ybar, Eigen::VectorXd* pbar) {
  RhsAdjoint(sys, channels, config).Apply(t, y, kbar, ybar->data(), pbar->data());
}

void ApplyPostStepAdjoint(const DoubleSystem& sys, const Eigen::VectorXd& y_pre,
                          Eigen::VectorXd* lambda) {
  std::vector<PostStepRecord> rec(static_cast<std::size_t>(sys.vehicle_count()));
  RecordPostStep(sys, y_pre, rec.data());
  Eigen::VectorXd y = y_pre;
  sys.PostStep(&y);
  PostStepAdjoint(sys, rec.data(), y, lambda);
}

bool AdversaryProblem::AdjointSupported() const { return parameter_first_ == size(); }

double AdversaryProblem::AdjointGradient(const Eigen::VectorXd& p, Eigen::VectorXd* grad,
                                         long block_steps, AdjointStats* stats) const {
  CheckSize(p.size());
  if (!AdjointSupported()) {
    throw std::invalid_argument(
        "adversary: the hand-derived adjoint does not cover parameter perturbations "
        "(gradient_method: reverse or forward)");
  }
  const DoubleSystem sys(fleet_, FormationController(formation_, fleet_), MakeSource<double>(p, false));
  const int ns = sys.size();
  const int nv = sys.vehicle_count();
  const double dt = integrator_.dt;
  long n0 = 0;
  Eigen::VectorXd y = StartState<double>(sys, p, true, &n0);
  const long total = std::max(1L, horizon_step_ - n0);
  const double step_mb = 4.0 * ns * sizeof(double) / (1024.0 * 1024.0);
  long every = block_steps > 0 ? block_steps
                               : std::max(1L, static_cast<long>(kStoreCapMb / step_mb));
  every = std::min(every, total);
  const long blocks = (total + every - 1) / every;
  const long last_from = n0 + (blocks - 1) * every;

  WindowObjective<double> objective(config_.objective, config_.peak_exponent, window_first_step_,
                                    horizon_step_, dt);
  std::vector<Eigen::VectorXd> block_start;
  // Y₁..Y₄ of each step of the block in hand. Kept from one gradient to the next in this
  // thread: a fresh allocation of this size is served by mmap, and faulting its pages in
  // again took a third of a gradient's time (measured at 820 variables).
  thread_local Eigen::MatrixXd stage_buffer;
  thread_local std::vector<PostStepRecord> post;
  if (stage_buffer.rows() != ns || stage_buffer.cols() < 4 * every) {
    stage_buffer.resize(ns, 4 * every);
  }
  auto stages = stage_buffer.leftCols(4 * every);
  post.assign(static_cast<std::size_t>(nv * every), PostStepRecord{});
  // The double run of steps from..to (E(t_n) into the objective on the first pass): the
  // block starts when `starts`, the stages and projections of the steps n ≥ keep_from.
  auto run = [&](long from, long to, long keep_from, bool with_objective, bool starts) {
    StepHooks hooks;
    hooks.before_step = [&](long n, const Eigen::VectorXd& yn) {
      if (starts && (n - from) % every == 0) block_start.push_back(yn);
      if (n >= keep_from) stages.col(4 * (n - keep_from)) = yn;
    };
    hooks.stage = [&](long n, int stage, const Eigen::VectorXd& Y) {
      if (n >= keep_from) stages.col(4 * (n - keep_from) + stage - 1) = Y;
    };
    hooks.before_projection = [&](long n, const Eigen::VectorXd& yn) {
      if (n >= keep_from) RecordPostStep(sys, yn, &post[static_cast<std::size_t>((n - keep_from) * nv)]);
    };
    IntegrateObserved(sys, from, to, &y, with_objective ? &objective : nullptr, hooks);
  };
  // First pass: J exactly as Evaluate<double>, the block starts, the last block's stages.
  run(n0, horizon_step_, last_from, true, true);
  const double J = objective.Result();
  const double sum_weight = objective.ResultDerivative(J);

  const RhsAdjoint rhs(sys, channels_, config_);
  std::vector<VehicleSignals<double>> signals(static_cast<std::size_t>(nv));
  // λ += ∂(J's term of step n)/∂y_n.
  auto add_objective = [&](long n, const Eigen::VectorXd& yn, Eigen::VectorXd* lambda) {
    if (!objective.InWindow(n)) return;
    const double t = static_cast<double>(n) * dt;
    const ReferenceSample ref = EvalReference(sys.controller().config().reference, t);
    double fleet_e2 = 0.0;
    for (int i = 0; i < nv; ++i) {
      signals[static_cast<std::size_t>(i)] = sys.controller().CalcSignals(i, ref, yn, sys.layout());
      fleet_e2 += signals[static_cast<std::size_t>(i)].e.squaredNorm();
    }
    for (int i = 0; i < nv; ++i) {
      const Eigen::Vector3d& e = signals[static_cast<std::size_t>(i)].e;
      const double w = objective.TermDerivative(
          n, objective.PerVehicle() ? e.squaredNorm() : fleet_e2, sum_weight);
      if (w != 0.0) {
        rhs.ErrorAdjoint(i, signals[static_cast<std::size_t>(i)], yn, (2.0 * w) * e, lambda->data());
      }
    }
  };

  grad->setZero(size());
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(ns);  // ∂J/∂y_n
  Eigen::VectorXd kbar[4], ybar(ns), stage_state(ns);
  for (auto& kb : kbar) kb.resize(ns);
  add_objective(horizon_step_, y, &lambda);
  Eigen::VectorXd next = y;  // y_{n+1}, after its projection
  for (long b = blocks - 1; b >= 0; --b) {
    const long from = n0 + b * every;
    const long to = std::min(from + every, horizon_step_);
    if (b + 1 < blocks) {  // recompute the block's stages from its stored start
      y = block_start[static_cast<std::size_t>(b)];
      run(from, to, from, false, false);
    }
    for (long n = to - 1; n >= from; --n) {
      const long j = n - from;
      const double t = static_cast<double>(n) * dt;
      PostStepAdjoint(sys, &post[static_cast<std::size_t>(j * nv)], next, &lambda);
      // y_{n+1} = y_n + h/6 (k₁ + 2k₂ + 2k₃ + k₄) with Y₁ = y_n, Y₂ = y_n + h/2 k₁,
      // Y₃ = y_n + h/2 k₂, Y₄ = y_n + h k₃ and k_s = f(t_s, Y_s).
      kbar[3] = (dt / 6.0) * lambda;
      kbar[2] = (dt / 3.0) * lambda;
      kbar[1] = (dt / 3.0) * lambda;
      kbar[0] = (dt / 6.0) * lambda;
      const double stage_t[4] = {t, t + 0.5 * dt, t + 0.5 * dt, t + dt};
      const double feed[4] = {0.0, 0.5 * dt, 0.5 * dt, dt};
      for (int st = 3; st >= 0; --st) {
        ybar.setZero();
        stage_state = stages.col(4 * j + st);
        rhs.Apply(stage_t[st], stage_state, kbar[st], ybar.data(), grad->data());
        lambda += ybar;
        if (st > 0) kbar[st - 1] += feed[st] * ybar;
      }
      next = stages.col(4 * j);
      add_objective(n, next, &lambda);
    }
  }
  // Offsets of the initial centres enter y(0) directly.
  if (!cache_prefix_) {
    for (int j = offset_first_; j < parameter_first_; ++j) {
      const Variable& v = variables_[static_cast<std::size_t>(j)];
      (*grad)[j] += lambda[sys.PlantOffset(v.vehicle) + v.index];
    }
  }
  if (stats) {
    stats->blocks = blocks;
    stats->steps_per_block = every;
    stats->stored_mb = step_mb * static_cast<double>(every) +
                       static_cast<double>(block_start.size() * static_cast<std::size_t>(ns) *
                                           sizeof(double)) / (1024.0 * 1024.0);
  }
  return J;
}

}  // namespace adversary
}  // namespace auvform
