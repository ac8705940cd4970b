#include "model/disturbance.hpp"

#include <cstring>

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

namespace auvform {
namespace {

std::string Describe(double magnitude, double bound) {
  std::ostringstream s;
  if (std::isnan(magnitude) || std::isnan(bound)) {
    s << "signal magnitude " << magnitude << " or bound d_bar = " << bound << " is not a number";
  } else {
    s << "signal can reach |d| = " << magnitude << ", above its bound d_bar = " << bound;
  }
  return s.str();
}

void Require(bool ok, const char* what, double value) {
  if (!ok) {
    std::ostringstream s;
    s << what << ", got " << value;
    throw std::invalid_argument(s.str());
  }
}

/// Parameters without which a signal cannot be evaluated (zero time steps, ...).
void CheckParameters(const SignalSpec& spec, double horizon) {
  if (const auto* p = std::get_if<PiecewiseLinearSignal<double>>(&spec)) {
    Require(p->knot_dt > 0 && std::isfinite(p->knot_dt), "piecewise-linear knot_dt must be positive",
            p->knot_dt);
  }
  if (const auto* g = std::get_if<GaussMarkovSignal>(&spec)) {
    Require(g->sample_dt > 0 && std::isfinite(g->sample_dt), "Gauss-Markov sample_dt must be positive",
            g->sample_dt);
    Require(g->time_constant > 0 && std::isfinite(g->time_constant),
            "Gauss-Markov time_constant must be positive", g->time_constant);
    Require(g->sigma >= 0 && std::isfinite(g->sigma), "Gauss-Markov sigma must be non-negative", g->sigma);
    Require(horizon >= 0 && std::isfinite(horizon), "Gauss-Markov horizon must be finite", horizon);
  }
}

/// Reflects x into [−b, b] (b > 0).
double Reflect(double x, double b) {
  const double period = 4.0 * b;
  double y = std::fmod(x + b, period);
  if (y < 0) y += period;
  const double reflected = y <= 2.0 * b ? y - b : 3.0 * b - y;
  return std::min(b, std::max(-b, reflected));  // 3b − y may round an ulp past b
}

struct MagnitudeOf {
  double operator()(const ConstantSignal& c) const { return std::fabs(c.value); }
  double operator()(const SinusoidSignal& s) const {
    double m = std::fabs(s.offset);
    for (const auto& term : s.terms) m += std::fabs(term.amplitude);
    return m;
  }
  double operator()(const PiecewiseLinearSignal<double>& p) const {
    double m = 0.0;
    for (double v : p.points) m = std::max(m, std::fabs(v));
    return m;
  }
  double operator()(const GaussMarkovSignal&) const { return 0.0; }  // set after sampling
};

}  // namespace

DisturbanceChannel::DisturbanceChannel(const SignalSpec& spec, double bound, double horizon)
    : spec_(spec) {
  CheckParameters(spec_, horizon);
  if (const auto* gm = std::get_if<GaussMarkovSignal>(&spec_)) {
    if (!(bound > 0) || !std::isfinite(bound)) {
      throw std::invalid_argument("a Gauss-Markov current needs a finite bound d_bar > 0");
    }
    if (std::fabs(gm->initial) > bound || std::fabs(gm->mean) > bound) {
      throw std::invalid_argument("Gauss-Markov initial value and mean must lie within the bound");
    }
    std::mt19937_64 rng(gm->seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const double a = std::exp(-gm->sample_dt / gm->time_constant);
    const double b = gm->sigma * std::sqrt(1.0 - a * a);
    const std::size_t n = static_cast<std::size_t>(std::ceil(horizon / gm->sample_dt)) + 2;
    sampled_.knot_dt = gm->sample_dt;
    sampled_.points.resize(n);
    double x = gm->initial;
    for (std::size_t k = 0; k < n; ++k) {
      sampled_.points[k] = x;
      x = Reflect(gm->mean + (x - gm->mean) * a + b * normal(rng), bound);
    }
    magnitude_ = MagnitudeOf{}(sampled_);
  } else {
    magnitude_ = std::visit(MagnitudeOf{}, spec_);
  }
  if (!(magnitude_ <= bound)) throw std::invalid_argument(Describe(magnitude_, bound));  // NaN too
}

namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace

bool DisturbanceChannel::SameSignal(const DisturbanceChannel& other) const {
  if (spec_.index() != other.spec_.index()) return false;
  switch (spec_.index()) {
    case 0:
      return SameBits(std::get<ConstantSignal>(spec_).value, std::get<ConstantSignal>(other.spec_).value);
    case 1: {
      const auto& a = std::get<SinusoidSignal>(spec_);
      const auto& b = std::get<SinusoidSignal>(other.spec_);
      if (!SameBits(a.offset, b.offset) || a.terms.size() != b.terms.size()) return false;
      for (std::size_t j = 0; j < a.terms.size(); ++j) {
        if (!SameBits(a.terms[j].amplitude, b.terms[j].amplitude) ||
            !SameBits(a.terms[j].frequency, b.terms[j].frequency) || !SameBits(a.terms[j].phase, b.terms[j].phase)) {
          return false;
        }
      }
      return true;
    }
    case 2: {
      const auto& a = std::get<PiecewiseLinearSignal<double>>(spec_);
      const auto& b = std::get<PiecewiseLinearSignal<double>>(other.spec_);
      return SameBits(a.knot_dt, b.knot_dt) && SameBits(a.points, b.points);
    }
    default:  // Gauss–Markov: what Eval reads is the realisation
      return SameBits(sampled_.knot_dt, other.sampled_.knot_dt) && SameBits(sampled_.points, other.sampled_.points);
  }
}

double DisturbanceChannel::Eval(double t) const {
  switch (spec_.index()) {
    case 0:
      return std::get<ConstantSignal>(spec_).value;
    case 1: {
      const auto& s = std::get<SinusoidSignal>(spec_);
      double d = s.offset;
      for (const auto& term : s.terms) d += term.amplitude * std::sin(term.frequency * t + term.phase);
      return d;
    }
    case 2:
      return std::get<PiecewiseLinearSignal<double>>(spec_).Eval(t);
    default:
      return sampled_.Eval(t);
  }
}

}  // namespace auvform
