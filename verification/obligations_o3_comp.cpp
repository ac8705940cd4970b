// O3.comp: the saturation bound of a law that carries the nominal-model compensation
// (docs/theory.md §4.10, §6.3). Its torque is τ_c = Jᵀ(τ_ζ,c + F̂): the paper's terms, whose
// bound over the attitude envelope O3.tau_k / O3.joint_k certify (S_k, the smaller of the
// PROVED ones), plus the compensation's Jᵀ F̂, which depends on the whole state. So
//     |τ_c,k| <= S_k + |J(:,k)ᵀ F̂(x)|   for x in Omega,
// and the obligation asks, by interval branch and bound over Omega (O4's level box × O8's
// box × the reference's ranges, verification/nn_budget_omega.hpp), that
//     τ̄_k − S_k − |J(:,k)ᵀ F̂(x)| >= 0 on all of Omega.
// F̂ is F_free with the controller's nominal parameters. The two terms' worst cases need not
// meet at one state, so a point where the sum exceeds τ̄_k refutes nothing: the verdict is
// PROVED or INCONCLUSIVE (with the bound and the best point found), never REFUTED.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/arb_interval.hpp"
#include "common/math.hpp"
#include "verification/attitude.hpp"
#include "verification/nn_budget_omega.hpp"
#include "verification/obligations.hpp"
#include "verification/predicate_util.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace {

using nlohmann::json;
const char* const kCompChannel[3] = {"u", "q", "r"};

/// The leaf budget over Omega, as O4.nn_budget's: the verdict does not depend on the load.
constexpr long kCompBoxBudget = 3000;

/// J(:,k)ᵀ F̂ at a point or box of Omega [N or N·m].
template <class T>
T CompensationTorque(const OmegaModel& model, int k, const std::vector<T>& x) {
  const std::array<T, 3> F = FreeForceOnOmega(model, x);
  const T psi = x[7] + x[10];  // psi = beta + chi_d
  const Vec3<T> col = JacobianColumn(CalcRotationT1(x[6], psi), k, model.gains.L);
  return col[0] * F[0] + col[1] * F[1] + col[2] * F[2];
}

/// |J(:,k)ᵀ F̂| at a point or box of Omega; over a box, of the mean-value enclosure of
/// J(:,k)ᵀ F̂ intersected with its natural inclusion (docs/theory.md §6.4).
template <class T>
T AbsCompensationTorque(const OmegaModel& model, int k, const std::vector<T>& x) {
  if constexpr (math::IsInterval<T>::value) {
    const auto torque = MeanValue<kOmegaDims>(x, [&model, k](const auto& y) {
      return std::array<typename std::decay_t<decltype(y)>::value_type, 1>{CompensationTorque(model, k, y)};
    });
    return math::abs(torque[0]);
  } else {
    return math::abs(CompensationTorque(model, k, x));
  }
}

/// τ̄_k − S_k in arithmetic I (τ̄ from its decimal text, S_k a stored binary number).
template <class I>
I Room(const json& in) {
  return I::DecimalAndBinary(in.at("tau_limit").get<double>()) - I(NumberFrom(in.at("base_sup")));
}

bool HasBase(const json& in) { return !in.at("base_sup").is_null(); }

std::vector<PartSpec> CompParts(const json& in, const json&) {
  const OmegaBox omega = MakeOmega(in.at("omega_inputs"));
  if (!omega.unavailable.empty() || !HasBase(in)) return {};
  const OmegaModel model = OmegaModel::FromJson(in.at("omega_inputs"));
  const int k = in.at("channel").get<int>();
  Predicate p;
  SetEvaluate(&p, [in, model, k](auto tag) {
    using I = typename decltype(tag)::type;
    const I room = Room<I>(in);
    return [room, model, k](const std::vector<I>& b) {
      return NonNegative(room - AbsCompensationTorque(model, k, b), "tau_bar - S - |J^T F_hat|");
    };
  });
  const double room = Room<Interval>(in).lower();
  p.point_slack = [room, model, k](const Point& x) { return room - AbsCompensationTorque(model, k, x); };
  const Box domain = omega.AsBox();
  p.split_dimension = [model, k, domain](const Box& b) {
    return SplitBySmear(
        b, domain,
        [&model, k](const std::vector<OmegaJet<Interval>>& x) {
          return std::vector<OmegaJet<Interval>>{CompensationTorque(model, k, x)};
        },
        [&model, k](const Point& x) { return CompensationTorque(model, k, x); });
  };
  return {{"omega", domain, p}};
}

using CompResult = OmegaDecision;

