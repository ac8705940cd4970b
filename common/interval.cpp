#include "common/interval.hpp"

#include <cfenv>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <sstream>

namespace auvform {
namespace {

/// glibc's strtod honours the current rounding mode, so parsing once rounding down and
/// once rounding up gives the tightest outward enclosure of the decimal text.
double ParseRounded(const std::string& text, int mode) {
  const int saved = std::fegetround();
  std::fesetround(mode);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  std::fesetround(saved);
  while (end != nullptr && *end == ' ') ++end;
  if (end == text.c_str() || (end != nullptr && *end != '\0')) {
    throw std::invalid_argument("not a decimal number: '" + text + "'");
  }
  return value;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// True when some integer k lies in the enclosure of (x − offset)/period taken between
/// the two endpoints, i.e. the interval may contain a point offset + k·period.
bool MayContainLattice(const Interval& a, const Interval& offset, const Interval& period) {
  const Interval lo = (Interval(a.lower()) - offset) / period;
  const Interval hi = (Interval(a.upper()) - offset) / period;
  return std::ceil(lo.lower()) <= hi.upper();
}

template <class F>
Interval PeriodicEnclosure(const Interval& a, F f, const Interval& max_at, const Interval& min_at) {
  const Interval two_pi = Interval::Pi() * Interval(2.0);
  if (!(a.width() < two_pi.lower())) return Interval(-1.0, 1.0);
  const double fa = f(a.lower());
  const double fb = f(a.upper());
  double lo = interval_detail::Down(std::min(fa, fb));
  double hi = interval_detail::Up(std::max(fa, fb));
  if (MayContainLattice(a, max_at, two_pi)) hi = 1.0;
  if (MayContainLattice(a, min_at, two_pi)) lo = -1.0;
  return Interval(std::max(-1.0, lo), std::min(1.0, hi));
}

}  // namespace

Interval Interval::FromDecimal(const std::string& text) {
  const std::string t = Trim(text);
  return Interval(ParseRounded(t, FE_DOWNWARD), ParseRounded(t, FE_UPWARD));
}

Interval Interval::Parse(const std::string& text) {
  const std::string t = Trim(text);
  if (!t.empty() && t.front() == '[') {
    const auto comma = t.find(',');
    if (t.back() != ']' || comma == std::string::npos) {
      throw std::invalid_argument("expected '[lo, hi]', got '" + text + "'");
    }
    const Interval lo = FromDecimal(t.substr(1, comma - 1));
    const Interval hi = FromDecimal(t.substr(comma + 1, t.size() - comma - 2));
    return Interval(lo.lower(), hi.upper());
  }
  return FromDecimal(t);
}

std::string ShortestDecimal(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

Interval EncloseDecimalAndBinary(double x) {
  if (!std::isfinite(x)) return Interval(x);
  return Hull(Interval(x), Interval::FromDecimal(ShortestDecimal(x)));
}

Interval sin(const Interval& a) {
  const Interval half_pi = Interval::Pi() / Interval(2.0);
  return PeriodicEnclosure(a, [](double x) { return std::sin(x); }, half_pi, -half_pi);
}

Interval cos(const Interval& a) {
  return PeriodicEnclosure(a, [](double x) { return std::cos(x); }, Interval(0.0),
                           Interval::Pi());
}

std::ostream& operator<<(std::ostream& os, const Interval& x) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << x.lower() << ", " << x.upper() << "]";
  return os << s.str();
}

}  // namespace auvform
