#pragma once
/// @file
/// The compact set Omega of O4.nn_budget (docs/theory.md §5.1, §6.4) in numbers, and F_free on
/// it. Omega is a box over the 14 independent coordinates of the state of a vehicle on the
/// reference: the formation error e and the filtered error r (O4's level box |e_k| <= e_bar,
/// |r_k| <= r_bar), the internal states (theta, beta, v, w) (O8's certified box), and the
/// reference's heading chi_d, horizontal speed V_h, climb v_z and heading rate chi_dot (from
/// its parameters). Every other quantity F_free reads follows from them:
///   e_dot = r - Lambda tanh e,  zeta_dot_d = (V_h cos chi_d, V_h sin chi_d, v_z),
///   zeta_dot = zeta_dot_d + e_dot,  psi = beta + chi_d,
///   u, q, r_yaw from g = T1(theta, psi)^T zeta_dot (verification/internal_dynamics.hpp),
///   zeta_ddot_d = V_h chi_dot (-sin chi_d, cos chi_d, 0) (a helix or a line: constant speed
///   and climb), and F_free = lyapunov::CalcSecondOrderTerms with tau_w = 0.

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

#include "common/interval.hpp"
#include "controller/formation_config.hpp"
#include "model/auv_params.hpp"
#include "verification/split_tree.hpp"

namespace auvform {
namespace verification {

struct VehicleGroup;
struct Obligation;

/// Number of coordinates of Omega.
inline constexpr int kOmegaDims = 14;

/// One coordinate of Omega: its name, unit, range and where the range comes from.
struct OmegaCoordinate {
  std::string name;    ///< "e_x", ..., "chi_dot"
  std::string unit;    ///< "m", "m/s", "rad", "rad/s"
  double lo{0.0};      ///< lower end
  double hi{0.0};      ///< upper end
  std::string source;  ///< "O4 level box", "O8.invariant_box", "reference"
};

/// Omega, or why it is not available.
struct OmegaBox {
  std::string unavailable;  ///< "" when the box is stated
  std::vector<OmegaCoordinate> coordinates;  ///< kOmegaDims of them when stated
  /// The box as the branch and bound's domain (empty when not available).
  Box AsBox() const;
  nlohmann::json ToJson() const;  ///< {"available", "reason" | "coordinates"}
};

/// Omega's ingredients for nn_budget's inputs: the plant and gains F_free needs, O4's level
/// box and O8's verdict and box as O8 states them (`o8`: its verdict and claims), the
/// reference. `o8` is the group's O8 with its verdict and claims; its inputs' e_bar, r_bar are
/// O4's level box (the numbers O8 itself uses).
nlohmann::json OmegaInputsJson(const VehicleGroup& group, const Obligation& o8);

/// Omega from those inputs (docs/theory.md §6.4): not available for a group with followers,
/// a waypoint reference, without O4's level box or without a PROVED O8.
OmegaBox MakeOmega(const nlohmann::json& omega_inputs);

/// What F_free needs besides the point: the plant's parameters, L and Lambda.
struct OmegaModel {
  AuvParams<double> params;    ///< the vehicle's masses and damping
  VehicleControlConfig gains;  ///< only L and lambda are read
  static OmegaModel FromJson(const nlohmann::json& omega_inputs);  ///< throws on a bad field
};

/// F_free at a point (or box) of Omega, over T = double, Interval, ArbInterval [N].
template <class T>
std::array<T, 3> FreeForceOnOmega(const OmegaModel& model, const std::vector<T>& x);

/// ||F_free||_2 at a point (or box) of Omega [N].
template <class T>
T FreeForceNormOnOmega(const OmegaModel& model, const std::vector<T>& x);

}  // namespace verification
}  // namespace auvform
