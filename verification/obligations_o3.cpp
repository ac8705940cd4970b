// O3: the saturation bound of theory §4. τ_c = Jᵀτ_ζ,c is linear in τ_ζ,c, so over the box
// |τ_ζ,c,j| ≤ w_j (⊕ a ball of radius n for the joint NN variant) the sup of |τ_c,k| at one
// attitude is exactly Σ_j w_j |J_jk| + n ‖J(:,k)‖; its sup over the attitude envelope is
// certified by interval branch and bound on (θ, ψ) and compared with τ̄_k.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>

#include "verification/attitude.hpp"
#include "verification/obligations.hpp"
#include "verification/predicate_util.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace {

using nlohmann::json;
const char* const kChannel[3] = {"u", "q", "r"};

Box AttitudeDomain(const O3Inputs& in) {
  const double pi_up = Interval::Pi().upper();
  return {Interval(-in.theta_max, in.theta_max), Interval(-pi_up, pi_up)};
}

/// Box weights w and ball radius n of τ_ζ,c (theory §4): T_j = k_pj + k_dj + W_M√(N_h+1)
/// + ρ_M for the box variant; the joint variant moves W_M√(N_h+1) into the ball, since
/// ‖Ŵᵀσ̄‖₂ ≤ ‖Ŵ‖_F ‖σ̄‖₂ ≤ W_M √(N_h+1). Disabled terms are left out.
template <class I>
struct Weights {
  Vec3<I> w;
  I n{0.0};
};
template <class I = Interval>
Weights<I> CalcWeights(const O3Inputs& in) {
  auto lift = [](double x) { return I::DecimalAndBinary(x); };
  const I nn_bound = in.nn_enabled ? lift(in.w_max) * sqrt(I(in.hidden + 1)) : I(0.0);
  const I rho = in.robust_enabled ? lift(in.rho_max) : I(0.0);
  const bool joint = in.variant == "joint";
  Weights<I> out;
  for (int j = 0; j < 3; ++j) {
    out.w[j] = lift(in.kp[j]) + lift(in.kd[j]) + rho + (joint ? I(0.0) : nn_bound);
  }
  out.n = joint ? nn_bound : I(0.0);
  return out;
}

Eigen::Vector3d Mid(const Vec3<Interval>& v) { return {v[0].mid(), v[1].mid(), v[2].mid()}; }

std::vector<PartSpec> SupParts(const json& inputs, const json& claims) {
  const O3Inputs in = O3Inputs::FromJson(inputs);
  const Weights<Interval> wt = CalcWeights(in);
  const int k = in.channel;
  const double L = in.L;
  const double certified_sup = O3Claims::FromJson(claims).certified_sup;
  const Eigen::Vector3d w_mid = Mid(wt.w);
  const double n_mid = wt.n.mid(), sup_mid = certified_sup;
  Predicate p;
  SetEvaluate(&p, [in, k, L, certified_sup](auto tag) {
    using I = typename decltype(tag)::type;
    const Weights<I> wi = CalcWeights<I>(in);
    const I sup(certified_sup);
    return [wi, k, L, sup](const std::vector<I>& b) {
      return NonNegative(sup - EncloseTorqueBound(b, k, L, wi.w, wi.n), "sup - |tau_c,k| bound");
    };
  });
  p.point_slack = [=](const Point& x) { return sup_mid - TorqueBound(x[0], x[1], k, L, w_mid, n_mid); };
  p.split_dimension = [wt, k, L](const Box& b) { return TorqueSplitDimension(b, k, L, wt.w); };
  return {{"attitude", AttitudeDomain(in), p}};
}

/// Enclosure of the bound at one attitude (a point box), in arithmetic I.
template <class I>
I AttainedEnclosure(const O3Inputs& in, double theta, double psi) {
  const Weights<I> wt = CalcWeights<I>(in);
  return EncloseTorqueBound<I>({I(theta), I(psi)}, in.channel, in.L, wt.w, wt.n);
}

