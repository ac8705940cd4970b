#include "common/arb_interval.hpp"

#include <arb.h>

#include <algorithm>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace auvform {
namespace {

constexpr double kInfD = std::numeric_limits<double>::infinity();
/// Precision of the endpoint operations: a double's 53 bits (the result is a double).
constexpr slong kEndPrec = 53;
/// Working precision of the ball functions, before the outward rounding to double.
constexpr slong kFnPrec = 96;

/// RAII holders (arf/arb values this small keep their limbs inline: no heap).
struct Arf {
  arf_t v;
  Arf() { arf_init(v); }
  explicit Arf(double x) { arf_init(v); arf_set_d(v, x); }
  ~Arf() { arf_clear(v); }
  Arf(const Arf&) = delete;
  Arf& operator=(const Arf&) = delete;
};
struct Arb {
  arb_t v;
  Arb() { arb_init(v); }
  ~Arb() { arb_clear(v); }
  Arb(const Arb&) = delete;
  Arb& operator=(const Arb&) = delete;
};

/// The rounding toward −∞ (down) or +∞. Passed as a variable: arf_mul is a macro that
/// does not parenthesise its rounding argument, so a conditional expression there would
/// silently select round-toward-zero.
arf_rnd_t Rounding(bool down) { return down ? ARF_RND_FLOOR : ARF_RND_CEIL; }

/// arf → double, rounded toward −∞ (down) or +∞; NaN becomes the matching infinity.
double ToDouble(const arf_t x, bool down) {
  if (arf_is_nan(x)) return down ? -kInfD : kInfD;
  return arf_get_d(x, Rounding(down));
}

double Add(double a, double b, bool down) {
  Arf x(a), y(b), r;
  const arf_rnd_t rnd = Rounding(down);
  arf_add(r.v, x.v, y.v, kEndPrec, rnd);
  return ToDouble(r.v, down);
}
double Sub(double a, double b, bool down) {
  Arf x(a), y(b), r;
  const arf_rnd_t rnd = Rounding(down);
  arf_sub(r.v, x.v, y.v, kEndPrec, rnd);
  return ToDouble(r.v, down);
}
/// Endpoint product; 0 · ∞ is 0 (the hull of the products of the real points).
double Mul(double a, double b, bool down) {
  if (a == 0.0 || b == 0.0) return 0.0;
  Arf x(a), y(b), r;
  const arf_rnd_t rnd = Rounding(down);
  arf_mul(r.v, x.v, y.v, kEndPrec, rnd);
  return ToDouble(r.v, down);
}
double Div(double a, double b, bool down) {
  if (a == 0.0) return 0.0;
  Arf x(a), y(b), r;
  const arf_rnd_t rnd = Rounding(down);
  arf_div(r.v, x.v, y.v, kEndPrec, rnd);
  return ToDouble(r.v, down);
}

/// Lower and upper bound of an Arb ball, rounded outward to doubles.
ArbInterval FromBall(const arb_t b) {
  if (!arb_is_finite(b)) return ArbInterval::Whole();
  Arf lo, hi;
  arb_get_lbound_arf(lo.v, b, kFnPrec);
  arb_get_ubound_arf(hi.v, b, kFnPrec);
  return ArbInterval::Raw(ToDouble(lo.v, true), ToDouble(hi.v, false));
}

using BallFn = void (*)(arb_t, const arb_t, slong);

/// Enclosure of f at the exact double x (finite).
ArbInterval AtPoint(BallFn f, double x) {
  Arb in, out;
  arb_set_d(in.v, x);
  f(out.v, in.v, kFnPrec);
  return FromBall(out.v);
}

/// An increasing f on [a.lower, a.upper]; `at_minus_inf`/`at_plus_inf` are its limits.
ArbInterval Increasing(const ArbInterval& a, BallFn f, double at_minus_inf, double at_plus_inf) {
  const double lo = std::isinf(a.lower()) ? at_minus_inf : AtPoint(f, a.lower()).lower();
  const double hi = std::isinf(a.upper()) ? at_plus_inf : AtPoint(f, a.upper()).upper();
  return ArbInterval::Raw(lo, hi);
}

void Exp(arb_t r, const arb_t x, slong p) { arb_exp(r, x, p); }
void Expm1(arb_t r, const arb_t x, slong p) { arb_expm1(r, x, p); }
void Log(arb_t r, const arb_t x, slong p) { arb_log(r, x, p); }
void Log1p(arb_t r, const arb_t x, slong p) { arb_log1p(r, x, p); }
void Tanh(arb_t r, const arb_t x, slong p) { arb_tanh(r, x, p); }
void Atanh(arb_t r, const arb_t x, slong p) { arb_atanh(r, x, p); }
void Acosh(arb_t r, const arb_t x, slong p) { arb_acosh(r, x, p); }
void Sinh(arb_t r, const arb_t x, slong p) { arb_sinh(r, x, p); }
void Cosh(arb_t r, const arb_t x, slong p) { arb_cosh(r, x, p); }
void Sin(arb_t r, const arb_t x, slong p) { arb_sin(r, x, p); }
void Cos(arb_t r, const arb_t x, slong p) { arb_cos(r, x, p); }

/// Whether some integer k may satisfy lo ≤ offset + 2πk ≤ hi (offset = c·π): with
/// A ⊇ (lo − cπ)/2π and B ⊇ (hi − cπ)/2π, no such k exists when ⌊B.upper⌋ < ⌈A.lower⌉.
bool MayHoldLattice(double lo, double hi, double c) {
  Arb pi, off, two_pi, a, b;
  arb_const_pi(pi.v, kFnPrec);
  arb_mul_2exp_si(two_pi.v, pi.v, 1);
  arb_set_d(off.v, c);
  arb_mul(off.v, off.v, pi.v, kFnPrec);
  arb_set_d(a.v, lo);
  arb_sub(a.v, a.v, off.v, kFnPrec);
  arb_div(a.v, a.v, two_pi.v, kFnPrec);
  arb_set_d(b.v, hi);
  arb_sub(b.v, b.v, off.v, kFnPrec);
  arb_div(b.v, b.v, two_pi.v, kFnPrec);
  const double a_lo = FromBall(a.v).lower();
  const double b_hi = FromBall(b.v).upper();
  return std::floor(b_hi) >= std::ceil(a_lo);
}

/// sin or cos over an interval: the hull of the endpoint enclosures, ±1 where an
/// extremum (max at max_c·π + 2πk, min at min_c·π + 2πk) may lie inside.
ArbInterval Periodic(const ArbInterval& a, BallFn f, double max_c, double min_c) {
  static const double two_pi_lower = 2.0 * ArbInterval::Pi().lower();  // exact doubling
  if (!std::isfinite(a.lower()) || !std::isfinite(a.upper()) || !(a.width() < two_pi_lower)) {
    return ArbInterval::Raw(-1.0, 1.0);
  }
  const ArbInterval fa = AtPoint(f, a.lower()), fb = AtPoint(f, a.upper());
  double lo = std::min(fa.lower(), fb.lower());
  double hi = std::max(fa.upper(), fb.upper());
  if (MayHoldLattice(a.lower(), a.upper(), max_c)) hi = 1.0;
  if (MayHoldLattice(a.lower(), a.upper(), min_c)) lo = -1.0;
  return ArbInterval::Raw(std::max(-1.0, lo), std::min(1.0, hi));
}

ArbInterval FromArbText(const std::string& text) {
  Arb x;
  if (arb_set_str(x.v, text.c_str(), kFnPrec) != 0) {
    throw std::invalid_argument("not a decimal number: '" + text + "'");
  }
  return FromBall(x.v);
}

}  // namespace

