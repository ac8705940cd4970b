#pragma once
/// @file
/// Obligation O6 of theory §6 (adversarial consistency): the worst case J* found by the
/// search of §7 against the bound the finite-time envelope of §5 implies for the same
/// horizon and window,
///   B = Σ_i Σ_k sup_{t ∈ [T_h − T_w, T_h]} ē_k,i(t)²,   ē_k,i(t) = arccosh(exp(V_env,i(t)/k_pk,i)),
/// valid for every objective of §7 (each is at most the window's max of Σ_i‖e_i‖²).
///  * some vehicle fails the semi-global condition (c ≥ min λ · min k_p, O4 INCONCLUSIVE)
///    → INCONCLUSIVE, with c and the threshold;
///  * J* > B → REFUTED, the disturbance is the witness; the result records whether the
///    witness run saturated (H_sat void) or needed ρ > ρ_M (the §5 residual bound void),
///    since either voids a hypothesis rather than the algebra;
///  * else PROVED for the statement "the worst case found stays within the envelope bound",
///    with the tightness ratio J*/B. A search cannot prove the bound itself.
/// Arithmetic: floating (the envelope in double, J from the double simulation).

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "adversary/problem.hpp"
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

struct O6Result {
  Verdict verdict{Verdict::kInconclusive};
  std::string statement;
  std::string reason;
  double J{0.0};            ///< the worst case found [m²]
  double bound{0.0};        ///< B [m²] (0 when INCONCLUSIVE)
  double tightness{0.0};    ///< J / B
  double margin{0.0};       ///< B − J [m²]
  bool witness_saturated{false};
  bool witness_needs_rho_above_max{false};
  std::vector<VehicleEnvelope> vehicles;
};

/// O6 for the witness p (its run `witness`, whose J is J*).
O6Result EvaluateO6(const AdversaryProblem& problem, const Eigen::VectorXd& p,
                    const WitnessRun& witness);

/// The "O6" object of adversary.json: verdict, statement, reason, numbers.
nlohmann::ordered_json O6Json(const O6Result& o6);

}  // namespace adversary
}  // namespace auvform
