// O2: the transformation facts of theory §2. det J by interval branch and bound on
// (θ, ψ) over the attitude envelope |θ| ≤ θ_max, ψ ∈ [−π, π]; T₁ᵀT₁ = I and
// m₁I ≤ M ≤ m₂I exactly, by a symbolic reduction of the identity (trig_identity.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>

#include "verification/attitude.hpp"
#include "verification/obligations.hpp"
#include "verification/predicate_util.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"
#include "verification/trig_identity.hpp"

namespace auvform {
namespace verification {
namespace {

using nlohmann::json;

/// [−θ_max, θ_max] × [−π, π] (π rounded up, so the box holds [−π, π]).
Box AttitudeDomain(const json& in) {
  const double theta_max = in.at("theta_max").get<double>();
  const double pi_up = Interval::Pi().upper();
  return {Interval(-theta_max, theta_max), Interval(-pi_up, pi_up)};
}

template <class T>
T Det3(const Mat3<T>& a) {
  return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
         a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
         a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}

// ---- O2.detJ: det J ∋ L², ∌ 0 ----------------------------------------------------------
std::vector<PartSpec> DetJParts(const json& in, const json&) {
  const double L = in.at("L").get<double>();
  Predicate p;
  SetEvaluate(&p, [L](auto tag) {
    using I = typename decltype(tag)::type;
    const I l2 = I(L) * I(L);
    return [L, l2](const std::vector<I>& b) {
      const I det = Det3(CalcJacobian(CalcRotationT1(b[0], b[1]), L));
      if (det.upper() < l2.lower() || det.lower() > l2.upper()) {
        return BoxVerdict{Tribool::kFalse, det.upper(), Describe("det J excludes L^2:", det)};
      }
      return Positive(det, "det J");
    };
  });
  p.point_slack = [L](const Point& x) { return Det3(CalcJacobian(CalcRotationT1(x[0], x[1]), L)); };
  return {{"attitude", AttitudeDomain(in), p}};
}

// ---- O2.orthonormal, O2.M_bounds: exact facts, no parts ---------------------------------
/// The identity behind both, T₁ᵀT₁ = T₁T₁ᵀ = I, reduced symbolically (trig_identity.hpp).
Expectation ExpectIdentity(const IdentityCheck& check, double margin) {
  Expectation e;
  e.verdict = check.holds ? Verdict::kProved : Verdict::kRefuted;
  e.margin = check.holds ? margin : 0.0;
  e.claims = json::object();  // verify writes none and no details for these two
  e.details = json::object();
  return e;
}

std::vector<PartSpec> NoParts(const json&, const json&) { return {}; }

Expectation ExpectOrthonormal(const json&, const std::vector<PartSpec>&, const std::vector<ReplayedPart>&) {
  return ExpectIdentity(CheckRotationOrthonormal(), 0.0);
}

/// Λ_M = diag(m11, m66/L², m55/L²) with every scenario number enclosed as decimal and
/// binary (one policy for all obligations); m1 = min λ_i, m2 = max λ_i.
template <class I = Interval>
struct MassBounds {
  I m1, m2;
};
template <class I = Interval>
MassBounds<I> EncloseMasses(const json& in) {
  auto lift = [&](const char* key) { return I::DecimalAndBinary(in.at(key).get<double>()); };
  const I L = lift("L");
  const I l2 = L * L;
  const I lam[3] = {lift("m11"), lift("m66") / l2, lift("m55") / l2};
  return {min(min(lam[0], lam[1]), lam[2]), max(max(lam[0], lam[1]), lam[2])};
}

/// m1 and m2 again in Arb: each claimed [lo, hi] must contain Arb's enclosure, and a
/// PROVED m1 > 0 must hold there too.
void CheckMassesInArb(const json& in, const MassBounds<>& boost, Expectation* e) {
  const MassBounds<ArbInterval> arb = EncloseMasses<ArbInterval>(in);
  e->boost.derived += 2;
  e->arb.derived += 2;
  const std::pair<const char*, std::pair<Interval, ArbInterval>> pairs[2] = {{"m1", {boost.m1, arb.m1}},
                                                                             {"m2", {boost.m2, arb.m2}}};
  for (const auto& [name, both] : pairs) {
    if (!(both.first.lower() <= both.second.lower() && both.second.upper() <= both.first.upper())) {
      e->problems.push_back(std::string(name) + " [" + NumberJson(both.first.lower()).dump() + ", " +
                            NumberJson(both.first.upper()).dump() + "] does not contain Arb's enclosure [" +
                            NumberJson(both.second.lower()).dump() + ", " + NumberJson(both.second.upper()).dump() +
                            "]");
    }
  }
  if (e->verdict == Verdict::kProved && !(arb.m1.lower() > 0.0)) {
    e->problems.push_back("m1 > 0 holds in Boost.Interval but not in Arb");
  }
}

/// O2.M_bounds' claims: the enclosures [lo, hi] of m1 and m2.
json MassClaims(const MassBounds<>& m) {
  return {{"m1", {m.m1.lower(), m.m1.upper()}}, {"m2", {m.m2.lower(), m.m2.upper()}}};
}

/// Margin: the certified lower bound of m1 (M ⪰ m1 I ≻ 0 needs m1 > 0).
Expectation ExpectMass(const json& ob, const std::vector<PartSpec>&, const std::vector<ReplayedPart>&) {
  const MassBounds m = EncloseMasses(ob.at("inputs"));
  Expectation e = ExpectIdentity(CheckRotationOrthonormal(), m.m1.lower());
  if (e.verdict == Verdict::kProved && !(m.m1.lower() > 0.0)) e.verdict = Verdict::kInconclusive;
  CheckMassesInArb(ob.at("inputs"), m, &e);
  e.claims = MassClaims(m);
  const json& claims = ob.at("claims");
  if (!claims.is_object() || claims.value("m1", json()) != e.claims.at("m1") ||
      claims.value("m2", json()) != e.claims.at("m2")) {
    e.problems.push_back("claims m1, m2 differ from the enclosures of min and max lambda_i");
  }
  return e;
}

Obligation Make(const std::string& id, const std::string& statement, const std::string& method,
                const std::string& unit, json inputs, const std::string& suffix) {
  Obligation o;
  o.id = id + suffix;
  o.recipe = id;
  o.statement = statement;
  o.spec_section = "docs/theory.md §2.7, §6.2 (O2)";
  o.method = method;
  o.hypothesis = "none: a fact over the stated envelope |theta| <= theta_max; applying it to a run "
                 "needs A0, see O4";
  o.margin_unit = unit;
  o.inputs = std::move(inputs);
  return o;
}

}  // namespace

void AddO2Recipes(std::vector<std::pair<std::string, Recipe>>* table) {
  table->push_back({"O2.detJ", {DetJParts, ExpectAllParts}});
  table->push_back({recipe::kO2Orthonormal, {NoParts, ExpectOrthonormal}});
  table->push_back({"O2.M_bounds", {NoParts, ExpectMass}});
}

std::vector<Obligation> DescribeO2(const VerificationInputs& in, const VehicleGroup& group) {
  const std::string sfx = GroupSuffix(group);
  const double L = group.gains.L;
  const json att = {{"theta_max", in.theta_max}, {"L", L}};
  std::vector<Obligation> out;
  out.push_back(Make("O2.detJ", "det J(theta, psi) has an enclosure containing L^2 and excluding 0 "
                     "on the envelope (J invertible at every attitude)",
                     "interval branch and bound on (theta, psi), cofactor expansion of J = T1 B_L",
                     "m^2 (lower bound of det J)", att, sfx));
  out.push_back(Make(recipe::kO2Orthonormal,
                     "T1^T T1 = T1 T1^T = I at every attitude (exact)",
                     "symbolic: CalcRotationT1 evaluated on angle symbols, every entry of "
                     "T1^T T1 - I and T1 T1^T - I reduced modulo c^2 + s^2 = 1 to the zero "
                     "polynomial (integer coefficients, no rounding)",
                     "exact identity (margin 0)", att, sfx));
  out.back().arithmetic = "exact algebra";
  json mass = att;
  mass["m11"] = group.params.m11;
  mass["m55"] = group.params.m55;
  mass["m66"] = group.params.m66;
  Obligation m = Make("O2.M_bounds",
                      "m1 I <= M <= m2 I at every attitude, m1 = min lambda_i > 0, m2 = max "
                      "lambda_i of Lambda_M = diag(m11, m66/L^2, m55/L^2) (exact: M - m1 I = "
                      "T1 (Lambda_M - m1 I) T1^T >= 0 and m2 I - M = T1 (m2 I - Lambda_M) "
                      "T1^T >= 0, since T1 T1^T = I)",
                      "the identity T1 T1^T = I proved symbolically (as O2.orthonormal); "
                      "lambda_i, m1, m2 enclosed from the decimal and binary scenario values",
                      "kg (certified lower bound of m1)", mass, sfx);
  m.arithmetic = "exact algebra and rigorous interval";
  const MassBounds enc = EncloseMasses(mass);
  m.claims = MassClaims(enc);
  out.push_back(std::move(m));
  return out;
}

std::vector<Obligation> RunO2(const VerificationInputs& in, const VehicleGroup& group,
                              const BnbOptions& options) {
  std::vector<Obligation> out = DescribeO2(in, group);
  BnbOptions tight = options;
  tight.slack_tightness = 0.5;
  RunParts(FindRecipe(out[0].recipe)->parts(out[0].inputs, out[0].claims), tight, &out[0]);
  for (std::size_t i = 1; i < out.size(); ++i) {  // the exact facts: no search
    const auto start = std::chrono::steady_clock::now();
    const Expectation e = FindRecipe(out[i].recipe)->expect(ToJson(out[i], 0), {}, {});
    out[i].verdict = e.verdict;
    out[i].margin = e.margin;
    out[i].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return out;
}

}  // namespace verification
}  // namespace auvform
