// The decision vector and J(p) of the worst-case disturbance search (theory §7).
#include "adversary/problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/scalar.hpp"
#include "controller/transformation.hpp"
#include "lyapunov/second_order.hpp"
#include "adversary/problem-inl.hpp"
#include "adversary/simulation.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace adversary {

const char* const kPerturbedParameters[10] = {"m11", "m22", "m33", "m55", "m66",
                                              "d11", "d22", "d33", "d55", "d66"};

namespace {

long StepOf(double t, double dt) { return std::llround(t / dt); }

/// Folds the signals at step (t, y) into the O6 diagnostics.
void Record(const AdversarialSystem<double>& sys, const std::vector<SelectedChannel>& channels,
            const Eigen::VectorXd& y, const FleetProbe& probe, WitnessRun* d) {
  const auto n = static_cast<std::size_t>(sys.vehicle_count());
  if (d->saturated_steps.size() != n) {
    d->saturated_steps.assign(n, 0);
    d->max_rho_hat.assign(n, 0.0);
    d->needed_rho_lower_bound.assign(n, 0.0);
  }
  std::vector<PlantState<double>> states(n);
  std::vector<DisturbanceVec<double>> tau_w(n);
  for (std::size_t i = 0; i < n; ++i) {
    const VehicleProbe& vp = probe[i];
    const Eigen::Vector3d limit = sys.fleet()[i].limits.AsVector();
    bool saturated = false;
    unsigned bits = 0;
    for (int k = 0; k < 3; ++k) {
      const bool clip = std::fabs(vp.tau_c[k]) > limit[k];
      saturated = saturated || clip;
      bits |= clip ? 1u << k : 0u;
    }
    const VehicleControlConfig& gains = sys.controller().vehicle(static_cast<int>(i));
    bits |= vp.w_norm >= gains.w_max ? 8u : 0u;
    bits |= vp.v_norm >= gains.v_max ? 16u : 0u;
    bits |= gains.robust_enabled && vp.rho_hat >= gains.rho_max ? 32u : 0u;
    if (bits != 0) {  // FNV-1a over (step, vehicle, bits)
      d->branch_steps++;
      for (const std::uint64_t word : {static_cast<std::uint64_t>(d->steps), static_cast<std::uint64_t>(i),
                                       static_cast<std::uint64_t>(bits)}) {
        d->branch_signature = (d->branch_signature ^ word) * 1099511628211ull;
      }
    }
    d->saturated_steps[i] += saturated ? 1 : 0;
    d->saturated = d->saturated || saturated;
    d->max_rho_hat[i] = std::max(d->max_rho_hat[i], vp.rho_hat);
    const int off = sys.PlantOffset(static_cast<int>(i));
    states[i] = y.segment<kPlantSize>(off);
    d->max_abs_theta = std::max(d->max_abs_theta, std::fabs(states[i][plant::kTheta]));
    tau_w[i] = vp.tau_w;
  }
  // The whole disturbance part of each F: a follower's carries its leader's F_dist too.
  const std::vector<Eigen::Vector3d> parts =
      lyapunov::CalcDisturbancePartsOfF(sys.source().params, sys.controller().config().vehicles,
                                        states, tau_w);
  for (std::size_t i = 0; i < n; ++i) {
    d->needed_rho_lower_bound[i] =
        std::max(d->needed_rho_lower_bound[i], parts[i].lpNorm<Eigen::Infinity>());
  }
  for (const SelectedChannel& c : channels) {
    const double w = probe[static_cast<std::size_t>(c.vehicle)].tau_w[c.channel];
    d->max_bound_ratio = std::max(d->max_bound_ratio, std::fabs(w) / c.bound);
  }
  d->steps++;
}

/// One RK4 step, after-step rescale and state check in double: model/simulator.hpp's own
/// arithmetic. With `diagnostics`, the signals at (t, y) are recorded first.
void Step(const AdversarialSystem<double>& sys, const std::vector<SelectedChannel>& channels,
          double t, double dt, double theta_max, VecX<double>* y, VecX<double> k[4],
          VecX<double>* tmp, FleetProbe* probe, WitnessRun* diagnostics, long n = 0,
          const StepHooks* hooks = nullptr) {
  int index = 1;
  auto stage = [&](double ts, const VecX<double>& x) {
    CheckPitch(sys, x, ts, theta_max, "an RK stage");
    if (hooks && hooks->stage) hooks->stage(n, ++index, x);
  };
  if (diagnostics) {
    sys.CalcDerivative(t, *y, &k[0], probe);
    Record(sys, channels, *y, *probe, diagnostics);
    Rk4FinishStep(sys, t, dt, y, k, tmp, stage);
  } else {
    Rk4Step(sys, t, dt, y, k, tmp, stage);
  }
  if (hooks && hooks->before_projection) hooks->before_projection(n, *y);
  sys.PostStep(y);
  CheckState(sys, *y, t + dt, theta_max);
}

/// The same in AutoDiff (PostStepAll differentiates the branch taken).
void Step(const AdversarialSystem<AutoDiff>& sys, const std::vector<SelectedChannel>&, double t,
          double dt, double theta_max, VecX<AutoDiff>* y, VecX<AutoDiff> k[4],
          VecX<AutoDiff>* tmp, FleetProbe*, WitnessRun*) {
  Rk4Step(sys, t, dt, y, k, tmp, [&](double ts, const VecX<AutoDiff>& x) {
    CheckPitch(sys, x, ts, theta_max, "an RK stage");
  });
  PostStepAll(sys.controller(), sys.layout(), y);
  Eigen::VectorXd values(y->size());
  for (Eigen::Index j = 0; j < y->size(); ++j) values[j] = (*y)[j].value();
  CheckState(sys, values, t + dt, theta_max);
}

/// Integrates steps n_from..n_to, adding E(t_n) of every window step to `objective`.
template <class T>
void Integrate(const AdversarialSystem<T>& sys, const std::vector<SelectedChannel>& channels,
               const IntegratorSettings& in, long n_from, long n_to, VecX<T>* y,
               WindowObjective<T>* objective, WitnessRun* diagnostics,
               long checkpoint_every = 0, std::vector<VecX<T>>* checkpoints = nullptr,
               const StepHooks* hooks = nullptr) {
  VecX<T> k[4], tmp;
  for (auto& ki : k) ki.resize(y->size());
  tmp.resize(y->size());
  FleetProbe probe(static_cast<std::size_t>(sys.vehicle_count()));
  for (long n = n_from;; ++n) {
    const double t = static_cast<double>(n) * in.dt;
    if (checkpoints && n < n_to && (n - n_from) % checkpoint_every == 0) checkpoints->push_back(*y);
    if (objective && objective->InWindow(n)) {
      if (objective->PerVehicle()) {
        for (const T& e2 : CalcSquaredVehicleErrors(sys, t, *y)) objective->AddVehicle(n, e2);
      } else {
        objective->Add(n, CalcSquaredFormationError(sys, t, *y));
      }
      if constexpr (std::is_same<T, double>::value) {
        if (diagnostics) {
          for (const double e2 : CalcSquaredVehicleErrors(sys, t, *y)) {
            diagnostics->window_max_error = std::max(diagnostics->window_max_error, std::sqrt(e2));
          }
        }
      }
    }
    if (n == n_to) break;
    if constexpr (std::is_same<T, double>::value) {
      if (hooks && hooks->before_step) hooks->before_step(n, *y);
      Step(sys, channels, t, in.dt, in.theta_max, y, k, &tmp, &probe, diagnostics, n, hooks);
    } else {
      Step(sys, channels, t, in.dt, in.theta_max, y, k, &tmp, &probe, diagnostics);
    }
  }
}

}  // namespace