/// Rigorous lower end of the bound at one attitude (a point box).
double AttainedLower(const O3Inputs& in, double theta, double psi) {
  return AttainedEnclosure<Interval>(in, theta, psi).lower();
}

/// Grid search then a coordinate pattern search from the best grid points.
std::array<double, 3> FindAttained(const std::function<double(double, double)>& f, const Box& dom) {
  const int nt = 41, np = 81;
  std::vector<std::array<double, 3>> grid;
  for (int i = 0; i < nt; ++i) {
    for (int j = 0; j < np; ++j) {
      // width() is rounded up: the last grid point is clamped into the envelope.
      const double t = std::min(dom[0].lower() + dom[0].width() * i / (nt - 1), dom[0].upper());
      const double p = std::min(dom[1].lower() + dom[1].width() * j / (np - 1), dom[1].upper());
      grid.push_back({t, p, f(t, p)});
    }
  }
  std::sort(grid.begin(), grid.end(), [](const auto& a, const auto& b) { return a[2] > b[2]; });
  std::array<double, 3> best = grid.front();
  for (std::size_t s = 0; s < 6; ++s) {
    std::array<double, 3> x = grid[s];
    double step_t = dom[0].width() / (nt - 1), step_p = dom[1].width() / (np - 1);
    while (step_t > 1e-13 || step_p > 1e-13) {
      bool moved = false;
      const std::array<std::array<double, 2>, 4> dirs{
          {{step_t, 0.0}, {-step_t, 0.0}, {0.0, step_p}, {0.0, -step_p}}};
      for (const auto& d : dirs) {
        const double t = std::clamp(x[0] + d[0], dom[0].lower(), dom[0].upper());
        const double p = std::clamp(x[1] + d[1], dom[1].lower(), dom[1].upper());
        const double v = f(t, p);
        if (v > x[2]) { x = {t, p, v}; moved = true; }
      }
      if (!moved) { step_t *= 0.5; step_p *= 0.5; }
    }
    if (x[2] > best[2]) best = x;
  }
  return best;
}

/// The attitude search of `verify` (FindAttained on the floating bound): deterministic,
/// so the checker re-runs it to see that no higher attained value was left out.
std::array<double, 3> SearchAttained(const O3Inputs& in) {
  const Weights<Interval> wt = CalcWeights(in);
  const Eigen::Vector3d w_mid = Mid(wt.w);
  const double n_mid = wt.n.mid();
  auto f = [&](double t, double p) { return TorqueBound(t, p, in.channel, in.L, w_mid, n_mid); };
  return FindAttained(f, AttitudeDomain(in));
}

/// The refuting witness at (θ, ψ): the corner of the τ_ζ set that attains the bound there.
O3Witness MakeWitness(const O3Inputs& in, double theta, double psi, double attained, double lower) {
  const Weights<Interval> wt = CalcWeights(in);
  const Eigen::Vector3d w_mid = Mid(wt.w);
  const Mat3<double> t1 = CalcRotationT1(theta, psi);
  const Vec3<double> col = JacobianColumn(t1, in.channel, in.L);
  O3Witness w;
  w.attitude = {theta, psi};
  for (int j = 0; j < 3; ++j) {
    w.tau_zeta[j] = (col[j] >= 0 ? 1.0 : -1.0) * w_mid[j] + wt.n.mid() * col[j] / col.norm();
  }
  w.tau_c = attained;
  w.attained_lower = lower;
  return w;
}

std::string Pair(double a, double b) { return json{a, b}.dump(); }

