// O2: the transformation facts of theory §2 over the attitude envelope |θ| ≤ θ_max,
// ψ ∈ [−π, π], by interval branch and bound on (θ, ψ).
#include <algorithm>
#include <cmath>

#include "verification/attitude.hpp"
#include "verification/obligations.hpp"
#include "verification/predicate_util.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"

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
  const Interval l2 = Interval(L) * Interval(L);
  Predicate p;
  p.evaluate = [L, l2](const Box& b) {
    const Interval det = Det3(CalcJacobian(CalcRotationT1(b[0], b[1]), L));
    if (det.upper() < l2.lower() || det.lower() > l2.upper()) {
      return BoxVerdict{Tribool::kFalse, det.upper(), Describe("det J excludes L^2:", det)};
    }
    return Positive(det, "det J");
  };
  p.point_slack = [L](const Point& x) { return Det3(CalcJacobian(CalcRotationT1(x[0], x[1]), L)); };
  return {{"attitude", AttitudeDomain(in), p}};
}

// ---- O2.orthonormal: T₁ᵀT₁ = I -----------------------------------------------------------
std::vector<PartSpec> OrthonormalParts(const json& in, const json&) {
  const double tol = in.at("tolerance").get<double>();
  Predicate p;
  p.evaluate = [tol](const Box& b) {
    const Mat3<Interval> gram = EncloseGram(b);
    double deviation = 0.0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const Interval d = gram(i, j) - Interval(i == j ? 1.0 : 0.0);
        if (!ContainsZero(d)) return BoxVerdict{Tribool::kFalse, -d.mag(), Describe("T1^T T1 - I", d)};
        deviation = std::max(deviation, d.mag());
      }
    }
    // Every enclosure holds I here, so the deviation's lower end is 0: never refuted.
    const Interval slack = Interval(tol) - Interval(deviation);
    if (slack.lower() >= 0.0) return BoxVerdict{Tribool::kTrue, slack.lower(), {}};
    return BoxVerdict{Tribool::kUnknown, slack.lower(), Describe("max|T1^T T1 - I| upper bound", Interval(deviation))};
  };
  return {{"attitude", AttitudeDomain(in), p}};
}

// ---- O2.M_bounds: eig(M) ⊂ [(1−δ)m₁, (1+δ)m₂] -----------------------------------------
/// M = T₁Λ_MT₁ᵀ = BBᵀ with B = T₁Λ_M^{1/2} has the eigenvalues of BᵀB = Λ^{1/2}PΛ^{1/2}
/// (P = T₁ᵀT₁), so Gershgorin discs of that interval matrix enclose eig(M) without using
/// T₁ᵀT₁ = I.
Interval GershgorinHull(const Box& b, const Vec3<Interval>& lambda_m) {
  const Mat3<Interval> gram = EncloseGram(b);
  const Vec3<Interval> root(sqrt(lambda_m[0]), sqrt(lambda_m[1]), sqrt(lambda_m[2]));
  Interval hull;
  for (int i = 0; i < 3; ++i) {
    Interval radius(0.0);
    for (int j = 0; j < 3; ++j) {
      if (j != i) radius += abs(root[i] * gram(i, j) * root[j]);
    }
    const Interval center = lambda_m[i] * gram(i, i);
    const Interval r(radius.upper());
    const Interval disc((Interval(center.lower()) - r).lower(), (Interval(center.upper()) + r).upper());
    hull = i == 0 ? disc : Hull(hull, disc);
  }
  return hull;
}

std::vector<PartSpec> MassParts(const json& in, const json&) {
  const double L = in.at("L").get<double>();
  AuvParams<double> params;
  params.m11 = in.at("m11").get<double>();
  params.m55 = in.at("m55").get<double>();
  params.m66 = in.at("m66").get<double>();
  const Vec3<Interval> lambda_m = CalcLambdaM<Interval>(params, L);
  const Interval m1 = min(min(lambda_m[0], lambda_m[1]), lambda_m[2]);
  const Interval m2 = max(max(lambda_m[0], lambda_m[1]), lambda_m[2]);
  const Interval delta(in.at("relative_tolerance").get<double>());
  const Interval lo = (Interval(1.0) - delta) * m1, hi = (Interval(1.0) + delta) * m2;
  Predicate p;
  p.evaluate = [lambda_m, lo, hi](const Box& b) {
    const Interval eig = GershgorinHull(b, lambda_m);
    if (!(eig.lower() > 0.0)) return BoxVerdict{Tribool::kUnknown, 0.0, Describe("eig(M) hull", eig)};
    // The Gershgorin hull over-approximates: outside the target it is undecided, not refuted.
    const Interval slack = min(Interval(eig.lower()) - lo, hi - Interval(eig.upper()));
    if (slack.lower() >= 0.0) return BoxVerdict{Tribool::kTrue, slack.lower(), {}};
    return BoxVerdict{Tribool::kUnknown, slack.lower(), Describe("eig(M) Gershgorin hull", eig)};
  };
  return {{"attitude", AttitudeDomain(in), p}};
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
  table->push_back({recipe::kO2Orthonormal, {OrthonormalParts, ExpectAllParts}});
  table->push_back({"O2.M_bounds", {MassParts, ExpectAllParts}});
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
  json orth = att;
  orth["tolerance"] = 0.01;
  out.push_back(Make(recipe::kO2Orthonormal,
                     "max_ij |(T1^T T1 - I)_ij| <= tolerance on the envelope, every enclosure "
                     "containing I (exactly T1^T T1 = I by cos^2 + sin^2 = 1)",
                     "interval branch and bound; natural and mean-value enclosures intersected",
                     "1 (tolerance minus the certified deviation)", orth, sfx));
  json mass = att;
  mass["m11"] = group.params.m11;
  mass["m55"] = group.params.m55;
  mass["m66"] = group.params.m66;
  mass["relative_tolerance"] = 0.02;
  out.push_back(Make("O2.M_bounds",
                     "(1 - d) m1 I <= M <= (1 + d) m2 I on the envelope, M positive definite "
                     "(exactly m1 I <= M <= m2 I: M - m1 I = T1 (Lambda_M - m1 I) T1^T >= 0)",
                     "interval branch and bound; Gershgorin discs of Lambda^{1/2} T1^T T1 "
                     "Lambda^{1/2}, which has the eigenvalues of M (BB^T vs B^T B)",
                     "kg", mass, sfx));
  return out;
}

std::vector<Obligation> RunO2(const VerificationInputs& in, const VehicleGroup& group,
                              const BnbOptions& options) {
  std::vector<Obligation> out = DescribeO2(in, group);
  BnbOptions tight = options;
  tight.slack_tightness = 0.5;
  RunParts(FindRecipe(out[0].recipe)->parts(out[0].inputs, out[0].claims), tight, &out[0]);
  for (std::size_t i = 1; i < out.size(); ++i) {
    RunParts(FindRecipe(out[i].recipe)->parts(out[i].inputs, out[i].claims), options, &out[i]);
  }
  return out;
}

}  // namespace verification
}  // namespace auvform