ArbInterval::ArbInterval(double lo, double hi) : lo_(lo), hi_(hi) {
  if (!(lo <= hi)) {
    throw std::invalid_argument("ArbInterval: lower bound " + std::to_string(lo) +
                                " exceeds upper bound " + std::to_string(hi));
  }
}

ArbInterval ArbInterval::FromDecimal(const std::string& text) {
  const auto b = text.find_first_not_of(" \t");
  const auto e = text.find_last_not_of(" \t");
  const std::string t = b == std::string::npos ? "" : text.substr(b, e - b + 1);
  return FromArbText(t);
}

ArbInterval ArbInterval::DecimalAndBinary(double x) {
  if (!std::isfinite(x)) return ArbInterval(x);
  return Hull(ArbInterval(x), FromArbText(ShortestDecimal(x)));
}

ArbInterval ArbInterval::Pi() {
  Arb pi;
  arb_const_pi(pi.v, kFnPrec);
  return FromBall(pi.v);
}

double ArbInterval::mid() const {
  if (std::isinf(lo_) && std::isinf(hi_)) return 0.0;
  if (std::isinf(lo_) || std::isinf(hi_)) return std::isinf(lo_) ? lo_ : hi_;
  return 0.5 * lo_ + 0.5 * hi_;
}

double ArbInterval::width() const { return Sub(hi_, lo_, false); }

