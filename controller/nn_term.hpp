#pragma once
/// @file
/// The NN term of the law (theory §4) as a forward function that keeps what its rates and
/// its derivative need: the clamp factors of Ŵ and V̂, the hidden layer z = s_V V̂ᵀx̄,
/// σ̄ = [1; σ(z)], σ̂′ and the output s_W Ŵᵀσ̄; then the Ŵ, V̂ tuning laws with their
/// projection. Templated over the scalar; FormationController composes them (its
/// CalcVehicle) and controller/nn_term_derivatives.hpp holds the vector–Jacobian product.

#include <Eigen/Core>

#include "common/math.hpp"
#include "controller/formation_config.hpp"
#include "model/auv_state.hpp"

namespace auvform {

/// NN input size n_x of theory §4.
inline constexpr int kNnInputs = 22;
/// Largest supported hidden layer (fixed storage, no heap in the control law).
inline constexpr int kMaxHidden = 64;

/// The NN input x̄ of theory §4 (n_x = 22).
template <class T>
using NnInput = Eigen::Matrix<T, kNnInputs, 1>;

/// Fraction min(1, max/‖Â‖) that puts an estimate back on its ball (theory §4 clamp),
/// from ‖Â‖²_F. Interval: a sound enclosure of that fraction.
template <class T>
T BallScale(const T& norm2, double max) {
  if constexpr (math::IsInterval<T>::value) {
    // min(1, max/√n) is decreasing in n: enclose it from the ends of n.
    const double m2 = max * max;
    auto at = [&](double n) { return n <= m2 ? Interval(1.0) : Interval(max) / sqrt(Interval(n)); };
    return Hull(at(norm2.lower()), at(norm2.upper()));
  } else {
    if (math::Value(norm2) <= max * max) return T(1.0);
    return T(max) / math::sqrt(norm2);
  }
}

/// The hidden layer of theory §4 with the clamp factor s_V = min(1, V_M/‖V̂‖_F):
/// z = s_V V̂ᵀx̄, σ̄ = [1; σ(z)] and the σ̂′ entries σ(z)(1 − σ(z)). The one evaluation of
/// the hidden layer (the law and the Lyapunov module's fitted-weight check call it). The
/// outputs are sized by the caller: z and dsigma N_h, sigma_bar N_h + 1.
template <class VMatrix, class T, class Hidden, class HiddenBar>
void EvalHiddenLayer(const Eigen::MatrixBase<VMatrix>& v_hat, const T& v_scale,
                     const NnInput<T>& xbar, Hidden* z, HiddenBar* sigma_bar, Hidden* dsigma) {
  // z = s_V V̂ᵀx̄, σ̄ = [1; σ(z)], σ̂′ = [0; diag(σ(1 − σ))].
  z->noalias() = v_hat.transpose().lazyProduct(xbar);
  *z *= v_scale;
  (*sigma_bar)[0] = T(1.0);
  for (Eigen::Index k = 0; k < z->size(); ++k) {
    (*sigma_bar)[k + 1] = math::Sigmoid((*z)[k]);
    (*dsigma)[k] = (*sigma_bar)[k + 1] * (T(1.0) - (*sigma_bar)[k + 1]);
  }
}

/// The forward NN term of one vehicle at its estimates (theory §4), with N_h = NH fixed
/// (unrolled) or Eigen::Dynamic (bounded storage, no heap): Ŵ and V̂ read in place from the
/// controller state, their squared norms and clamp factors, the hidden layer and the
/// output s_W Ŵᵀσ̄. Holds views of the state: it must not outlive it.
template <class T, int NH>
struct NnTermForward {
  /// Rows of Ŵ, N_h + 1 (Dynamic when NH is).
  static constexpr int kRowsW = NH == Eigen::Dynamic ? Eigen::Dynamic : NH + 1;
  /// Largest number of rows of Ŵ (bounded storage).
  static constexpr int kMaxRowsW = NH == Eigen::Dynamic ? kMaxHidden + 1 : NH + 1;
  /// Largest N_h (bounded storage).
  static constexpr int kMaxNh = NH == Eigen::Dynamic ? kMaxHidden : NH;
  /// A hidden-layer vector (N_h entries).
  using HiddenVec = Eigen::Matrix<T, NH, 1, 0, kMaxNh, 1>;
  /// A hidden-layer vector with the bias entry (N_h + 1 entries).
  using HiddenBarVec = Eigen::Matrix<T, kRowsW, 1, 0, kMaxRowsW, 1>;
  /// Ŵ's shape, (N_h+1)×3.
  using WMatrix = Eigen::Matrix<T, kRowsW, 3>;
  /// V̂'s shape, n_x×N_h.
  using VMatrix = Eigen::Matrix<T, kNnInputs, NH>;

