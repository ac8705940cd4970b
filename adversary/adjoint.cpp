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

/// λ += ∂(J's term of step n)/∂y_n: each vehicle's error's weight in J onto the vehicle
/// and its leader (FormationController::AddErrorVjp).
class ObjectiveAdjoint {
 public:
  ObjectiveAdjoint(const DoubleSystem& sys, const WindowObjective<double>& objective,
                   double sum_weight, double dt)
      : sys_(sys), objective_(objective), sum_weight_(sum_weight), dt_(dt),
        signals_(static_cast<std::size_t>(sys.vehicle_count())) {}

  void Add(long n, const Eigen::VectorXd& yn, Eigen::VectorXd* lambda) {
    if (!objective_.InWindow(n)) return;
    const int nv = sys_.vehicle_count();
    const double t = static_cast<double>(n) * dt_;
    const ReferenceSample ref = EvalReference(sys_.controller().config().reference, t);
    double fleet_e2 = 0.0;
    for (int i = 0; i < nv; ++i) {
      signals_[static_cast<std::size_t>(i)] = sys_.controller().CalcSignals(i, ref, yn, sys_.layout());
      fleet_e2 += signals_[static_cast<std::size_t>(i)].e.squaredNorm();
    }
    for (int i = 0; i < nv; ++i) {
      const Eigen::Vector3d& e = signals_[static_cast<std::size_t>(i)].e;
      const double w = objective_.TermDerivative(
          n, objective_.PerVehicle() ? e.squaredNorm() : fleet_e2, sum_weight_);
      if (w != 0.0) {
        sys_.controller().AddErrorVjp(i, yn, sys_.layout(), signals_[static_cast<std::size_t>(i)],
                                      (2.0 * w) * e, lambda->data());
      }
    }
  }

 private:
  const DoubleSystem& sys_;
  const WindowObjective<double>& objective_;
  double sum_weight_;
  double dt_;
  std::vector<VehicleSignals<double>> signals_;
};

/// The adjoint of one RK4 step from t, y_{n+1} = P(y_n + h/6 (k₁ + 2k₂ + 2k₃ + k₄)) with
/// Y₁ = y_n, Y₂ = y_n + h/2 k₁, Y₃ = y_n + h/2 k₂, Y₄ = y_n + h k₃ and k_s = f(t_s, Y_s):
/// λ = ∂J/∂y_{n+1} becomes ∂J/∂y_n (without step n's own objective term) and p̄ += the
/// knots' share. `stages` holds Y₁..Y₄, `post` the projection's records, `next` y_{n+1}.
class StepAdjoint {
 public:
  StepAdjoint(const DoubleSystem& sys, const RhsAdjoint& rhs, double dt)
      : sys_(sys), rhs_(rhs), dt_(dt), ybar_(sys.size()), stage_state_(sys.size()) {
    for (auto& kb : kbar_) kb.resize(sys.size());
  }

  void Apply(double t, const Eigen::Ref<const Eigen::MatrixXd>& stages,
             const ProjectionRecord* post, const Eigen::VectorXd& next, Eigen::VectorXd* lambda,
             double* pbar) {
    AddClosedLoopProjectionVjp(sys_, post, next, lambda);
    kbar_[3] = (dt_ / 6.0) * *lambda;
    kbar_[2] = (dt_ / 3.0) * *lambda;
    kbar_[1] = (dt_ / 3.0) * *lambda;
    kbar_[0] = (dt_ / 6.0) * *lambda;
    const double stage_t[4] = {t, t + 0.5 * dt_, t + 0.5 * dt_, t + dt_};
    const double feed[4] = {0.0, 0.5 * dt_, 0.5 * dt_, dt_};
    for (int st = 3; st >= 0; --st) {
      ybar_.setZero();
      stage_state_ = stages.col(st);
      rhs_.Apply(stage_t[st], stage_state_, kbar_[st], ybar_.data(), pbar);
      *lambda += ybar_;
      if (st > 0) kbar_[st - 1] += feed[st] * ybar_;
    }
  }

 private:
  const DoubleSystem& sys_;
  const RhsAdjoint& rhs_;
  double dt_;
  Eigen::VectorXd kbar_[4], ybar_, stage_state_;
};

constexpr double kStoreCapMb = 512.0;  ///< stage states kept at once, at most [MB]

/// Whole columns of the stage buffer.
using StageBlock = Eigen::Block<Eigen::MatrixXd, Eigen::Dynamic, Eigen::Dynamic, true>;

/// Y₁..Y₄ of each step of a block, ns × 4·every. Kept from one gradient to the next in
/// this thread: a fresh allocation of this size is served by mmap, and faulting its pages
/// in again took a third of a gradient's time (measured at 820 variables).
StageBlock StageBuffer(int ns, long every) {
  thread_local Eigen::MatrixXd buffer;
  if (buffer.rows() != ns || buffer.cols() < 4 * every) buffer.resize(ns, 4 * every);
  return buffer.leftCols(4 * every);
}

/// The projection's records of each step of a block, nv · every (kept as StageBuffer is).
std::vector<ProjectionRecord>& ProjectionBuffer(int nv, long every) {
  thread_local std::vector<ProjectionRecord> post;
  post.assign(static_cast<std::size_t>(nv * every), ProjectionRecord{});
  return post;
}

/// What the double run keeps for the sweep: the block-start states, and the stage states
/// and the projection's records of each step of the block in hand.
class StageStore {
 public:
  StageStore(const DoubleSystem& sys, long every)
      : stages(StageBuffer(sys.size(), every)),
        sys_(sys),
        every_(every),
        post_(ProjectionBuffer(sys.vehicle_count(), every)) {}

