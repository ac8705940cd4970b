// Symbolic proofs of the T₁ identities (trig_identity.hpp).
#include "verification/trig_identity.hpp"

#include <cmath>
#include <stdexcept>

#include "common/math.hpp"
#include "controller/transformation.hpp"

namespace auvform {
namespace verification {

TrigPoly TrigPolyMath::cos(const TrigPoly& x) {
  if (x.angle() < 0) throw std::invalid_argument("TrigPoly: cos of a non-symbol");
  return TrigPoly::Variable(2 * x.angle());
}
TrigPoly TrigPolyMath::sin(const TrigPoly& x) {
  if (x.angle() < 0) throw std::invalid_argument("TrigPoly: sin of a non-symbol");
  return TrigPoly::Variable(2 * x.angle() + 1);
}

TrigPoly::TrigPoly(double constant) {
  if (constant != std::floor(constant) || std::fabs(constant) > 1e15) {
    throw std::invalid_argument("TrigPoly: constant " + std::to_string(constant) + " is not a small integer");
  }
  if (constant != 0.0) terms_[{0, 0, 0, 0}] = static_cast<long long>(constant);
}

TrigPoly TrigPoly::Angle(int which) {
  TrigPoly p;
  p.angle_ = which;
  return p;
}

TrigPoly TrigPoly::Variable(int index) {
  TrigPoly p;
  Monomial m{0, 0, 0, 0};
  m.at(static_cast<std::size_t>(index)) = 1;
  p.terms_[m] = 1;
  return p;
}

void TrigPoly::Clean() {
  for (auto it = terms_.begin(); it != terms_.end();) {
    it = it->second == 0 ? terms_.erase(it) : std::next(it);
  }
}

TrigPoly& TrigPoly::operator+=(const TrigPoly& o) {
  for (const auto& [m, c] : o.terms_) terms_[m] += c;
  angle_ = -1;
  Clean();
  return *this;
}

TrigPoly& TrigPoly::operator-=(const TrigPoly& o) {
  for (const auto& [m, c] : o.terms_) terms_[m] -= c;
  angle_ = -1;
  Clean();
  return *this;
}

TrigPoly& TrigPoly::operator*=(const TrigPoly& o) {
  std::map<Monomial, long long> out;
  for (const auto& [ma, ca] : terms_) {
    for (const auto& [mb, cb] : o.terms_) {
      Monomial m;
      for (std::size_t i = 0; i < 4; ++i) m[i] = ma[i] + mb[i];
      out[m] += ca * cb;
    }
  }
  terms_ = std::move(out);
  angle_ = -1;
  Clean();
  return *this;
}

TrigPoly TrigPoly::operator-() const {
  TrigPoly r = *this;
  for (auto& t : r.terms_) t.second = -t.second;
  r.angle_ = -1;
  return r;
}

TrigPoly TrigPoly::Reduced() const {
  // Repeatedly s^k = s^{k-2} (1 − c²) for the first s exponent ≥ 2; each pass lowers the
  // total s degree, so it ends.
  std::map<Monomial, long long> cur = terms_;
  bool changed = true;
  while (changed) {
    changed = false;
    std::map<Monomial, long long> next;
    for (const auto& [m, c] : cur) {
      int s = -1;
      if (m[1] >= 2) s = 1;
      else if (m[3] >= 2) s = 3;
      if (s < 0) { next[m] += c; continue; }
      changed = true;
      Monomial a = m;
      a[static_cast<std::size_t>(s)] -= 2;
      next[a] += c;
      Monomial b = a;
      b[static_cast<std::size_t>(s - 1)] += 2;
      next[b] -= c;
    }
    cur = std::move(next);
  }
  TrigPoly r;
  r.terms_ = std::move(cur);
  r.Clean();
  return r;
}

std::string TrigPoly::ToString() const {
  if (terms_.empty()) return "0";
  static const char* const kName[4] = {"ct", "st", "cp", "sp"};
  std::string out;
  for (const auto& [m, c] : terms_) {
    std::string mono;
    for (std::size_t i = 0; i < 4; ++i) {
      for (int k = 0; k < m[i]; ++k) mono += (mono.empty() ? "" : "*") + std::string(kName[i]);
    }
    const long long a = c < 0 ? -c : c;
    std::string term = mono.empty() ? std::to_string(a) : (a == 1 ? mono : std::to_string(a) + "*" + mono);
    out += out.empty() ? (c < 0 ? "-" : "") + term : (c < 0 ? " - " : " + ") + term;
  }
  return out;
}

namespace {

using PolyMat = Eigen::Matrix<TrigPoly, 3, 3>;

PolyMat ProductionT1(const TrigPoly& theta, const TrigPoly& psi) {
  return CalcRotationT1<TrigPoly>(theta, psi);
}

bool CheckEntries(const PolyMat& m, const char* name, IdentityCheck* out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      TrigPoly e = m(i, j);
      if (i == j) e -= TrigPoly(1.0);
      const TrigPoly r = e.Reduced();
      ++out->entries;
      if (!r.IsZero()) {
        out->failure = std::string(name) + "(" + std::to_string(i) + "," + std::to_string(j) +
                       ") = " + r.ToString();
        return false;
      }
    }
  }
  return true;
}

}  // namespace

IdentityCheck CheckOrthonormal(RotationBuilder build) {
  const PolyMat t1 = build(TrigPoly::Angle(0), TrigPoly::Angle(1));
  IdentityCheck out;
  const PolyMat gram = t1.transpose() * t1;
  const PolyMat outer = t1 * t1.transpose();
  out.holds = CheckEntries(gram, "(T1^T T1 - I)", &out) && CheckEntries(outer, "(T1 T1^T - I)", &out);
  return out;
}

IdentityCheck CheckRotationOrthonormal() { return CheckOrthonormal(ProductionT1); }

IdentityCheck CheckRotationDeterminant() {
  const PolyMat a = ProductionT1(TrigPoly::Angle(0), TrigPoly::Angle(1));
  const TrigPoly det = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
                       a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
                       a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
  IdentityCheck out;
  out.entries = 1;
  const TrigPoly r = (det - TrigPoly(1.0)).Reduced();
  out.holds = r.IsZero();
  if (!out.holds) out.failure = "det T1 - 1 = " + r.ToString();
  return out;
}

}  // namespace verification
}  // namespace auvform