ArbInterval& ArbInterval::operator+=(const ArbInterval& o) {
  const double lo = Add(lo_, o.lo_, true), hi = Add(hi_, o.hi_, false);
  lo_ = lo;
  hi_ = hi;
  return *this;
}

ArbInterval& ArbInterval::operator-=(const ArbInterval& o) {
  const double lo = Sub(lo_, o.hi_, true), hi = Sub(hi_, o.lo_, false);
  lo_ = lo;
  hi_ = hi;
  return *this;
}

// Each endpoint product is formed once, exactly (two doubles' product fits 106 bits), and
// rounded down and up to double: the same two doubles as Mul(x, y, true) and Mul(x, y,
// false), which round to 53 bits first (rounding to 53 bits and then to a double in the
// same direction is rounding to that double once), at half the conversions and products.
ArbInterval& ArbInterval::operator*=(const ArbInterval& o) {
  const double a[2] = {lo_, hi_}, b[2] = {o.lo_, o.hi_};
  const Arf x[2] = {Arf(a[0]), Arf(a[1])}, y[2] = {Arf(b[0]), Arf(b[1])};
  double lo = kInfD, hi = -kInfD;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      if (a[i] == 0.0 || b[j] == 0.0) {  // 0 · ∞ is 0, as in Mul
        lo = std::min(lo, 0.0);
        hi = std::max(hi, 0.0);
        continue;
      }
      Arf r;
      arf_mul(r.v, x[i].v, y[j].v, ARF_PREC_EXACT, ARF_RND_DOWN);
      lo = std::min(lo, ToDouble(r.v, true));
      hi = std::max(hi, ToDouble(r.v, false));
    }
  }
  lo_ = lo;
  hi_ = hi;
  return *this;
}

ArbInterval& ArbInterval::operator/=(const ArbInterval& o) {
  if (o.lo_ <= 0.0 && 0.0 <= o.hi_) return *this = Whole();
  const double a[2] = {lo_, hi_}, b[2] = {o.lo_, o.hi_};
  double lo = kInfD, hi = -kInfD;
  for (double x : a) {
    for (double y : b) {
      if (std::isinf(x) && std::isinf(y)) return *this = Whole();
      lo = std::min(lo, Div(x, y, true));
      hi = std::max(hi, Div(x, y, false));
    }
  }
  lo_ = lo;
  hi_ = hi;
  return *this;
}

std::ostream& operator<<(std::ostream& os, const ArbInterval& x) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << x.lower() << ", " << x.upper() << "]";
  return os << s.str();
}

ArbInterval abs(const ArbInterval& a) {
  if (a.lower() >= 0.0) return a;
  if (a.upper() <= 0.0) return -a;
  return ArbInterval::Raw(0.0, a.mag());
}

