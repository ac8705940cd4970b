#include "lyapunov/bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/math.hpp"
#include "common/scalar.hpp"

namespace auvform {
namespace lyapunov {
namespace {

inline double Min(double a, double b) { return std::min(a, b); }
inline Interval Min(const Interval& a, const Interval& b) { return auvform::min(a, b); }
inline ArbInterval Min(const ArbInterval& a, const ArbInterval& b) { return auvform::min(a, b); }
inline double Max(double a, double b) { return std::max(a, b); }
inline Interval Max(const Interval& a, const Interval& b) { return auvform::max(a, b); }
inline ArbInterval Max(const ArbInterval& a, const ArbInterval& b) { return auvform::max(a, b); }

template <class T>
T MinEntry(const Vec3<T>& v) {
  return Min(Min(v[0], v[1]), v[2]);
}

/// The certain truth of x ≥ 0: for double its value, for Interval kTrue only when the
/// whole enclosure is non-negative.
template <class T>
bool CertainlyNonNegative(const T& x) {
  return math::GreaterEqual(x, T(0.0)) == Tribool::kTrue;
}

/// The upper end of a bound as a double (the value itself for double).
inline double UpperEnd(double x) { return x; }
inline double UpperEnd(const Interval& x) { return x.upper(); }
inline double UpperEnd(const ArbInterval& x) { return x.upper(); }

/// α(V̄)V̄ − c, increasing in V̄ (theory §5).
template <class T>
T LevelExcess(const BoundInputs<T>& in, const T& c, double v_bar) {
  return CalcRateAtLevel(in, v_bar) * T(v_bar) - c;
}

/// The root of the increasing α(V̄)V̄ − c in double, by bisection on a log scale.
double SolveLevelInDouble(const BoundInputs<double>& in, double c) {
  double lo = 0.0, hi = 1.0;
  while (LevelExcess(in, c, hi) <= 0.0) {
    lo = hi;
    hi *= 2.0;
    if (!std::isfinite(hi)) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = lo + 0.5 * (hi - lo);
    (LevelExcess(in, c, mid) <= 0.0 ? lo : hi) = mid;
  }
  return hi;
}

BoundInputs<double> ToDouble(const BoundInputs<double>& in) { return in; }
template <class I>
BoundInputs<double> ToDouble(const BoundInputs<I>& in) {
  auto mid = [](const I& x) { return x.mid(); };
  BoundInputs<double> d;
  d.kp = in.kp.unaryExpr(mid);
  d.kd = in.kd.unaryExpr(mid);
  d.lambda = in.lambda.unaryExpr(mid);
  d.gamma_w = mid(in.gamma_w); d.kappa_w = mid(in.kappa_w); d.w_max = mid(in.w_max);
  d.gamma_v = mid(in.gamma_v); d.kappa_v = mid(in.kappa_v); d.v_max = mid(in.v_max);
  d.gamma_rho = mid(in.gamma_rho); d.kappa_rho = mid(in.kappa_rho);
  d.rho_max = mid(in.rho_max); d.epsilon = mid(in.epsilon);
  d.m1 = mid(in.m1); d.m2 = mid(in.m2);
  d.nn = in.nn;
  return d;
}

/// The smallest V̄ ≥ the double root at which c ≤ α(V̄)V̄ is certain in T.
template <class T>
double CertifyLevel(const BoundInputs<T>& in, const T& c, double v_root) {
  double v = v_root;
  for (int i = 0; i < 200 && std::isfinite(v); ++i) {
    if (CertainlyNonNegative(LevelExcess(in, c, v))) return v;
    v *= 1.0 + 1e-14 * std::ldexp(1.0, i);
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

template <class T>
BoundInputs<T> MakeBoundInputs(const VehicleControlConfig& g, const AuvParams<double>& p) {
  BoundInputs<T> in;
  for (int k = 0; k < 3; ++k) {
    in.kp[k] = Lift<T>(g.kp[k]);
    in.kd[k] = Lift<T>(g.kd[k]);
    in.lambda[k] = Lift<T>(g.lambda[k]);
  }
  in.gamma_w = Lift<T>(g.gamma_w); in.kappa_w = Lift<T>(g.kappa_w); in.w_max = Lift<T>(g.w_max);
  in.gamma_v = Lift<T>(g.gamma_v); in.kappa_v = Lift<T>(g.kappa_v); in.v_max = Lift<T>(g.v_max);
  in.gamma_rho = Lift<T>(g.gamma_rho); in.kappa_rho = Lift<T>(g.kappa_rho);
  in.rho_max = Lift<T>(g.rho_max);
  in.epsilon = Lift<T>(g.epsilon);
  in.nn = g.nn_enabled;
  const T l2 = Lift<T>(g.L) * Lift<T>(g.L);
  const T a = Lift<T>(p.m11), b = Lift<T>(p.m66) / l2, d = Lift<T>(p.m55) / l2;  // Λ_M (§2)
  in.m1 = Min(Min(a, b), d);
  in.m2 = Max(Max(a, b), d);
  return in;
}

template <class T>
T CalcConstantC(const BoundInputs<T>& in) {
  if (!in.nn) return ConstantC(in.kappa_w, T(0.0), in.kappa_v, T(0.0), in.kappa_rho, in.rho_max, in.epsilon);
  return ConstantC(in.kappa_w, in.w_max, in.kappa_v, in.v_max, in.kappa_rho, in.rho_max, in.epsilon);
}

template <class T>
T CalcDecayRate(const BoundInputs<T>& in, const T& e_bar, const T& r_bar) {
  const T error_rate = Beta(e_bar) * MinEntry(in.lambda);
  const T filtered_rate = FilteredErrorRate(MinEntry(in.kd), r_bar, in.m2);
  const T robust_rate = in.kappa_rho * in.gamma_rho;
  const T adaptation =
      in.nn ? Min(Min(in.kappa_w * in.gamma_w, in.kappa_v * in.gamma_v), robust_rate) : robust_rate;
  return Min(Min(error_rate, filtered_rate), adaptation);
}

template <class T>
T CalcSemiGlobalThreshold(const BoundInputs<T>& in) {
  return MinEntry(in.lambda) * MinEntry(in.kp);
}

template <class T>
LevelBox<T> CalcLevelBox(const BoundInputs<T>& in, double v_bar) {
  const T v(v_bar);
  return {LevelError(v, MinEntry(in.kp)), LevelFilteredError(v, in.m1)};
}

template <class T>
T CalcRateAtLevel(const BoundInputs<T>& in, double v_bar) {
  const LevelBox<T> box = CalcLevelBox(in, v_bar);
  return CalcDecayRate(in, box.e_bar, box.r_bar);
}

template <class T>
T CalcInitialLevel(const BoundInputs<T>& in, const T& v_e0, const T& vhat0_frobenius) {
  const T half(0.5);
  if (!in.nn) return v_e0 + half * math::Square(in.rho_max) / in.gamma_rho;
  return v_e0 + half * math::Square(in.w_max) / in.gamma_w +
         half * math::Square(in.v_max + vhat0_frobenius) / in.gamma_v +
         half * math::Square(in.rho_max) / in.gamma_rho;
}

template <class T>
T CalcUltimateFilteredError(const T& c, const T& alpha, const T& m1) {
  return UltimateFilteredError(c, alpha, m1);
}

template <class T>
T CalcUltimateError(const T& c, const T& alpha, const T& kp_k, const T& r_inf,
                    const T& lambda_k) {
  const T from_level = UltimateLevelError(c, alpha, kp_k);
  if (math::Greater(lambda_k, r_inf) != Tribool::kTrue) return from_level;
  return Min(from_level, math::atanh(r_inf / lambda_k));
}

template <class T>
T CalcEnvelope(const T& v_bar, const T& alpha, const T& c, double t) {
  const T decay = math::exp(-alpha * T(t));
  return v_bar * decay + (c / alpha) * (-math::expm1(-alpha * T(t)));
}

template <class T>
T CalcEnvelopeErrorBound(const T& v_env, const T& kp_k) {
  return ArccoshExp(v_env / kp_k);
}

namespace {
/// c, the threshold, the criterion and V̄₀: what both entry points start from.
template <class T>
SemiGlobalBounds<T> CriterionPart(const BoundInputs<T>& in, const T& v_e0, const T& vhat0_frobenius) {
  SemiGlobalBounds<T> out;
  out.c = CalcConstantC(in);
  out.threshold = CalcSemiGlobalThreshold(in);
  out.exists = math::Greater(out.threshold, out.c);
  out.v_bar0 = CalcInitialLevel(in, v_e0, vhat0_frobenius);
  return out;
}

/// r_∞ and e_∞,k of §5.7 for the rate `alpha`.
template <class T>
void UltimateBounds(const BoundInputs<T>& in, const T& c, const T& alpha, T* r_inf, Vec3<T>* e_inf) {
  *r_inf = CalcUltimateFilteredError(c, alpha, in.m1);
  for (int k = 0; k < 3; ++k) (*e_inf)[k] = CalcUltimateError(c, alpha, in.kp[k], *r_inf, in.lambda[k]);
}

/// Completes `out` (its criterion part computed and holding) at the level V̄*.
template <class T>
SemiGlobalBounds<T> AtLevel(const BoundInputs<T>& in, SemiGlobalBounds<T> out, double v_bar_star) {
  out.v_bar_star = v_bar_star;
  out.v_bar = std::max(UpperEnd(out.v_bar0), out.v_bar_star);
  out.level_certified = std::isfinite(out.v_bar) && std::isfinite(out.v_bar_star) &&
                        CertainlyNonNegative(LevelExcess(in, out.c, out.v_bar)) &&
                        CertainlyNonNegative(LevelExcess(in, out.c, out.v_bar_star));
  if (!out.level_certified) return out;
  const LevelBox<T> box = CalcLevelBox(in, out.v_bar);
  out.e_bar = box.e_bar;
  out.r_bar = box.r_bar;
  out.alpha = CalcDecayRate(in, box.e_bar, box.r_bar);
  UltimateBounds(in, out.c, out.alpha, &out.r_inf_at_v_bar, &out.e_inf_at_v_bar);
  // Ultimate bounds (§5.7): every level above the root of α(V̄)V̄ = c is entered and not
  // left, so limsup V ≤ the root ≤ V̄*, and the rate on {V ≤ V̄*} is α(V̄*) ≥ α(V̄).
  out.alpha_star = CalcRateAtLevel(in, out.v_bar_star);
  UltimateBounds(in, out.c, out.alpha_star, &out.r_inf, &out.e_inf);
  return out;
}
}  // namespace

template <class T>
SemiGlobalBounds<T> CalcSemiGlobalBounds(const BoundInputs<T>& in, const T& v_e0,
                                         const T& vhat0_frobenius) {
  SemiGlobalBounds<T> out = CriterionPart(in, v_e0, vhat0_frobenius);
  if (out.exists != Tribool::kTrue) return out;
  const BoundInputs<double> mid = ToDouble(in);
  const double root = SolveLevelInDouble(mid, CalcConstantC(mid));
  return AtLevel(in, out, CertifyLevel(in, out.c, root));
}

template <class T>
SemiGlobalBounds<T> CalcSemiGlobalBoundsAtLevel(const BoundInputs<T>& in, const T& v_e0,
                                                const T& vhat0_frobenius, double v_bar_star) {
  const SemiGlobalBounds<T> out = CriterionPart(in, v_e0, vhat0_frobenius);
  if (out.exists != Tribool::kTrue) return out;
  return AtLevel(in, out, v_bar_star);
}


#define AUVFORM_INSTANTIATE_BOUNDS(T)                                                      \
  template BoundInputs<T> MakeBoundInputs<T>(const VehicleControlConfig&,                  \
                                             const AuvParams<double>&);                    \
  template T CalcConstantC<T>(const BoundInputs<T>&);                                      \
  template T CalcDecayRate<T>(const BoundInputs<T>&, const T&, const T&);                  \
  template T CalcSemiGlobalThreshold<T>(const BoundInputs<T>&);                            \
  template LevelBox<T> CalcLevelBox<T>(const BoundInputs<T>&, double);                     \
  template T CalcRateAtLevel<T>(const BoundInputs<T>&, double);                            \
  template T CalcInitialLevel<T>(const BoundInputs<T>&, const T&, const T&);               \
  template T CalcUltimateFilteredError<T>(const T&, const T&, const T&);                   \
  template T CalcUltimateError<T>(const T&, const T&, const T&, const T&, const T&);       \
  template T CalcEnvelope<T>(const T&, const T&, const T&, double);                        \
  template T CalcEnvelopeErrorBound<T>(const T&, const T&);                                \
  template SemiGlobalBounds<T> CalcSemiGlobalBounds<T>(const BoundInputs<T>&, const T&,    \
                                                       const T&);                          \
  template SemiGlobalBounds<T> CalcSemiGlobalBoundsAtLevel<T>(const BoundInputs<T>&, const T&, \
                                                              const T&, double);
// ArbInterval, the checker's second arithmetic: the O1.sector_e constant β(ē) and O4's numbers.
AUVFORM_FOR_EACH_BOUND_SCALAR(AUVFORM_INSTANTIATE_BOUNDS)
#undef AUVFORM_INSTANTIATE_BOUNDS

}  // namespace lyapunov
}  // namespace auvform
