// The hand-derived discrete adjoint of J(p) (docs/theory.md §7.3): the exact gradient of
// the RK4-discretised objective, swept backwards step by step through the transposed
// Jacobian of every stage of every step.
//
// One vector–Jacobian product of the closed loop's right-hand side per RK4 stage,
// ȳ += (∂f/∂y)ᵀ k̄ and p̄ += (∂f/∂p)ᵀ k̄: the closed loop's own product
// (controller/closed_loop_derivatives.hpp), composed of the products that sit beside each
// law piece in model/ and controller/, with the forward record each piece keeps (so the
// branches are those the double run takes). Here: the sweep itself, the knots' share of
// τ̄_w (PiecewiseLinearSignal's weights), the objective's terms and the after-step
// projection's adjoint between steps. The stage states come from a first double run (all
// of them when they fit the memory cap, otherwise block by block from stored block-start
// states). Checked against ADOL-C's tape and forward AutoDiff in
// tests/adversary/adjoint_test.cpp.
#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "adversary/adjoint.hpp"
#include "adversary/problem-inl.hpp"
#include "adversary/problem.hpp"
#include "adversary/simulation.hpp"
#include "controller/closed_loop_derivatives.hpp"

namespace auvform {
namespace adversary {

namespace {

using DoubleSystem = AdversarialSystem<double>;

/// The closed loop's vector–Jacobian product (controller/closed_loop_derivatives.hpp) with
/// the adversary's knots as parameters: τ̄_w of each vehicle onto its selected channels.
class RhsAdjoint {
 public:
  RhsAdjoint(const DoubleSystem& sys, const std::vector<SelectedChannel>& channels,
             const AdversaryConfig& config)
      : sys_(sys), channels_(channels), config_(config) {}

  /// ȳ += (∂f/∂y)ᵀ k̄ at (t, Y), and p̄ += (∂f/∂p)ᵀ k̄ for the selected channels' knots.
  void Apply(double t, const Eigen::VectorXd& Y, const Eigen::VectorXd& kbar, double* ybar,
             double* pbar) const {
    AddClosedLoopVjp(sys_, t, Y, kbar.data(), ybar, &tau_w_bar_);
    for (int i = 0; i < sys_.vehicle_count(); ++i) {
      AddKnotAdjoint(i, t, tau_w_bar_[static_cast<std::size_t>(i)], pbar);
    }
  }

 private:
  /// p̄ of the knots of vehicle i's selected channels from τ̄_w at stage time t
  /// (PiecewiseLinearSignal::Eval's weights; AdversarySource's switch at `start`).
  void AddKnotAdjoint(int i, double t, const DisturbanceVec<double>& wbar, double* pbar) const {
    if (!(t >= config_.start)) return;
    const int knots = config_.KnotCount();
    for (const SelectedChannel& c : channels_) {
      if (c.vehicle != i) continue;
      const double g = wbar[c.channel];
      const double tt = t - config_.start;
      if (tt <= 0.0) {
        pbar[c.offset] += g;
        continue;
      }
      const double s = tt / config_.knot_dt;
      const auto k = static_cast<std::size_t>(s);
      if (k + 1 >= static_cast<std::size_t>(knots)) {
        pbar[c.offset + knots - 1] += g;
        continue;
      }
      const double frac = s - static_cast<double>(k);
      pbar[c.offset + static_cast<int>(k)] += (1.0 - frac) * g;
      pbar[c.offset + static_cast<int>(k) + 1] += frac * g;
    }
  }

