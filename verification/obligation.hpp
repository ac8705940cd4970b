#pragma once
/// @file
/// A proof obligation of theory §6 as a value: statement, section, method, verdict,
/// margin, counts, time, the hypothesis it rests on, the inputs a checker needs to rebuild
/// its predicates, the certified numbers it claims, its proof parts (split trees) and its
/// witness; and its JSON form in certificate.json.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "verification/branch_and_bound.hpp"
#include "common/verdict.hpp"

namespace auvform {
namespace verification {

/// Whether a hypothesis a verdict rests on holds (docs/theory.md §6.9).
enum class HypothesisStatus {
  kProved,   ///< shown by another obligation of the certificate (named in the evidence)
  kRefuted,  ///< shown false by the tool's own numbers (given in the evidence)
  /// decided neither way: the obligation that would decide it is not PROVED or REFUTED (the
  /// evidence gives its numbers); a PROVED derivation resting on it is INCONCLUSIVE
  kInconclusive,
  /// not a question the tool can decide (kept for the plant model and the disturbance
  /// class); the verdict reads "PROVED given …". No hypothesis of O4 is ASSUMED.
  kAssumed,
};

/// "PROVED", "REFUTED", "INCONCLUSIVE" or "ASSUMED".
const char* HypothesisStatusName(HypothesisStatus s);
/// Inverse of HypothesisStatusName; throws std::invalid_argument for any other text.
HypothesisStatus ParseHypothesisStatus(const std::string& text);

/// One hypothesis a verdict rests on.
struct Hypothesis {
  std::string name;       ///< "H_sat", "A_rho", "A_NN", "A0" or the id of a lemma's obligation
  std::string statement;  ///< what it says
  HypothesisStatus status{HypothesisStatus::kInconclusive};  ///< PROVED, REFUTED, INCONCLUSIVE, ASSUMED
  /// PROVED: by which obligation; REFUTED: the numbers; INCONCLUSIVE: what is missing, in numbers
  std::string evidence;
};

/// The verdict an obligation may state given its hypotheses: a PROVED derivation with a
/// REFUTED or INCONCLUSIVE hypothesis is INCONCLUSIVE (the claim is not established); else
/// `derived`.
Verdict VerdictGiven(Verdict derived, const std::vector<Hypothesis>& hypotheses);
/// The verdict in words: "PROVED given A_NN, A0" when PROVED rests on ASSUMED hypotheses,
/// else the verdict's name.
std::string VerdictText(Verdict verdict, const std::vector<Hypothesis>& hypotheses);
/// details.downgraded of a derivation VerdictGiven turned into INCONCLUSIVE: "the derivation
/// gives PROVED but it rests on REFUTED … and on INCONCLUSIVE …" (the hypotheses by name).
std::string DowngradeNote(Verdict derived, const std::vector<Hypothesis>& hypotheses);
/// One line per hypothesis: "name STATUS (evidence)", joined by "; ".
std::string HypothesisSummary(const std::vector<Hypothesis>& hypotheses);

/// JSON list of hypotheses [{name, statement, status, evidence}].
nlohmann::json HypothesesJson(const std::vector<Hypothesis>& hypotheses);
/// Inverse of HypothesesJson (throws on a missing field or an unknown status).
std::vector<Hypothesis> HypothesesFrom(const nlohmann::json& j);

/// One branch-and-bound run (or a single tail box) of an obligation.
struct ProofPart {
  std::string name;  ///< "core", "tail+", "m2", ...
  /// The run's verdict, split tree, leaves and counts.
  BnbResult result;
};

/// One proof obligation (docs/theory.md §6.1–§6.7) and everything certificate.json says of it.
struct Obligation {
  std::string id;            ///< "O1.lncosh", "O3.tau_u", "O7.core/auv1,auv2"
  std::string recipe;        ///< the checker's key to rebuild the predicates ("O3.box")
  /// The claim in words (with its formula).
  std::string statement;
  std::string spec_section;  ///< where docs/theory.md states it, e.g. "docs/theory.md §6.1 (O1)"
  /// How it is decided (e.g. interval branch and bound, outward-rounded formulas).
  std::string method;
  /// The arithmetic used ("rigorous interval" unless set otherwise).
  std::string arithmetic{"rigorous interval"};
  std::string hypothesis;    ///< in words: HypothesisSummary(hypotheses), or a scope note
  /// The hypotheses the verdict rests on, each PROVED, REFUTED or ASSUMED.
  std::vector<Hypothesis> hypotheses;
  /// PROVED, REFUTED or INCONCLUSIVE.
  Verdict verdict{Verdict::kInconclusive};
  double margin{0.0};        ///< certified slack of the claim (negative: by how much it fails)
  /// Unit of `margin` (e.g. "N", "N*m").
  std::string margin_unit;
  /// Wall time spent on it [s].
  double seconds{0.0};
  nlohmann::json inputs = nlohmann::json::object();  ///< everything the predicates depend on
  nlohmann::json claims = nlohmann::json::object();  ///< certified numbers (re-derived by the checker)
  nlohmann::json witness;                            ///< null, or the refuting point
  nlohmann::json details = nlohmann::json::object(); ///< extra figures for people
  /// Its branch-and-bound runs (one per domain part).
  std::vector<ProofPart> parts;

  /// Number of leaf boxes over all parts.
  long BoxCount() const;
  /// Deepest split-tree node over all parts.
  int MaxDepth() const;
};

/// Why the verdict is what it is, in one line (verify's "reason" column): the ASSUMED
/// hypotheses a PROVED rests on; for a verdict downgraded by a REFUTED hypothesis, that
/// hypothesis and its evidence; else the obligation's stated reason; else, for undecided
/// boxes, how many and what stopped the search, with the blocking term. Every INCONCLUSIVE
/// gets a reason, also one whose margin (over its decided boxes) is positive.
std::string VerdictReason(const Obligation& o);

/// JSON of an obligation. Parts list their leaf boxes explicitly (17 significant digits)
/// while their total stays within `explicit_box_limit`; beyond it only the split tree is
/// written, from which the checker rebuilds every box.
nlohmann::json ToJson(const Obligation& o, long explicit_box_limit);

/// Everything of an obligation, its parts' leaves, witnesses and counts included, as JSON
/// that ObligationFromTransfer turns back into the same value bit for bit (NaN too): what
/// an MPI rank sends back for a vehicle group it verified (verification/run.hpp).
nlohmann::json TransferJson(const Obligation& o);
/// Inverse of TransferJson; throws std::invalid_argument or nlohmann::json::exception on
/// anything else.
Obligation ObligationFromTransfer(const nlohmann::json& j);
/// A double as JSON: finite values as numbers (17 significant digits, exact round trip),
/// ±∞ as the strings "inf" / "-inf". NumberFrom inverts it and throws on anything else.
nlohmann::json NumberJson(double x);
/// Inverse of NumberJson: a JSON number, or "inf" / "-inf"; throws std::invalid_argument otherwise.
double NumberFrom(const nlohmann::json& j);

/// [[lo, hi], ...] per dimension.
nlohmann::json BoxJson(const Box& box);
/// Inverse of BoxJson; throws std::invalid_argument for anything but a list of [lo, hi].
Box BoxFrom(const nlohmann::json& j);

/// The margin of the tightest leaf, or +∞ for none; shared by the search and the checker.
double MinSlack(const std::vector<Leaf>& leaves);

}  // namespace verification
}  // namespace auvform
