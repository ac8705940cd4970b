#pragma once
/// @file
/// Vector–Jacobian product of the NN term and its tuning laws (controller/nn_term.hpp,
/// theory §4), beside the forward it transposes. Double only; the branches (ball scales,
/// projection) are those the forward took. Checked against forward-mode AutoDiff of
/// NnTermForward and CalcNnRates (tests/controller/law_derivatives_test.cpp).

#include "controller/nn_term.hpp"

namespace auvform {

/// Vector–Jacobian product of ProjectRate, Y − (tr(ÂᵀY)/‖Â‖²) Â on or past the boundary
/// ‖Â‖ ≥ max with tr > 0: given the projected rate's adjoint *dA_bar (replaced by the
/// unprojected rate's), adds to Â's adjoint *A_bar and to ‖Â‖²'s *norm2_bar, at the
/// estimate A and its unprojected rate dA.
template <class Estimate, class Rate, class Adjoint>
void AddProjectRateVjp(const Estimate& A, const Rate& dA, double norm2, double max,
                       Adjoint* A_bar, Adjoint* dA_bar, double* norm2_bar) {
  if (!(norm2 >= max * max)) return;
  const double tr = A.cwiseProduct(dA).sum();
  if (!(tr > 0.0)) return;
  const double factor = tr / norm2;
  const double fbar = -A.cwiseProduct(*dA_bar).sum();
  *A_bar -= factor * *dA_bar;
  const double trbar = fbar / norm2;
  *norm2_bar -= fbar * factor / norm2;
  *A_bar += trbar * dA;
  *dA_bar += trbar * A;
}

/// Given ō (out_bar, adjoint of the output s_W Ŵᵀσ̄) and the adjoints of the projected
/// rates Ŵ̇, V̂̇ (dw_bar, dv_bar: (N_h+1)×3 and n_x×N_h, column-major), adds to the estimates'
/// adjoints w_bar, v_bar, to x̄'s (xbar_bar) and to r's (r_bar), at the forward term `f` of
/// input x̄ and filtered error r.
template <int NH>
void AddNnTermVjp(const VehicleControlConfig& cfg, const NnTermForward<double, NH>& f,
                  const NnInput<double>& xbar, const Eigen::Vector3d& r,
                  const Eigen::Vector3d& out_bar, const double* dw_bar, const double* dv_bar,
                  double* w_bar, double* v_bar, NnInput<double>* xbar_bar,
                  Eigen::Vector3d* r_bar) {
  using Fwd = NnTermForward<double, NH>;
  using WMat = Eigen::Matrix<double, Fwd::kRowsW, 3, 0, Fwd::kMaxRowsW, 3>;
  using VMat = Eigen::Matrix<double, kNnInputs, NH, 0, kNnInputs, Fwd::kMaxNh>;
  using HiddenVec = typename Fwd::HiddenVec;
  using HiddenBarVec = typename Fwd::HiddenBarVec;
  const int nh = f.nh;
  const double gw = -cfg.gamma_w, gv = -cfg.gamma_v;
  // The laws' factors and their unprojected rates, as CalcNnRates computes them.
  HiddenBarVec a;
  HiddenVec b(nh);
  NnRateFactors(f, r, &a, &b);
  const HiddenVec c = f.W.bottomRows(nh) * r;  // Ŵ₁: r, b = s_W c∘σ̂′
  WMat dW(nh + 1, 3);
  VMat dV(kNnInputs, nh);
  CalcNnRates(cfg, f, xbar, r, &dW, &dV, false);

  WMat Wbar = WMat::Zero(nh + 1, 3);
  VMat Vbar = VMat::Zero(kNnInputs, nh);
  double w2bar = 0.0, v2bar = 0.0, swbar = 0.0, svbar = 0.0;
  WMat dWbar = Eigen::Map<const Eigen::Matrix<double, Fwd::kRowsW, 3>>(dw_bar, nh + 1, 3);
  VMat dVbar = Eigen::Map<const Eigen::Matrix<double, kNnInputs, NH>>(dv_bar, kNnInputs, nh);
  AddProjectRateVjp(f.W, dW, f.w2, cfg.w_max, &Wbar, &dWbar, &w2bar);
  AddProjectRateVjp(f.V, dV, f.v2, cfg.v_max, &Vbar, &dVbar, &v2bar);
  // dŴ = −γκ sw Ŵ + (−γ a) rᵀ;  dV̂ = −γκ sv V̂ + x̄ (−γ b)ᵀ.
  Wbar += (-cfg.gamma_w * cfg.kappa_w * f.sw) * dWbar;
  swbar += -cfg.gamma_w * cfg.kappa_w * f.W.cwiseProduct(dWbar).sum();
  const HiddenBarVec abar = gw * (dWbar * r);
  *r_bar += gw * (dWbar.transpose() * a);
  Vbar += (-cfg.gamma_v * cfg.kappa_v * f.sv) * dVbar;
  svbar += -cfg.gamma_v * cfg.kappa_v * f.V.cwiseProduct(dVbar).sum();
  *xbar_bar += dVbar * (gv * b);
  const HiddenVec bbar = gv * (dVbar.transpose() * xbar);
  // b = sw c∘σ′, c = Ŵ₁: r.
  swbar += bbar.cwiseProduct(c).cwiseProduct(f.dsigma).sum();
  const HiddenVec cbar = f.sw * bbar.cwiseProduct(f.dsigma);
  HiddenVec dsbar = f.sw * bbar.cwiseProduct(c);
  Wbar.bottomRows(nh) += cbar * r.transpose();
  *r_bar += f.W.bottomRows(nh).transpose() * cbar;
  // a₁: = σ − σ′∘z.
  HiddenVec sigbar = abar.tail(nh);
  dsbar -= abar.tail(nh).cwiseProduct(f.z);
  HiddenVec zbar = -abar.tail(nh).cwiseProduct(f.dsigma);
  // out = sw Ŵᵀσ̄.
  swbar += out_bar.dot(f.W.transpose() * f.sigma_bar);
  Wbar += f.sw * f.sigma_bar * out_bar.transpose();
  sigbar += (f.sw * (f.W * out_bar)).tail(nh);
  // σ′ = σ(1 − σ), σ = sigmoid(z), z = sv V̂ᵀx̄.
  sigbar += dsbar.cwiseProduct((1.0 - 2.0 * f.sigma_bar.tail(nh).array()).matrix());
  zbar += sigbar.cwiseProduct(f.dsigma);
  const HiddenVec zpre = f.V.transpose() * xbar;
  svbar += zbar.dot(zpre);
  const HiddenVec zprebar = f.sv * zbar;
  Vbar += xbar * zprebar.transpose();
  *xbar_bar += f.V * zprebar;
  // Ball scales min(1, M/√n): −½ s/n on the branch n > M².
  if (f.w2 > cfg.w_max * cfg.w_max) w2bar += swbar * (-0.5 * f.sw / f.w2);
  if (f.v2 > cfg.v_max * cfg.v_max) v2bar += svbar * (-0.5 * f.sv / f.v2);
  Wbar += (2.0 * w2bar) * f.W;
  Vbar += (2.0 * v2bar) * f.V;
  Eigen::Map<Eigen::Matrix<double, Fwd::kRowsW, 3>>(w_bar, nh + 1, 3) += Wbar;
  Eigen::Map<Eigen::Matrix<double, kNnInputs, NH>>(v_bar, kNnInputs, nh) += Vbar;
}

}  // namespace auvform
