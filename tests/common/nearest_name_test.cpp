// NearestName: the "did you mean" of unknown commands and keys.
#include <catch2/catch.hpp>

#include "common/nearest_name.hpp"

namespace auvform {
namespace nearest_name_test_file {

TEST_CASE("the edit distance and the nearest name", "[common]") {
  CHECK(EditDistance("", "") == 0);
  CHECK(EditDistance("kitten", "sitting") == 3);
  CHECK(EditDistance("verfy", "verify") == 1);
  CHECK(EditDistance("abc", "") == 3);
  const std::vector<std::string> commands{"simulate", "lyapunov", "verify", "check-certificate", "tune",
                                          "campaign", "report", "adversary", "replay", "validate"};
  CHECK(NearestName("simulat", commands) == std::optional<std::string>("simulate"));
  CHECK(NearestName("verfy", commands) == std::optional<std::string>("verify"));
  CHECK(NearestName("check", commands) == std::optional<std::string>("check-certificate"));  // a prefix
  CHECK(NearestName("replya", commands) == std::optional<std::string>("replay"));
  CHECK_FALSE(NearestName("frobnicate", commands).has_value());  // nothing near enough
  CHECK_FALSE(NearestName("x", {}).has_value());
}

}  // namespace nearest_name_test_file
}  // namespace auvform
