#include "verification/attitude.hpp"

#include <cmath>

#include "common/scalar.hpp"

namespace auvform {
namespace verification {
namespace {

/// Index of the T₁ column behind J(:,k) and its scale ℓ_k (1, −L, L).
int SourceColumn(int k) { return k == 0 ? 0 : k == 1 ? 2 : 1; }

}  // namespace

template <class I>
I EncloseGramEntry(const std::vector<I>& b, int i, int j) {
  // (AᵀC)(i, j) as Eigen's coefficient-wise product and sum evaluates it (its order of the
  // three additions depends on the scalar type).
  auto entry = [i, j](const Mat3<I>& a, const Mat3<I>& c) { return a.col(i).cwiseProduct(c.col(j)).sum(); };
  const Mat3<I> t1 = CalcRotationT1(b[0], b[1]);
  const I natural = entry(t1, t1);
  const std::vector<I> m = MidBox(b);
  const Mat3<I> t1m = CalcRotationT1(m[0], m[1]);
  const Mat3<I> dth = CalcRotationT1DTheta(b[0], b[1]);
  const Mat3<I> dps = CalcRotationT1DPsi(b[0], b[1]);
  const I dp_th = entry(dth, t1) + entry(t1, dth);
  const I dp_ps = entry(dps, t1) + entry(t1, dps);
  const I d_th = b[0] - m[0], d_ps = b[1] - m[1];
  const I mean_value = entry(t1m, t1m) + dp_th * d_th + dp_ps * d_ps;
  return Intersect(natural, mean_value);
}

template <class I>
I EncloseTorqueBound(const std::vector<I>& b, int k, double L, const Vec3<I>& w, const I& n) {
  const Mat3<I> t1 = CalcRotationT1(b[0], b[1]);
  // Natural enclosure of the column through the project's own CalcBodyTorque: J_jk is
  // component k of Jᵀe_j.
  Vec3<I> column;
  for (int j = 0; j < 3; ++j) {
    column[j] = CalcBodyTorque(t1, Vec3<I>(Vec3<I>::Unit(j)), L)[k];
  }
  // Sign-definite entries enter a mean-value form of Σ s_j w_j J_jk; the rest stay natural.
  const std::vector<I> m = MidBox(b);
  const Vec3<I> col_m = JacobianColumn(CalcRotationT1(m[0], m[1]), k, L);
  const Vec3<I> col_th = JacobianColumn(CalcRotationT1DTheta(b[0], b[1]), k, L);
  const Vec3<I> col_ps = JacobianColumn(CalcRotationT1DPsi(b[0], b[1]), k, L);
  // The gradient of the smooth sum is accumulated before it multiplies the box offsets, so
  // that it can be near 0 at a maximum (term-by-term products would not cancel).
  I smooth_natural(0.0), at_mid(0.0), grad_th(0.0), grad_ps(0.0), rest(0.0);
  for (int j = 0; j < 3; ++j) {
    const I& c = column[j];
    if (c.lower() > 0.0 || c.upper() < 0.0) {
      const I sw = I(c.lower() > 0.0 ? 1.0 : -1.0) * w[j];
      smooth_natural += sw * c;
      at_mid += sw * col_m[j];
      grad_th += sw * col_th[j];
      grad_ps += sw * col_ps[j];
    } else {
      rest += w[j] * abs(c);
    }
  }
  const I smooth_mv = at_mid + grad_th * (b[0] - m[0]) + grad_ps * (b[1] - m[1]);
  const I smooth = Intersect(smooth_natural, smooth_mv);
  const int i = SourceColumn(k);
  const I scale = k == 0 ? I(1.0) : I(L);
  const I norm = scale * sqrt(EncloseGramEntry(b, i, i));
  return smooth + rest + n * norm;
}

#define AUVFORM_INSTANTIATE_ATTITUDE(I)                                                    \
  template I EncloseGramEntry<I>(const std::vector<I>&, int, int);                         \
  template I EncloseTorqueBound<I>(const std::vector<I>&, int, double, const Vec3<I>&, const I&);
AUVFORM_FOR_EACH_INTERVAL(AUVFORM_INSTANTIATE_ATTITUDE)
#undef AUVFORM_INSTANTIATE_ATTITUDE

int TorqueSplitDimension(const Box& b, int k, double L, const Vec3<Interval>& w) {
  const Vec3<Interval> col_th = JacobianColumn(CalcRotationT1DTheta(b[0], b[1]), k, L);
  const Vec3<Interval> col_ps = JacobianColumn(CalcRotationT1DPsi(b[0], b[1]), k, L);
  double smear_th = 0.0, smear_ps = 0.0;
  for (int j = 0; j < 3; ++j) {
    smear_th += w[j].mag() * col_th[j].mag() * b[0].width();
    smear_ps += w[j].mag() * col_ps[j].mag() * b[1].width();
  }
  const int first = smear_th > smear_ps ? 0 : 1;
  if (CanSplit(b, first)) return first;
  return CanSplit(b, 1 - first) ? 1 - first : -1;
}

double TorqueBound(double theta, double psi, int k, double L, const Eigen::Vector3d& w, double n) {
  const Mat3<double> t1 = CalcRotationT1(theta, psi);
  double sum = 0.0;
  for (int j = 0; j < 3; ++j) {
    sum += w[j] * std::fabs(CalcBodyTorque(t1, Vec3<double>(Vec3<double>::Unit(j)), L)[k]);
  }
  const double norm = JacobianColumn(t1, k, L).norm();
  return sum + n * norm;
}

}  // namespace verification
}  // namespace auvform
