#pragma once
/// @file
/// The scalar registry: the only header that names the concrete scalar types.
/// Every model, controller and Lyapunov function is a template over `T` and is
/// instantiated for the types listed here (docs/style.md, "One model, three scalars").

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <tuple>

#include "common/interval.hpp"

namespace auvform {

/// Number of derivative directions carried by the fixed-size forward-mode scalar. A
/// gradient with more inputs is taken in chunks of this size (no heap per operation).
inline constexpr int kAutoDiffChunk = 8;

using AutoDiff = Eigen::AutoDiffScalar<Eigen::Matrix<double, kAutoDiffChunk, 1>>;

/// The scalars every templated model is instantiated for.
using AllScalars = std::tuple<double, Interval, AutoDiff>;

/// Instantiate `MACRO(T)` once per registered scalar; used in the .cpp files so the slow
/// interval and autodiff code compiles once.
#define AUVFORM_FOR_EACH_SCALAR(MACRO) \
  MACRO(double)                        \
  MACRO(::auvform::Interval)           \
  MACRO(::auvform::AutoDiff)

}  // namespace auvform
