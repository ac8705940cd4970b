#pragma once
/// @file
/// Settings of the worst-case disturbance search of theory §7 (the `adversary:` section of
/// a scenario). The defaults, which a scenario without the section gets (and is told so,
/// AdversaryDefaultsNote), are a small search — scenarios/paper_default.yaml sets its own:
/// the formation is left to converge under the scenario's own disturbance until `start`,
/// then the adversary's piecewise-linear surge disturbance acts on every vehicle until the
/// horizon T_h, and J averages Σ_i ‖e_i‖² over the last `window` seconds.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "model/fleet.hpp"
#include "model/simulator.hpp"

namespace auvform {
namespace adversary {

/// J of theory §7 [m²]: windowed mean of Σ_i‖e_i‖², its value at T_h, a smooth peak of it,
/// or the smooth late-error maximum max_i max_n ‖e_i(t_n)‖² over the window (kLate: the
/// square of the late error a campaign and the report show).
enum class ObjectiveKind { kMean, kTerminal, kPeak, kLate };

/// How ∇J is computed: the hand-derived discrete adjoint (adversary/adjoint.cpp; a few
/// simulations whatever the number of variables; every variable but parameter
/// perturbations), reverse mode by ADOL-C tapes swept backwards (adversary/reverse.cpp;
/// about 190 simulations measured at 52 and at 820 variables; covers parameters too),
/// forward-mode AutoDiff in chunks of 8 directions (the reference both are checked against;
/// about 1.6 simulations per variable), or auto: the adjoint where it applies, otherwise
/// the cheaper of reverse and forward (reverse above kReverseFromVariables).
enum class GradientMethod { kAuto, kReverse, kForward, kAdjoint };
/// RK4 steps per reverse-mode tape by default: a tape holds about 30 k ADOL-C operations
/// per step and vehicle (measured), so 20 steps of 4 vehicles take about 60 MB of buffers.
inline constexpr long kDefaultCheckpointSteps = 20;
/// "auto", "reverse", "forward", "adjoint".
const char* GradientMethodName(GradientMethod method);
/// Where reverse mode becomes the cheaper (measured, docs/theory.md §7.3).
inline constexpr int kReverseFromVariables = 120;
/// The method a gradient of n variables uses (auto resolved); `adjoint_applies`: p has no
/// parameter perturbations (AdversaryProblem::AdjointSupported).
GradientMethod ResolveGradientMethod(GradientMethod method, int n, bool adjoint_applies);

/// "mean", "terminal", "peak", "late".
const char* ObjectiveName(ObjectiveKind kind);
/// Inverse of ObjectiveName; std::nullopt for any other text.
std::optional<ObjectiveKind> ParseObjective(const std::string& text);

struct AdversaryConfig {
  double start{68.0};     ///< the adversary acts on [start, horizon] [s]
  double horizon{80.0};   ///< T_h [s], ≤ integrator.t_final
  double knot_dt{4.0};    ///< Δt_k: control points at start + jΔt_k, j = 0..K [s]
  double window{6.0};    ///< T_w: J uses [T_h − T_w, T_h] ⊂ [start, T_h] [s]
  std::vector<int> vehicles;      ///< selected vehicles; empty: all
  std::vector<int> channels{0};   ///< selected channels, 0..4 = u, v, w, q, r
  ObjectiveKind objective{ObjectiveKind::kMean};
  int peak_exponent{8};           ///< p of the smooth peak (integer)
  int starts{2};                  ///< Ipopt multi-start count
  double budget{22.0};            ///< wall time of all Ipopt starts [s]
  int max_iter{60};               ///< Ipopt iterations per start
  std::uint64_t seed{1};          ///< multi-start and baseline seed
  /// Optional extra decision variables (theory §7), 0 = off: offsets of each selected
  /// vehicle's initial centre, |δη₁,k| ≤ initial_offset [m]; relative perturbations of its
  /// masses and linear dampings, |δ| ≤ parameter_perturbation [-].
  double initial_offset{0.0};
  double parameter_perturbation{0.0};
  bool gradient_check{true};      ///< check ∇J against central differences once
  GradientMethod gradient_method{GradientMethod::kAuto};
  /// RK4 steps per reverse-mode tape (memory ∝ this; 0 = one tape for the whole run).
  long checkpoint_steps{kDefaultCheckpointSteps};
  /// Optional rate limit of each channel u, v, w, q, r [N/s, N/s, N/s, N·m/s, N·m/s]: the
  /// searched signal changes by at most rate_limit·Δt_k between two knots, so |dτ_w/dt| ≤
  /// rate_limit at every time (waves are not arbitrarily fast). Empty: no limit.
  std::vector<double> rate_limit;

  /// The selected vehicles (all when `vehicles` is empty).
  std::vector<int> SelectedVehicles(int vehicle_count) const;
  /// K + 1 control points per selected channel.
  int KnotCount() const;
  /// The largest change between two knots of channel k [N or N·m]; +∞ without a limit.
  double KnotStepLimit(int channel) const;
};

/// A problem with a configuration: the key it concerns ("adversary.horizon") and why.
struct ConfigProblem {
  std::string key;
  std::string message;
};

/// Checks a configuration against the scenario it runs on (RK4 grid, t_final, finite
/// bounds d̄ on the selected channels, ranges). std::nullopt when it is usable.
std::optional<ConfigProblem> CheckConfig(const AdversaryConfig& config, const Fleet& fleet,
                                         const IntegratorSettings& integrator);

/// Channel names u, v, w, q, r and units N, N, N, N*m, N*m (model/auv_state.hpp).
int ChannelIndex(const std::string& name);  ///< −1 if unknown

}  // namespace adversary
}  // namespace auvform
