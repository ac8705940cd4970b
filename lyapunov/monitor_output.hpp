#pragma once
/// @file
/// lyapunov.json and lyapunov.csv of `auvform lyapunov` from a MonitorResult.

#include <nlohmann/json.hpp>

#include <string>

#include "lyapunov/trajectory_monitor.hpp"

namespace auvform {
namespace lyapunov {

/// max_k late |e_k| / e_∞,k: ≤ 1 is consistent with the bound, ≪ 1 means the bound is
/// loose. NaN when e_∞ is not available.
double TightnessRatio(const Eigen::Vector3d& late_abs_error, const Eigen::Vector3d& e_inf);

/// The JSON body: definitions, H_sat and one object per vehicle with F_residual_max,
/// dVdt_residual_max, the identity checks, semi_global, envelope, r_inf, e_inf,
/// late_error_max, tightness_ratio, A0, saturation and assumptions (null for numbers that
/// do not exist, e.g. r_inf when the semi-global condition fails).
nlohmann::ordered_json MonitorJson(const MonitorResult& result);

/// lyapunov.csv: t[s] then per vehicle NAME.V_e[J], NAME.dVdt_ad[W],
/// NAME.dVdt_identity[W], NAME.V_env[J], NAME.e_env_bound[m], NAME.e_abs_max[m],
/// NAME.F_residual[1], NAME.dVdt_residual[1]; V_env and e_env_bound are empty cells when
/// the semi-global condition fails (no envelope exists), which the header says.
std::string MonitorCsv(const MonitorResult& result);

}  // namespace lyapunov
}  // namespace auvform