/// The stored attitude lies in the envelope and attains at least what the search finds: a
/// lower, non-maximal attitude could turn a REFUTED channel into INCONCLUSIVE.
void CheckAttainedIsMaximum(const O3Inputs& in, const O3Claims& claims, Expectation* e) {
  const auto& att = claims.attained_attitude;
  if (!InBox(AttitudeDomain(in), {att[0], att[1]})) {
    e->problems.push_back("attained_attitude " + Pair(att[0], att[1]) + " lies outside the attitude envelope " +
                          BoxJson(AttitudeDomain(in)).dump());
  }
  const std::array<double, 3> found = SearchAttained(in);
  if (claims.attained < found[2] - 1e-12 * std::max(1.0, std::fabs(found[2]))) {
    e->problems.push_back("attained " + NumberJson(claims.attained).dump() + " at " + Pair(att[0], att[1]) +
                          " is below the " + NumberJson(found[2]).dump() + " that verify's attitude search finds at " +
                          Pair(found[0], found[1]) + ": not the attained maximum (a refutation may be hidden)");
  }
}

/// The attained value and its comparison with τ̄ in Arb: the stored (Boost) lower end may
/// not exceed Arb's enclosure, and a REFUTED or PROVED comparison must hold in Arb too.
void CheckSupInArb(const O3Inputs& in, const O3Claims& claims, Verdict boost_verdict, Expectation* e) {
  const auto& att = claims.attained_attitude;
  const ArbInterval at = AttainedEnclosure<ArbInterval>(in, att[0], att[1]);
  const ArbInterval limit = ArbInterval::DecimalAndBinary(in.tau_limit);
  e->arb.derived += 2;
  e->boost.derived += 2;
  if (claims.attained_lower > at.upper()) {
    e->problems.push_back("attained_lower " + NumberJson(claims.attained_lower).dump() +
                          " exceeds Arb's enclosure " + Pair(at.lower(), at.upper()) + " of the bound at the attitude");
  }
  if (boost_verdict == Verdict::kRefuted && !(at.lower() > limit.upper())) {
    e->problems.push_back("REFUTED in Boost.Interval, but Arb does not confirm the attained value " +
                          Pair(at.lower(), at.upper()) + " above tau_limit " + Pair(limit.lower(), limit.upper()));
  }
  if (boost_verdict == Verdict::kProved && !(claims.certified_sup <= limit.lower())) {
    e->problems.push_back("PROVED in Boost.Interval, but Arb does not confirm certified_sup <= tau_limit " +
                          Pair(limit.lower(), limit.upper()));
  }
  if (boost_verdict == Verdict::kRefuted) {
    ++e->boost.witnesses;
    ++e->arb.witnesses;
  }
}

/// The stored witness: the attained attitude and value, the commanded torque and the corner
/// of the tau_zeta set it uses.
void CheckSupWitness(const json& w, const O3Inputs& in, const O3Claims& claims, double lower, Expectation* e) {
  const auto& att = claims.attained_attitude;
  if (e->verdict == Verdict::kRefuted && w.is_null()) e->problems.push_back("REFUTED without a witness");
  if (w.is_null()) return;
  if (w.at("attitude") != json{att[0], att[1]} || NumberFrom(w.at("attained_lower")) != lower) {
    e->problems.push_back("witness attitude or value differs from its re-evaluation");
  }
  const O3Witness stored = O3Witness::FromJson(w);
  const O3Witness again = MakeWitness(in, att[0], att[1], claims.attained, lower);
  bool same = std::fabs(stored.tau_c - again.tau_c) <= 1e-12 * std::max(1.0, std::fabs(again.tau_c));
  for (int j = 0; j < 3; ++j) {
    same = same && std::fabs(stored.tau_zeta[j] - again.tau_zeta[j]) <=
                       1e-12 * std::max(1.0, std::fabs(again.tau_zeta[j]));
  }
  if (!same) e->problems.push_back("witness tau_c or tau_zeta differs from its re-evaluation");
  e->witness = again.ToJson();
  e->witness_derived = true;
}

