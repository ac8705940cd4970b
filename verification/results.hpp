#pragma once
/// @file
/// Typed obligation results (docs/theory.md §6): each obligation's inputs, claims, details
/// and witness as structs with one ToJson/FromJson, and the recipe ids as named constants.
/// The JSON keys of certificate.json's "inputs", "claims", "details" and "witness" live
/// here and in the obligation that writes them; every other reader (the CLI's table, the
/// report, the baseline tool) goes through these types, so renaming a claim is a compile
/// error, not a run-time one.

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/tribool.hpp"
#include "common/verdict.hpp"
#include "verification/branch_and_bound.hpp"

namespace auvform {
namespace verification {

/// Recipe ids (Obligation::recipe): the checker's key to rebuild an obligation's predicates.
namespace recipe {
inline constexpr const char kO1XTanhX[] = "O1.xtanhx";        ///< x tanh x ≥ 0
inline constexpr const char kO1LnCosh[] = "O1.lncosh";        ///< ln cosh x ≥ tanh²x / 2
inline constexpr const char kO1Robust[] = "O1.robust";        ///< the robust-term inequality
inline constexpr const char kO1SectorE[] = "O1.sector_e";     ///< the sector bound in e
inline constexpr const char kO1SectorR[] = "O1.sector_r";     ///< the sector bound in r
inline constexpr const char kO1Frobenius[] = "O1.frobenius";  ///< the Frobenius-norm lemma
inline constexpr const char kO2Orthonormal[] = "O2.orthonormal";  ///< O2's attitude facts
inline constexpr const char kO3Box[] = "O3.box";              ///< O3 over the τ_ζ box
inline constexpr const char kO3Joint[] = "O3.joint";          ///< O3 over box + NN ball
inline constexpr const char kO3Comp[] = "O3.comp";            ///< O3 with the compensation over Omega
inline constexpr const char kO4UltimateBound[] = "O4.ultimate_bound";  ///< O4
inline constexpr const char kO4NnBudget[] = "O4.nn_budget";  ///< A_NN with A_rho's budget
inline constexpr const char kO7Core[] = "O7.core";            ///< O7's simplified core loop
}  // namespace recipe

/// An enclosure [lo, hi] as the certificate stores it (two NumberJson values).
struct IntervalClaim {
  double lo{0.0};  ///< lower end
  double hi{0.0};  ///< upper end
  nlohmann::json ToJson() const;  ///< its JSON form
  static IntervalClaim FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

// ---- O3 (recipes O3.box, O3.joint; docs/theory.md §6.3) ----

/// What an O3 predicate depends on: one channel k of one vehicle group.
struct O3Inputs {
  double theta_max{0.0};        ///< attitude envelope |θ| ≤ θ_max [rad]
  double L{0.0};                ///< output-point offset [m]
  int channel{0};               ///< k: 0 = τ_u [N], 1 = τ_q, 2 = τ_r [N·m]
  std::string variant;          ///< "box" or "joint"
  double tau_limit{0.0};        ///< τ̄_k [N or N·m]
  std::array<double, 3> kp{};   ///< gains k_p
  std::array<double, 3> kd{};   ///< gains k_d
  double w_max{0.0};            ///< W_M
  int hidden{0};                ///< N_h
  double rho_max{0.0};          ///< ρ_M [N]
  bool nn_enabled{true};        ///< the NN term is in the law
  bool robust_enabled{true};    ///< the robust term is in the law
  nlohmann::json ToJson() const;  ///< its JSON form
  static O3Inputs FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

/// O3's certified numbers: sup |τ_c,k| ≤ certified_sup over the attitude envelope, and
/// the attained value found at attained_attitude (attained_lower: its rigorous lower end).
struct O3Claims {
  double certified_sup{0.0};                 ///< S [N or N·m]
  double attained{0.0};                      ///< value of the search's best attitude
  double attained_lower{0.0};                ///< rigorous lower end at that attitude
  std::array<double, 2> attained_attitude{};  ///< (θ, ψ) [rad]
  nlohmann::json ToJson() const;  ///< its JSON form
  static O3Claims FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

/// O3's figures for people.
struct O3Details {
  double tau_limit{0.0};      ///< τ̄_k
  bool sup_certified{false};  ///< the branch and bound proved sup ≤ certified_sup
  double certified_sup{0.0};  ///< S
  double attained{0.0};       ///< attained value
  double tightness{0.0};      ///< attained / S
  std::array<double, 3> weights_T{};  ///< T_j = k_pj + k_dj (+ the NN ball) + ρ_M
  double nn_ball{0.0};        ///< W_M √(N_h + 1) of the joint variant (0 for the box)
  double crude_closed_form{0.0};  ///< the closed-form bound the search improves on
  nlohmann::json ToJson() const;  ///< its JSON form
  static O3Details FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

/// O3's refutation: at this attitude the law can command more than the limit.
struct O3Witness {
  std::array<double, 2> attitude{};  ///< (θ, ψ) [rad]
  std::array<double, 3> tau_zeta{};  ///< the corner of the τ_ζ,c set [N]
  double tau_c{0.0};                 ///< |τ_c,k| there [N or N·m]
  double attained_lower{0.0};        ///< its rigorous lower end
  nlohmann::json ToJson() const;  ///< its JSON form
  static O3Witness FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

// ---- O4 (recipe O4.ultimate_bound; docs/theory.md §6.4) ----

/// O4's certified numbers (outward-rounded §5 formulas); the optional ones exist only when
/// the semi-global criterion holds (and, for α … e_inf, when the level is certified).
struct O4Claims {
  IntervalClaim c;            ///< c [W]
  IntervalClaim threshold;    ///< min λ · min k_p [W]
  Tribool criterion{Tribool::kUnknown};  ///< c < threshold
  IntervalClaim v_bar0;       ///< V̄₀ [J]
  IntervalClaim m1;           ///< inertia lower bound m₁ [kg]
  IntervalClaim m2;           ///< inertia upper bound m₂ [kg]
  std::optional<double> v_bar_star;         ///< V̄* [J]
  std::optional<double> v_bar;              ///< V̄ = max(V̄₀, V̄*) [J]
  std::optional<bool> level_certified;      ///< c ≤ α(V̄)V̄ certified
  std::optional<IntervalClaim> alpha;       ///< α(V̄) [1/s], the transient envelope's rate
  std::optional<IntervalClaim> alpha_star;  ///< α(V̄*) [1/s], the ultimate bounds' rate
  std::optional<IntervalClaim> e_bar;       ///< ē of the level set [m]
  std::optional<IntervalClaim> r_bar;       ///< r̄ of the level set [m/s]
  std::optional<IntervalClaim> r_inf;       ///< r_∞ [m/s], from α(V̄*)
  std::optional<std::array<IntervalClaim, 3>> e_inf;        ///< e_∞,k [m], from α(V̄*)
  /// e_∞,k from α(V̄) instead (the looser bound before §5.8's argument) [m].
  std::optional<std::array<IntervalClaim, 3>> e_inf_at_v_bar;
  /// The bound on max_i ‖e_i(t)‖ over the adversary window [T_h − T_w, T_h]: the envelope's
  /// arccosh(exp(V_env(T_h − T_w)/min k_p)), V_env decreasing, so it holds over the whole
  /// window (docs/theory.md §5.8) [m]. Only with a level and a window in the inputs.
  std::optional<IntervalClaim> e_bound_window;
  /// Whether the ultimate bounds (α … e_inf) are present.
  bool HasUltimateBounds() const { return e_inf.has_value() && r_inf.has_value(); }
  nlohmann::json ToJson() const;  ///< its JSON form
  static O4Claims FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

/// The same numbers in plain double arithmetic (for comparison; not certified).
struct O4DoubleFigures {
  double c{0.0};          ///< c [W]
  double threshold{0.0};  ///< min λ · min k_p [W]
  double v_bar0{0.0};     ///< V̄₀ [J]
  std::optional<double> v_bar;   ///< V̄ [J]
  std::optional<double> alpha;   ///< α(V̄) [1/s]
  std::optional<double> r_inf;   ///< r_∞ [m/s]
  std::optional<std::array<double, 3>> e_inf;  ///< [m]
};

/// O4's figures for people.
struct O4Details {
  std::string note;    ///< why it is not PROVED although computed (empty: none)
  std::string reason;  ///< why the criterion fails (empty: it holds)
  O4DoubleFigures double_figures;  ///< the double-arithmetic values
  nlohmann::json ToJson() const;  ///< its JSON form
  static O4Details FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

// ---- O7 (recipe O7.core; docs/theory.md §6.7) ----

/// The simplified core loop of one axis.
struct O7Inputs {
  std::string axis;           ///< "x", "y", "z" or "all"
  double kp{0.0};             ///< k_p of the axis
  double kd{0.0};             ///< k_d of the axis
  double lambda{0.0};         ///< λ of the axis
  double d_bar{0.0};          ///< disturbance bound d̄ [N]
  double mass_m2{0.0};        ///< m₂ [kg] (in double, for people and the float replay)
  double mass_m1{0.0};        ///< m₁ ≤ m₂ [kg] (in double)
  /// The scenario numbers m₁, m₂ are derived from (Λ_M = diag(m11, m66/L², m55/L²)); the
  /// predicates enclose m₁, m₂ from these, decimal and binary (MassEnclosure).
  double m11{0.0};  ///< surge added mass [kg]
  double m55{0.0};  ///< pitch inertia [kg m²]
  double m66{0.0};  ///< yaw inertia [kg m²]
  double L{0.0};    ///< output point distance L [m]
  double e_box{0.0};          ///< B = {|e| ≤ e_box, |r| ≤ r_box}: e_box [m]
  double r_box{0.0};          ///< r_box [m/s]
  /// m₂ for part "m2", m₁ for "m1".
  double MassOf(const std::string& part) const { return part == "m1" ? mass_m1 : mass_m2; }
  nlohmann::json ToJson() const;  ///< its JSON form
  static O7Inputs FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

/// The level one part certifies.
struct O7Level {
  double level{0.0};            ///< ℓ, smallest provable level [J]
  double level_box{0.0};        ///< ℓ_box, the largest level set inside B [J]
  double error_bound{0.0};      ///< arccosh(exp(ℓ/k_p)) [m]
  /// Why the bisection stopped early (empty: it did not). Its history (the largest level
  /// that failed, the number of attempts) is in the details: the checker cannot re-derive it.
  std::string bisection_cut_short;
  bool certified{false};        ///< the part is PROVED
  nlohmann::json ToJson() const;  ///< its JSON form
  static O7Level FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

/// O7's claims: one level per part.
struct O7Claims {
  O7Level m2;  ///< with m = m₂
  O7Level m1;  ///< with m = m₁
  /// The level of part "m2" or "m1".
  const O7Level& Of(const std::string& part) const { return part == "m1" ? m1 : m2; }
  nlohmann::json ToJson() const;  ///< its JSON form
  static O7Claims FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

/// O7's divergence witness: an RK4 replay of the core loop with d ≡ −d̄.
struct O7Replay {
  double e0{0.0};                ///< start e [m]
  double r0{0.0};                ///< start r [m/s]
  double d{0.0};                 ///< the constant disturbance [N]
  double dt{0.0};                ///< step [s]
  long steps{0};                 ///< number of steps
  double e_final{0.0};           ///< end e [m]
  double r_final{0.0};           ///< end r [m/s]
  nlohmann::json ToJson() const;  ///< its JSON form
  static O7Replay FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

// ---- an obligation as certificate.json stores it ----

/// One stored part: its name, verdict, domain and leaves (listed or rebuilt from the
/// split tree).
struct StoredPart {
  std::string name;          ///< "core", "m2", ...
  Verdict verdict{Verdict::kInconclusive};  ///< the part's verdict
  Box domain;                ///< its box
  std::vector<Leaf> leaves;  ///< its leaf boxes and kinds (slack not stored: 0)
};

/// An entry of certificate.json's "obligations", parsed (the reader's view of an
/// Obligation). The typed accessors throw std::invalid_argument when the entry is of
/// another recipe or its fields do not parse.
struct StoredObligation {
  std::string id;            ///< "O3.tau_u", ...
  std::string recipe;        ///< one of recipe::
  Verdict verdict{Verdict::kInconclusive};  ///< PROVED, REFUTED, INCONCLUSIVE
  double margin{0.0};        ///< in margin_unit
  std::string margin_unit;   ///< e.g. "N"
  std::string hypothesis;    ///< what it rests on, in words
  /// "PROVED given A_NN, A0" when a PROVED rests on ASSUMED hypotheses, else the verdict.
  std::string verdict_text;
  std::string statement;     ///< the claim in words
  std::string spec_section;  ///< where docs/theory.md states it
  std::string method;        ///< how it is decided
  std::string arithmetic;    ///< e.g. "rigorous interval"
  double seconds{0.0};       ///< wall time [s]

