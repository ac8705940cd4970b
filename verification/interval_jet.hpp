#pragma once
/// @file
/// The mean-value inclusion of the searches over Omega (docs/theory.md §6.4): a forward-mode
/// scalar whose value and N partial derivatives are intervals (Interval or ArbInterval), and
/// the enclosure
///
///   f(X) ⊆ f(X)_natural ∩ ( f(m) + Σ_k ∂f/∂x_k(X) · (X_k − m_k) ),   m the midpoint of X,
///
/// which holds by the mean-value theorem along the segment from m to any x in X (the
/// derivative enclosure ∂f/∂x_k(X) is taken over the whole box). The natural inclusion's
/// width grows with the box's; the mean-value form's shrinks quadratically with it, so the
/// branch and bound over Omega's 14 coordinates stops where the natural inclusion keeps
/// splitting.
///
/// The templates run unchanged on IntervalJet through the math shim's extension point. Where
/// a template asks for something a box cannot answer — a comparison the box leaves undecided,
/// or a plain value (math::Value) — the jet throws UndecidedJet and MeanValue falls back to
/// the natural inclusion alone, so the enclosure is never narrower than the arithmetic
/// justifies. Where a kink is crossed (abs of an interval holding 0) the derivative is the
/// hull of both one-sided derivatives, which the mean-value theorem for Lipschitz functions
/// allows.

#include <array>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"
#include "common/math.hpp"

namespace auvform {
namespace verification {

/// A jet asked for something its box does not decide (see the file comment).
struct UndecidedJet : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Value and gradient enclosures over a box, in interval arithmetic I.
template <class I, int N>
class IntervalJet {
 public:
  using Gradient = std::array<I, N>;  ///< ∂/∂x_0 … ∂/∂x_{N−1}

  /// A constant.
  IntervalJet() : v_(0.0) { g_.fill(I(0.0)); }
  /// A constant (no derivative).
  template <class U, std::enable_if_t<std::is_arithmetic_v<U>, int> = 0>
  IntervalJet(U c) : v_(static_cast<double>(c)) {  // NOLINT(runtime/explicit)
    g_.fill(I(0.0));
  }
  /// A constant interval (no derivative).
  IntervalJet(const I& c) : v_(c) { g_.fill(I(0.0)); }  // NOLINT(runtime/explicit)
  /// Value v with gradient g.
  IntervalJet(const I& v, const Gradient& g) : v_(v), g_(g) {}
  /// The independent variable k over the interval x.
  static IntervalJet Variable(const I& x, int k) {
    IntervalJet j(x);
    j.g_[static_cast<std::size_t>(k)] = I(1.0);
    return j;
  }

  const I& value() const { return v_; }     ///< the value's enclosure
  const Gradient& gradient() const { return g_; }  ///< the gradient's enclosure

  /// Arithmetic with the product and quotient rules in I.
  ///@{
  IntervalJet& operator+=(const IntervalJet& o) {
    v_ += o.v_;
    for (int k = 0; k < N; ++k) g_[k] += o.g_[k];
    return *this;
  }
  IntervalJet& operator-=(const IntervalJet& o) {
    v_ -= o.v_;
    for (int k = 0; k < N; ++k) g_[k] -= o.g_[k];
    return *this;
  }
  IntervalJet& operator*=(const IntervalJet& o) {
    for (int k = 0; k < N; ++k) g_[k] = g_[k] * o.v_ + v_ * o.g_[k];
    v_ *= o.v_;
    return *this;
  }
  IntervalJet& operator/=(const IntervalJet& o) {
    if (!(o.v_.lower() > 0.0 || o.v_.upper() < 0.0)) throw UndecidedJet("jet: divisor may be 0");
    v_ /= o.v_;
    for (int k = 0; k < N; ++k) g_[k] = (g_[k] - v_ * o.g_[k]) / o.v_;
    return *this;
  }
  IntervalJet operator-() const {
    IntervalJet r(-v_, g_);
    for (int k = 0; k < N; ++k) r.g_[k] = -g_[k];
    return r;
  }
  IntervalJet operator+() const { return *this; }
  friend IntervalJet operator+(IntervalJet a, const IntervalJet& b) { return a += b; }
  friend IntervalJet operator-(IntervalJet a, const IntervalJet& b) { return a -= b; }
  friend IntervalJet operator*(IntervalJet a, const IntervalJet& b) { return a *= b; }
  friend IntervalJet operator/(IntervalJet a, const IntervalJet& b) { return a /= b; }
  ///@}

  /// f(x) with derivative f'(x)·dx, f' an enclosure over the box.
  IntervalJet Chain(const I& f, const I& df) const {
    IntervalJet r(f, g_);
    for (int k = 0; k < N; ++k) r.g_[k] = df * g_[k];
    return r;
  }

