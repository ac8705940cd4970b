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

/// How a verdict was reached; it decides the qualifier the verdict is printed with.
enum class Evidence {
  kRigorous,       ///< outward-rounded interval arithmetic or exact algebra (verify's O1–O4, O7)
  kSampled,        ///< floating point along a run or over a search (lyapunov's O5 checks, O6)
  kFloatingPoint,  ///< a condition evaluated once in floating point (lyapunov's semi-global condition)
};

/// The one display form of a verdict, used by every command and the report: the bare word
/// for rigorous evidence and for INCONCLUSIVE (which claims nothing), else the word and its
/// qualifier ("REFUTED (sampled)", "NOT REFUTED (floating point)"). A check that is not
/// rigorous is never PROVED: that pair throws std::logic_error.
inline std::string VerdictDisplay(Verdict v, Evidence e) {
  if (e == Evidence::kRigorous || v == Verdict::kInconclusive) return VerdictName(v);
  if (v == Verdict::kProved) throw std::logic_error("a sampled or floating-point check cannot be PROVED");
  return std::string(VerdictName(v)) + (e == Evidence::kSampled ? " (sampled)" : " (floating point)");
}

/// What each verdict word promises, in one line: the "what it promises" column of the table
/// in README "Verdict words" and docs/theory.md §6.9 (tests/common/verdict_test.cpp holds
/// the three to the same text).
inline const char* VerdictMeaning(Verdict v) {
  switch (v) {
    case Verdict::kProved:
      return "proved in intervals: holds on the whole stated domain, in outward-rounded interval arithmetic or "
             "exact algebra";
    case Verdict::kRefuted:
      return "refuted by a confirmed witness: a point or box false in both arithmetics, a certified bound beyond "
             "its limit, a replayed divergence; for a sampled check its first violating step or worst case found";
    case Verdict::kInconclusive:
      return "undecided, and the reason is printed with it: the theorem does not apply, a hypothesis is REFUTED "
             "or undecided, or a budget ran out";
    case Verdict::kNotRefuted:
      return "sampled and not contradicted: checked in floating point along a run or over a search; never a proof";
  }
  return "";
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
