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
    std::cout << "OK: " << sc.display_path << ": " << sc.fleet.size()
              << (sc.fleet.size() == 1 ? " vehicle" : " vehicles") << ", controller "
              << ControllerKindName(sc.controller) << ", t_final " << sc.integrator.t_final
              << " s\n";
  });
}

}  // namespace auvform::cli
