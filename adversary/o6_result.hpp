#pragma once
/// @file
/// The result of obligation O6 (docs/theory.md §6.6) as a value, and its JSON form in
/// adversary.json; light enough for the report to include (adversary/o6.hpp computes it).

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "common/verdict.hpp"

namespace auvform {
namespace adversary {

/// The §5 envelope of one vehicle as the witness run starts it.
struct VehicleEnvelope {
  std::string name;
  double c{0.0};            ///< §5 constant c [W]
  double threshold{0.0};    ///< min λ · min k_p [W]
  bool exists{false};       ///< c < threshold and the level V̄ is certified
  double v_e0{0.0};         ///< V_e(0) of the witness run [J]
  double vhat0_frobenius{0.0};
  double v_bar{0.0};        ///< V̄ [J]
  double alpha{0.0};        ///< α(V̄) [1/s]
  Eigen::Vector3d sup_e_bar{0, 0, 0};  ///< sup over the window of ē_k(t) [m]
  double rho_max{0.0};      ///< ρ_M [N]
};

/// O6 (docs/theory.md §6.6) as a value; O6Json writes it, O6FromJson reads it back.
struct O6Result {
  Verdict verdict{Verdict::kInconclusive};
  std::string statement;
  std::string reason;
  /// The arithmetic the verdict rests on.
  std::string arithmetic{"floating (double envelope, double simulation of the witness)"};
  /// What the verdict rests on.
  std::string hypothesis{"rests on H_sat and the NN/residual assumptions of docs/theory.md §5"};
  double J{0.0};            ///< the worst case found [m²]
  double bound{0.0};        ///< B [m²] (0 when INCONCLUSIVE; NaN when read back without one)
  double tightness{0.0};    ///< J / B (NaN when read back without a bound)
  double margin{0.0};       ///< B − J [m²] (NaN when read back without a bound)
  bool witness_saturated{false};
  bool witness_needs_rho_above_max{false};
  std::vector<VehicleEnvelope> vehicles;
};

/// The "O6" object of adversary.json: verdict, statement, reason, numbers.
nlohmann::ordered_json O6Json(const O6Result& o6);
/// Inverse of O6Json (throws nlohmann::json::exception or std::invalid_argument on a
/// missing or malformed field).
O6Result O6FromJson(const nlohmann::json& o6);

}  // namespace adversary
}  // namespace auvform
