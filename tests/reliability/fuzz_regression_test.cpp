// The fuzzers' contracts (fuzz/*_target.hpp) replayed on fixed inputs: the
// shipped scenarios, the valid witness and certificate seeds, and every input saved in
// tests/reliability/corpus/<target>/ — the crashes the fuzzers found (kept as regression
// tests once fixed) and hand-written hostile inputs.
#include <algorithm>
#include <catch2/catch.hpp>

#include <filesystem>

#include "fuzz/certificate_target.hpp"
#include "fuzz/scenario_target.hpp"
#include "fuzz/witness_target.hpp"
#include "tests/common/cli_support.hpp"

namespace auvform {
namespace fuzz_regression_test_file {

namespace fs = std::filesystem;

std::vector<std::string> FilesIn(const std::string& dir) {
  std::vector<std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string Corpus(const std::string& target) { return test::SourcePath("tests/reliability/corpus/" + target); }

/// Checks the contract on every file; returns how many were accepted.
template <class Check>
int CheckAll(const std::vector<std::string>& files, const Check& check) {
  int accepted = 0;
  for (const std::string& file : files) {
    bool ok = false;
    const std::optional<std::string> finding = check(test::ReadText(file), &ok);
    INFO(file << ": " << finding.value_or(""));
    CHECK_FALSE(finding.has_value());
    accepted += ok ? 1 : 0;
  }
  return accepted;
}

/// Removes the fuzz scratch folder of this process at scope exit.
struct ScratchCleanup {
  ~ScratchCleanup() {
    std::error_code ec;
    fs::remove_all(fuzz::ScratchDir(), ec);
  }
};

TEST_CASE("scenario parser: shipped scenarios and saved inputs keep the contract", "[reliability][fuzz]") {
  const std::vector<std::string> shipped = FilesIn(test::SourcePath("scenarios"));
  REQUIRE(shipped.size() >= 3);
  // scenarios/campaign_*.yaml are campaign files (tests/campaign/): the scenario parser
  // rejects them within the contract (one clean error line), every other file it accepts.
  const auto campaigns = std::count_if(shipped.begin(), shipped.end(), [](const std::string& f) {
    return fs::path(f).filename().string().rfind("campaign_", 0) == 0;
  });
  CHECK(CheckAll(shipped, fuzz::CheckScenarioInput) == static_cast<int>(shipped.size() - campaigns));
  const std::vector<std::string> saved = FilesIn(Corpus("scenario"));
  CHECK(saved.size() >= 1);
  CheckAll(saved, fuzz::CheckScenarioInput);
}

TEST_CASE("witness reader: valid seeds are accepted, saved inputs keep the contract", "[reliability][fuzz]") {
  ScratchCleanup cleanup;
  test::TempDir seeds;
  fuzz::WriteWitnessSeeds(seeds.path());
  const std::vector<std::string> valid = FilesIn(seeds.path());
  REQUIRE(valid.size() == 6);
  CHECK(CheckAll(valid, fuzz::CheckWitnessInput) == 6);
  for (const std::string& file : valid) {  // one byte more in the first knot time: rejected
    std::string text = test::ReadText(file);
    text.insert(text.find("\n68,") + 1, "x");
    bool accepted = true;
    CHECK_FALSE(fuzz::CheckWitnessInput(text, &accepted).has_value());
    CHECK_FALSE(accepted);
  }
  const std::vector<std::string> saved = FilesIn(Corpus("witness"));
  CHECK(saved.size() >= 1);
  CheckAll(saved, fuzz::CheckWitnessInput);
}

TEST_CASE("certificate checker: saved inputs keep the contract", "[reliability][fuzz]") {
  const std::vector<std::string> saved = FilesIn(Corpus("certificate"));
  CHECK(saved.size() >= 1);
  CheckAll(saved, [](std::string_view text, bool*) { return fuzz::CheckCertificateInput(text); });
}

}  // namespace fuzz_regression_test_file
}  // namespace auvform
