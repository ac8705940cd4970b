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

#include <algorithm>
#include <array>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"
#include "common/verdict.hpp"
#include "controller/formation_config.hpp"
#include "model/auv_params.hpp"
#include "verification/branch_and_bound.hpp"
#include "verification/interval_jet.hpp"
#include "verification/split_tree.hpp"

namespace auvform {
namespace verification {

struct VehicleGroup;
struct Obligation;
struct PartSpec;
struct Expectation;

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

/// The jet over Omega's coordinates in interval arithmetic I (verification/interval_jet.hpp).
template <class I>
using OmegaJet = IntervalJet<I, kOmegaDims>;

/// F_free at a point (or box) of Omega, over T = double, Interval, ArbInterval, and the jets
/// OmegaJet<Interval>, OmegaJet<ArbInterval> (its natural inclusion, with derivatives) [N].
template <class T>
std::array<T, 3> FreeForceOnOmega(const OmegaModel& model, const std::vector<T>& x);

/// ||F_free||_2 at a point (or box) of Omega [N]; over a box, of the components' mean-value
/// enclosures (each intersected with its natural inclusion: docs/theory.md §6.4).
template <class T>
T FreeForceNormOnOmega(const OmegaModel& model, const std::vector<T>& x);

/// The dimension of b along which f changes most between the centres of its two faces
/// (double); the widest relative to `domain` when f is flat along every one; -1 when no
/// dimension can be split. The split rule of the searches over Omega.
int SplitWhereChangesMost(const Box& b, const Box& domain, const std::function<double(const Point&)>& f);

/// The dimension of b with the largest smear, the sum over f's outputs of the magnitude of
/// their derivative enclosure over b times b's width there (the part of the mean-value form's
/// width that coordinate contributes); as SplitWhereChangesMost of `fallback` where the jet
/// cannot run; -1 when no dimension can be split.
int SplitBySmear(const Box& b, const Box& domain,
                 const std::function<std::vector<OmegaJet<Interval>>(const std::vector<OmegaJet<Interval>>&)>& f,
                 const std::function<double(const Point&)>& fallback);

/// Runs the search over Omega of `specs` (its one part; none: no search) into o->parts, with
/// at most `max_boxes` boxes and over the whole of Omega (no stop at a refutation). Returns
/// its leaves (nullptr without a search) and sets *proved to the part's verdict.
const std::vector<Leaf>* RunOmegaSearch(const std::vector<PartSpec>& specs, const BnbOptions& options,
                                        long max_boxes, Obligation* o, bool* proved);

/// An obligation's outcome decided over Omega: claims, verdict, margin and the reason.
struct OmegaDecision {
  nlohmann::json claims;                      ///< the claims as verify writes them
  Verdict verdict{Verdict::kInconclusive};    ///< the verdict
  double margin{0.0};                         ///< the margin in the obligation's unit
  std::string reason;                         ///< details.reason
};

/// The search and verdict of an obligation over Omega: RunOmegaSearch of `parts(inputs)`, then
/// `decide(inputs, leaves or nullptr, proved)` into o's claims, verdict, margin, details.reason
/// and seconds.
void SearchAndDecideOnOmega(
    const BnbOptions& options, long max_boxes,
    const std::function<std::vector<PartSpec>(const nlohmann::json&)>& parts,
    const std::function<OmegaDecision(const nlohmann::json&, const std::vector<Leaf>*, bool)>& decide,
    Obligation* o);

/// The checker's expectation from a decision re-derived over Omega: its verdict, margin, claims
/// and details.reason, with a problem when the stored claims of `ob` differ from its claims.
/// The arithmetic tallies are the caller's.
void ExpectDecision(const nlohmann::json& ob, const OmegaDecision& r, Expectation* e);

/// Omega's inputs as OmegaInputsJson gives them, with `params` in place of the group's plant
/// parameters (O3.comp evaluates F_hat with the controller's nominal model).
nlohmann::json WithParams(nlohmann::json omega_inputs, const AuvParams<double>& params);

/// What a search over Omega leaves, re-derivable from its leaves: the upper end of a
/// non-negative quantity g over every leaf in both arithmetics, and the best point (the leaf
/// midpoint with the largest g in double) with its lower ends in both.
struct OmegaLeafNumbers {
  double sup_upper{0.0};       ///< max over the leaves of the upper end of g (Boost.Interval)
  double sup_upper_arb{0.0};   ///< the same in Arb
  std::vector<double> best;    ///< the best point
  double best_double{0.0};     ///< g there in double
  double best_lower{0.0};      ///< lower end of g there (Boost.Interval)
  double best_lower_arb{0.0};  ///< the same in Arb
  long leaves{0};              ///< leaves evaluated
  long undecided{0};           ///< leaves the search left undecided
};

/// OmegaLeafNumbers of g, a callable templated on the arithmetic (double, Interval, ArbInterval)
/// taking a point or box of Omega.
template <class G>
OmegaLeafNumbers EvaluateOnLeaves(const std::vector<Leaf>& leaves, const G& g) {
  OmegaLeafNumbers n;
  const double inf = std::numeric_limits<double>::infinity();
  n.sup_upper = n.sup_upper_arb = n.best_double = -inf;
  for (const Leaf& leaf : leaves) {
    n.sup_upper = std::max(n.sup_upper, g(leaf.box).upper());
    n.sup_upper_arb = std::max(n.sup_upper_arb, g(ToArb(leaf.box)).upper());
    const Point mid = Midpoint(leaf.box);
    const double at = g(mid);
    if (at > n.best_double) {
      n.best_double = at;
      n.best = mid;
    }
    ++n.leaves;
    n.undecided += leaf.kind == LeafKind::kUndecided;
  }
  Box point;
  for (double x : n.best) point.emplace_back(x);
  n.best_lower = g(point).lower();
  n.best_lower_arb = g(ToArb(point)).lower();
  return n;
}

}  // namespace verification
}  // namespace auvform
