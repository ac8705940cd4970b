#pragma once
/// @file
/// The one list of the controller's real-valued gains (docs/theory.md §4, §8): the keys of
/// a scenario's `control:` block, the design parameters of `auvform tune` with their
/// default ranges, the fields gains.KEY a campaign samples and the gains O4's inputs carry
/// in a certificate are all read from kGains. Adding a gain is one line of kGains (and its
/// use in the law and in the §5 constants); scripts/check-gain-list fails on a second list.

#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "controller/formation_config.hpp"

namespace auvform {

/// The sign a gain must have in a scenario.
enum class GainSign {
  kPositive,     ///< > 0
  kNonNegative,  ///< ≥ 0 (the leakage coefficients κ)
};

/// Where a gain takes part besides the scenario and the certificate (bit flags of
/// GainSpec::use).
namespace gain_use {
/// A variable of tune's Ipopt problem (tuning/tune_problem.hpp, in kGains order).
inline constexpr unsigned kTuneVariable = 1u << 0;
/// Tuned by a scan of a geometric grid over its range instead (L: d_F and Λ_M depend on
/// it, without a derivative); its range needs lo > 0.
inline constexpr unsigned kTuneGrid = 1u << 1;
/// A coordinate of tune's outer search: a per-axis gain as one scale of its vector, a
/// scalar gain as its value (docs/theory.md §8.9).
inline constexpr unsigned kOuterSearch = 1u << 2;
/// A field `gains.KEY` a campaign may sample (every axis of a per-axis gain at once).
inline constexpr unsigned kCampaign = 1u << 3;
}  // namespace gain_use

/// One gain of VehicleControlConfig: its key, unit, sign, field and uses.
struct GainSpec {
  /// Key in the `control:` block, tune's parameter name and tune.json's, a campaign's
  /// `gains.KEY`, the key in O4's certificate inputs.
  const char* key;
  /// Unit in the scenario reader's messages ("-": dimensionless as the reader prints it).
  const char* unit;
  /// The sign the scenario reader requires.
  GainSign sign;
  /// The field of a scalar gain (null for a per-axis gain).
  double VehicleControlConfig::*scalar;
  /// The field of a per-axis gain, K_p, K_d, Λ (null for a scalar gain).
  Eigen::Vector3d VehicleControlConfig::*axes;
  /// The lower end of tune's default search range (units as in the `control:` block).
  double tune_lo;
  /// The upper end of tune's default search range.
  double tune_hi;
  /// gain_use flags.
  unsigned use;