AdversaryProblem::AdversaryProblem(Fleet fleet, FormationConfig formation,
                                   IntegratorSettings integrator, AdversaryConfig config)
    : fleet_(std::move(fleet)),
      formation_(std::move(formation)),
      integrator_(integrator),
      config_(std::move(config)) {
  if (const auto problem = CheckConfig(config_, fleet_, integrator_)) {
    throw std::invalid_argument(problem->key + ": " + problem->message);
  }
  const double dt = integrator_.dt;
  start_step_ = StepOf(config_.start, dt);
  horizon_step_ = StepOf(config_.horizon, dt);
  window_first_step_ = StepOf(config_.horizon - config_.window, dt);
  BuildVariables();
  cache_prefix_ = config_.initial_offset == 0.0 && config_.parameter_perturbation == 0.0;
  if (cache_prefix_) {
    // p acts from `start` on: y one step earlier is the same for every p.
    const AdversarialSystem<double> sys(fleet_, FormationController(formation_, fleet_),
                                        MakeSource<double>(Eigen::VectorXd(), true));
    cached_step_ = std::max(0L, start_step_ - 1);
    cached_state_ = sys.InitialState();
    Integrate<double>(sys, channels_, integrator_, 0, cached_step_, &cached_state_, nullptr,
                      nullptr);
  }
}

