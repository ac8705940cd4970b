// auvform_baseline: regenerates tests/baseline/default.json — run by
// scripts/update-baseline, never by a test.
//   auvform_baseline --write FILE   recompute the figures, keep FILE's tolerances, rewrite FILE
//   auvform_baseline --check FILE   recompute and print the drift (exit 1 if any)
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "common/atomic_file.hpp"
#include "tests/reliability/baseline_figures.hpp"

int main(int argc, char** argv) {
  using namespace auvform;
  if (argc != 3 || (std::string(argv[1]) != "--write" && std::string(argv[1]) != "--check")) {
    std::cerr << "usage: auvform_baseline --write|--check tests/baseline/default.json\n";
    return 2;
  }
  const std::string mode = argv[1], path = argv[2];
  nlohmann::json previous;
  if (std::ifstream in(path); in) previous = nlohmann::json::parse(in);
  std::string scratch = (std::filesystem::temp_directory_path() / "auvform-baseline-XXXXXX").string();
  if (!::mkdtemp(scratch.data())) {
    std::cerr << "auvform_baseline: cannot create a scratch folder\n";
    return 1;
  }
  try {
    std::cerr << "auvform_baseline: running simulate, lyapunov and verify (budget "
              << baseline::kVerifyBudget << " s) on the built-in scenario ...\n";
    const baseline::Outputs outputs = baseline::RunDefaultScenario(AUVFORM_BINARY, scratch);
    const auto figures = baseline::CollectFigures(outputs);
    const auto drift = previous.is_null() ? std::vector<std::string>{}
                                          : baseline::CompareWithBaseline(previous, figures);
    for (const std::string& line : drift) std::cout << (mode == "--write" ? "changed: " : "DRIFT: ") << line << "\n";
    if (mode == "--check") {
      std::filesystem::remove_all(scratch);
      return drift.empty() ? 0 : 1;
    }
    WriteFileAtomic(path, baseline::MakeBaseline(outputs, figures, previous).dump(2) + "\n");
    std::cout << "wrote " << path << " (" << figures.size() << " figures, " << drift.size() << " changed)\n";
  } catch (const std::exception& e) {
    std::cerr << "auvform_baseline: " << e.what() << " (scratch folder kept: " << scratch << ")\n";
    return 1;
  }
  std::filesystem::remove_all(scratch);
  return 0;
}