  /// Why it is not PROVED, from its details and parts ("" when they say nothing).
  std::string NotProvedReason() const;

  /// Whether it is an O3 (box or joint) obligation.
  bool IsO3() const;
  /// Whether it is the O3 of one vehicle group's own gains (its id has no "/" suffix).
  bool IsUngroupedO3() const;
  O3Inputs o3_inputs() const;     ///< O3 only
  O3Claims o3_claims() const;     ///< O3 only
  O3Details o3_details() const;   ///< O3 only
  /// O3's refutation, when it has one.
  std::optional<O3Witness> o3_witness() const;
  O4Claims o4_claims() const;     ///< O4 only
  O4Details o4_details() const;   ///< O4 only
  O7Inputs o7_inputs() const;     ///< O7 only
  O7Claims o7_claims() const;     ///< O7 only
  /// O7's divergence witness, when it has one.
  std::optional<O7Replay> o7_replay() const;
  /// The stored part named `name`, or nullopt.
  std::optional<StoredPart> Part(const std::string& name) const;

  nlohmann::json entry;  ///< the whole entry as stored
};

/// Parses one entry of certificate.json's "obligations" (throws std::invalid_argument or
/// nlohmann::json::exception when a required field is missing).
StoredObligation StoredObligationFrom(const nlohmann::json& entry);
/// Every obligation of a certificate.json document, in order.
std::vector<StoredObligation> StoredObligationsOf(const nlohmann::json& certificate);

}  // namespace verification
}  // namespace auvform