void AdversaryProblem::BuildVariables() {
  const int n = static_cast<int>(fleet_.size());
  const std::vector<int> selected = config_.SelectedVehicles(n);
  const int knots = config_.KnotCount();
  for (int v : selected) {
    const VehicleConfig& veh = fleet_[static_cast<std::size_t>(v)];
    for (int k : config_.channels) {
      const double bound = veh.disturbance.bound[k];
      channels_.push_back({v, k, bound, size()});
      for (int j = 0; j < knots; ++j) {
        variables_.push_back({Variable::Kind::kKnot, v, k, j,
                              veh.name + "." + kDisturbanceNames[k] + "[" + std::to_string(j) + "]",
                              kDisturbanceUnits[k], -bound, bound});
      }
    }
  }
  offset_first_ = size();
  if (config_.initial_offset > 0) {
    const char* axes[3] = {"dx0", "dy0", "dz0"};
    for (int v : selected) {
      for (int a = 0; a < 3; ++a) {
        variables_.push_back({Variable::Kind::kInitialOffset, v, a, 0,
                              fleet_[static_cast<std::size_t>(v)].name + "." + axes[a], "m",
                              -config_.initial_offset, config_.initial_offset});
      }
    }
  }
  parameter_first_ = size();
  if (config_.parameter_perturbation > 0) {
    for (int v : selected) {
      for (int j = 0; j < 10; ++j) {
        variables_.push_back({Variable::Kind::kParameter, v, j, 0,
                              fleet_[static_cast<std::size_t>(v)].name + "." +
                                  kPerturbedParameters[j] + "_rel",
                              "-", -config_.parameter_perturbation,
                              config_.parameter_perturbation});
      }
    }
  }
}

Eigen::VectorXd AdversaryProblem::Lower() const {
  Eigen::VectorXd l(size());
  for (int j = 0; j < size(); ++j) l[j] = variables_[static_cast<std::size_t>(j)].lower;
  return l;
}

Eigen::VectorXd AdversaryProblem::Upper() const {
  Eigen::VectorXd u(size());
  for (int j = 0; j < size(); ++j) u[j] = variables_[static_cast<std::size_t>(j)].upper;
  return u;
}

Eigen::VectorXd AdversaryProblem::Project(const Eigen::VectorXd& p) const {
  return p.cwiseMax(Lower()).cwiseMin(Upper());
}

Eigen::VectorXd AdversaryProblem::Repair(const Eigen::VectorXd& p) const {
  Eigen::VectorXd q = Project(p);
  if (!HasRateLimit()) return q;
  const int knots = config_.KnotCount();
  for (const SelectedChannel& c : channels_) {
    const double step = config_.KnotStepLimit(c.channel);
    for (int j = 1; j < knots; ++j) {
      const double prev = q[c.offset + j - 1];
      q[c.offset + j] = std::min(std::max(q[c.offset + j], std::max(-c.bound, prev - step)), std::min(c.bound, prev + step));
    }
  }
  return q;
}