  /// The hooks that fill the store on a run from step `from`: the block starts when
  /// `starts`, the stages and projections of the steps n ≥ keep_from.
  StepHooks Hooks(long from, long keep_from, bool starts) {
    StepHooks hooks;
    hooks.before_step = [this, from, keep_from, starts](long n, const Eigen::VectorXd& yn) {
      if (starts && (n - from) % every_ == 0) block_start.push_back(yn);
      if (n >= keep_from) stages.col(4 * (n - keep_from)) = yn;
    };
    hooks.stage = [this, keep_from](long n, int stage, const Eigen::VectorXd& Y) {
      if (n >= keep_from) stages.col(4 * (n - keep_from) + stage - 1) = Y;
    };
    hooks.before_projection = [this, keep_from](long n, const Eigen::VectorXd& yn) {
      if (n >= keep_from) RecordClosedLoopProjection(sys_, yn, Post(n - keep_from));
    };
    return hooks;
  }

  /// The projection's records of step j of the block (one per vehicle).
  ProjectionRecord* Post(long j) {
    return &post_[static_cast<std::size_t>(j * sys_.vehicle_count())];
  }

  StageBlock stages;                         ///< Y₁..Y₄ of each step of the block in hand
  std::vector<Eigen::VectorXd> block_start;  ///< y at the start of each block

 private:
  const DoubleSystem& sys_;
  long every_;
  std::vector<ProjectionRecord>& post_;
};

/// How the p-dependent stretch is cut into blocks whose stage states are kept at once.
struct BlockPlan {
  double step_mb{0.0};  ///< the four stage states of one step [MB]
  long every{1};        ///< steps per block
  long blocks{1};       ///< number of blocks
};

/// `total` steps of a state of ns entries: blocks of block_steps steps when positive, else
/// as many as fit kStoreCapMb.
BlockPlan PlanBlocks(int ns, long total, long block_steps) {
  BlockPlan plan;
  plan.step_mb = 4.0 * ns * sizeof(double) / (1024.0 * 1024.0);
  plan.every = block_steps > 0 ? block_steps
                               : std::max(1L, static_cast<long>(kStoreCapMb / plan.step_mb));
  plan.every = std::min(plan.every, total);
  plan.blocks = (total + plan.every - 1) / plan.every;
  return plan;
}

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

constexpr const char* kNoParameterAdjoint =
    "adversary: the hand-derived adjoint does not cover parameter perturbations "
    "(gradient_method: reverse or forward)";

bool AdversaryProblem::AdjointSupported() const { return parameter_first_ == size(); }

double AdversaryProblem::AdjointGradient(const Eigen::VectorXd& p, Eigen::VectorXd* grad,
                                         long block_steps, AdjointStats* stats) const {
  CheckSize(p.size());
  if (!AdjointSupported()) throw std::invalid_argument(kNoParameterAdjoint);
  const DoubleSystem sys(fleet_, FormationController(formation_, fleet_), MakeSource<double>(p, false));
  const int ns = sys.size();
  const double dt = integrator_.dt;
  long n0 = 0;
  Eigen::VectorXd y = StartState<double>(sys, p, true, &n0);
  const BlockPlan plan = PlanBlocks(ns, std::max(1L, horizon_step_ - n0), block_steps);
  const long every = plan.every, blocks = plan.blocks;
  const long last_from = n0 + (blocks - 1) * every;

  WindowObjective<double> objective(config_.objective, config_.peak_exponent, window_first_step_,
                                    horizon_step_, dt);
  StageStore store(sys, every);
  // The double run of steps from..to (E(t_n) into the objective on the first pass).
  auto run = [&](long from, long to, long keep_from, bool with_objective, bool starts) {
    IntegrateObserved(sys, from, to, &y, with_objective ? &objective : nullptr,
                      store.Hooks(from, keep_from, starts));
  };
  // First pass: J exactly as Evaluate<double>, the block starts, the last block's stages.
  run(n0, horizon_step_, last_from, true, true);
  const double J = objective.Result();
  const double sum_weight = objective.ResultDerivative(J);

  const RhsAdjoint rhs(sys, channels_, config_);
  ObjectiveAdjoint objective_adjoint(sys, objective, sum_weight, dt);
  StepAdjoint step_adjoint(sys, rhs, dt);
  grad->setZero(size());
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(ns);  // ∂J/∂y_n
  objective_adjoint.Add(horizon_step_, y, &lambda);
  Eigen::VectorXd next = y;  // y_{n+1}, after its projection
  for (long b = blocks - 1; b >= 0; --b) {
    const long from = n0 + b * every;
    const long to = std::min(from + every, horizon_step_);
    if (b + 1 < blocks) {  // recompute the block's stages from its stored start
      y = store.block_start[static_cast<std::size_t>(b)];
      run(from, to, from, false, false);
    }
    for (long n = to - 1; n >= from; --n) {
      const long j = n - from;
      step_adjoint.Apply(static_cast<double>(n) * dt, store.stages.middleCols(4 * j, 4),
                         store.Post(j), next, &lambda, grad->data());
      next = store.stages.col(4 * j);
      objective_adjoint.Add(n, next, &lambda);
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
    stats->stored_mb = plan.step_mb * static_cast<double>(every) +
                       static_cast<double>(store.block_start.size() * static_cast<std::size_t>(ns) *
                                           sizeof(double)) / (1024.0 * 1024.0);
  }
  return J;
}

}  // namespace adversary
}  // namespace auvform
