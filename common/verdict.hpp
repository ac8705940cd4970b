#pragma once
/// @file
/// The verdict of a proof obligation or a trajectory check (theory §6) and its text form
/// in certificates and reports. In common/ because the Lyapunov monitor, the rigorous
/// verification and the adversary all produce verdicts.

#include <stdexcept>
#include <string>

namespace auvform {

/// PROVED: holds (rigorously, unless the record says sampled); REFUTED: a witness shows it
/// false; INCONCLUSIVE: neither; NOT REFUTED: a search looked for a counterexample and
/// found none — a finding, never a proof (docs/theory.md §6.9).
enum class Verdict { kProved, kRefuted, kInconclusive, kNotRefuted };

inline const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kProved: return "PROVED";
    case Verdict::kRefuted: return "REFUTED";
    case Verdict::kInconclusive: return "INCONCLUSIVE";
    case Verdict::kNotRefuted: return "NOT REFUTED";
  }
  return "INCONCLUSIVE";
}

/// Inverse of VerdictName; throws std::invalid_argument for any other text.
inline Verdict ParseVerdict(const std::string& text) {
  if (text == "PROVED") return Verdict::kProved;
  if (text == "REFUTED") return Verdict::kRefuted;
  if (text == "INCONCLUSIVE") return Verdict::kInconclusive;
  if (text == "NOT REFUTED") return Verdict::kNotRefuted;
  throw std::invalid_argument("unknown verdict '" + text + "'");
}

}  // namespace auvform
