// auvform validate SCENARIO: checks a scenario file without running it.
#include <iostream>

#include "app/commands.hpp"

namespace auvform::cli {

void RegisterValidate(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("validate", "Check a scenario file without running it");
  auto path = std::make_shared<std::string>();
  cmd->add_option("SCENARIO", *path, "Scenario file (YAML)")->required();
  cmd->callback([path] {
    const Scenario sc = LoadScenarioFile(*path);
    std::size_t compensated = 0, classes = 0;
    for (const auto& v : sc.formation.vehicles) compensated += v.compensation ? 1 : 0;
    for (const auto& v : sc.fleet) classes += v.uncertainty.Declared() ? 1 : 0;
    std::cout << "OK: " << sc.display_path << ": " << sc.fleet.size()
              << (sc.fleet.size() == 1 ? " vehicle" : " vehicles") << ", controller "
              << ControllerKindName(sc.controller) << ", t_final " << sc.integrator.t_final << " s";
    // What beyond the paper the file uses (docs/theory.md §4.10), and that verify refuses a class.
    if (compensated > 0) std::cout << ", compensation on " << compensated;
    if (classes > 0) std::cout << ", uncertainty class on " << classes << " (verify refuses a class)";
    std::cout << "\n";
  });
}

}  // namespace auvform::cli
