#pragma once
/// @file
/// The leader's reference ζ_r(t) and its first two derivatives (theory §3, §8): helix,
/// straight line, or a waypoint polyline with smooth (C²) velocity.

#include <Eigen/Core>

#include "controller/formation_config.hpp"

namespace auvform {

/// The leader's reference at one instant (earth frame; docs/theory.md §3).
struct ReferenceSample {
  Eigen::Vector3d position;      ///< ζ_r [m]
  Eigen::Vector3d velocity;      ///< ζ̇_r [m/s]
  Eigen::Vector3d acceleration;  ///< ζ̈_r [m/s²], broadcast as the NN input a_ff (§4)
};

/// Evaluates the reference at time t [s]. Waypoint references follow the polyline at
/// `speed`; each corner's velocity change is spread over `blend_time` with the quintic
/// smooth-step, so position, velocity and acceleration are continuous; after the last
/// waypoint the reference comes to rest there.
ReferenceSample EvalReference(const ReferenceConfig& ref, double t);

/// Throws std::invalid_argument with a clear message if the reference is unusable
/// (fewer than two waypoints, repeated waypoints, blend_time longer than a segment).
void ValidateReference(const ReferenceConfig& ref);

}  // namespace auvform