/// O3's details, figures for people: all from the inputs, the claims and whether the sup
/// over the attitude envelope was certified.
json O3DetailsOf(const O3Inputs& in, const O3Claims& claims, bool certified) {
  const Weights wt = CalcWeights(in);
  const Eigen::Vector3d w_mid = Mid(wt.w);
  const double tmax = std::max({wt.w[0].mid(), wt.w[1].mid(), wt.w[2].mid()});
  const double scale = in.channel == 0 ? 1.0 : in.L;
  O3Details details;
  details.tau_limit = in.tau_limit;
  details.sup_certified = certified;
  details.certified_sup = claims.certified_sup;
  details.attained = claims.attained;
  details.tightness = claims.attained / claims.certified_sup;
  details.weights_T = {w_mid[0], w_mid[1], w_mid[2]};
  details.nn_ball = wt.n.mid();
  details.crude_closed_form = scale * std::sqrt(3.0) * tmax + scale * wt.n.mid();
  return details.ToJson();
}

Expectation ExpectSup(const json& ob, const std::vector<PartSpec>&, const std::vector<ReplayedPart>& parts) {
  Expectation e;
  const O3Inputs in = O3Inputs::FromJson(ob.at("inputs"));
  const O3Claims claims = O3Claims::FromJson(ob.at("claims"));
  const double sup = claims.certified_sup;
  const auto& att = claims.attained_attitude;
  const double lower = AttainedLower(in, att[0], att[1]);
  if (lower != claims.attained_lower) {
    e.problems.push_back("attained_lower does not match its re-evaluation at the stored attitude");
  }
  {  // the attained value is the floating-point bound at that attitude (to the last bits)
    const Weights<Interval> wt = CalcWeights(in);
    const double at = TorqueBound(att[0], att[1], in.channel, in.L, Mid(wt.w), wt.n.mid());
    if (!(std::fabs(at - claims.attained) <= 1e-12 * std::max(1.0, std::fabs(at)))) {
      e.problems.push_back("attained does not match the bound at the stored attitude");
    }
  }
  CheckAttainedIsMaximum(in, claims, &e);
  const Interval limit = EncloseDecimalAndBinary(in.tau_limit);
  const bool certified = !parts.empty() && parts.front().proved;
  if (certified && sup <= limit.lower()) {
    e.verdict = Verdict::kProved;
  } else if (lower > limit.upper()) {
    e.verdict = Verdict::kRefuted;
  }
  e.margin = e.verdict == Verdict::kRefuted ? limit.mid() - lower : limit.mid() - sup;
  CheckSupInArb(in, claims, e.verdict, &e);
  CheckSupWitness(ob.at("witness"), in, claims, lower, &e);
  e.claims = claims.ToJson();  // its keys as verify writes them; the values checked above
  e.details = O3DetailsOf(in, claims, certified);
  return e;
}

O3Inputs ChannelInputs(const VerificationInputs& in, const VehicleGroup& g, int k, const char* variant) {
  const auto& c = g.gains;
  const double limit[3] = {g.limits.tau_u, g.limits.tau_q, g.limits.tau_r};
  O3Inputs out;
  out.theta_max = in.theta_max;
  out.L = c.L;
  out.channel = k;
  out.variant = variant;
  out.tau_limit = limit[k];
  out.kp = {c.kp[0], c.kp[1], c.kp[2]};
  out.kd = {c.kd[0], c.kd[1], c.kd[2]};
  out.w_max = c.w_max;
  out.hidden = c.hidden;
  out.rho_max = c.rho_max;
  out.nn_enabled = c.nn_enabled;
  out.robust_enabled = c.robust_enabled;
  return out;
}

/// Certifies sup f ≤ S for an S just above the attained value, retrying wider if needed.
void CertifySup(const BnbOptions& options, std::array<double, 3>* attained, Obligation* o) {
  const double gaps[] = {1e-6, 1e-4, 1e-2, 1e-1};
  for (double gap : gaps) {
    const double s = (*attained)[2] + std::max(gap * std::fabs((*attained)[2]), 1e-9);
    O3Claims claims;
    claims.certified_sup = s;
    o->claims = claims.ToJson();
    RunParts(FindRecipe(o->recipe)->parts(o->inputs, o->claims), options, o);
    if (o->verdict == Verdict::kProved) return;
    if (!o->witness.is_null()) {  // a better attitude than the search found
      const auto& p = o->witness.at("point");
      const double t = p[0].get<double>(), q = p[1].get<double>();
      *attained = {t, q, s - NumberFrom(o->witness.at("float_slack"))};
    }
  }
}