  /// Whether the gain has one value per axis.
  constexpr bool PerAxis() const { return axes != nullptr; }
  /// Number of values: 3 per axis, else 1.
  constexpr int Width() const { return PerAxis() ? 3 : 1; }
  /// Whether `flag` (a gain_use bit) is set.
  constexpr bool Has(unsigned flag) const { return (use & flag) != 0; }
};

/// Shorthands of the table below.
namespace gain_detail {
/// The configuration the fields belong to.
using C = VehicleControlConfig;
/// A variable of tune's solve that campaigns may sample.
inline constexpr unsigned kTuned = gain_use::kTuneVariable | gain_use::kCampaign;
/// The same, and a coordinate of tune's outer search.
inline constexpr unsigned kOuter = kTuned | gain_use::kOuterSearch;
}  // namespace gain_detail

/// The gains, in the order of the scenario reader, of tune's parameters and variables and
/// of O4's inputs. ϵ's range starts at 0.05 m/s: below it the robust term ρ̂ tanh(r/ϵ) is
/// too stiff for the scenarios' RK4 step (a tuned ϵ = 0.001 made the run fail), which no
/// proof sees.
inline constexpr GainSpec kGains[] = {
    // key        unit   sign                    scalar field            per-axis field   tune range      use
    {"L",         "m",   GainSign::kPositive,    &gain_detail::C::L,         nullptr, 0.1,  10.0,  gain_use::kTuneGrid | gain_use::kOuterSearch},
    {"kp",        "N",   GainSign::kPositive,    nullptr, &gain_detail::C::kp,          1.0,  500.0, gain_detail::kOuter},
    {"kd",        "N",   GainSign::kPositive,    nullptr, &gain_detail::C::kd,          1.0,  500.0, gain_detail::kOuter},
    {"lambda",    "1/s", GainSign::kPositive,    nullptr, &gain_detail::C::lambda,      0.01, 10.0,  gain_detail::kOuter},
    {"gamma_w",   "-",   GainSign::kPositive,    &gain_detail::C::gamma_w,   nullptr, 0.1,  100.0, gain_detail::kTuned},
    {"kappa_w",   "-",   GainSign::kNonNegative, &gain_detail::C::kappa_w,   nullptr, 1e-4, 10.0,  gain_detail::kTuned},
    {"w_max",     "N",   GainSign::kPositive,    &gain_detail::C::w_max,     nullptr, 0.0,  500.0, gain_detail::kTuned},
    {"gamma_v",   "-",   GainSign::kPositive,    &gain_detail::C::gamma_v,   nullptr, 0.1,  100.0, gain_detail::kTuned},
    {"kappa_v",   "-",   GainSign::kNonNegative, &gain_detail::C::kappa_v,   nullptr, 1e-4, 10.0,  gain_detail::kTuned},
    {"v_max",     "-",   GainSign::kPositive,    &gain_detail::C::v_max,     nullptr, 0.1,  100.0, gain_detail::kTuned},
    {"gamma_rho", "-",   GainSign::kPositive,    &gain_detail::C::gamma_rho, nullptr, 0.1,  100.0, gain_detail::kTuned},
    {"kappa_rho", "-",   GainSign::kNonNegative, &gain_detail::C::kappa_rho, nullptr, 1e-4, 10.0,  gain_detail::kTuned},
    {"rho_max",   "N",   GainSign::kPositive,    &gain_detail::C::rho_max,   nullptr, 0.0,  500.0, gain_detail::kTuned},
    {"epsilon",   "m/s", GainSign::kPositive,    &gain_detail::C::epsilon,   nullptr, 0.05, 10.0,  gain_detail::kOuter},
};

/// Number of entries of kGains.
inline constexpr int kGainCount = static_cast<int>(sizeof(kGains) / sizeof(kGains[0]));

/// The entry whose key is `key`, or null.
inline const GainSpec* FindGain(const std::string& key) {
  for (const GainSpec& g : kGains) {
    if (key == g.key) return &g;
  }
  return nullptr;
}

/// The value of `gain` in `config` (axis 0..2 of a per-axis gain; ignored for a scalar).
inline double GainValue(const VehicleControlConfig& config, const GainSpec& gain, int axis) {
  return gain.PerAxis() ? (config.*gain.axes)[axis] : config.*gain.scalar;
}

/// The field of `gain` in `config` (axis 0..2 of a per-axis gain; ignored for a scalar).
inline double& GainField(VehicleControlConfig& config, const GainSpec& gain, int axis) {
  return gain.PerAxis() ? (config.*gain.axes)[axis] : config.*gain.scalar;
}

/// Sets every value of `gain` in `config` (all three axes of a per-axis gain).
inline void SetGainEverywhere(VehicleControlConfig& config, const GainSpec& gain, double value) {
  if (gain.PerAxis()) {
    (config.*gain.axes).setConstant(value);
  } else {
    config.*gain.scalar = value;
  }
}

/// Whether every gain of kGains is equal in `a` and `b` (not N_h, the switches, the graph).
inline bool SameGainValues(const VehicleControlConfig& a, const VehicleControlConfig& b) {
  for (const GainSpec& g : kGains) {
    if (g.PerAxis() ? (a.*g.axes) != (b.*g.axes) : a.*g.scalar != b.*g.scalar) return false;
  }
  return true;
}

/// The index of a gain's first value among tune's variables: the values of the
/// kTuneVariable gains in kGains order (−1 when the gain is not one).
constexpr int TuneVariableIndex(const GainSpec& gain) {
  int index = 0;
  for (const GainSpec& g : kGains) {
    if (&g == &gain) return g.Has(gain_use::kTuneVariable) ? index : -1;
    if (g.Has(gain_use::kTuneVariable)) index += g.Width();
  }
  return -1;
}

/// The tune variable index of the scalar gain with field `field` (−1 if none).
constexpr int TuneVariableIndex(double VehicleControlConfig::*field) {
  for (const GainSpec& g : kGains) {
    if (g.scalar == field) return TuneVariableIndex(g);
  }
  return -1;
}

/// The tune variable index of the per-axis gain with field `field` (its x axis; −1 if none).
constexpr int TuneVariableIndex(Eigen::Vector3d VehicleControlConfig::*field) {
  for (const GainSpec& g : kGains) {
    if (g.axes == field) return TuneVariableIndex(g);
  }
  return -1;
}

/// Number of tune variables that are gains.
constexpr int TuneVariableCount() {
  int n = 0;
  for (const GainSpec& g : kGains) {
    if (g.Has(gain_use::kTuneVariable)) n += g.Width();
  }
  return n;
}

}  // namespace auvform
