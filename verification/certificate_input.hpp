#pragma once
/// @file
/// Reading certificate.json strictly (docs/theory.md §6.8), before and around
/// CheckCertificate: a file larger or nested deeper than verify writes, a string longer than
/// it writes, a key repeated in one object (readers that keep the first and the last
/// would see two certificates) and a key verify never writes are refused with one line;
/// and a certificate without some vehicle groups' obligations must say it is partial.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "verification/certificate.hpp"

namespace auvform {
namespace verification {

/// What a certificate may be, well above what verify writes for the shipped scenarios.
struct CertificateInputLimits {
  std::uintmax_t max_bytes;  ///< file size
  int max_depth;             ///< nesting of arrays and objects (the top object is 1)
  std::size_t max_string;    ///< bytes of one string (a key or a value)
};

/// How deep verify nests: top object, obligations, entry, parts, part, boxes, leaf, box, side.
inline constexpr int kCertificateFormatDepth = 9;

/// verify's certificates: the largest shipped one (fleet_32, 30 vehicle groups) is 42 MB
/// (40 MiB; checking it peaks at 212 MB), the default's 1.3 MB; the longest string is a split
/// tree, one character per box of a search of at most 4,000,000 boxes (BnbOptions::max_boxes).
inline constexpr CertificateInputLimits kCertificateLimits{128ull << 20, 16, 16u << 20};

/// A certificate refused before its obligations are looked at (one line, exit 2).
class CertificateInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Why a file of `bytes` is refused ("" when it is within `limits`).
std::string OversizedCertificate(std::uintmax_t bytes, const CertificateInputLimits& limits = kCertificateLimits);

/// Parses certificate text; throws CertificateInputError for text that is not JSON (or a
/// number beyond double), is too large, nests too deep, holds a too long string or repeats
/// a key in one object, each naming the place (e.g. "obligations[3].parts[0]"). The depth
/// is refused while parsing, before the document is built.
nlohmann::json ParseCertificateText(std::string_view text,
                                    const CertificateInputLimits& limits = kCertificateLimits);

/// Why `certificate` nests deeper than `limits` allow (nullopt: it does not), found without
/// recursion: a document built in code never went through ParseCertificateText.
std::optional<std::string> TooDeepCertificate(const nlohmann::json& certificate,
                                              const CertificateInputLimits& limits = kCertificateLimits);

/// The first key verify does not write at the top level, in "scenario", "arithmetic",
/// "libraries", "summary", an obligation entry, its counts, hypotheses, parts, their
/// counts, blocking box and leaf boxes, as one line naming it and its place; nullopt when
/// there is none. (What "inputs" may hold is checked against the scenario.)
std::optional<std::string> UnknownCertificateKey(const nlohmann::json& certificate);

/// The partial-certificate rules: "partial" and "interrupted" are true or false and agree;
/// "groups_not_evaluated" (with verify's reason) names distinct vehicle groups of
/// `scenario` (when given), and a certificate that lists any is partial. Appends problems
/// to the report and sets its `partial` and `groups_not_rechecked`.
void CheckPartialClaims(const nlohmann::json& certificate, const VerificationInputs* scenario,
                        CheckReport* report);

}  // namespace verification
}  // namespace auvform
