/// @file
/// The one verdict vocabulary (common/verdict.hpp): the display form every command prints,
/// a sampled or floating-point check never PROVED, and a meaning for every word.

#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/verdict.hpp"

namespace auvform {
namespace verdict_test_file {

/// The text of `relative` in the source tree from the line `heading` up to the next heading
/// of the same or a higher level ("" when the heading is missing).
std::string Section(const std::string& relative, const std::string& heading) {
  std::ifstream in(std::string(AUVFORM_SOURCE_DIR) + "/" + relative);
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  const std::size_t at = all.find("\n" + heading + "\n");
  if (at == std::string::npos) return "";
  const std::size_t level = heading.find(' ');  // the number of '#'
  std::size_t end = all.find("\n#", at + 1);
  while (end != std::string::npos && all.find_first_not_of('#', end + 1) - (end + 1) > level) {
    end = all.find("\n#", end + 1);
  }
  return all.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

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

TEST_CASE("README's Verdict words and theory §6.9 promise what common/verdict.hpp says, word by word", "[verdict]") {
  const std::string readme = Section("README.md", "## Verdict words");
  const std::string theory = Section("docs/theory.md", "### 6.9 Verdict semantics");
  REQUIRE(readme.size() > 200);
  REQUIRE(theory.size() > 200);
  for (Verdict v : {Verdict::kProved, Verdict::kRefuted, Verdict::kInconclusive, Verdict::kNotRefuted}) {
    const std::string row = std::string("| **") + VerdictName(v) + "** | " + VerdictMeaning(v) + " |";
    INFO(row);
    CHECK(readme.find(row) != std::string::npos);
    CHECK(theory.find(row) != std::string::npos);
  }
  // The qualified forms and the one word for a failed sampled check.
  for (const std::string& s : {VerdictDisplay(Verdict::kRefuted, Evidence::kSampled),
                               VerdictDisplay(Verdict::kNotRefuted, Evidence::kSampled),
                               std::string("(floating point)"), std::string("never \"did not hold\"")}) {
    INFO(s);
    CHECK(readme.find(s) != std::string::npos);
  }
}

}  // namespace verdict_test_file
}  // namespace auvform
