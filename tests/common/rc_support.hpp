#pragma once
/// @file
/// Test support shared by the test folders: RapidCheck properties with a fixed seed (so a
/// failure reproduces on every machine and CI run) and generators of reals.
///
/// rc::prop of rapidcheck/catch.h takes its seed from RC_PARAMS and otherwise draws a
/// random one; FixedProp below passes explicit TestParams instead. RC_PARAMS="seed=N"
/// still overrides the seed, for exploring other cases by hand.

#include <rapidcheck/catch.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <utility>

namespace auvform {
namespace test {

/// Seed used by FixedProp unless RC_PARAMS sets one.
inline constexpr std::uint64_t kDefaultSeed = 20160372;

/// The seed named in RC_PARAMS ("seed=N") by the user, read once before FixedProp sets
/// RC_PARAMS itself; 0 when none.
inline std::uint64_t UserSeed() {
  static const std::uint64_t seed = [] {
    const char* params = std::getenv("RC_PARAMS");
    if (params == nullptr) return std::uint64_t{0};
    const std::string text(params);
    const auto at = text.find("seed=");
    if (at == std::string::npos) return std::uint64_t{0};
    return static_cast<std::uint64_t>(std::strtoull(text.c_str() + at + 5, nullptr, 10));
  }();
  return seed;
}

/// Like rc::prop (a Catch SECTION checking `testable`), with a fixed seed and
/// `max_success` cases.
template <class Testable>
void FixedProp(const std::string& description, Testable&& testable, int max_success = 100,
               std::uint64_t seed = kDefaultSeed) {
  SECTION(description) {
    // RapidCheck prints its global configuration (a random seed unless RC_PARAMS names
    // one) when first used; make that the seed actually used here.
    const std::uint64_t used = UserSeed() != 0 ? UserSeed() : seed;
    setenv("RC_PARAMS", ("seed=" + std::to_string(used)).c_str(), /*overwrite=*/0);
    rc::detail::TestParams params;
    params.seed = used;
    params.maxSuccess = max_success;
    params.maxSize = rc::kNominalSize;
    rc::detail::TestMetadata metadata;
    metadata.id = description;
    metadata.description = description;
    const auto result =
        rc::detail::checkTestable(std::forward<Testable>(testable), metadata, params);
    if (result.template is<rc::detail::SuccessResult>()) {
      SUCCEED();
    } else {
      std::ostringstream message;
      rc::detail::printResultMessage(result, message);
      INFO(message.str() << "\n(seed " << params.seed << ")");
      FAIL();
    }
  }
}

/// A real uniformly distributed in [0, 1] on a grid of 2^-53, independent of the
/// RapidCheck size; shrinks towards 0.
inline rc::Gen<double> Unit() {
  constexpr std::int64_t kSteps = std::int64_t{1} << 53;
  return rc::gen::map(rc::gen::resize(rc::kNominalSize, rc::gen::inRange<std::int64_t>(0, kSteps + 1)),
                      [](std::int64_t k) { return static_cast<double>(k) / static_cast<double>(kSteps); });
}

/// A real uniformly distributed in [lo, hi].
inline rc::Gen<double> Uniform(double lo, double hi) {
  return rc::gen::map(Unit(), [lo, hi](double s) { return lo + (hi - lo) * s; });
}

/// A real whose magnitude is log-uniform in [10^lo_exp, 10^hi_exp], with a random sign.
inline rc::Gen<double> LogUniform(double lo_exp, double hi_exp) {
  return rc::gen::map(rc::gen::pair(Unit(), rc::gen::arbitrary<bool>()),
                      [lo_exp, hi_exp](const std::pair<double, bool>& p) {
                        const double m = std::pow(10.0, lo_exp + (hi_exp - lo_exp) * p.first);
                        return p.second ? -m : m;
                      });
}

}  // namespace test
}  // namespace auvform
