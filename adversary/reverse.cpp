// The reverse-mode gradient of J(p) (theory §7.3): ADOL-C tapes of the discrete
// RK4 run, one checkpoint block at a time, swept backwards with fos_reverse.
//
// The closed loop's templates run here in ADOL-C's adouble. Every elementary
// function is taped as its linearisation at the current point
// (adversary/adouble.hpp): the values are those of the double run bit for bit, so the
// tape records the branches the double run took, and the sweep gives the
// derivative of that branch — as forward AutoDiff does.
#include <adolc/interfaces.h>
#include <adolc/taping.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "adversary/adouble.hpp"
#include "adversary/problem-inl.hpp"
#include "adversary/problem.hpp"
#include "adversary/simulation.hpp"
#include "controller/formation_controller-inl.hpp"
#include "model/rk4.hpp"

namespace auvform {
namespace adversary {

namespace {
/// f(x₀) + f'(x₀)(x − x₀) with x₀ = x's value: value f(x₀) exactly, derivative
/// f'(x₀).
::adouble Linearised(const ::adouble& x, double f, double derivative) {
  const double x0 = x.getValue();
  ::adouble out = (x - x0) * derivative + f;
  return out;
}
}  // namespace

double AdoubleMath::Value(const ::adouble& x) { return x.getValue(); }

#define AUVFORM_MATH_DEFINE_ADOUBLE(NAME, DERIV)      \
  ::adouble AdoubleMath::NAME(const ::adouble& ax) {  \
    const double x = ax.getValue();                   \
    const double f = math::NAME(x);                   \
    (void)f;                                          \
    return Linearised(ax, f, (DERIV));                \
  }
AUVFORM_MATH_DIFFERENTIABLE(AUVFORM_MATH_DEFINE_ADOUBLE)
AUVFORM_MATH_DEFINE_ADOUBLE(abs, x < 0 ? -1.0 : 1.0)
AUVFORM_MATH_DEFINE_ADOUBLE(Sigmoid, f*(1.0 - f))
AUVFORM_MATH_DEFINE_ADOUBLE(LogCosh, std::tanh(x))
#undef AUVFORM_MATH_DEFINE_ADOUBLE

Tribool AdoubleMath::Greater(const ::adouble& a, const ::adouble& b) {
  return ToTribool(a.getValue() > b.getValue());
}

namespace {

/// ADOL-C keeps its tapes in process-wide state: one gradient at a time per
/// process.
std::mutex& TapeLock() {
  static std::mutex lock;
  return lock;
}

constexpr short kTapeTag = 7;

/// ADOL-C's counts per RK4 step of one vehicle: operations, locations, values and Taylor
/// entries.
struct PerStepCounts {
  double operations{0.0}, locations{0.0}, values{0.0}, taylors{0.0};
};

/// ADOL-C writes what does not fit a tape's buffers to tape files in the working directory.
/// So that it never does, a gradient first tapes one step alone (the probe) in buffers
/// kProbeHeadroom times this first guess, and sizes its blocks' buffers from the probe's
/// counts. The default scenario needs about 26k operations, 62k locations, 0.5k values and
/// 27k Taylor entries per vehicle-step: the probe fits up to a law some 25 times larger.
constexpr PerStepCounts kFirstGuess{40000.0, 120000.0, 40000.0, 40000.0};
constexpr double kProbeHeadroom = 16.0;

/// Entries for `vehicle_steps` vehicle-steps of `per_step` each, with a margin for the steps
/// that take other branches than those measured.
unsigned BufferSize(double per_step, long vehicle_steps) {
  const double want = per_step * static_cast<double>(vehicle_steps) * 1.25 + 65536.0;
  return static_cast<unsigned>(std::min(want, 4.0e9));
}

/// Buffers for `vehicle_steps` vehicle-steps of `c`.
std::array<unsigned, 4> Buffers(const PerStepCounts& c, long vehicle_steps) {
  return {BufferSize(c.operations, vehicle_steps), BufferSize(c.locations, vehicle_steps),
          BufferSize(c.values, vehicle_steps), BufferSize(c.taylors, vehicle_steps)};
}

/// Folds a tape of `vehicle_steps` vehicle-steps into *c (the largest per vehicle-step);
/// true when the tape fitted its buffers, in memory.
bool Fitted(const std::size_t counts[], const std::array<unsigned, 4>& buffers,
            long vehicle_steps, PerStepCounts* c) {
  const double n = static_cast<double>(std::max(1L, vehicle_steps));
  c->operations = std::max(c->operations, static_cast<double>(counts[NUM_OPERATIONS]) / n);
  c->locations = std::max(c->locations, static_cast<double>(counts[NUM_LOCATIONS]) / n);
  c->values = std::max(c->values, static_cast<double>(counts[NUM_VALUES]) / n);
  c->taylors = std::max(c->taylors, static_cast<double>(counts[TAY_STACK_SIZE]) / n);
  return counts[NUM_OPERATIONS] <= buffers[0] && counts[NUM_LOCATIONS] <= buffers[1] &&
         counts[NUM_VALUES] <= buffers[2] && counts[TAY_STACK_SIZE] <= buffers[3] &&
         counts[OP_FILE_ACCESS] == 0 && counts[LOC_FILE_ACCESS] == 0 &&
         counts[VAL_FILE_ACCESS] == 0;
}


/// The error of a tape that outgrew its buffers (ADOL-C wrote it to files): the tape is
/// removed, and the gradient fails (the probe's headroom is there so that none does).
std::runtime_error TapeOutgrew(long first, long last) {
  removeTape(kTapeTag, ADOLC_REMOVE_COMPLETELY);
  return std::runtime_error("adversary: the reverse-mode tape of steps " + std::to_string(first) +
                            ".." + std::to_string(last) +
                            " outgrew its memory buffers (a control law far larger than"
                            " the reverse mode's first guess)");
}

/// The memory of a tape's buffers [MB]: operations 1 byte, locations 4, values and Taylor
/// entries 8 each.
double TapeMemoryMb(const std::array<unsigned, 4>& buffers) {
  return (static_cast<double>(buffers[0]) + 4.0 * buffers[1] + 8.0 * buffers[2] +
          8.0 * buffers[3]) /
         (1024.0 * 1024.0);
}

}  // namespace

void AdversaryProblem::TapeBlock(const Eigen::VectorXd& p, const Eigen::VectorXd* start,
                                 long first, long last, double scale,
                                 const std::array<unsigned, 4>& buffers,
                                 std::size_t* counts) const {
  const int np = size();
  const FormationController controller(formation_, fleet_);
  trace_on(kTapeTag, 1, buffers[0], buffers[1], buffers[2], buffers[3]);
  {
    VecX<adouble> pa(np);
    for (int j = 0; j < np; ++j) pa[j] <<= p[j];
    const AdversarialSystem<adouble> sys(fleet_, controller, MakeSource<adouble>(pa, false));
    const int ns = sys.size();
    VecX<adouble> y(ns);
    if (start == nullptr) {
      long first_step = 0;
      y = StartState<adouble>(sys, pa, false, &first_step);
    } else {
      for (int k = 0; k < ns; ++k) y[k] <<= (*start)[k];
    }
    WindowObjective<adouble> objective(config_.objective, config_.peak_exponent,
                                       window_first_step_, horizon_step_, integrator_.dt);
    objective.FixScale(scale);
    VecX<adouble> k[4], tmp(ns);
    for (auto& ki : k) ki.resize(ns);
    for (long n = first;; ++n) {
      const double t = static_cast<double>(n) * integrator_.dt;
      // E(t_last) belongs to the next block, except at the end of the run.
      if (objective.InWindow(n) && (n < last || last == horizon_step_)) {
        if (objective.PerVehicle()) {
          for (const adouble& e2 : CalcSquaredVehicleErrors(sys, t, y)) objective.AddVehicle(n, e2);
        } else {
          objective.Add(n, CalcSquaredFormationError(sys, t, y));
        }
      }
      if (n == last) break;
      Rk4Step(sys, t, integrator_.dt, &y, k, &tmp);
      PostStepAll(sys.controller(), sys.layout(), &y);
    }
    double sink = 0.0;
    for (int j = 0; j < ns; ++j) y[j] >>= sink;
    adouble block_sum = objective.Sum();
    block_sum >>= sink;
  }
  trace_off();
  tapestats(kTapeTag, counts);
}

double AdversaryProblem::ReverseGradient(const Eigen::VectorXd& p, Eigen::VectorXd* grad,
                                         long checkpoint_steps, ReverseStats* stats) const {
  std::lock_guard<std::mutex> guard(TapeLock());
  const long total_steps = horizon_step_ - (cache_prefix_ ? cached_step_ : 0);
  const long every = checkpoint_steps > 0 ? checkpoint_steps : std::max(1L, total_steps);
  std::vector<Eigen::VectorXd> states;
  long n0 = 0;
  double sum_weight = 0.0;  // dJ/dΣ of the finished run (Σ the objective's sum)
  double scale = 1.0;       // the objective's scale
  const double J = RunCheckpointed(p, every, &states, &n0, &sum_weight, &scale);

  const int np = size();
  const int ns = AdversarialSystem<double>(fleet_, FormationController(formation_, fleet_),
                                           MakeSource<double>(p, false))
                     .size();
  grad->setZero(np);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(ns);  // ∂J/∂y at the end of the block
  std::vector<double> weights(static_cast<std::size_t>(ns) + 1);
  std::vector<double> adjoint(static_cast<std::size_t>(np + ns));
  ReverseStats s;
  s.steps_per_block = every;
  const long blocks = static_cast<long>(states.size());
  const long vehicles = static_cast<long>(fleet_.size());
  std::size_t counts[STAT_SIZE];
  PerStepCounts per_step;  // the largest per RK4 step of one vehicle in this gradient
  // Tapes block b's steps first..last (from y(0) for the first block of a run that starts
  // at step 0, which depends on the offsets in p) and folds its counts into per_step.
  auto tape = [&](long b, long first, long last, const std::array<unsigned, 4>& buffers) {
    const bool from_zero = b == 0 && !cache_prefix_;
    TapeBlock(p, from_zero ? nullptr : &states[static_cast<std::size_t>(b)], first, last, scale,
              buffers, counts);
    if (!Fitted(counts, buffers, std::max(1L, last - first) * vehicles, &per_step)) {
      throw TapeOutgrew(first, last);
    }
    return from_zero;
  };
  {
    // The probe: the last block's first step alone, in buffers for kProbeHeadroom times
    // the first guess. (Outside the objective's window it misses the objective's few
    // entries a step, which BufferSize's margin holds.)
    const long first = n0 + (blocks - 1) * every, last = std::min(first + 1, horizon_step_);
    const PerStepCounts guess{kFirstGuess.operations * kProbeHeadroom,
                              kFirstGuess.locations * kProbeHeadroom,
                              kFirstGuess.values * kProbeHeadroom,
                              kFirstGuess.taylors * kProbeHeadroom};
    tape(blocks - 1, first, last, Buffers(guess, (last - first + 1) * vehicles));
  }
  for (long b = blocks - 1; b >= 0; --b) {
    const long first = n0 + b * every;
    const long last = std::min(first + every, horizon_step_);
    const std::array<unsigned, 4> buffers = Buffers(per_step, (last - first + 1) * vehicles);
    const bool from_zero = tape(b, first, last, buffers);
    s.max_tape_operations =
        std::max(s.max_tape_operations, static_cast<long>(counts[NUM_OPERATIONS]));
    s.tape_memory_mb = std::max(s.tape_memory_mb, TapeMemoryMb(buffers));
    for (int j = 0; j < ns; ++j) weights[static_cast<std::size_t>(j)] = lambda[j];
    weights[static_cast<std::size_t>(ns)] = sum_weight;
    const int inputs = from_zero ? np : np + ns;
    fos_reverse(kTapeTag, ns + 1, inputs, weights.data(), adjoint.data());
    for (int j = 0; j < np; ++j) (*grad)[j] += adjoint[static_cast<std::size_t>(j)];
    if (!from_zero) {
      for (int j = 0; j < ns; ++j) lambda[j] = adjoint[static_cast<std::size_t>(np + j)];
    }
    s.blocks++;
  }
  removeTape(kTapeTag, ADOLC_REMOVE_COMPLETELY);
  s.tape_memory_mb += static_cast<double>(states.size()) * ns * sizeof(double) / (1024.0 * 1024.0);
  if (stats) *stats = s;
  return J;
}

}  // namespace adversary
}  // namespace auvform
