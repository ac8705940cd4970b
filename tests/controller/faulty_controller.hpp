#pragma once
/// @file
/// A test-only controller with one deliberate sign error in the theory §4 law, to show
/// that the tests of tests/controller and tests/lyapunov catch wrong signs. It wraps the
/// production FormationController and corrects its outputs by the difference the wrong
/// sign makes, so the production types carry no test switches.

#include <Eigen/Core>

#include "controller/closed_loop.hpp"
#include "controller/formation_controller.hpp"
#include "controller/reference.hpp"
#include "controller/transformation.hpp"

namespace auvform {
namespace test {

/// Which sign of the law is wrong.
enum class LawFault {
  kFlipKd,        ///< +K_d s(r) instead of −K_d s(r) in τ_ζ,c
  kFlipNnOutput,  ///< −Ŵᵀσ̄ instead of +Ŵᵀσ̄ in τ_ζ,c
  kFlipWLaw,      ///< the error term of the Ŵ law, −γ_W[(σ̄ − σ̂′V̂ᵀx̄)rᵀ], with + instead
};

/// A Controller for controller/closed_loop.hpp: FormationController with one LawFault.
class FaultyController {
 public:
  FaultyController(FormationController inner, LawFault fault)
      : inner_(std::move(inner)), fault_(fault) {}

  int StateSize(int i) const { return inner_.StateSize(i); }
  void InitState(int i, double* out) const { inner_.InitState(i, out); }
  void PostStep(int i, double* state) const { inner_.PostStep(i, state); }
  std::string StateName(int i, int k) const { return inner_.StateName(i, k); }
  const FormationController& inner() const { return inner_; }

  /// The production law, then the difference the wrong sign makes: the torque terms are
  /// linear in τ_ζ,c (τ_c = Jᵀτ_ζ,c), the Ŵ term is added to the projected derivative.
  template <class T>
  Torque<T> CalcVehicle(int i, double t, const VecX<T>& y, const FleetLayout& layout,
                        VecX<T>* dy, VehicleProbe* probe) const {
    Torque<T> tau_c = inner_.CalcVehicle(i, t, y, layout, dy, probe);
    const VehicleControlConfig& cfg = inner_.vehicle(i);
    const ReferenceSample ref = EvalReference(inner_.config().reference, t);
    const VehicleSignals<T> s = inner_.CalcSignals(i, ref, y, layout);
    switch (fault_) {
      case LawFault::kFlipKd: {
        Vec3<T> delta;
        for (int k = 0; k < 3; ++k) delta[k] = T(2.0 * cfg.kd[k]) * s.tanh_r[k];
        tau_c += CalcBodyTorque(s.T1, delta, cfg.L);
        break;
      }
      case LawFault::kFlipNnOutput: {
        const AdaptiveTerms<T> a = inner_.CalcAdaptiveTerms(i, ref, y, layout, s);
        tau_c -= CalcBodyTorque(s.T1, Vec3<T>(T(2.0) * a.nn_output), cfg.L);
        break;
      }
      case LawFault::kFlipWLaw:
        if (dy != nullptr && cfg.nn_enabled) AddFlippedWTerm(i, ref, y, layout, s, dy);
        break;
    }
    return tau_c;
  }

 private:
  /// dŴ += 2γ_W a rᵀ with a = [1; σ̄ − σ̂′V̂ᵀx̄] (theory §4): the error term with its sign
  /// reversed.
  template <class T>
  void AddFlippedWTerm(int i, const ReferenceSample& ref, const VecX<T>& y,
                       const FleetLayout& layout, const VehicleSignals<T>& s,
                       VecX<T>* dy) const {
    const VehicleControlConfig& cfg = inner_.vehicle(i);
    const EstimateLayout l = inner_.Layout(i);
    const int nh = cfg.hidden;
    const T* state = y.data() + layout.ControllerOffset(i);
    const Eigen::Map<const Eigen::Matrix<T, kNnInputs, Eigen::Dynamic>> V(
        state + l.v_offset(), kNnInputs, nh);
    const T sv = BallScale(V.squaredNorm(), cfg.v_max);
    const AdaptiveTerms<T> terms = inner_.CalcAdaptiveTerms(i, ref, y, layout, s);
    Eigen::Matrix<T, Eigen::Dynamic, 1> z(nh), dsigma(nh), sigma_bar(nh + 1);
    EvalHiddenLayer(V, sv, terms.xbar, &z, &sigma_bar, &dsigma);
    Eigen::Matrix<T, Eigen::Dynamic, 1> a(nh + 1);
    a[0] = T(1.0);
    a.tail(nh) = sigma_bar.tail(nh) - dsigma.cwiseProduct(z);
    Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 3>> dW(
        dy->data() + layout.ControllerOffset(i) + l.w_offset(), nh + 1, 3);
    dW += (T(2.0 * cfg.gamma_w) * a) * s.r.transpose();
  }

  FormationController inner_;
  LawFault fault_;
};

}  // namespace test
}  // namespace auvform