  const DoubleSystem& sys_;
  const std::vector<SelectedChannel>& channels_;
  const AdversaryConfig& config_;
  mutable std::vector<DisturbanceVec<double>> tau_w_bar_;  ///< per vehicle, reused
};

constexpr double kStoreCapMb = 512.0;  ///< stage states kept at once, at most [MB]

}  // namespace

void AddRhsAdjoint(const DoubleSystem& sys, const std::vector<SelectedChannel>& channels,
                   const AdversaryConfig& config, double t, const Eigen::VectorXd& y,
                   const Eigen::VectorXd& kbar, Eigen::VectorXd* ybar, Eigen::VectorXd* pbar) {
  RhsAdjoint(sys, channels, config).Apply(t, y, kbar, ybar->data(), pbar->data());
}

void ApplyPostStepAdjoint(const DoubleSystem& sys, const Eigen::VectorXd& y_pre,
                          Eigen::VectorXd* lambda) {
  std::vector<ProjectionRecord> rec(static_cast<std::size_t>(sys.vehicle_count()));
  RecordClosedLoopProjection(sys, y_pre, rec.data());
  Eigen::VectorXd y = y_pre;
  sys.PostStep(&y);
  AddClosedLoopProjectionVjp(sys, rec.data(), y, lambda);
}

bool AdversaryProblem::AdjointSupported() const { return parameter_first_ == size(); }

double AdversaryProblem::AdjointGradient(const Eigen::VectorXd& p, Eigen::VectorXd* grad,
                                         long block_steps, AdjointStats* stats) const {
  CheckSize(p.size());
  if (!AdjointSupported()) {
    throw std::invalid_argument(
        "adversary: the hand-derived adjoint does not cover parameter perturbations "
        "(gradient_method: reverse or forward)");
  }
  const DoubleSystem sys(fleet_, FormationController(formation_, fleet_), MakeSource<double>(p, false));
  const int ns = sys.size();
  const int nv = sys.vehicle_count();
  const double dt = integrator_.dt;
  long n0 = 0;
  Eigen::VectorXd y = StartState<double>(sys, p, true, &n0);
  const long total = std::max(1L, horizon_step_ - n0);
  const double step_mb = 4.0 * ns * sizeof(double) / (1024.0 * 1024.0);
  long every = block_steps > 0 ? block_steps
                               : std::max(1L, static_cast<long>(kStoreCapMb / step_mb));
  every = std::min(every, total);
  const long blocks = (total + every - 1) / every;
  const long last_from = n0 + (blocks - 1) * every;

  WindowObjective<double> objective(config_.objective, config_.peak_exponent, window_first_step_,
                                    horizon_step_, dt);
  std::vector<Eigen::VectorXd> block_start;
  // Y₁..Y₄ of each step of the block in hand. Kept from one gradient to the next in this
  // thread: a fresh allocation of this size is served by mmap, and faulting its pages in
  // again took a third of a gradient's time (measured at 820 variables).
  thread_local Eigen::MatrixXd stage_buffer;
  thread_local std::vector<ProjectionRecord> post;
  if (stage_buffer.rows() != ns || stage_buffer.cols() < 4 * every) {
    stage_buffer.resize(ns, 4 * every);
  }
  auto stages = stage_buffer.leftCols(4 * every);
  post.assign(static_cast<std::size_t>(nv * every), ProjectionRecord{});
  // The double run of steps from..to (E(t_n) into the objective on the first pass): the
  // block starts when `starts`, the stages and projections of the steps n ≥ keep_from.
  auto run = [&](long from, long to, long keep_from, bool with_objective, bool starts) {
    StepHooks hooks;
    hooks.before_step = [&](long n, const Eigen::VectorXd& yn) {
      if (starts && (n - from) % every == 0) block_start.push_back(yn);
      if (n >= keep_from) stages.col(4 * (n - keep_from)) = yn;
    };
    hooks.stage = [&](long n, int stage, const Eigen::VectorXd& Y) {
      if (n >= keep_from) stages.col(4 * (n - keep_from) + stage - 1) = Y;
    };
    hooks.before_projection = [&](long n, const Eigen::VectorXd& yn) {
      if (n >= keep_from) RecordClosedLoopProjection(sys, yn, &post[static_cast<std::size_t>((n - keep_from) * nv)]);
    };
    IntegrateObserved(sys, from, to, &y, with_objective ? &objective : nullptr, hooks);
  };
  // First pass: J exactly as Evaluate<double>, the block starts, the last block's stages.
  run(n0, horizon_step_, last_from, true, true);
  const double J = objective.Result();
  const double sum_weight = objective.ResultDerivative(J);

  const RhsAdjoint rhs(sys, channels_, config_);
  std::vector<VehicleSignals<double>> signals(static_cast<std::size_t>(nv));
  // λ += ∂(J's term of step n)/∂y_n.
  auto add_objective = [&](long n, const Eigen::VectorXd& yn, Eigen::VectorXd* lambda) {
    if (!objective.InWindow(n)) return;
    const double t = static_cast<double>(n) * dt;
    const ReferenceSample ref = EvalReference(sys.controller().config().reference, t);
    double fleet_e2 = 0.0;
    for (int i = 0; i < nv; ++i) {
      signals[static_cast<std::size_t>(i)] = sys.controller().CalcSignals(i, ref, yn, sys.layout());
      fleet_e2 += signals[static_cast<std::size_t>(i)].e.squaredNorm();
    }
    for (int i = 0; i < nv; ++i) {
      const Eigen::Vector3d& e = signals[static_cast<std::size_t>(i)].e;
      const double w = objective.TermDerivative(
          n, objective.PerVehicle() ? e.squaredNorm() : fleet_e2, sum_weight);
      if (w != 0.0) {
        sys.controller().AddErrorVjp(i, yn, sys.layout(), signals[static_cast<std::size_t>(i)],
                                     (2.0 * w) * e, lambda->data());
      }
    }
  };

  grad->setZero(size());
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(ns);  // ∂J/∂y_n
  Eigen::VectorXd kbar[4], ybar(ns), stage_state(ns);
  for (auto& kb : kbar) kb.resize(ns);
  add_objective(horizon_step_, y, &lambda);
  Eigen::VectorXd next = y;  // y_{n+1}, after its projection
  for (long b = blocks - 1; b >= 0; --b) {
    const long from = n0 + b * every;
    const long to = std::min(from + every, horizon_step_);
    if (b + 1 < blocks) {  // recompute the block's stages from its stored start
      y = block_start[static_cast<std::size_t>(b)];
      run(from, to, from, false, false);
    }
    for (long n = to - 1; n >= from; --n) {
      const long j = n - from;
      const double t = static_cast<double>(n) * dt;
      AddClosedLoopProjectionVjp(sys, &post[static_cast<std::size_t>(j * nv)], next, &lambda);
      // y_{n+1} = y_n + h/6 (k₁ + 2k₂ + 2k₃ + k₄) with Y₁ = y_n, Y₂ = y_n + h/2 k₁,
      // Y₃ = y_n + h/2 k₂, Y₄ = y_n + h k₃ and k_s = f(t_s, Y_s).
      kbar[3] = (dt / 6.0) * lambda;
      kbar[2] = (dt / 3.0) * lambda;
      kbar[1] = (dt / 3.0) * lambda;
      kbar[0] = (dt / 6.0) * lambda;
      const double stage_t[4] = {t, t + 0.5 * dt, t + 0.5 * dt, t + dt};
      const double feed[4] = {0.0, 0.5 * dt, 0.5 * dt, dt};
      for (int st = 3; st >= 0; --st) {
        ybar.setZero();
        stage_state = stages.col(4 * j + st);
        rhs.Apply(stage_t[st], stage_state, kbar[st], ybar.data(), grad->data());
        lambda += ybar;
        if (st > 0) kbar[st - 1] += feed[st] * ybar;
      }
      next = stages.col(4 * j);
      add_objective(n, next, &lambda);
    }
  }
  // Offsets of the initial centres enter y(0) directly.
  if (!cache_prefix_) {
    for (int j = offset_first_; j < parameter_first_; ++j) {
      const Variable& v = variables_[static_cast<std::size_t>(j)];
      (*grad)[j] += lambda[sys.PlantOffset(v.vehicle) + v.index];
    }
  }
  if (stats) {
    stats->blocks = blocks;
    stats->steps_per_block = every;
    stats->stored_mb = step_mb * static_cast<double>(every) +
                       static_cast<double>(block_start.size() * static_cast<std::size_t>(ns) *
                                           sizeof(double)) / (1024.0 * 1024.0);
  }
  return J;
}

}  // namespace adversary
}  // namespace auvform