/// The claims, verdict, margin and reason from the inputs and, with Omega stated, the leaves.
CompResult ComputeComp(const json& in, const std::vector<Leaf>* leaves, bool part_proved) {
  CompResult r;
  const OmegaBox omega = MakeOmega(in.at("omega_inputs"));
  const std::string ch = kCompChannel[in.at("channel").get<int>()];
  r.claims = {{"omega", omega.ToJson()}};
  r.margin = -kInf;
  // Every reason that applies, as for Omega.
  std::string why;
  if (!HasBase(in)) {
    why = "neither O3.tau_" + ch + " nor O3.joint_" + ch + " is PROVED: the law's own torque is not certified "
          "below tau_bar_" + ch + ", before the compensation adds J^T F_hat";
  }
  if (!omega.unavailable.empty()) {
    why += std::string(why.empty() ? "" : "; ") + "J^T F_hat depends on the whole state and is bounded only over "
           "Omega, which is not available: " + omega.unavailable;
  }
  if (!why.empty()) {
    r.reason = why;
    return r;
  }
  const Interval room = Room<Interval>(in);
  const ArbInterval room_arb = Room<ArbInterval>(in);
  const std::string budget = "tau_bar_" + ch + " - S = " + Significant(room.lower(), 6) + " (S = " +
                             Significant(NumberFrom(in.at("base_sup")), 6) + " from " + in.at("base_from").get<std::string>() + ")";
  if (leaves == nullptr || leaves->empty()) throw std::invalid_argument("O3.comp: Omega has no search");
  const OmegaModel model = OmegaModel::FromJson(in.at("omega_inputs"));
  const int k = in.at("channel").get<int>();
  const OmegaLeafNumbers n =
      EvaluateOnLeaves(*leaves, [&model, k](const auto& x) { return AbsCompensationTorque(model, k, x); });
  json point = json::array();
  for (double x : n.best) point.push_back(NumberJson(x));
  r.claims["sup_bound"] = {{"abs_upper", NumberJson(n.sup_upper)}, {"abs_upper_arb", NumberJson(n.sup_upper_arb)},
                           {"leaves", n.leaves}, {"undecided_leaves", n.undecided}};
  r.claims["best_point"] = {{"point", point}, {"abs_double", NumberJson(n.best_double)},
                            {"abs_lower", NumberJson(n.best_lower)}, {"abs_lower_arb", NumberJson(n.best_lower_arb)}};
  r.margin = room.lower() - n.sup_upper;
  const std::string sup = "sup over Omega of |J^T F_hat|_" + ch + " <= " + Significant(n.sup_upper, 6) + " (Arb " +
                          Significant(n.sup_upper_arb, 6) + ", " + std::to_string(n.leaves) + " boxes)";
  if (part_proved && n.undecided == 0 && n.sup_upper <= room.lower() && n.sup_upper_arb <= room_arb.lower()) {
    r.verdict = Verdict::kProved;
    r.reason = sup + " <= " + budget;
  } else {
    r.reason = sup + ", the best point found has " + Significant(n.best_double, 6) + ", against " + budget +
               (n.undecided > 0 ? " (" + std::to_string(n.undecided) + " boxes undecided)" : "") +
               "; not decided (the two worst cases need not meet: no refutation from their sum)";
  }
  return r;
}

Expectation ExpectComp(const json& ob, const std::vector<PartSpec>& specs, const std::vector<ReplayedPart>& replayed) {
  const json& in = ob.at("inputs");
  const bool searched = !specs.empty() && !replayed.empty();
  const CompResult r = ComputeComp(in, searched ? &replayed[0].leaves : nullptr, searched && replayed[0].proved);
  Expectation e{r.verdict, r.margin, {}, {}, {}};
  const long omega = searched ? static_cast<long>(replayed[0].leaves.size()) + 1 : 0;
  e.boost = {0, omega};
  e.arb = e.boost;
  ExpectDecision(ob, r, &e);
  return e;
}

}  // namespace

CompensationBase FindCompensationBase(const std::string& suffix, int k,
                                      const std::function<Verdict(const std::string&)>& verdict_of,
                                      const std::function<json(const std::string&)>& claims_of) {
  CompensationBase base;
  for (const char* variant : {"O3.tau_", "O3.joint_"}) {
    const std::string id = std::string(variant) + kCompChannel[k] + suffix;
    if (verdict_of(id) != Verdict::kProved) continue;
    const double s = O3Claims::FromJson(claims_of(id)).certified_sup;
    if (!base.sup || s < *base.sup) {
      base.sup = s;
      base.from = id;
    }
  }
  return base;
}

void AddO3CompRecipes(std::vector<std::pair<std::string, Recipe>>* table) {
  table->push_back({recipe::kO3Comp, {CompParts, ExpectComp}});
}

Obligation DescribeO3Comp(const VehicleGroup& group, const Obligation& o8, int k, const CompensationBase& base) {
  const double limit[3] = {group.limits.tau_u, group.limits.tau_q, group.limits.tau_r};
  const std::string ch = kCompChannel[k];
  Obligation o;
  o.id = std::string("O3.comp_") + ch + GroupSuffix(group);
  o.recipe = recipe::kO3Comp;
  o.spec_section = "docs/theory.md §4.10, §6.3 (O3 with the compensation)";
  o.statement = "S + sup over Omega of |J(:," + ch + ")^T F_hat| <= tau_bar_" + ch +
                ", where S bounds the paper's terms of |tau_c," + ch + "| (O3.tau_" + ch + " or O3.joint_" + ch +
                ") and F_hat is the nominal-model compensation; Omega = O4's level box x O8's box x the reference's "
                "ranges";
  o.method = "interval branch and bound over Omega of tau_bar - S - |J^T F_hat| (natural inclusion of the one "
             "templated F, split where |J^T F_hat| varies most, at most 3000 boxes), every leaf enclosed again in "
             "Boost.Interval and Arb";
  o.arithmetic = "rigorous interval";
  o.hypothesis = "none: a fact over the stated Omega; applying it to a run needs the run to stay in Omega (A0 "
                 "by O8, the level box by O4)";
  o.margin_unit = k == 0 ? "N" : "N*m";
  o.inputs = {{"channel", k},
              {"tau_limit", limit[k]},
              {"base_sup", base.sup ? NumberJson(*base.sup) : json()},
              {"base_from", base.from},
              {"omega_inputs", WithParams(OmegaInputsJson(group, o8), group.nominal)}};
  return o;
}

void SearchO3Comp(const BnbOptions& options, Obligation* o) {
  SearchAndDecideOnOmega(options, kCompBoxBudget, [](const json& in) { return CompParts(in, json()); }, ComputeComp, o);
}

}  // namespace verification
}  // namespace auvform
