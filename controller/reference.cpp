#include "controller/reference.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace auvform {
namespace {

/// Quintic smooth-step S(x) = 6x⁵ − 15x⁴ + 10x³ on [0, 1] with its integral and slope;
/// S ∈ C², so a velocity blended with it has a continuous acceleration.
struct SmoothStep {
  double value, integral, slope;
};
SmoothStep EvalSmoothStep(double x) {
  if (x <= 0.0) return {0.0, 0.0, 0.0};
  if (x >= 1.0) return {1.0, 0.5 + (x - 1.0), 0.0};
  const double x2 = x * x, x3 = x2 * x;
  return {x3 * (10.0 - 15.0 * x + 6.0 * x2), x2 * x2 * (2.5 - 3.0 * x + x2),
          30.0 * x2 * (1.0 - x) * (1.0 - x)};
}

/// Waypoints: v(t) = Σ_k (v_k − v_{k−1}) S((t − t_k)/b + ½) with v_{−1} = 0 and the
/// final segment velocity 0; t_k are the corner times of the sharp-cornered polyline
/// traversed at constant speed. The blend is symmetric about t_k, so after each blend
/// the position is exactly that of the sharp polyline.
ReferenceSample EvalWaypoints(const ReferenceConfig& ref, double t) {
  const auto& p = ref.waypoints;
  const double b = ref.blend_time;
  ReferenceSample s{p.front(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_prev = Eigen::Vector3d::Zero();
  double t_corner = 0.0;
  for (std::size_t k = 0; k <= p.size() - 1; ++k) {
    Eigen::Vector3d v_next = Eigen::Vector3d::Zero();
    double duration = 0.0;
    if (k + 1 < p.size()) {
      const Eigen::Vector3d seg = p[k + 1] - p[k];
      duration = seg.norm() / ref.speed;
      v_next = seg / duration;
    }
    const Eigen::Vector3d dv = v_next - v_prev;
    // The first corner (start) is shifted by b/2 so the reference starts at rest at p₀.
    const double tc = (k == 0) ? b / 2.0 : t_corner;
    const SmoothStep st = EvalSmoothStep((t - tc) / b + 0.5);
    s.position += dv * (b * st.integral);
    s.velocity += dv * st.value;
    s.acceleration += dv * (st.slope / b);
    t_corner = tc + duration;
    v_prev = v_next;
  }
  return s;
}

}  // namespace

ReferenceSample EvalReference(const ReferenceConfig& ref, double t) {
  switch (ref.kind) {
    case ReferenceConfig::Kind::kHelix: {
      const double a = ref.angular_rate * t + ref.phase;
      const double R = ref.radius, w = ref.angular_rate;
      const double c = std::cos(a), s = std::sin(a);
      return {Eigen::Vector3d(ref.center[0] + R * c, ref.center[1] + R * s,
                              ref.center[2] + ref.climb_rate * t),
              Eigen::Vector3d(-R * w * s, R * w * c, ref.climb_rate),
              Eigen::Vector3d(-R * w * w * c, -R * w * w * s, 0.0)};
    }
    case ReferenceConfig::Kind::kLine:
      return {ref.start + ref.velocity * t, ref.velocity, Eigen::Vector3d::Zero()};
    case ReferenceConfig::Kind::kWaypoints:
      return EvalWaypoints(ref, t);
  }
  throw std::logic_error("unknown reference kind");
}

void ValidateReference(const ReferenceConfig& ref) {
  if (ref.kind != ReferenceConfig::Kind::kWaypoints) return;
  const auto& p = ref.waypoints;
  if (p.size() < 2) throw std::invalid_argument("a waypoint reference needs at least 2 points");
  if (!(ref.speed > 0)) throw std::invalid_argument("waypoint speed must be > 0 m/s");
  if (!(ref.blend_time > 0)) throw std::invalid_argument("blend_time must be > 0 s");
  for (std::size_t k = 0; k + 1 < p.size(); ++k) {
    const double duration = (p[k + 1] - p[k]).norm() / ref.speed;
    if (!(duration > ref.blend_time)) {
      std::ostringstream s;
      s << "waypoint segment " << k << " -> " << k + 1 << " takes " << duration
        << " s at speed " << ref.speed << " m/s, not longer than blend_time " << ref.blend_time
        << " s (points must be distinct and far enough apart)";
      throw std::invalid_argument(s.str());
    }
  }
}

}  // namespace auvform
