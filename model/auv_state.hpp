#pragma once
/// @file
/// Layout of one AUV's plant state and its inputs (SPEC.md §1).

#include <Eigen/Core>

namespace auvform {

template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using Vec5 = Eigen::Matrix<T, 5, 1>;
template <class T> using Mat3 = Eigen::Matrix<T, 3, 3>;

/// Plant state x = [η; ν_full] = [x, y, z, θ, ψ, u, v, w, q, r] (m, rad, m/s, rad/s).
inline constexpr int kPlantSize = 10;
template <class T> using PlantState = Eigen::Matrix<T, kPlantSize, 1>;

namespace plant {
enum Index : int { kX = 0, kY, kZ, kTheta, kPsi, kU, kV, kW, kQ, kR };
/// Names and units, in state order, for CSV headers and error messages.
inline const char* const kNames[kPlantSize] = {"x", "y", "z", "theta", "psi",
                                              "u", "v", "w", "q", "r"};
inline const char* const kUnits[kPlantSize] = {"m", "m", "m", "rad", "rad",
                                              "m/s", "m/s", "m/s", "rad/s", "rad/s"};
}  // namespace plant

/// Actuated torques in the order [τ_u (N), τ_q (N·m), τ_r (N·m)] (paper eq. 6).
template <class T> using Torque = Vec3<T>;
inline const char* const kTorqueNames[3] = {"u", "q", "r"};
inline const char* const kTorqueUnits[3] = {"N", "N*m", "N*m"};

/// Environmental disturbance [τ_wu, τ_wv, τ_ww, τ_wq, τ_wr] (N, N, N, N·m, N·m).
template <class T> using DisturbanceVec = Vec5<T>;
inline const char* const kDisturbanceNames[5] = {"u", "v", "w", "q", "r"};
inline const char* const kDisturbanceUnits[5] = {"N", "N", "N", "N*m", "N*m"};

}  // namespace auvform