int AdversaryProblem::RateRows() const {
  return HasRateLimit() ? static_cast<int>(channels_.size()) * (config_.KnotCount() - 1) : 0;
}

Eigen::VectorXd AdversaryProblem::KnotSteps(const Eigen::VectorXd& p) const {
  Eigen::VectorXd d(RateRows());
  int row = 0;
  for (const SelectedChannel& c : channels_) {
    for (int j = 1; j < config_.KnotCount() && HasRateLimit(); ++j) d[row++] = p[c.offset + j] - p[c.offset + j - 1];
  }
  return d;
}

bool AdversaryProblem::WithinLimits(const Eigen::VectorXd& p) const {
  if (p.size() != size()) return false;
  for (int j = 0; j < size(); ++j) {
    if (!(p[j] >= variables_[static_cast<std::size_t>(j)].lower && p[j] <= variables_[static_cast<std::size_t>(j)].upper)) {
      return false;
    }
  }
  if (!HasRateLimit()) return true;
  const Eigen::VectorXd d = KnotSteps(p);
  int row = 0;
  for (const SelectedChannel& c : channels_) {
    const double step = config_.KnotStepLimit(c.channel);
    for (int j = 1; j < config_.KnotCount(); ++j, ++row) {
      // Repair's clamp to prev ± step is exact up to the rounding of prev ± step.
      if (!(std::fabs(d[row]) <= step * (1.0 + 1e-12))) return false;
    }
  }
  return true;
}

template <class T>
T AdversaryProblem::Run(const VecX<T>& p, bool nominal, WitnessRun* diagnostics) const {
  if (!nominal) CheckSize(p.size());
  const AdversarialSystem<T> sys(fleet_, FormationController(formation_, fleet_),
                                 MakeSource<T>(p, nominal));
  WindowObjective<T> objective(config_.objective, config_.peak_exponent, window_first_step_,
                               horizon_step_, integrator_.dt);
  long n0 = 0;
  VecX<T> y = StartState<T>(sys, p, diagnostics == nullptr, &n0);
  Integrate<T>(sys, channels_, integrator_, n0, horizon_step_, &y, &objective, diagnostics);
  return objective.Result();
}

void AdversaryProblem::CheckSize(Eigen::Index n) const {
  if (n != size()) {
    throw std::invalid_argument("adversary: decision vector of size " + std::to_string(n) +
                                ", expected " + std::to_string(size()));
  }
}

double AdversaryProblem::RunCheckpointed(const Eigen::VectorXd& p, long every,
                                         std::vector<Eigen::VectorXd>* states, long* n0,
                                         double* sum_weight, double* scale) const {
  CheckSize(p.size());
  const AdversarialSystem<double> sys(fleet_, FormationController(formation_, fleet_),
                                      MakeSource<double>(p, false));
  WindowObjective<double> objective(config_.objective, config_.peak_exponent, window_first_step_,
                                    horizon_step_, integrator_.dt);
  Eigen::VectorXd y = StartState<double>(sys, p, true, n0);
  states->clear();
  Integrate<double>(sys, channels_, integrator_, *n0, horizon_step_, &y, &objective, nullptr,
                    every, states);
  const double J = objective.Result();
  *sum_weight = objective.ResultDerivative(J);
  *scale = objective.Scale();
  return J;
}

void AdversaryProblem::IntegrateObserved(const AdversarialSystem<double>& sys, long n_from,
                                         long n_to, Eigen::VectorXd* y,
                                         WindowObjective<double>* objective,
                                         const StepHooks& hooks) const {
  Integrate<double>(sys, channels_, integrator_, n_from, n_to, y, objective, nullptr, 0, nullptr,
                    &hooks);
}

