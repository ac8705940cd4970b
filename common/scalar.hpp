#pragma once
/// @file
/// The scalar registry: the only header of this layer that names the concrete scalar types.
/// Every model, controller and Lyapunov function is a template over `T`; every explicit
/// instantiation in the tree names its scalars through the lists below, one per role:
///
///   double       the simulation, the objective and the bounds' plain values
///   Interval     the rigorous enclosures (Boost.Interval, outward rounding; theory §9)
///   ArbInterval  the checker's second arithmetic (Arb balls; common/arb_interval.hpp)
///   AutoDiff     forward-mode derivatives (the adversary's gradients, the tests' Jacobians)
///
/// Two more scalars live in layers above and extend the math shim for themselves
/// (common/math.hpp, ScalarMath); each is instantiated implicitly in the one translation unit
/// that uses it: the taping scalar of the adversary's reverse mode, which runs the closed
/// loop, and verification's symbolic TrigPoly, which runs the rotation T₁ for the exact O2
/// identities. Expression types of the derivative scalars reach the math shim too and are
/// evaluated there.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <tuple>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"

namespace auvform {

/// Number of derivative directions carried by the fixed-size forward-mode scalar. A
/// gradient with more inputs is taken in chunks of this size (no heap per operation).
inline constexpr int kAutoDiffChunk = 8;

using AutoDiff = Eigen::AutoDiffScalar<Eigen::Matrix<double, kAutoDiffChunk, 1>>;

/// The closed loop's scalars (model, controller, adversary): the plain run, its rigorous
/// enclosure and its forward derivative; the plant and the law are instantiated for these.
using AllScalars = std::tuple<double, Interval, AutoDiff>;

/// Instantiate `MACRO(T)` once per scalar of the closed loop (AllScalars); used in the .cpp
/// files so the slow interval and autodiff code compiles once.
#define AUVFORM_FOR_EACH_SCALAR(MACRO) \
  MACRO(double)                        \
  MACRO(::auvform::Interval)           \
  MACRO(::auvform::AutoDiff)

/// Both interval arithmetics: the checker's enclosures (verification/attitude.hpp).
#define AUVFORM_FOR_EACH_INTERVAL(MACRO) \
  MACRO(::auvform::Interval)             \
  MACRO(::auvform::ArbInterval)

/// The closed-form bounds (lyapunov/bounds.hpp): plain values and both enclosures.
#define AUVFORM_FOR_EACH_BOUND_SCALAR(MACRO) \
  MACRO(double)                              \
  AUVFORM_FOR_EACH_INTERVAL(MACRO)

/// A point evaluation and its forward derivative (the adversary's objective J(p); its
/// reverse mode is instantiated implicitly where it tapes).
#define AUVFORM_FOR_EACH_POINT_SCALAR(MACRO) \
  MACRO(double)                              \
  MACRO(::auvform::AutoDiff)

}  // namespace auvform
