#pragma once
/// @file
/// Environmental disturbance classes of theory §1. Each channel (τ_wu, τ_wv, τ_ww, τ_wq,
/// τ_wr) carries one signal and a bound d̄; every class is checked against its bound when
/// it is built (Validate), and random classes are seeded.

#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "common/math.hpp"
#include "model/auv_state.hpp"

namespace auvform {

/// d(t) = value.
struct ConstantSignal {
  /// The constant d [channel unit: N or N·m].
  double value{0.0};
};

/// d(t) = offset + Σ_j a_j sin(ω_j t + φ_j) (waves). Bounded by |offset| + Σ|a_j|.
struct SinusoidSignal {
  /// One sinusoid a_j sin(ω_j t + φ_j).
  struct Term {
    double amplitude{0.0};  ///< a_j [channel unit]
    double frequency{0.0};  ///< ω_j [rad/s]
    double phase{0.0};      ///< φ_j [rad]
  };
  /// The constant part [channel unit].
  double offset{0.0};
  /// The sinusoids (none: a constant).
  std::vector<Term> terms;
};

/// Piecewise-linear interpolation of control points p_k at knots t_k = k·knot_dt (the
/// adversary's class, theory §7); held constant after the last knot. Templated on the
/// control-point scalar so the adversary can differentiate through it.
template <class T>
struct PiecewiseLinearSignal {
  double knot_dt{1.0};     ///< Δt_k [s]
  std::vector<T> points;   ///< p_0 … p_K [channel unit]

  /// x with its value replaced by `target` (an ulp away) and its derivatives kept:
  /// target − x is exact there (Sterbenz), so for double the result is target itself.
  static T MoveValue(const T& x, double target) { return x + T(target - math::Value(x)); }

  /// d(t) at time t [s]: p_0 for t ≤ 0 (0 with no points), p_K after the last knot; for a
  /// non-Interval T the value is kept between its segment's two end points.
  T Eval(double t) const {
    if (points.empty()) return T(0.0);
    if (t <= 0.0) return points.front();
    const double s = t / knot_dt;
    const std::size_t k = static_cast<std::size_t>(s);
    if (k + 1 >= points.size()) return points.back();
    const double frac = s - static_cast<double>(k);
    const T& a = points[k];
    const T& b = points[k + 1];
    const T value = a * (1.0 - frac) + b * frac;
    if constexpr (math::IsInterval<T>::value) {
      return value;  // an enclosure of the exact convex combination already
    } else {
      // Rounding can leave the segment by an ulp (a = b = d̄ gives d̄(1 + ε)); keep the
      // value between the end points so |d(t)| ≤ max_k |p_k| holds exactly.
      // Only the value is moved back: the derivative stays that of the convex combination,
      // (1 − f) da + f db, also when a and b are tied (a bang-bang optimum at ±d̄), where
      // returning an end point would give da or db instead.
      const bool rising = math::Value(a) < math::Value(b);
      const double upper = math::Value(rising ? b : a);
      const double lower = math::Value(rising ? a : b);
      const double v = math::Value(value);
      if (v > upper) return MoveValue(value, upper);
      if (v < lower) return MoveValue(value, lower);
      return value;
    }
  }
};

/// First-order Gauss–Markov current, sampled every sample_dt and linearly interpolated,
/// reflected at ±bound so it stays bounded (theory §1):
///   x_{k+1} = mean + (x_k − mean) e^{−Δ/τ} + σ √(1 − e^{−2Δ/τ}) ξ_k,  ξ_k ~ N(0, 1).
struct GaussMarkovSignal {
  /// Mean the process reverts to [channel unit]; must lie within the bound.
  double mean{0.0};
  double sigma{1.0};          ///< stationary standard deviation [channel unit]
  double time_constant{10.0}; ///< τ [s]
  double sample_dt{0.1};      ///< [s]
  /// Value at t = 0 [channel unit]; must lie within the bound.
  double initial{0.0};
  /// Seed of the std::mt19937_64 that draws ξ_k.
  std::uint64_t seed{1};
};

/// The signal of one disturbance channel, one of the classes above (docs/theory.md §1).
using SignalSpec = std::variant<ConstantSignal, SinusoidSignal, PiecewiseLinearSignal<double>,
                                GaussMarkovSignal>;

/// A channel's signal ready to evaluate at any t in [0, horizon] (Gauss–Markov is
/// generated once, up to the horizon, from its seed).
class DisturbanceChannel {
 public:
  DisturbanceChannel() = default;
  /// Builds the signal; throws std::invalid_argument if it can exceed `bound`.
  DisturbanceChannel(const SignalSpec& spec, double bound, double horizon);

  /// d(t) at time t [s] (Gauss–Markov: its sampled realisation, interpolated).
  double Eval(double t) const;
  /// A sound upper bound of |d(t)| over all t (what Validate compared with the bound).
  double Magnitude() const { return magnitude_; }
  /// Whether `other` gives bit for bit the same d(t) at every t: the same kind of signal
  /// with the same numbers (compared bitwise), a Gauss–Markov channel the same realisation.
  bool SameSignal(const DisturbanceChannel& other) const;
  /// The signal it was built from.
  const SignalSpec& spec() const { return spec_; }

 private:
  SignalSpec spec_{ConstantSignal{}};
  PiecewiseLinearSignal<double> sampled_;  // Gauss–Markov realisation
  double magnitude_{0.0};
};

/// The five channels of one vehicle with their bounds d̄ (N, N, N, N·m, N·m).
struct VehicleDisturbance {
  /// The channels τ_wu, τ_wv, τ_ww, τ_wq, τ_wr, in DisturbanceVec order.
  DisturbanceChannel channel[5];
  /// Bound d̄ per channel, |τ_w,k(t)| ≤ d̄_k (N, N, N, N·m, N·m); +∞ when none was given.
  DisturbanceVec<double> bound{DisturbanceVec<double>::Constant(
      std::numeric_limits<double>::infinity())};

  /// τ_w(t) = [τ_wu, τ_wv, τ_ww, τ_wq, τ_wr] at time t [s] (N, N, N, N·m, N·m).
  DisturbanceVec<double> Eval(double t) const {
    DisturbanceVec<double> d;
    for (int k = 0; k < 5; ++k) d[k] = channel[k].Eval(t);
    return d;
  }

  /// Whether `other` evaluates to the same τ_w(t) at every t, bit for bit (the bounds d̄
  /// are not compared: Eval does not use them).
  bool SameSignals(const VehicleDisturbance& other) const {
    for (int k = 0; k < 5; ++k) {
      if (!channel[k].SameSignal(other.channel[k])) return false;
    }
    return true;
  }
};

}  // namespace auvform