template <class T>
T AdversaryProblem::Evaluate(const VecX<T>& p) const {
  return Run<T>(p, false, nullptr);
}

AdversarialSystem<double> AdversaryProblem::MakeSystem(const Eigen::VectorXd& p) const {
  CheckSize(p.size());
  return AdversarialSystem<double>(fleet_, FormationController(formation_, fleet_),
                                   MakeSource<double>(p, false));
}

double AdversaryProblem::EvaluateNominal() const {
  return Run<double>(Eigen::VectorXd::Zero(size()), true, nullptr);
}

Eigen::VectorXd AdversaryProblem::NominalPoint() const {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(size());
  for (const SelectedChannel& c : channels_) {
    const DisturbanceChannel& d = fleet_[static_cast<std::size_t>(c.vehicle)].disturbance.channel[c.channel];
    for (int j = 0; j < config_.KnotCount(); ++j) {
      p[c.offset + j] = d.Eval(config_.start + static_cast<double>(j) * config_.knot_dt);
    }
  }
  return Project(p);  // a no-op but for rounding: the channel was checked against d̄
}

AdversaryProblem::NominalFit AdversaryProblem::FitNominal() const {
  NominalFit fit;
  const Eigen::VectorXd p = NominalPoint();
  fit.repaired = HasRateLimit() && !WithinLimits(p);
  const long first = 2 * start_step_, last = 2 * horizon_step_;
  for (int c = 0; c < static_cast<int>(channels_.size()); ++c) {
    const SelectedChannel& ch = channels_[static_cast<std::size_t>(c)];
    const DisturbanceChannel& d = fleet_[static_cast<std::size_t>(ch.vehicle)].disturbance.channel[ch.channel];
    double worst = 0.0;
    for (long m = first; m <= last; ++m) {
      const double t = 0.5 * integrator_.dt * static_cast<double>(m);
      worst = std::max(worst, std::fabs(d.Eval(t) - ChannelValue(p, c, t)));
    }
    if (worst / ch.bound > fit.max_deviation || fit.channel < 0) {
      fit.max_deviation = worst / ch.bound;
      fit.channel = c;
      fit.deviation = worst;
    }
  }
  return fit;
}

WitnessRun AdversaryProblem::RunWitness(const Eigen::VectorXd& p) const {
  WitnessRun w;
  w.J = Run<double>(p, false, &w);
  return w;
}

Fleet AdversaryProblem::WitnessFleet(const Eigen::VectorXd& p) const {
  Fleet fleet = fleet_;
  for (int j = offset_first_; j < size(); ++j) {
    const Variable& v = variables_[static_cast<std::size_t>(j)];
    VehicleConfig& veh = fleet[static_cast<std::size_t>(v.vehicle)];
    if (v.kind == Variable::Kind::kInitialOffset) {
      veh.initial[v.index] += p[j];
    } else {
      detail::PerturbedField(veh.params, v.index) *= 1.0 + p[j];
    }
  }
  return fleet;
}

double AdversaryProblem::ChannelValue(const Eigen::VectorXd& p, int c, double t) const {
  const SelectedChannel& ch = channels_[static_cast<std::size_t>(c)];
  if (t < config_.start) {
    return fleet_[static_cast<std::size_t>(ch.vehicle)].disturbance.channel[ch.channel].Eval(t);
  }
  PiecewiseLinearSignal<double> signal;
  signal.knot_dt = config_.knot_dt;
  signal.points.assign(p.data() + ch.offset, p.data() + ch.offset + config_.KnotCount());
  return signal.Eval(t - config_.start);
}

#define AUVFORM_INSTANTIATE_EVALUATE(T) template T AdversaryProblem::Evaluate<T>(const VecX<T>&) const;
AUVFORM_FOR_EACH_POINT_SCALAR(AUVFORM_INSTANTIATE_EVALUATE)
#undef AUVFORM_INSTANTIATE_EVALUATE

}  // namespace adversary
}  // namespace auvform
