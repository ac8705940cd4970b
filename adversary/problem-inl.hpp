#pragma once
/// @file
/// AdversaryProblem::MakeSource for every scalar: the double and AutoDiff runs of
/// adversary/problem.cpp and the ADOL-C tapes of adversary/reverse.cpp build their
/// disturbance source from p with the same code.

#include "adversary/problem.hpp"
#include "adversary/simulation.hpp"

namespace auvform {
namespace adversary {
namespace detail {

/// The j-th perturbed parameter of a (kPerturbedParameters order).
template <class T>
T& PerturbedField(AuvParams<T>& a, int j) {
  T* const fields[10] = {&a.m11, &a.m22, &a.m33, &a.m55, &a.m66,
                         &a.d11, &a.d22, &a.d33, &a.d55, &a.d66};
  return *fields[j];
}

}  // namespace detail

template <class T>
AdversarySource<T> AdversaryProblem::MakeSource(const VecX<T>& p, bool nominal) const {
  AdversarySource<T> s;
  s.start = config_.start;
  s.slot.assign(fleet_.size(), {-1, -1, -1, -1, -1});
  for (const VehicleConfig& veh : fleet_) s.params.push_back(veh.params.template Cast<T>());
  if (nominal) return s;
  const int knots = config_.KnotCount();
  for (const SelectedChannel& c : channels_) {
    s.slot[static_cast<std::size_t>(c.vehicle)][static_cast<std::size_t>(c.channel)] =
        static_cast<int>(s.signals.size());
    PiecewiseLinearSignal<T> signal;
    signal.knot_dt = config_.knot_dt;
    signal.points.assign(p.data() + c.offset, p.data() + c.offset + knots);
    s.signals.push_back(std::move(signal));
  }
  for (int j = parameter_first_; j < size(); ++j) {
    const Variable& v = variables_[static_cast<std::size_t>(j)];
    T& field = detail::PerturbedField(s.params[static_cast<std::size_t>(v.vehicle)], v.index);
    field = field * (T(1.0) + p[j]);
  }
  return s;
}

template <class T, class System>
VecX<T> AdversaryProblem::StartState(const System& sys, const VecX<T>& p, bool from_cache,
                                     long* n0) const {
  if (cache_prefix_ && from_cache) {
    *n0 = cached_step_;
    return cached_state_.template cast<T>();
  }
  *n0 = 0;
  VecX<T> y = sys.InitialState().template cast<T>();
  for (int j = offset_first_; j < parameter_first_; ++j) {
    const Variable& v = variables_[static_cast<std::size_t>(j)];
    y[sys.PlantOffset(v.vehicle) + v.index] += p[j];
  }
  return y;
}

}  // namespace adversary
}  // namespace auvform
