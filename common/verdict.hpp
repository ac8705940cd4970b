#pragma once
/// @file
/// The verdict of a proof obligation or a trajectory check (theory §6) and its text form
/// in certificates and reports. In common/ because the Lyapunov monitor, the rigorous
/// verification and the adversary all produce verdicts.

#include <stdexcept>
#include <string>

namespace auvform {

enum class Verdict { kProved, kRefuted, kInconclusive };

inline const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kProved: return "PROVED";
    case Verdict::kRefuted: return "REFUTED";
    case Verdict::kInconclusive: return "INCONCLUSIVE";
  }
  return "INCONCLUSIVE";
}

/// Inverse of VerdictName; throws std::invalid_argument for any other text.
inline Verdict ParseVerdict(const std::string& text) {
  if (text == "PROVED") return Verdict::kProved;
  if (text == "REFUTED") return Verdict::kRefuted;
  if (text == "INCONCLUSIVE") return Verdict::kInconclusive;
  throw std::invalid_argument("unknown verdict '" + text + "'");
}

}  // namespace auvform
