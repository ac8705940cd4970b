#pragma once
/// @file
/// A campaign file (README "auvform campaign", docs/theory.md §8.10): a base scenario, the
/// fields each sample varies and their distributions, the sample count, the campaign seed
/// and the analyses run per sample. Read with the scenario layer's checked NodeReader, so
/// every problem is one line "FILE:LINE:COL: key 'campaign.vary[2].distribution': ...".

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace auvform {
namespace campaign {

/// A distribution of one varied field, drawn from a seeded std::mt19937_64 with portable
/// transforms (uniform: 53 random bits; normal: Box–Muller), so a sample's values are the
/// same on every machine and in every process layout.
struct Distribution {
  enum class Kind { kUniform, kNormal, kChoice };
  Kind kind{Kind::kUniform};
  double a{0.0}, b{0.0};          ///< uniform: [a, b); normal: mean a, standard deviation b
  std::vector<double> choices;    ///< choice: equally likely values
  double Draw(std::mt19937_64& gen) const;
  std::string Text() const;       ///< "uniform [a, b]", "normal(a, b)", "choice {…}"
};

/// What a varied field does to the base scenario.
enum class FieldKind {
  kInitialOffset,     ///< initial.S: added to the initial state component S [its unit]
  kParameterScale,    ///< params.P: the parameter multiplied by the value [-]
  kAmplitudeScale,    ///< disturbance.C.amplitude: every term of the channel's sinusoid scaled [-]
  kPhaseOffset,       ///< disturbance.C.phase: added to every term's phase [rad]
  kGain,              ///< gains.G: the control parameter set to the value (all three axes for kp, kd, lambda)
};

struct Variation {
  std::string field;          ///< as written, e.g. "initial.x", "params.m11", "gains.kp"
  FieldKind kind{FieldKind::kInitialOffset};
  int index{0};               ///< state index, parameter index, channel or the entry of kGains (controller/gains.hpp)
  std::vector<int> vehicles;  ///< the vehicles it applies to (all when the key is absent)
  bool shared{false};         ///< one draw for all its vehicles (else one per vehicle)
  Distribution distribution;
  std::string unit;           ///< the unit of the drawn value ("m", "-", "rad", ...)
};

enum class Analysis { kSimulate, kLyapunov, kVerify, kAdversary };
const char* AnalysisName(Analysis a);

struct CampaignConfig {
  std::string name;
  std::string display_path;   ///< the campaign file as given
  std::string text;           ///< its bytes
  std::string hash;           ///< SHA-256 of its bytes
  std::string scenario_ref;   ///< `scenario:` as written ("builtin" or a path)
  Scenario base;              ///< the base scenario (t_final overridden when `t_final:` is given)
  int samples{1};
  std::uint64_t seed{1};
  std::vector<Analysis> analyses{Analysis::kSimulate};
  double verify_budget{10.0};    ///< [s] per sample
  /// Wall-time safety cap per sample [s] of the budgeted adversary (Ipopt, one start).
  double adversary_budget{30.0};
  /// Its budget: Ipopt iterations per sample (the same J* on a busy or an idle machine).
  int adversary_iterations{10};
  std::vector<Variation> vary;

  bool Has(Analysis a) const;
  /// The column name of draw j of a sample ("initial.x@leader"), in draw order.
  std::vector<std::string> ValueNames() const;
};

/// Reads and validates a campaign file; `scenario:` paths are relative to its folder.
/// Throws ScenarioError (one line with file:line:col) for any problem.
CampaignConfig LoadCampaignFile(const std::string& path);
/// The same from text; `base_dir` resolves a relative `scenario:` path.
CampaignConfig LoadCampaignText(const std::string& text, const std::string& display_path,
                                const std::string& base_dir);

}  // namespace campaign
}  // namespace auvform
