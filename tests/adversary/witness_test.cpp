// Witness files of the search (adversary/witness.hpp): exact round trip, and
// a malformed or mismatched CSV / sidecar rejected with one clear "FILE:LINE:COL:" line.
#include <catch2/catch.hpp>

#include <string>

#include "tests/common/cli_support.hpp"
#include "tests/controller/default_scenario.hpp"
#include "adversary/search.hpp"
#include "adversary/witness.hpp"

namespace auvform {
namespace adversary {
namespace witness_test_file {

using Catch::Contains;

constexpr const char* kHash = "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef";

AdversaryConfig Config() {
  AdversaryConfig c;
  c.start = 1.0;
  c.horizon = 2.0;
  c.knot_dt = 0.5;
  c.window = 0.5;
  c.vehicles = {0, 2};
  c.channels = {0, 3};
  return c;
}

AdversaryProblem MakeProblem(const AdversaryConfig& c) {
  const test::FormationScenario sc = test::DefaultScenario(2.0);
  return AdversaryProblem(sc.fleet, sc.formation, test::DefaultIntegrator(2.0), c);
}

/// Writes a witness of `problem` at p into dir and returns the CSV path.
std::string Write(const test::TempDir& dir, const AdversaryProblem& problem,
                  const Eigen::VectorXd& p, double J) {
  const std::string csv = dir / "w.csv";
  test::WriteText(csv, WitnessCsv(problem, p));
  test::WriteText(dir / "w.json",
                  WitnessSidecar(problem, p, {"test", kHash, "ipopt", J}).dump(2) + "\n");
  return csv;
}

Eigen::VectorXd Read(const AdversaryProblem& problem, const std::string& csv) {
  return ReadWitness(problem, csv, ReadSidecar(SidecarPath(csv), kHash));
}

/// The CSV with line `line` (1-based) replaced.
void ReplaceLine(const std::string& csv, int line, const std::string& text) {
  auto lines = test::Lines(test::ReadText(csv));
  lines[static_cast<std::size_t>(line - 1)] = text;
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  test::WriteText(csv, out);
}

TEST_CASE("a witness round-trips exactly, header and knot rows as documented") {
  const AdversaryProblem problem = MakeProblem(Config());
  const Eigen::VectorXd p = StartPoint(problem, 5, 1);
  test::TempDir dir;
  const std::string csv = Write(dir, problem, p, 0.25);
  const auto lines = test::Lines(test::ReadText(csv));
  REQUIRE(lines.size() == 4);  // header + knots at 1, 1.5, 2 s
  CHECK(lines[0] == "t[s],leader.u[N],leader.q[N*m],follower2.u[N],follower2.q[N*m]");
  CHECK(lines[2].rfind("1.5,", 0) == 0);
  CHECK(SidecarPath(csv) == dir / "w.json");
  const Eigen::VectorXd back = Read(problem, csv);
  CHECK(back == p);  // 17 significant digits: bit for bit
  CHECK(problem.Evaluate<double>(back) == problem.Evaluate<double>(p));
}

TEST_CASE("extra variables travel in the sidecar") {
  AdversaryConfig c = Config();
  c.initial_offset = 0.3;
  c.parameter_perturbation = 0.05;
  const AdversaryProblem problem = MakeProblem(c);
  const Eigen::VectorXd p = StartPoint(problem, 9, 0);
  test::TempDir dir;
  const std::string csv = Write(dir, problem, p, 1.0);
  CHECK(Read(problem, csv) == p);
  // The same files against a search without those variables: rejected.
  const AdversaryProblem plain = MakeProblem(Config());
  CHECK_THROWS_WITH(Read(plain, csv), Contains("w.json:1:1:") && Contains("extra_variables has 26"));
}

TEST_CASE("malformed or mismatched witnesses are rejected with file, line and column") {
  const AdversaryProblem problem = MakeProblem(Config());
  const Eigen::VectorXd p = StartPoint(problem, 5, 1);
  test::TempDir dir;
  auto fresh = [&] { return Write(dir, problem, p, 0.25); };

  SECTION("wrong column") {
    const std::string csv = fresh();
    ReplaceLine(csv, 1, "t[s],leader.u[N],leader.r[N*m],follower2.u[N],follower2.q[N*m]");
    CHECK_THROWS_WITH(Read(problem, csv), Contains("w.csv:1:18:") &&
                                              Contains("'leader.r[N*m]', expected 'leader.q[N*m]'"));
  }
  SECTION("missing column") {
    const std::string csv = fresh();
    ReplaceLine(csv, 1, "t[s],leader.u[N],leader.q[N*m],follower2.u[N]");
    CHECK_THROWS_WITH(Read(problem, csv), Contains("w.csv:1:") &&
                                              Contains("missing column 'follower2.q[N*m]'"));
  }
  SECTION("a knot at the wrong time") {
    const std::string csv = fresh();
    auto lines = test::Lines(test::ReadText(csv));
    ReplaceLine(csv, 3, "1.75" + lines[2].substr(lines[2].find(',')));
    CHECK_THROWS_WITH(Read(problem, csv), Contains("w.csv:3:1:") && Contains("expected knot 1 at 1.5 s"));
  }
  SECTION("another horizon: too many or too few rows") {
    std::string csv = fresh();
    test::WriteText(csv, test::ReadText(csv) + "2.5,0,0,0,0\n");
    CHECK_THROWS_WITH(Read(problem, csv), Contains("w.csv:5:1:") && Contains("another horizon"));
    csv = fresh();
    auto lines = test::Lines(test::ReadText(csv));
    test::WriteText(csv, lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n");
    CHECK_THROWS_WITH(Read(problem, csv), Contains("ends after 2 knots; expected 3"));
  }
  SECTION("a value above its bound d_bar") {
    const std::string csv = fresh();
    ReplaceLine(csv, 2, "1,3,2.5,0,0");
    CHECK_THROWS_WITH(Read(problem, csv), Contains("w.csv:2:5:") &&
                                              Contains("leader.q[N*m] = 2.5 exceeds its bound d_bar = 2 N*m"));
  }
  SECTION("not a number, wrong field count") {
    const std::string csv = fresh();
    ReplaceLine(csv, 2, "1,abc,0,0,0");
    CHECK_THROWS_WITH(Read(problem, csv), Contains("w.csv:2:3:") && Contains("'abc' is not a finite number"));
    ReplaceLine(csv, 2, "1,0,0,0");
    CHECK_THROWS_WITH(Read(problem, csv), Contains("w.csv:2:1: 4 fields, expected 5"));
  }
  SECTION("another scenario, another grid, a broken sidecar") {
    const std::string csv = fresh();
    CHECK_THROWS_WITH(ReadSidecar(dir / "w.json", std::string(64, 'f')),
                      Contains("w.json:1:1: scenario_hash 0123456789ab... does not match"));
    AdversaryConfig longer = Config();
    longer.start = 0.5;
    const AdversaryProblem other = MakeProblem(longer);
    CHECK_THROWS_WITH(ReadWitness(other, csv, ReadSidecar(dir / "w.json", kHash)),
                      Contains("w.json:1:1: start = 1 s, but the scenario's adversary grid has start = 0.5 s"));
    test::WriteText(dir / "w.json", "{\"format\": 3");
    CHECK_THROWS_WITH(ReadSidecar(dir / "w.json", kHash), Contains("w.json:1:") && Contains("not valid JSON"));
    test::WriteText(dir / "w.json", "{\"format\": \"something else\"}");
    CHECK_THROWS_WITH(ReadSidecar(dir / "w.json", kHash), Contains("not a witness sidecar"));
  }
}

}  // namespace witness_test_file
}  // namespace adversary
}  // namespace auvform
