#pragma once
/// @file
/// certificate.json: every obligation with its verdict, inputs, claims, split
/// trees and boxes, plus the arithmetic it was computed with (rounding mode, library
/// versions) and the scenario it belongs to — and its independent re-check.

#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

#include "verification/run.hpp"

namespace auvform {
namespace verification {

/// What certificate.json records about its origin besides the obligations.
struct CertificateMeta {
  /// Name of the scenario the obligations were derived from.
  std::string scenario_name;
  std::string scenario_hash;   ///< SHA-256 of the scenario file
  /// Version of the auvform that wrote the certificate.
  std::string auvform_version;
  std::string created;         ///< ISO 8601 UTC
  /// The scenario's YAML text, embedded so that check-certificate can re-derive every
  /// obligation from it (empty: not embedded).
  std::string scenario_text;
};

/// Leaf boxes are listed explicitly while an obligation has at most this many.
inline constexpr long kExplicitBoxLimit = 4000;

/// "groups_not_evaluated_reason" of a certificate that Ctrl-C cut short before some groups.
inline constexpr char kGroupsNotEvaluatedReason[] = "interrupted before their obligations ran";

/// certificate.json of a verify run (docs/theory.md §6.8): format, origin, arithmetic and
/// library versions, summary, whether it is partial and every obligation (ToJson with
/// `explicit_box_limit`).
nlohmann::json MakeCertificate(const VerifyResult& result, const CertificateMeta& meta,
                               long explicit_box_limit = kExplicitBoxLimit);

/// The top-level fields of certificate.json that are the same for every run of this build
/// and that the checker requires as they are: "format_version", "note" and "arithmetic"
/// (the rounding mode is read when called).
nlohmann::json CertificateConstants();

/// The current time as "2024-01-31T12:00:00Z".
std::string UtcTimestamp();

/// Outcome of CheckCertificate.
struct CheckReport {
  bool malformed{false};                 ///< not a certificate at all (exit 2)
  std::vector<std::string> problems;     ///< reasons for rejection, "id: reason"
  std::vector<std::string> accepted;     ///< ids re-checked without problems
  long boost_leaves{0};  ///< leaves re-evaluated in Boost.Interval
  long arb_leaves{0};    ///< leaves re-evaluated in Arb too (those Boost accepted, and every U leaf)
  /// Witness points (O3: attained attitudes; O7: divergence conditions) re-evaluated in
  /// Boost.Interval.
  long boost_witnesses{0};
  long arb_witnesses{0};  ///< the same in Arb
  /// Derived numbers (O3's attained value and limit, O7's level box and error bound,
  /// m1/m2, O4's claims, A_rho's margin, d_F) re-evaluated in Boost.Interval.
  long boost_derived{0};
  long arb_derived{0};  ///< the same in Arb
  /// Of the leaves, those stored undecided (U), re-evaluated in both arithmetics too.
  long undecided_leaves{0};
  /// The stored fields the check does not vouch for (timings and provenance always; any
  /// field a recipe does not re-derive), one line each.
  std::set<std::string> not_vouched;
  /// The certificate says verify was cut short ("partial"): it vouches only for what it holds.
  bool partial{false};
  /// The vehicle groups whose obligations it does not hold ("groups_not_evaluated").
  std::vector<std::string> groups_not_rechecked;
  /// True when the file is a certificate and no problem was found.
  bool Accepted() const { return !malformed && problems.empty(); }
};

/// Failing leaves of one part listed one by one in CheckReport::problems; the others are
/// counted in one more line (a file of millions of wrong leaves stays a short report).
inline constexpr long kLeafProblemsListed = 20;

/// Re-checks a certificate without searching: rebuilds each obligation's predicates from
/// its stored inputs, replays every split tree from its domain (so the leaves cover the
/// domain by construction), compares any explicit box list with the leaves, re-evaluates
/// each leaf (T: predicate true, H: tangent handler true, F: predicate false) twice, in
/// Boost.Interval and in Arb (common/arb_interval.hpp), accepting it only when both
/// decide it as stored (a U leaf: certainly false in neither, and one Boost proves only as
/// a leaf verify left unevaluated), and
/// re-derives each verdict, margin, certified number and hypothesis, and every other stored
/// field but the timings and provenance (claims, details and witness key for key, each
/// part's record, the top-level constants; verification/checker_fields.hpp); what it does
/// not vouch for is listed in `not_vouched`. A REFUTED is
/// re-checked like a PROVED: its witness must lie in its part's domain and be confirmed in
/// both arithmetics, and O3's attained attitude must attain what verify's (deterministic)
/// attitude search finds, so no refutation is hidden (docs/theory.md §6.8).
///
/// With `scenario` (the verification inputs of the scenario the certificate names, whose
/// hash the caller has matched) it is also bound to that scenario: the certificate must
/// hold exactly the obligations verify produces for it, in order, each with the statement,
/// section, method, arithmetic, hypothesis, unit and inputs verify gives it, and a summary
/// that counts the verdicts (docs/theory.md §6.8). Before that, a key verify does not write
/// makes the file malformed, and a file without some groups' obligations must say it is
/// partial (verification/certificate_input.hpp). At most kLeafProblemsListed failing leaves
/// of one part are listed, the rest counted in one line.
///
/// `threads`: the obligations' trees are replayed and re-evaluated on up to that many threads
/// (each independent of the others); the hypotheses, which rest on the obligations before,
/// are then checked in order, so the report is the same for every thread count.
CheckReport CheckCertificate(const nlohmann::json& certificate,
                             const VerificationInputs* scenario = nullptr, int threads = 1);

}  // namespace verification
}  // namespace auvform