ArbInterval sqrt(const ArbInterval& a) {
  if (a.upper() < 0) throw std::domain_error("sqrt of a negative interval");
  Arf lo(std::max(a.lower(), 0.0)), hi(a.upper()), rl, rh;
  arf_sqrt(rl.v, lo.v, kEndPrec, ARF_RND_FLOOR);
  arf_sqrt(rh.v, hi.v, kEndPrec, ARF_RND_CEIL);
  return ArbInterval::Raw(std::max(0.0, ToDouble(rl.v, true)), ToDouble(rh.v, false));
}

ArbInterval square(const ArbInterval& a) {
  const ArbInterval m = abs(a);
  return ArbInterval::Raw(Mul(m.lower(), m.lower(), true), Mul(m.upper(), m.upper(), false));
}

ArbInterval exp(const ArbInterval& a) {
  const ArbInterval r = Increasing(a, Exp, 0.0, kInfD);
  return ArbInterval::Raw(std::max(0.0, r.lower()), r.upper());
}

ArbInterval expm1(const ArbInterval& a) {
  const ArbInterval r = Increasing(a, Expm1, -1.0, kInfD);
  return ArbInterval::Raw(std::max(-1.0, r.lower()), r.upper());
}

ArbInterval log(const ArbInterval& a) {
  if (a.upper() <= 0) throw std::domain_error("log of a non-positive interval");
  const double lo = a.lower() <= 0 ? -kInfD : AtPoint(Log, a.lower()).lower();
  const double hi = std::isinf(a.upper()) ? kInfD : AtPoint(Log, a.upper()).upper();
  return ArbInterval::Raw(lo, hi);
}

ArbInterval log1p(const ArbInterval& a) {
  if (a.upper() <= -1) throw std::domain_error("log1p of an interval <= -1");
  const double lo = a.lower() <= -1 ? -kInfD : AtPoint(Log1p, a.lower()).lower();
  const double hi = std::isinf(a.upper()) ? kInfD : AtPoint(Log1p, a.upper()).upper();
  return ArbInterval::Raw(lo, hi);
}

ArbInterval tanh(const ArbInterval& a) {
  const ArbInterval r = Increasing(a, Tanh, -1.0, 1.0);
  return ArbInterval::Raw(std::max(-1.0, r.lower()), std::min(1.0, r.upper()));
}

ArbInterval atanh(const ArbInterval& a) {
  if (a.lower() <= -1 || a.upper() >= 1) throw std::domain_error("atanh outside (-1, 1)");
  return Increasing(a, Atanh, -kInfD, kInfD);
}

ArbInterval acosh(const ArbInterval& a) {
  if (a.upper() < 1) throw std::domain_error("acosh of an interval below 1");
  const ArbInterval r = Increasing(ArbInterval::Raw(std::max(a.lower(), 1.0), a.upper()), Acosh,
                                   0.0, kInfD);
  return ArbInterval::Raw(std::max(0.0, r.lower()), r.upper());
}

ArbInterval sinh(const ArbInterval& a) { return Increasing(a, Sinh, -kInfD, kInfD); }

ArbInterval cosh(const ArbInterval& a) {
  const ArbInterval m = abs(a);  // even, increasing in |x|
  const ArbInterval r = Increasing(m, Cosh, 1.0, kInfD);
  return ArbInterval::Raw(std::max(1.0, r.lower()), r.upper());
}

ArbInterval sin(const ArbInterval& a) { return Periodic(a, Sin, 0.5, -0.5); }
ArbInterval cos(const ArbInterval& a) { return Periodic(a, Cos, 0.0, 1.0); }

ArbInterval Sigmoid(const ArbInterval& a) {
  const ArbInterval one(1.0);
  const ArbInterval r = one / (one + exp(-a));
  return ArbInterval::Raw(std::max(0.0, r.lower()), std::min(1.0, r.upper()));
}

}  // namespace auvform
