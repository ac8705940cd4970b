#pragma once
/// @file
/// Layout of one AUV's plant state and its inputs (theory §1).

#include <Eigen/Core>

namespace auvform {

/// Column 3-vector of scalar T.
template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
/// Column 5-vector of scalar T.
template <class T> using Vec5 = Eigen::Matrix<T, 5, 1>;
/// 3×3 matrix of scalar T.
template <class T> using Mat3 = Eigen::Matrix<T, 3, 3>;

/// Plant state x = [η; ν_full] = [x, y, z, θ, ψ, u, v, w, q, r] (m, rad, m/s, rad/s).
inline constexpr int kPlantSize = 10;
/// One vehicle's plant state x (layout: kPlantSize, plant::Index; docs/theory.md §1).
template <class T> using PlantState = Eigen::Matrix<T, kPlantSize, 1>;

/// Indices, names and units of the plant state x.
namespace plant {
/// Position of each component in PlantState: earth-frame position x, y, z [m], pitch θ and
/// yaw ψ [rad], body-frame velocities u, v, w [m/s] and rates q, r [rad/s].
enum Index : int { kX = 0, kY, kZ, kTheta, kPsi, kU, kV, kW, kQ, kR };
/// Names and units, in state order, for CSV headers and error messages.
inline const char* const kNames[kPlantSize] = {"x", "y", "z", "theta", "psi",
                                              "u", "v", "w", "q", "r"};
/// Units of the components, in state order ("m", "rad", "m/s", "rad/s").
inline const char* const kUnits[kPlantSize] = {"m", "m", "m", "rad", "rad",
                                              "m/s", "m/s", "m/s", "rad/s", "rad/s"};
}  // namespace plant

/// Actuated torques in the order [τ_u (N), τ_q (N·m), τ_r (N·m)] (paper eq. 6).
template <class T> using Torque = Vec3<T>;
/// Names of the torque channels, in Torque order.
inline const char* const kTorqueNames[3] = {"u", "q", "r"};
/// Units of the torque channels, in Torque order.
inline const char* const kTorqueUnits[3] = {"N", "N*m", "N*m"};

/// Environmental disturbance [τ_wu, τ_wv, τ_ww, τ_wq, τ_wr] (N, N, N, N·m, N·m).
template <class T> using DisturbanceVec = Vec5<T>;
/// Names of the disturbance channels, in DisturbanceVec order.
inline const char* const kDisturbanceNames[5] = {"u", "v", "w", "q", "r"};
/// Units of the disturbance channels, in DisturbanceVec order.
inline const char* const kDisturbanceUnits[5] = {"N", "N", "N", "N*m", "N*m"};

}  // namespace auvform
