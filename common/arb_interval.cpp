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

/// Whether the exact sum or difference of a and b fits two limbs (exponents within 64 of
/// each other, or one of them zero): then it is formed exactly and rounded once, to the
/// double; otherwise rounded to 53 bits first (then the conversion is exact).
bool ShortSum(double a, double b) {
  if (a == 0.0 || b == 0.0 || !std::isfinite(a) || !std::isfinite(b)) return true;
  return std::abs(std::ilogb(a) - std::ilogb(b)) < 64;
}
double Add(double a, double b, bool down) {
  Arf x(a), y(b), r;
  arf_add(r.v, x.v, y.v, ShortSum(a, b) ? ARF_PREC_EXACT : kEndPrec, Rounding(down));
  return ToDouble(r.v, down);
}
double Sub(double a, double b, bool down) {
  Arf x(a), y(b), r;
  arf_sub(r.v, x.v, y.v, ShortSum(a, b) ? ARF_PREC_EXACT : kEndPrec, Rounding(down));
  return ToDouble(r.v, down);
}
/// Endpoint product; 0 · ∞ is 0 (the hull of the products of the real points). The product
/// of two doubles fits 106 bits: formed exactly, it is rounded once, to the double.
double Mul(double a, double b, bool down) {
  if (a == 0.0 || b == 0.0) return 0.0;
  Arf x(a), y(b), r;
  arf_mul(r.v, x.v, y.v, ARF_PREC_EXACT, ARF_RND_DOWN);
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
  if (a.lower() == a.upper() && std::isfinite(a.lower())) return AtPoint(f, a.lower());  // one ball, both ends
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

/// The integers m that may satisfy lo ≤ m·π/2 ≤ hi, as [first, last] (empty when last <
/// first): first = ⌈L⌉ and last = ⌊U⌋ for a lower bound L of lo/(π/2) and an upper bound U
/// of hi/(π/2), formed in this file's directed endpoint arithmetic from Arb's enclosure of
/// π (π/2 scales it exactly). Every extremum of sin and cos lies on this lattice.
struct Multiples {
  double first, last;
};
Multiples HalfPiMultiples(double lo, double hi) {
  static const ArbInterval half_pi = ArbInterval(0.5) * ArbInterval::Pi();
  return {std::ceil((ArbInterval(lo) / half_pi).lower()), std::floor((ArbInterval(hi) / half_pi).upper())};
}

/// Whether some m in `range` has m ≡ residue (mod 4): sin is 1 at m ≡ 1, −1 at m ≡ 3; cos
/// is 1 at m ≡ 0, −1 at m ≡ 2. A range of four or more holds every residue.
bool HoldsResidue(const Multiples& range, int residue) {
  if (!(range.first <= range.last)) return false;
  if (range.last - range.first >= 3.0) return true;
  for (double m = range.first; m <= range.last; m += 1.0) {
    const double r = m - 4.0 * std::floor(m / 4.0);  // exact: |m| < 2^53 here (|x| < 2^52)
    if (r == residue) return true;
  }
  return false;
}

/// Enclosures of sin and cos over one interval.
struct SinCos {
  ArbInterval sin, cos;
};

/// sin and cos over a finite interval narrower than 2π below 2^52 in magnitude: the hull of
/// the endpoint enclosures (one arb_sin_cos per endpoint), ±1 where an extremum may lie
/// inside. The last few intervals are remembered per thread: the rotations take sin and cos
/// of the same angle one after the other.
SinCos SinCosOver(const ArbInterval& a) {
  constexpr int kSlots = 4;
  struct Cache {
    double lo[kSlots], hi[kSlots];
    SinCos value[kSlots];
    int used = 0, next = 0;
  };
  thread_local Cache cache;
  for (int i = 0; i < cache.used; ++i) {
    if (cache.lo[i] == a.lower() && cache.hi[i] == a.upper()) return cache.value[i];
  }
  Arb in, s[2], c[2];
  const int ends = a.lower() == a.upper() ? 1 : 2;  // a point: one ball serves both ends
  for (int e = 0; e < ends; ++e) {
    arb_set_d(in.v, e == 0 ? a.lower() : a.upper());
    arb_sin_cos(s[e].v, c[e].v, in.v, kFnPrec);
  }
  if (ends == 1) {
    arb_set(s[1].v, s[0].v);
    arb_set(c[1].v, c[0].v);
  }
  const Multiples m = HalfPiMultiples(a.lower(), a.upper());
  auto hull = [&](Arb (&f)[2], int max_residue) {
    const ArbInterval fa = FromBall(f[0].v), fb = FromBall(f[1].v);
    const double lo = HoldsResidue(m, (max_residue + 2) % 4) ? -1.0 : std::min(fa.lower(), fb.lower());
    const double hi = HoldsResidue(m, max_residue) ? 1.0 : std::max(fa.upper(), fb.upper());
    return ArbInterval::Raw(std::max(-1.0, lo), std::min(1.0, hi));
  };
  const SinCos r{hull(s, 1), hull(c, 0)};
  cache.lo[cache.next] = a.lower();
  cache.hi[cache.next] = a.upper();
  cache.value[cache.next] = r;
  cache.next = (cache.next + 1) % kSlots;
  cache.used = std::min(cache.used + 1, kSlots);
  return r;
}

/// sin (sine) or cos over an interval: [−1, 1] for one not finite, 2π wide or beyond 2^52.
ArbInterval Periodic(const ArbInterval& a, bool sine) {
  static const double two_pi_lower = 2.0 * ArbInterval::Pi().lower();  // exact doubling
  if (!std::isfinite(a.lower()) || !std::isfinite(a.upper()) || !(a.width() < two_pi_lower) ||
      !(std::fabs(a.lower()) < 0x1p52 && std::fabs(a.upper()) < 0x1p52)) {
    return ArbInterval::Raw(-1.0, 1.0);
  }
  const SinCos r = SinCosOver(a);
  return sine ? r.sin : r.cos;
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

// The endpoints that bound a product or quotient follow from the operands' signs (the
// classic case table): two directed endpoint operations, four only when both factors of a
// product straddle zero, instead of every endpoint combination in both directions.
namespace {
/// -1 when x ≤ 0 throughout (and not the point 0), +1 when x ≥ 0 throughout, 0 when it
/// straddles zero.
int SignOf(double lo, double hi) {
  if (lo >= 0.0) return 1;
  if (hi <= 0.0) return -1;
  return 0;
}
}  // namespace

ArbInterval& ArbInterval::operator*=(const ArbInterval& o) {
  const double a = lo_, b = hi_, c = o.lo_, d = o.hi_;
  const int sa = SignOf(a, b), sb = SignOf(c, d);
  double lo, hi;
  if (sa == 0 && sb == 0) {
    lo = std::min(Mul(a, d, true), Mul(b, c, true));
    hi = std::max(Mul(a, c, false), Mul(b, d, false));
  } else if (sa >= 0 && sb >= 0) {  // [a, b] ≥ 0 or [c, d] ≥ 0, the other not negative
    if (sa == 1 && sb == 1) {
      lo = Mul(a, c, true), hi = Mul(b, d, false);
    } else if (sa == 1) {  // [c, d] straddles
      lo = Mul(b, c, true), hi = Mul(b, d, false);
    } else {  // [a, b] straddles
      lo = Mul(a, d, true), hi = Mul(b, d, false);
    }
  } else if (sa <= 0 && sb <= 0) {  // both ≤ 0, or one ≤ 0 and the other straddling
    if (sa == -1 && sb == -1) {
      lo = Mul(b, d, true), hi = Mul(a, c, false);
    } else if (sa == -1) {  // [c, d] straddles
      lo = Mul(a, d, true), hi = Mul(a, c, false);
    } else {  // [a, b] straddles
      lo = Mul(b, c, true), hi = Mul(a, c, false);
    }
  } else if (sa == 1) {  // [a, b] ≥ 0, [c, d] ≤ 0
    lo = Mul(b, c, true), hi = Mul(a, d, false);
  } else {  // [a, b] ≤ 0, [c, d] ≥ 0
    lo = Mul(a, d, true), hi = Mul(b, c, false);
  }
  lo_ = lo;
  hi_ = hi;
  return *this;
}

ArbInterval& ArbInterval::operator/=(const ArbInterval& o) {
  if (o.lo_ <= 0.0 && 0.0 <= o.hi_) return *this = Whole();
  const double a = lo_, b = hi_, c = o.lo_, d = o.hi_;
  if (std::isinf(a) || std::isinf(b) || std::isinf(c) || std::isinf(d)) {
    // ∞/∞ makes the quotient the whole line: every endpoint pair, as the real points give.
    double lo = kInfD, hi = -kInfD;
    for (double x : {a, b}) {
      for (double y : {c, d}) {
        if (std::isinf(x) && std::isinf(y)) return *this = Whole();
        lo = std::min(lo, Div(x, y, true));
        hi = std::max(hi, Div(x, y, false));
      }
    }
    lo_ = lo;
    hi_ = hi;
    return *this;
  }
  const int sa = SignOf(a, b);
  double lo, hi;
  if (c > 0.0) {  // positive divisor
    if (sa == 1) {
      lo = Div(a, d, true), hi = Div(b, c, false);
    } else if (sa == -1) {
      lo = Div(a, c, true), hi = Div(b, d, false);
    } else {
      lo = Div(a, c, true), hi = Div(b, c, false);
    }
  } else {  // negative divisor
    if (sa == 1) {
      lo = Div(b, d, true), hi = Div(a, c, false);
    } else if (sa == -1) {
      lo = Div(b, c, true), hi = Div(a, d, false);
    } else {
      lo = Div(b, d, true), hi = Div(a, d, false);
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

ArbInterval sin(const ArbInterval& a) { return Periodic(a, true); }
ArbInterval cos(const ArbInterval& a) { return Periodic(a, false); }

ArbInterval Sigmoid(const ArbInterval& a) {
  const ArbInterval one(1.0);
  const ArbInterval r = one / (one + exp(-a));
  return ArbInterval::Raw(std::max(0.0, r.lower()), std::min(1.0, r.upper()));
}

}  // namespace auvform