 private:
  I v_;
  Gradient g_;
};

/// The elementary functions of the math shim on IntervalJet (derivatives over the box).
template <class I, int N>
struct IntervalJetMath {
  /// The jet type, a plain value (never: it throws UndecidedJet), the functions of the math
  /// shim with their derivatives over the box, and a comparison (UndecidedJet when open).
  ///@{
  using J = IntervalJet<I, N>;
  static double Value(const J&) { throw UndecidedJet("jet: a plain value of a box was asked for"); }
  static J sin(const J& x) { return x.Chain(auvform::sin(x.value()), auvform::cos(x.value())); }
  static J cos(const J& x) { return x.Chain(auvform::cos(x.value()), -auvform::sin(x.value())); }
  static J exp(const J& x) {
    const I f = auvform::exp(x.value());
    return x.Chain(f, f);
  }
  static J log(const J& x) { return x.Chain(auvform::log(x.value()), I(1.0) / Positive(x.value())); }
  static J sqrt(const J& x) {
    const I f = auvform::sqrt(x.value());
    return x.Chain(f, I(0.5) / Positive(f));
  }
  static J tanh(const J& x) {
    const I f = auvform::tanh(x.value());
    return x.Chain(f, I(1.0) - auvform::square(f));
  }
  static J atanh(const J& x) {
    return x.Chain(auvform::atanh(x.value()), I(1.0) / Positive(I(1.0) - auvform::square(x.value())));
  }
  static J acosh(const J& x) {
    return x.Chain(auvform::acosh(x.value()),
                   I(1.0) / Positive(auvform::sqrt(auvform::square(x.value()) - I(1.0))));
  }
  static J cosh(const J& x) { return x.Chain(auvform::cosh(x.value()), auvform::sinh(x.value())); }
  static J sinh(const J& x) { return x.Chain(auvform::sinh(x.value()), auvform::cosh(x.value())); }
  static J expm1(const J& x) {
    const I f = auvform::expm1(x.value());
    return x.Chain(f, f + I(1.0));
  }
  static J log1p(const J& x) {
    return x.Chain(auvform::log1p(x.value()), I(1.0) / Positive(I(1.0) + x.value()));
  }
  static J abs(const J& x) {
    const I& v = x.value();
    const I slope = v.lower() >= 0.0 ? I(1.0) : v.upper() <= 0.0 ? I(-1.0) : I(-1.0, 1.0);
    return x.Chain(auvform::abs(v), slope);
  }
  static J Sigmoid(const J& x) {
    const I s = auvform::Sigmoid(x.value());
    return x.Chain(s, s * (I(1.0) - s));
  }
  static J LogCosh(const J& x) { return x.Chain(math::LogCosh(x.value()), auvform::tanh(x.value())); }
  static Tribool Greater(const J& a, const J& b) {
    const Tribool t = Less(b.value(), a.value());
    if (t == Tribool::kUnknown) throw UndecidedJet("jet: a comparison the box does not decide");
    return t;
  }
  ///@}

 private:
  /// x itself, when it is bounded away from 0 (a derivative that divides by it).
  static const I& Positive(const I& x) {
    if (!(x.lower() > 0.0)) throw UndecidedJet("jet: a derivative divides by a box holding 0");
    return x;
  }
};

/// Intersect with the natural inclusion the mean-value form of one output, given f at the
/// midpoint (`at_mid`), the jet over the box and the box's offsets X_k − m_k.
template <class I, int N>
I MeanValueOf(const IntervalJet<I, N>& jet, const I& at_mid, const std::vector<I>& offset) {
  I mv = at_mid;
  for (int k = 0; k < N; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (offset[ku].lower() == 0.0 && offset[ku].upper() == 0.0) continue;  // a point coordinate
    const I& d = jet.gradient()[ku];
    if (!std::isfinite(d.lower()) || !std::isfinite(d.upper())) return jet.value();
    mv += d * offset[ku];
  }
  if (!std::isfinite(mv.lower()) || !std::isfinite(mv.upper())) return jet.value();
  if (mv.upper() < jet.value().lower() || mv.lower() > jet.value().upper()) {
    // Both enclose f(X), so they meet; only a wrong enclosure gets here.
    throw std::logic_error("mean-value form and natural inclusion do not meet");
  }
  return Intersect(jet.value(), mv);
}

/// The mean-value enclosure of f over `box` (interval arithmetic I, N = box.size()): f is a
/// callable templated on the scalar, taking std::vector<S> and returning std::array<S, K>.
/// Every output is the natural inclusion (in I, and in the jet's value) intersected with its
/// mean-value form; a template the jet cannot run (UndecidedJet) gives the natural inclusion
/// alone. So the result is never wider than f(box) in I.
template <int N, class I, class F>
auto MeanValue(const std::vector<I>& box, const F& f) {
  using J = IntervalJet<I, N>;
  if (box.size() != static_cast<std::size_t>(N)) throw std::invalid_argument("MeanValue: wrong box size");
  std::vector<J> jets;
  std::vector<I> mid, offset;
  jets.reserve(box.size());
  for (int k = 0; k < N; ++k) {
    const I& x = box[static_cast<std::size_t>(k)];
    jets.push_back(J::Variable(x, k));
    const double m = x.mid();
    mid.emplace_back(m);
    offset.push_back(x - I(m));
  }
  using Out = decltype(f(box));
  Out out = f(box);  // the natural inclusion, in I itself
  try {
    const auto fj = f(jets);
    const Out fm = f(mid);
    for (std::size_t j = 0; j < out.size(); ++j) {
      const I mv = MeanValueOf<I, N>(fj[j], fm[j], offset);
      if (mv.upper() < out[j].lower() || mv.lower() > out[j].upper()) {
        throw std::logic_error("mean-value form and natural inclusion do not meet");
      }
      out[j] = Intersect(out[j], mv);
    }
  } catch (const UndecidedJet&) {
    out = f(box);
  }
  return out;
}

}  // namespace verification

namespace math {
/// math::sin(x), math::tanh(x), ... on a jet reach IntervalJetMath through the shim.
template <class I, int N>
struct ScalarMath<verification::IntervalJet<I, N>> : verification::IntervalJetMath<I, N> {};
}  // namespace math
}  // namespace auvform

namespace Eigen {
/// Lets Eigen hold jets (the rotation T₁ and the force of theory §3 in jets).
template <class I, int N>
struct NumTraits<auvform::verification::IntervalJet<I, N>>
    : auvform::RealScalarNumTraits<auvform::verification::IntervalJet<I, N>, 4 * (N + 1), 8 * (N + 1)> {};
}  // namespace Eigen
