#pragma once
/// @file
/// O8 (docs/theory.md §6.10): the standing assumption A0 decided by a certified invariant
/// box of the internal dynamics (θ, β, v, w) of verification/internal_dynamics.hpp, driven
/// by the output point's velocity ζ̇ = ζ̇_d + ė with ė from O4's level box, the reference's
/// speed, climb and heading rate, and the sway and heave disturbances.

#include <nlohmann/json.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "controller/formation_config.hpp"
#include "model/fleet.hpp"
#include "verification/branch_and_bound.hpp"
#include "verification/obligation.hpp"

namespace auvform {
namespace verification {

struct VehicleGroup;
struct VerificationInputs;
struct Recipe;

namespace recipe {
inline constexpr const char kO8InvariantBox[] = "O8.invariant_box";  ///< O8
}  // namespace recipe

/// A follower of a group: its chain of leaders up to the one on the reference.
struct FollowerChain {
  std::vector<int> leaders;            ///< j, j's leader, ..., the vehicle on the reference
  /// An offset on the chain rotates with its leader's yaw (or the chain is a cycle): not covered.
  bool rotating{false};
  std::array<double, 4> initial{};     ///< its initial (θ, β, v, w), β against χ_r(0)
};

/// What a vehicle group gives O8 besides its gains and masses (filled vehicle by vehicle
/// by AddInternalInputs, then FinishInternalInputs).
struct InternalGroupInputs {
  /// The initial internal states (θ, β, v, w) of the members O8 covers: those on the
  /// reference and the covered followers, β = ψ(0) − χ_r(0) wrapped to [−π, π].
  std::vector<std::array<double, 4>> initial;
  /// Followers not covered: a rotating offset on the chain, or a leader in another group.
  int followers{0};
  /// The longest covered chain: a follower k links from the reference with earth-frame
  /// offsets has ζ̇_d = ζ̇_r + the k leaders' ė, so ė's bound counts k + 1 times.
  int follower_depth{0};
  bool damping_differs{false};  ///< a member's sway/heave damping differs from the first's
  std::vector<FollowerChain> chains;  ///< the followers, resolved by FinishInternalInputs
};

/// Adds vehicle i of the fleet to `group` (whose masses and damping are `params`).
void AddInternalInputs(const Fleet& fleet, const FormationConfig& formation, int i,
                       const AuvParams<double>& params, InternalGroupInputs* group);

/// Once every vehicle is grouped: a follower is covered when its whole chain of leaders is in
/// its own group (one O4 level box bounds every ė on it) and no offset on it rotates.
void FinishInternalInputs(VerificationInputs* in);

/// Everything O8's predicates and its verdict depend on.
struct O8Inputs {
  double L{0.0};                                 ///< output point distance [m]
  double m11{0.0};      ///< surge mass [kg]
  double m22{0.0};      ///< sway mass [kg]
  double m33{0.0};      ///< heave mass [kg]
  double d22{0.0};      ///< linear sway damping [kg/s]
  double d33{0.0};      ///< linear heave damping [kg/s]
  double d22q{0.0};     ///< quadratic sway damping [kg/m]
  double d33q{0.0};     ///< quadratic heave damping [kg/m]
  double d_bar_v{0.0};  ///< sway disturbance bound d̄_v [N]
  double d_bar_w{0.0};  ///< heave disturbance bound d̄_w [N]
  double theta_max{0.0};                         ///< attitude envelope [rad]
  std::string reference;                         ///< "helix", "line" or "waypoints"
  /// helix: radius R, angular rate ω, climb v_z; line: velocity (x, y, z).
  std::array<double, 3> reference_numbers{};
  std::array<double, 3> lambda{};                ///< Λ of the group's gains [1/s]
  /// ē of the group's O4 level box (absent when O4 certifies none) [m].
  std::optional<double> e_bar;
  std::optional<double> r_bar;  ///< r̄ of that box [m/s] (absent with ē)
  std::vector<std::array<double, 4>> initial;    ///< InternalGroupInputs::initial
  int followers{0};                              ///< InternalGroupInputs::followers
  int follower_depth{0};                         ///< InternalGroupInputs::follower_depth
  bool damping_differs{false};                   ///< InternalGroupInputs::damping_differs
  nlohmann::json ToJson() const;                 ///< its JSON form
  static O8Inputs FromJson(const nlohmann::json& j);  ///< inverse of ToJson; throws on a bad field
};

/// The face where the box's invariance is blocked: a point of the face (the 4 states and
/// the 6 drive inputs) and the field component there (outward when `confirmed`).
struct O8Blocking {
  std::string face;      ///< e.g. "v_hi"
  std::vector<double> point;  ///< θ, β, v, w, along, across, down, χ̇_d, τ_wv, τ_ww
  double field{0.0};     ///< the face's field component there (double) [rad/s or m/s²]
  bool confirmed{false}; ///< certainly outward there in interval arithmetic
  std::string reason;    ///< the blocking term
  nlohmann::json ToJson() const;  ///< its JSON form
  static O8Blocking FromJson(const nlohmann::json& j);  ///< inverse of ToJson
};

/// O8's claims: the box, what holds of it, and the blocking face when not proved.
struct O8Claims {
  std::string not_checked;                        ///< why no box was checked ("" when one was)
  std::array<std::array<double, 2>, 4> box{};     ///< [lo, hi] of θ, β, v, w
  bool initial_inside{false};                     ///< the initial set lies in the box
  bool theta_inside{false};                       ///< |θ| ≤ θ_max on the box
  std::vector<std::pair<std::string, bool>> faces;  ///< each face and whether it is proved inward
  std::optional<O8Blocking> blocking;             ///< when some face is not proved
  nlohmann::json ToJson() const;                  ///< its JSON form
  static O8Claims FromJson(const nlohmann::json& j);  ///< inverse of ToJson
};

/// Why O8 checks no box for these inputs ("" when it does): a waypoint reference, no member
/// on the reference, members with different damping, θ_max ≥ π/2. (Without O4's level box
/// the box is checked with ė = 0, perfect tracking, and the verdict stays INCONCLUSIVE.)
std::string O8NotCheckedReason(const O8Inputs& in);

/// Why an O8 with these inputs and claims is not PROVED, in words ("" when it is).
std::string O8Reason(const nlohmann::json& inputs, const nlohmann::json& claims);

/// The 10-D domain of face `face` (0..7: θ lo, θ hi, β lo, ..., w hi) of `box`: the box with
/// the face's coordinate fixed, times the drive ranges (docs/theory.md §6.10).
Box O8FaceDomain(const O8Inputs& in, const std::array<std::array<double, 2>, 4>& box, int face);

/// The claim of one face: the field component points strictly inward on its domain.
Predicate O8FacePredicate(const O8Inputs& in, const std::array<std::array<double, 2>, 4>& box, int face);

/// Searches the candidate boxes of O8Candidates; the first whose faces all point inward, or
/// else the one with the most proved faces, is the one reported.
Obligation RunO8(const VerificationInputs& in, const VehicleGroup& group, const Obligation& o4,
                 const BnbOptions& options);
/// The search of RunO8 for an obligation whose id, recipe and inputs (O8Inputs) are set:
/// fills its claims, parts, verdict, margin and details.
void SearchO8(const BnbOptions& options, Obligation* o);
/// RunO8 without its searches.
Obligation DescribeO8(const VerificationInputs& in, const VehicleGroup& group, const Obligation& o4);
/// Checks one given box (faces, initial set, envelope): claims and parts of `o`.
void CheckO8Box(const std::array<std::array<double, 2>, 4>& box, const BnbOptions& options, Obligation* o);

/// The candidate boxes in their deterministic order (around the equilibrium of the internal
/// dynamics at the nominal drive, grown by a fixed family of scalings, each holding the
/// initial set).
std::vector<std::array<std::array<double, 2>, 4>> O8Candidates(const O8Inputs& in);

/// Registration hook (recipes.cpp).
void AddO8Recipes(std::vector<std::pair<std::string, Recipe>>* table);

}  // namespace verification
}  // namespace auvform
