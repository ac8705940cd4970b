/// @file
/// The one verdict vocabulary (common/verdict.hpp): the display form every command prints,
/// a sampled or floating-point check never PROVED, and a meaning for every word.

#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

#include "common/verdict.hpp"

namespace auvform {
namespace verdict_test_file {

TEST_CASE("verdicts display with their kind of evidence: a check that is not rigorous is never PROVED", "[verdict]") {
  CHECK(VerdictDisplay(Verdict::kProved, Evidence::kRigorous) == "PROVED");
  CHECK(VerdictDisplay(Verdict::kRefuted, Evidence::kRigorous) == "REFUTED");
  CHECK(VerdictDisplay(Verdict::kRefuted, Evidence::kSampled) == "REFUTED (sampled)");
  CHECK(VerdictDisplay(Verdict::kNotRefuted, Evidence::kSampled) == "NOT REFUTED (sampled)");
  CHECK(VerdictDisplay(Verdict::kNotRefuted, Evidence::kFloatingPoint) == "NOT REFUTED (floating point)");
  CHECK(VerdictDisplay(Verdict::kInconclusive, Evidence::kSampled) == "INCONCLUSIVE");
  CHECK_THROWS_AS(VerdictDisplay(Verdict::kProved, Evidence::kSampled), std::logic_error);
  CHECK_THROWS_AS(VerdictDisplay(Verdict::kProved, Evidence::kFloatingPoint), std::logic_error);
  for (Verdict v : {Verdict::kProved, Verdict::kRefuted, Verdict::kInconclusive, Verdict::kNotRefuted}) {
    CHECK(ParseVerdict(VerdictName(v)) == v);
    CHECK(std::string(VerdictMeaning(v)).size() > 20);
  }
  CHECK(std::string(VerdictMeaning(Verdict::kNotRefuted)).find("never a proof") != std::string::npos);
}

}  // namespace verdict_test_file
}  // namespace auvform