  /// Evaluates the term at Ŵ (w_state, (N_h+1)×3 column-major) and V̂ (v_state, n_x×N_h)
  /// for the input x̄.
  NnTermForward(const VehicleControlConfig& cfg, const T* w_state, const T* v_state,
                const NnInput<T>& xbar)
      : nh(cfg.hidden),
        W(w_state, nh + 1, 3),
        V(v_state, kNnInputs, nh),
        w2(W.squaredNorm()),
        v2(V.squaredNorm()),
        sw(BallScale(w2, cfg.w_max)),
        sv(BallScale(v2, cfg.v_max)),
        z(nh),
        dsigma(nh),
        sigma_bar(nh + 1) {
    EvalHiddenLayer(V, sv, xbar, &z, &sigma_bar, &dsigma);
    out = sw * (W.transpose() * sigma_bar);
  }

  int nh;                              ///< N_h
  Eigen::Map<const WMatrix> W;         ///< Ŵ, (N_h+1)×3
  Eigen::Map<const VMatrix> V;         ///< V̂, n_x×N_h
  T w2;                                ///< ‖Ŵ‖²_F
  T v2;                                ///< ‖V̂‖²_F
  T sw;                                ///< clamp factor min(1, W_M/‖Ŵ‖)
  T sv;                                ///< clamp factor min(1, V_M/‖V̂‖)
  HiddenVec z;                         ///< z = s_V V̂ᵀx̄
  HiddenVec dsigma;                    ///< σ̂′ = σ(z)(1 − σ(z))
  HiddenBarVec sigma_bar;              ///< σ̄ = [1; σ(z)]
  Vec3<T> out;                         ///< s_W Ŵᵀσ̄ [N]
};

/// The factors of the Ŵ and V̂ laws of theory §4 at a forward NN term and r:
/// a = σ̄ − σ̂′∘z with a₀ = 1 and b = s_W (Ŵ₁:r)∘σ̂′ (Ŵ₁: Ŵ without its bias row).
template <class T, int NH>
void NnRateFactors(const NnTermForward<T, NH>& f, const Vec3<T>& r,
                   typename NnTermForward<T, NH>::HiddenBarVec* a,
                   typename NnTermForward<T, NH>::HiddenVec* b) {
  const int nh = f.nh;
  a->resize(nh + 1);
  (*a)[0] = T(1.0);
  a->tail(nh) = f.sigma_bar.tail(nh) - f.dsigma.cwiseProduct(f.z);
  *b = f.sw * (f.W.bottomRows(nh) * r).cwiseProduct(f.dsigma);  // σ̂′ᵀ Ŵ r
}

/// Proj(Â, Y; A_M) of theory §4 in place: removes the outward component of the rate dA on
/// or past the ball's boundary (‖Â‖² ≥ A_M² and tr(ÂᵀY) > 0). For Interval an undecided
/// condition gives the hull of both branches.
template <class T, class Rate, class Estimate>
void ProjectRate(Rate* dA, const Estimate& A, const T& norm2, double max) {
  const Tribool outside = math::GreaterEqual(norm2, T(max * max));
  if (outside == Tribool::kFalse) return;  // inside the ball: Y unchanged, skip tr(ÂᵀY)
  const T tr = A.cwiseProduct(*dA).sum();
  const Tribool on_boundary = outside && math::Greater(tr, T(0.0));
  if (on_boundary == Tribool::kFalse) return;
  const T factor = tr / norm2;
  for (Eigen::Index k = 0; k < dA->size(); ++k) {
    const T projected = dA->data()[k] - factor * A.data()[k];
    dA->data()[k] = math::Select<T>(on_boundary, projected, dA->data()[k]);
  }
}

/// The Ŵ, V̂ tuning laws of theory §4 at a forward NN term: Y_W = −γ_W [(σ̄ − σ̂′V̂ᵀx̄) rᵀ +
/// κ_W Ŵ], Y_V = −γ_V [x̄ rᵀŴᵀσ̂′ + κ_V V̂] with the clamped estimates, written into dW
/// ((N_h+1)×3) and dV (n_x×N_h); with `project`, then Proj onto the balls.
template <class T, int NH, class DW, class DV>
void CalcNnRates(const VehicleControlConfig& cfg, const NnTermForward<T, NH>& f,
                 const NnInput<T>& xbar, const Vec3<T>& r, DW* dW, DV* dV, bool project) {
  typename NnTermForward<T, NH>::HiddenBarVec a;
  typename NnTermForward<T, NH>::HiddenVec b(f.nh);
  NnRateFactors(f, r, &a, &b);
  // Leakage plus the rank-one term, one pass per coefficient (the outer product lazily, no
  // temporary): the same roundings as the leakage first and the rank-one term added after.
  const typename NnTermForward<T, NH>::HiddenBarVec ga = T(-cfg.gamma_w) * a;
  const typename NnTermForward<T, NH>::HiddenVec gb = T(-cfg.gamma_v) * b;
  dW->noalias() = (T(-cfg.gamma_w * cfg.kappa_w) * f.sw) * f.W + ga.lazyProduct(r.transpose());
  dV->noalias() = (T(-cfg.gamma_v * cfg.kappa_v) * f.sv) * f.V + xbar.lazyProduct(gb.transpose());
  if (!project) return;
  // The direction of Â is that of the clamped estimate, so tr(ÂᵀY)/‖Â‖² Â is the same.
  ProjectRate(dW, f.W, f.w2, cfg.w_max);
  ProjectRate(dV, f.V, f.v2, cfg.v_max);
}

}  // namespace auvform
