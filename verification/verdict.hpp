#pragma once
/// @file
/// The verdict of a proof obligation (SPEC.md §6) and its text form in certificates.

#include <stdexcept>
#include <string>

namespace auvform {
namespace verification {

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

}  // namespace verification
}  // namespace auvform
