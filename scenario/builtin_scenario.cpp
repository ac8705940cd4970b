// The built-in default scenario: scenarios/paper_default.yaml embedded at build time
// (app/embed_text.cmake), so `auvform simulate` works from any directory.
#include "scenario/scenario.hpp"

namespace auvform {

extern const char kPaperDefaultYaml[];

Scenario LoadBuiltinScenario(std::optional<std::uint64_t> seed_override) {
  return LoadScenarioText(kPaperDefaultYaml, "built-in:paper_default.yaml", seed_override);
}

}  // namespace auvform
