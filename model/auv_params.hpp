#pragma once
/// @file
/// Parameters of the 5-DOF underactuated AUV (theory §1, paper eq. 3) and its actuator
/// limits. A plain struct over the scalar with Cast<U>() so a double model becomes an
/// Interval model whose masses may be ranges.

#include <Eigen/Core>

namespace auvform {

/// Mass, damping and restoring parameters of one AUV (SI units). Defaults: theory §1.
template <class T>
struct AuvParams {
  T m11{215.0};  ///< surge mass incl. added mass [kg]
  T m22{265.0};  ///< sway mass [kg]
  T m33{265.0};  ///< heave mass [kg]
  T m55{80.0};   ///< pitch inertia [kg·m²]
  T m66{80.0};   ///< yaw inertia [kg·m²]
  T d11{70.0};   ///< linear surge damping [kg/s]
  T d22{100.0};  ///< linear sway damping [kg/s]
  T d33{100.0};  ///< linear heave damping [kg/s]
  T d55{50.0};   ///< linear pitch damping [kg·m²/s]
  T d66{50.0};   ///< linear yaw damping [kg·m²/s]
  ///@{
  /// Optional quadratic damping d_ii,2 |x| x (default 0), order u, v, w, q, r.
  T d11q{0.0}, d22q{0.0}, d33q{0.0}, d55q{0.0}, d66q{0.0};
  ///@}
  T rho_g_nabla_gml{36.26};  ///< restoring coefficient ρ g ∇ GM_L [N·m]

  /// The same parameters converted to the scalar U (e.g. double → Interval).
  template <class U>
  AuvParams<U> Cast() const {
    AuvParams<U> p;
    p.m11 = U(m11); p.m22 = U(m22); p.m33 = U(m33); p.m55 = U(m55); p.m66 = U(m66);
    p.d11 = U(d11); p.d22 = U(d22); p.d33 = U(d33); p.d55 = U(d55); p.d66 = U(d66);
    p.d11q = U(d11q); p.d22q = U(d22q); p.d33q = U(d33q); p.d55q = U(d55q);
    p.d66q = U(d66q);
    p.rho_g_nabla_gml = U(rho_g_nabla_gml);
    return p;
  }
};

/// One parameter of AuvParams<double>: its scenario key, unit, sign and field. The one list
/// the scenario reader, the model-uncertainty class and its messages read.
struct AuvParamSpec {
  const char* key;                    ///< key in a scenario's `params:` (and `plant:`, `uncertainty:`)
  const char* unit;                   ///< its unit as messages print it
  bool positive;                      ///< > 0 (masses, inertias); else ≥ 0
  double AuvParams<double>::*field;   ///< the field
};

/// The parameters of AuvParams in the scenario's order (theory §1).
inline constexpr AuvParamSpec kAuvParams[] = {
    {"m11", "kg", true, &AuvParams<double>::m11},          {"m22", "kg", true, &AuvParams<double>::m22},
    {"m33", "kg", true, &AuvParams<double>::m33},          {"m55", "kg·m²", true, &AuvParams<double>::m55},
    {"m66", "kg·m²", true, &AuvParams<double>::m66},       {"d11", "kg/s", false, &AuvParams<double>::d11},
    {"d22", "kg/s", false, &AuvParams<double>::d22},       {"d33", "kg/s", false, &AuvParams<double>::d33},
    {"d55", "kg·m²/s", false, &AuvParams<double>::d55},    {"d66", "kg·m²/s", false, &AuvParams<double>::d66},
    {"d11q", "kg/m", false, &AuvParams<double>::d11q},     {"d22q", "kg/m", false, &AuvParams<double>::d22q},
    {"d33q", "kg/m", false, &AuvParams<double>::d33q},     {"d55q", "kg·m²", false, &AuvParams<double>::d55q},
    {"d66q", "kg·m²", false, &AuvParams<double>::d66q},
    {"rho_g_nabla_gml", "N·m", false, &AuvParams<double>::rho_g_nabla_gml},
};

/// Number of entries of kAuvParams.
inline constexpr int kAuvParamCount = static_cast<int>(sizeof(kAuvParams) / sizeof(kAuvParams[0]));

/// Actuator limits τ̄ (theory §1): |τ_u| ≤ tau_u [N], |τ_q| ≤ tau_q, |τ_r| ≤ tau_r [N·m].
struct ActuatorLimits {
  /// Surge force limit τ̄_u [N].
  double tau_u{300.0};
  /// Pitch torque limit τ̄_q [N·m].
  double tau_q{150.0};
  /// Yaw torque limit τ̄_r [N·m].
  double tau_r{150.0};
  /// The limits as [τ̄_u, τ̄_q, τ̄_r] (N, N·m, N·m).
  Eigen::Vector3d AsVector() const { return {tau_u, tau_q, tau_r}; }
};

}  // namespace auvform
