#pragma once
/// @file
/// The checker's field-for-field comparisons (verification/checker.cpp): one stored part
/// replayed leaf by leaf, undecided leaves included, and its record (verdict, counts,
/// undecided volume, blocking box and term, evaluations) recounted from the leaves; and a
/// JSON field compared key for key with the value the checker re-derives for it.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "verification/certificate.hpp"
#include "verification/recipes.hpp"

namespace auvform {
namespace verification {

/// Leaves one part's replay evaluated, per arithmetic and for the undecided ones.
struct LeafTally {
  long boost{0};      ///< leaves re-evaluated in Boost.Interval
  long arb{0};        ///< leaves re-evaluated in Arb
  long undecided{0};  ///< of them stored U, re-evaluated in both
};

/// Replays the stored part against `spec`: the tree from the domain, the explicit boxes
/// with their kinds and slacks, every leaf in both arithmetics (a T, H or F leaf must be
/// decided so in both; a U leaf may be certainly violated in neither, and one Boost.Interval
/// proves or refutes must be a leaf verify left unevaluated), then the part's record.
/// Problems are appended prefixed with `where`.
ReplayedPart ReplayPart(const nlohmann::json& stored, const PartSpec& spec, const std::string& where,
                        std::vector<std::string>* problems, LeafTally* tally);

/// The part's verdict against its leaves and the obligation's witness: PROVED exactly when
/// every leaf is T or H; REFUTED only for the part the stored witness names or one where a
/// leaf's midpoint is a confirmed witness (verify's TryWitness); INCONCLUSIVE only when no
/// F leaf's midpoint is one (that would hide a refutation).
void CheckPartVerdict(const nlohmann::json& stored, const PartSpec& spec, const ReplayedPart& replayed,
                      bool witness_names_it, const std::string& where, std::vector<std::string>* problems);

/// One place where a stored JSON value differs from the re-derived one.
struct JsonDifference {
  std::string path;        ///< "claims.det_J_lower_bound", "details.note"
  nlohmann::json stored;   ///< the stored value there (null: absent)
  nlohmann::json derived;  ///< the re-derived value there (null: absent)
};

/// The first difference between `stored` and `derived` below `path` (numbers within the
/// checker's last-bit tolerance), skipping the top-level keys in `skip`; nullopt if none.
std::optional<JsonDifference> FirstJsonDifference(const nlohmann::json& stored, const nlohmann::json& derived,
                                                  const std::string& path,
                                                  const std::vector<std::string>& skip = {});

/// "its claims.x is 1000 where the re-check derives absent (not a key verify writes there)".
std::string DifferenceLine(const JsonDifference& d);

/// Numbers both sides compute the same way agree to the last bits (never a tampered value).
bool SameNumber(double a, double b);

}  // namespace verification
}  // namespace auvform