/// Channel k's obligation without its search: id, texts and inputs.
Obligation DescribeChannel(const VerificationInputs& in, const VehicleGroup& g, int k, bool joint) {
  Obligation o;
  const std::string ch = kChannel[k];
  o.id = std::string(joint ? "O3.joint_" : "O3.tau_") + ch + GroupSuffix(g);
  o.recipe = joint ? recipe::kO3Joint : recipe::kO3Box;
  o.spec_section = "docs/theory.md §4.8, §4.9, §6.3 (O3)";
  o.statement = "sup over |theta| <= theta_max, psi in [-pi, pi] and " +
                std::string(joint ? "|tau_zeta,j| <= k_pj + k_dj + rho_M plus the NN ball "
                                    "||W^T sigma|| <= W_M sqrt(N_h+1)"
                                  : "the box |tau_zeta,c,j| <= T_j = k_pj + k_dj + W_M sqrt(N_h+1) + rho_M") +
                " of |tau_c," + ch + "| <= tau_bar_" + ch;
  o.method = "exact sup over the tau_zeta set at fixed attitude (linearity), interval branch and "
             "bound on the attitude (natural and mean-value forms); attained value by grid and "
             "pattern search, confirmed as a point interval";
  o.hypothesis = "none: a fact over the stated attitude envelope and tau_zeta set (the law clamps "
                 "its estimates, docs/theory.md §4.5); applying it to a run needs A0, see O4";
  o.margin_unit = k == 0 ? "N" : "N*m";
  o.inputs = ChannelInputs(in, g, k, joint ? "joint" : "box").ToJson();
  return o;
}

Obligation RunChannel(const VerificationInputs& in, const VehicleGroup& g, int k, bool joint,
                      const BnbOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  Obligation o = DescribeChannel(in, g, k, joint);
  const O3Inputs inputs = O3Inputs::FromJson(o.inputs);
  std::array<double, 3> best = SearchAttained(inputs);
  CertifySup(options, &best, &o);
  const double lower = AttainedLower(inputs, best[0], best[1]);
  O3Claims claims = O3Claims::FromJson(o.claims);
  claims.attained_attitude = {best[0], best[1]};
  claims.attained = best[2];
  claims.attained_lower = lower;
  o.claims = claims.ToJson();
  const Expectation e = ExpectSup(ToJson(o, 0), {}, {{"attitude", {}, o.verdict == Verdict::kProved, 0}});
  const bool certified = o.verdict == Verdict::kProved;
  o.verdict = e.verdict;
  o.margin = e.margin;
  o.witness = nullptr;
  if (o.verdict == Verdict::kRefuted) o.witness = MakeWitness(inputs, best[0], best[1], best[2], lower).ToJson();
  o.details = O3DetailsOf(inputs, claims, certified);
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return o;
}

}  // namespace

void AddO3Recipes(std::vector<std::pair<std::string, Recipe>>* table) {
  table->push_back({recipe::kO3Box, {SupParts, ExpectSup}});
  table->push_back({recipe::kO3Joint, {SupParts, ExpectSup}});
}

std::vector<Obligation> DescribeO3(const VerificationInputs& in, const VehicleGroup& group) {
  std::vector<Obligation> out;
  for (bool joint : {false, true}) {
    for (int k = 0; k < 3; ++k) out.push_back(DescribeChannel(in, group, k, joint));
  }
  return out;
}

std::vector<Obligation> RunO3(const VerificationInputs& in, const VehicleGroup& group,
                              const BnbOptions& options) {
  std::vector<Obligation> out;
  for (bool joint : {false, true}) {
    for (int k = 0; k < 3; ++k) out.push_back(RunChannel(in, group, k, joint, options));
  }
  return out;
}

}  // namespace verification
}  // namespace auvform
