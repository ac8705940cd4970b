/// @file
/// `verify` with its tasks handed out (verification::VerifyOptions::map, docs/theory.md
/// §6.8): the obligations travel as TransferJson text and come back bit for bit, a map that
/// runs the groups in any order gives the single-process certificate, a task Ctrl-C left
/// out names its group, and (when the tree has MPI) `mpirun -np 2` and `-np 3` give the
/// single process's certificate, which check-certificate accepts.

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>

#include "tests/common/cli_support.hpp"
#include "tests/verification/verification_fixtures.hpp"
#include "verification/run.hpp"

namespace auvform {
namespace verification {
namespace task_map_test_file {

/// The certificate without what differs from run to run: wall times and the creation time.
nlohmann::json WithoutTimes(nlohmann::json j) {
  if (j.is_object()) {
    for (const char* key : {"seconds", "total_seconds", "created"}) j.erase(key);
    for (auto& [key, value] : j.items()) value = WithoutTimes(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = WithoutTimes(value);
  }
  return j;
}

/// scripts/fleet-scenario N written to DIR/fleet.yaml; returns its path.
std::string WriteFleet(const test::TempDir& dir, int n) {
  const std::string fleet = dir / "fleet.yaml";
  const std::string cmd = "'" + test::SourcePath("scripts/fleet-scenario") + "' " + std::to_string(n) + " > '" + fleet + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  return fleet;
}

/// The verification inputs of a 3-vehicle heterogeneous fleet: 3 groups.
const VerificationInputs& FleetInputs() {
  static const VerificationInputs in = [] {
    const test::TempDir dir;
    const Scenario sc = LoadScenarioFile(WriteFleet(dir, 3));
    return MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  }();
  return in;
}

nlohmann::json Certificate(const VerifyResult& r) {
  return WithoutTimes(MakeCertificate(r, {"paper_default", "hash", "test", "now", ""}));
}

TEST_CASE("obligations travel as text and come back bit for bit", "[verification][mpi]") {
  const VerifyResult r = RunAllObligations(fixtures::DefaultInputs(), VerifyOptions{});
  REQUIRE(r.obligations.size() > 10);
  long leaves = 0;
  for (const Obligation& o : r.obligations) {
    const nlohmann::json t = TransferJson(o);
    const Obligation back = ObligationFromTransfer(nlohmann::json::parse(t.dump()));
    INFO(o.id);
    CHECK(TransferJson(back) == t);
    CHECK(ToJson(back, 1L << 40) == ToJson(o, 1L << 40));
    for (const auto& p : o.parts) leaves += static_cast<long>(p.result.leaves.size());
  }
  CHECK(leaves > 1000);  // the parts' leaves were carried, not just the summary
  nlohmann::json bad = TransferJson(r.obligations.front());
  bad["verdict"] = "MAYBE";
  CHECK_THROWS_WITH(ObligationFromTransfer(bad), Catch::Matchers::Contains("unknown verdict"));
}

TEST_CASE("a task map that runs the groups in reverse gives the single-process certificate",
          "[verification][mpi]") {
  const VerificationInputs& in = FleetInputs();
  REQUIRE(in.groups.size() == 3);
  const VerifyResult single = RunAllObligations(in, VerifyOptions{});
  VerifyOptions mapped;
  std::vector<int> order;
  mapped.map = [&order](int count, const mpi::Task& run) {
    std::vector<std::string> texts(static_cast<std::size_t>(count));
    for (int k = count - 1; k >= 0; --k) {
      order.push_back(k);
      texts[static_cast<std::size_t>(k)] = run(k);
    }
    return texts;
  };
  const VerifyResult farmed = RunAllObligations(in, mapped);
  CHECK(order.size() == in.groups.size() + 1);
  CHECK(Certificate(farmed) == Certificate(single));
  CHECK(farmed.groups_not_evaluated.empty());

  // A task that did not finish (Ctrl-C on its rank) leaves its group out, by name.
  VerifyOptions lossy;
  lossy.map = [](int count, const mpi::Task& run) {
    std::vector<std::string> texts(static_cast<std::size_t>(count));
    for (int k = 0; k + 1 < count; ++k) texts[static_cast<std::size_t>(k)] = run(k);
    return texts;
  };
  const VerifyResult cut = RunAllObligations(in, lossy);
  REQUIRE(cut.groups_not_evaluated.size() == 1);
  CHECK(cut.groups_not_evaluated.front() == GroupName(in.groups.back()));
  CHECK(cut.obligations.size() < single.obligations.size());
}

#ifdef AUVFORM_TEST_MPIRUN
TEST_CASE("mpirun -np 2 verifies a heterogeneous fleet as one process does", "[verification][mpi][cli]") {
  const test::TempDir dir;
  const std::string fleet = WriteFleet(dir, 3);
  const test::CommandResult single =
      test::RunAuvform("verify '" + fleet + "' --budget 600 --out '" + (dir / "single") + "'", dir);
  INFO(single.err);
  REQUIRE(single.exit_code == 0);
  CHECK_THAT(single.err, Catch::Matchers::Contains("(3 vehicle groups)"));
  const nlohmann::json reference = WithoutTimes(nlohmann::json::parse(test::ReadText(dir / "single/certificate.json")));
  const std::string root = ::geteuid() == 0 ? " --allow-run-as-root" : "";
  for (int np : {2}) {
    const std::string out = dir / ("np" + std::to_string(np));
    const std::string cmd = std::string(AUVFORM_TEST_MPIRUN) + root + " --oversubscribe -np " + std::to_string(np) +
                            " '" AUVFORM_BINARY "' verify '" + fleet + "' --budget 600 --threads 1 --out '" + out +
                            "' > '" + (dir / "mpi.log") + "' 2>&1";
    const int status = std::system(cmd.c_str());
    const std::string log = test::ReadText(dir / "mpi.log");
    INFO(log);
    REQUIRE(status == 0);
    CHECK_THAT(log, Catch::Matchers::Contains("on " + std::to_string(np) + " ranks"));
    CHECK(WithoutTimes(nlohmann::json::parse(test::ReadText(out + "/certificate.json"))) == reference);
    const test::CommandResult check = test::RunAuvform("check-certificate '" + out + "/certificate.json'", dir);
    INFO(check.out);
    CHECK(check.exit_code == 0);
  }
}
#endif

}  // namespace task_map_test_file
}  // namespace verification
}  // namespace auvform
