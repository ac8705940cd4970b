// Entry point of the command line: exception → exit code mapping (app/commands.hpp).
#include <algorithm>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "common/interrupt.hpp"
#include "common/nearest_name.hpp"
#include "common/task_farm.hpp"
#include "common/version.hpp"

namespace auvform::cli {

void Exit(int code) { throw CLI::RuntimeError(code); }

void RefuseSeveralRanks(const std::string& command) {
  const mpi::Session session;  // MPI only when mpirun started the process, finalised on return
  if (session.size() <= 1) return;
  if (session.rank() == 0) {
    std::cerr << "auvform: error: " << command << " does not distribute its work over MPI ranks: under mpirun -np "
              << session.size() << " every rank would run it in full and write the same files; run it without "
              << "mpirun (or with mpirun -np 1)\n";
  }
  Exit(kExitBadInput);
}

bool OnRankZeroOnly(const std::string& command) {
  const mpi::Session session;
  if (session.size() <= 1) return true;
  if (session.rank() > 0) return false;
  std::cerr << "auvform " << command << ": runs on rank 0 alone (it does not distribute its work over MPI ranks); "
            << (session.size() == 2 ? std::string("rank 1 does") : "ranks 1.." + std::to_string(session.size() - 1) + " do")
            << " nothing\n";
  return true;
}

Scenario LoadScenarioArgument(const std::string& path, std::optional<std::uint64_t> seed) {
  return path.empty() ? LoadBuiltinScenario(seed) : LoadScenarioFile(path, seed);
}

namespace {

/// "unknown command 'X'" with the nearest command and the list, when the first argument is
/// a word that names none (CLI11 would say only "A subcommand is required"); empty otherwise.
std::string UnknownCommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return {};
  const std::string word = argv[1];
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(sub->get_name());
  }
  if (std::find(names.begin(), names.end(), word) != names.end()) return {};
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::optional<std::string> near = NearestName(word, names);
  return "unknown command '" + word + "'" + (near ? "; did you mean '" + *near + "'?" : "") +
         " (the commands: " + list + ")";
}

int RunCommand(CLI::App& app, int argc, char** argv) {
  try {
    if (const std::string unknown = UnknownCommand(app, argc, argv); !unknown.empty()) {
      std::cerr << "auvform: error: " << unknown << "\n";
      return kExitBadInput;
    }
    app.parse(argc, argv);
    return kExitOk;
  } catch (const CLI::RuntimeError& e) {  // a command's own exit code
    return e.get_exit_code();
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "auvform: error: " << e.what() << " (see 'auvform --help')\n";
    return kExitBadInput;
  } catch (const ScenarioError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::cerr << "auvform: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const Interrupted& e) {  // a command without partial output of its own
    std::cerr << "auvform: " << e.what() << "; stopped before writing its outputs\n";
    return InterruptExitCode();
  } catch (const std::exception& e) {
    std::cerr << "auvform: error: " << e.what() << "\n";
    return kExitError;
  } catch (...) {
    std::cerr << "auvform: error: unknown exception\n";
    return kExitError;
  }
}

}  // namespace

int Run(CLI::App& app, int argc, char** argv) {
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(AuvformVersion()));
  InstallInterruptHandlers();  // Ctrl-C: stop, write partial results, exit 130
  const int code = RunCommand(app, argc, argv);
  // A command stopped by Ctrl-C (its partial outputs marked) ends with 128 + signal.
  return InterruptRequested() && code != kExitBadInput ? InterruptExitCode() : code;
}

}  // namespace auvform::cli
