// Omega of O4.nn_budget in numbers and its PROVED branch (docs/theory.md §6.4): F_free on
// Omega's coordinates is the F_free the start states use; on a case built to hold (O8's mild
// case: a slow straight line, strong sway/heave damping, a tight level box, rho_M = 106 N, which
// neither the natural inclusion on the whole of Omega (143.1 N) nor the mean-value one (109.0 N)
// reaches but a few splits do) the branch and bound bounds sup ||F_free|| below the budget,
// lower budgets give INCONCLUSIVE and REFUTED from the same numbers; the bound encloses F_free at
// Omega's corners, which the best leaf midpoint does not reach (a midpoint evaluation in place of
// the inclusion fails); the checker re-derives Omega, the bound and the best point and rejects
// forged ones.
#include <catch2/catch.hpp>

#include <cmath>
#include <array>
#include <cstdint>
#include <string>

#include "controller/transformation.hpp"
#include "scenario/scenario.hpp"
#include "tests/verification/verification_fixtures.hpp"
#include "verification/certificate.hpp"
#include "verification/nn_budget_omega.hpp"
#include "verification/obligations.hpp"
#include "verification/obligations_o8.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace omega_test_file {

using nlohmann::json;
using Catch::Matchers::Contains;

const Obligation& MildO8() {
  static const Obligation o = [] {
    Obligation out;
    out.id = out.recipe = recipe::kO8InvariantBox;
    out.inputs = fixtures::MildO8Inputs().ToJson();
    BnbOptions opt;
    opt.max_boxes = 20'000;
    opt.threads = 1;
    SearchO8(opt, &out);
    return out;
  }();
  return o;
}

/// The group of the mild case: the default plant with O8's damping, rho_M = `rho` N, the NN
/// as `nn` says, d_F = 1 N, no followers.
VehicleGroup MildGroup(double rho, bool nn) {
  VehicleGroup g;
  g.vehicles = {0};
  g.params.d22 = g.params.d33 = 1000;
  g.gains.rho_max = rho;
  g.gains.robust_enabled = true;
  g.gains.nn_enabled = nn;
  g.f_dist_bound = 1.0;
  return g;
}

/// O4.nn_budget of g over the mild Omega, with at most `max_boxes` boxes (the obligation's own
/// budget, 3000, by default).
Obligation NnBudgetOf(const VehicleGroup& g, long max_boxes = 1'000'000) {
  Obligation o = DescribeNnBudget(g, MildO8());
  BnbOptions opt;
  opt.threads = 1;
  opt.max_boxes = max_boxes;
  SearchNnBudget(opt, &o);
  return o;
}

/// rho_M = 106 N, d_F = 1 N: a budget of 105 N, below the mean-value bound on the whole of
/// Omega (109.0 N), so the search must split, and above the largest F_free found (75.3 N at a
/// corner).
const Obligation& MildProved() {
  static const Obligation o = NnBudgetOf(MildGroup(106.0, true));
  return o;
}

/// ||F_free|| over a box from the natural inclusion of its components alone.
Interval NaturalNorm(const OmegaModel& model, const Box& b) {
  const std::array<Interval, 3> F = FreeForceOnOmega(model, b);
  return sqrt(square(F[0]) + square(F[1]) + square(F[2]));
}

TEST_CASE("F_free on Omega's coordinates is the start states' F_free", "[verification][nn_budget][omega]") {
  const Scenario sc = LoadBuiltinScenario();
  const VehicleGroup& g = fixtures::DefaultInputs().groups.at(0);
  REQUIRE(g.start_forces.size() == 1);
  const std::vector<InitialCoreState> core = CalcInitialCoreStates(sc.fleet, sc.formation);
  const int leader = g.vehicles.at(0);
  REQUIRE(sc.formation.vehicles.at(static_cast<std::size_t>(leader)).leader < 0);
  const PlantState<double>& x = sc.fleet.at(static_cast<std::size_t>(leader)).initial;
  const ReferenceSample ref = EvalReference(sc.formation.reference, 0.0);
  const double chi = std::atan2(ref.velocity[1], ref.velocity[0]);
  const double rate = sc.formation.reference.kind == ReferenceConfig::Kind::kHelix
                          ? sc.formation.reference.angular_rate : 0.0;
  const InitialCoreState& c = core.at(static_cast<std::size_t>(leader));
  const std::vector<double> point{c.e[0], c.e[1], c.e[2], c.r[0], c.r[1], c.r[2],
                                  x[plant::kTheta], x[plant::kPsi] - chi, x[plant::kV], x[plant::kW],
                                  chi, std::hypot(ref.velocity[0], ref.velocity[1]), ref.velocity[2], rate};
  Obligation none;
  none.inputs = {{"e_bar", nullptr}, {"r_bar", nullptr}};
  const OmegaModel model = OmegaModel::FromJson(OmegaInputsJson(g, none));
  const std::array<double, 3> F = FreeForceOnOmega(model, point);
  for (int k = 0; k < 3; ++k) {
    CHECK(F[static_cast<std::size_t>(k)] == Approx(g.start_forces[0].value[k]).epsilon(1e-9).margin(1e-9));
  }
  CHECK(std::hypot(F[0], F[1], F[2]) > 1.0);  // a non-trivial point
}

TEST_CASE("O4.nn_budget is PROVED over Omega on a case built to hold", "[verification][nn_budget][omega]") {
  REQUIRE(MildO8().verdict == Verdict::kProved);
  const Obligation& o = MildProved();
  INFO(o.details.dump());
  REQUIRE(o.verdict == Verdict::kProved);
  const json& omega = o.claims.at("omega");
  REQUIRE(omega.at("available") == true);
  REQUIRE(omega.at("coordinates").size() == 14);
  const auto box = O8Claims::FromJson(MildO8().claims).box;
  CHECK(omega.at("coordinates")[6].at("name") == "theta");
  CHECK(NumberFrom(omega.at("coordinates")[6].at("lo")) == box[0][0]);
  CHECK(NumberFrom(omega.at("coordinates")[9].at("hi")) == box[3][1]);
  CHECK(NumberFrom(omega.at("coordinates")[0].at("hi")) == 0.02);
  const double sup = NumberFrom(o.claims.at("sup_bound").at("norm_upper"));
  const double best = NumberFrom(o.claims.at("best_point").at("norm_double"));
  CHECK(best <= sup);
  CHECK(sup < 105.0);
  // Neither inclusion on the whole of Omega proves it: the natural one gives 143.1 N, the
  // mean-value one 109.0 N; the search must split.
  const OmegaModel model = OmegaModel::FromJson(o.inputs.at("omega_inputs"));
  const Box whole = MakeOmega(o.inputs.at("omega_inputs")).AsBox();
  const double natural = NaturalNorm(model, whole).upper();
  const double mean_value = FreeForceNormOnOmega(model, whole).upper();
  CHECK(natural > 140.0);
  CHECK(mean_value < natural - 30.0);
  CHECK(mean_value > 105.0);
  CHECK(o.parts.at(0).result.leaves.size() > 1);
  CHECK(o.margin == Approx(105.0 - sup).margin(1e-6));
  CHECK_THAT(o.details.at("reason").get<std::string>(), Contains("W = 0 declared"));
  SECTION("a budget below the best point is not PROVED, and far below it REFUTED") {
    const Obligation low = NnBudgetOf(MildGroup(1.0 + 0.9 * best, true), 300);
    CHECK(low.verdict == Verdict::kInconclusive);
    CHECK(low.claims.at("sup_bound").is_object());
    CHECK(low.claims.at("best_point").at("refutes") == false);
    CHECK_THAT(low.details.at("reason").get<std::string>(), Contains("best point found"));
    const Obligation none = NnBudgetOf(MildGroup(1.0 + 0.5 * best, false), 300);  // no NN: no cover
    CHECK(none.verdict == Verdict::kRefuted);
    CHECK(none.claims.at("best_point").at("refutes") == true);
    CHECK(none.margin < 0.0);
  }
}

TEST_CASE("the bound over Omega encloses F_free at Omega's corners, and the best midpoint does not reach them",
          "[verification][nn_budget][omega]") {
  const Obligation& o = MildProved();
  const double sup = NumberFrom(o.claims.at("sup_bound").at("norm_upper"));
  const double best = NumberFrom(o.claims.at("best_point").at("norm_double"));
  const OmegaModel model = OmegaModel::FromJson(o.inputs.at("omega_inputs"));
  const Box omega = MakeOmega(o.inputs.at("omega_inputs")).AsBox();
  // Every corner of the ten coordinates of non-zero width (e, r, theta, beta, v, w).
  double corners = 0.0;
  for (int mask = 0; mask < 1024; ++mask) {
    Point x = Midpoint(omega);
    for (int d = 0; d < 10; ++d) {
      x[static_cast<std::size_t>(d)] = (mask >> d) & 1 ? omega[static_cast<std::size_t>(d)].upper()
                                                       : omega[static_cast<std::size_t>(d)].lower();
    }
    corners = std::max(corners, FreeForceNormOnOmega(model, x));
  }
  CHECK(corners <= sup);
  // The largest value at the leaves' midpoints falls short of the corners: a bound taken from
  // point evaluations instead of the enclosure would not be one.
  CHECK(best < corners);
}

TEST_CASE("the checker re-derives Omega, the sup bound and the best point", "[verification][nn_budget][omega]") {
  VerifyResult result;
  result.obligations = {MildO8(), MildProved()};
  json cert = MakeCertificate(result, {"mild", "0", "test", UtcTimestamp(), ""});
  {
    const CheckReport report = CheckCertificate(cert);
    INFO(json(report.problems).dump());
    CHECK(report.Accepted());
  }
  json& ob = cert.at("obligations")[1];
  REQUIRE(ob.at("id") == "O4.nn_budget");
  SECTION("a forged Omega") {
    ob["claims"]["omega"]["coordinates"][8]["hi"] = 0.001;
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
  SECTION("a forged Omega in the inputs is another domain: its tree no longer fits or its claims differ") {
    ob["inputs"]["omega_inputs"]["e_bar"] = 0.5;
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
  SECTION("a forged sup bound") {
    ob["claims"]["sup_bound"]["norm_upper"] = 1.0;
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
  SECTION("a forged best point (a witness)") {
    ob["claims"]["best_point"]["norm_double"] = 1e4;
    ob["claims"]["best_point"]["refutes"] = true;
    ob["verdict"] = "REFUTED";
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
}

TEST_CASE("O4.nn_budget on the default: Omega not available, INCONCLUSIVE with the start numbers",
          "[verification][nn_budget][omega]") {
  json cert = fixtures::DefaultCertificate();
  const json& ob = fixtures::Entry(cert, "O4.nn_budget");
  CHECK(ob.at("verdict") == "INCONCLUSIVE");
  CHECK(ob.at("claims").at("omega").at("available") == false);
  CHECK_THAT(ob.at("claims").at("omega").at("reason").get<std::string>(), Contains("level box"));
  CHECK(ob.at("parts").empty());
  const std::string reason = ob.at("details").at("reason").get<std::string>();
  CHECK_THAT(reason, Contains("the start points give ||F_free|| >= ") && Contains("Omega not available"));
}


// ---- O3.comp: the compensated law's torque over Omega (docs/theory.md §4.10, §6.3) ----

/// The mild case's group with the compensation and the plant as its nominal model.
VehicleGroup MildCompensatedGroup() {
  VehicleGroup g = MildGroup(197.0, true);
  g.compensation = true;
  g.nominal = g.params;
  return g;
}

Obligation O3CompOf(int k, double base, long max_boxes = 1'000'000) {
  Obligation o = DescribeO3Comp(MildCompensatedGroup(), MildO8(), k, CompensationBase{base, "O3.tau_u"});
  BnbOptions opt;
  opt.threads = 1;
  opt.max_boxes = max_boxes;
  SearchO3Comp(opt, &o);
  return o;
}

TEST_CASE("O3.comp bounds |J^T F_hat| over Omega: PROVED with room, INCONCLUSIVE without, never REFUTED",
          "[verification][o3][omega]") {
  const Obligation o = O3CompOf(0, 50.0);  // tau_bar_u = 300 N: 250 N of room
  INFO(o.details.dump());
  REQUIRE(o.verdict == Verdict::kProved);
  const double sup = NumberFrom(o.claims.at("sup_bound").at("abs_upper"));
  CHECK(sup <= 250.0);
  CHECK(o.margin == Approx(250.0 - sup).margin(1e-6));
  // The bound holds at random points of Omega (F_hat by the one formula, J's first column).
  const OmegaModel model = OmegaModel::FromJson(o.inputs.at("omega_inputs"));
  const Box omega = MakeOmega(o.inputs.at("omega_inputs")).AsBox();
  std::uint64_t state = 12345;
  auto uniform = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  double most = 0.0;
  for (int n = 0; n < 500; ++n) {
    Point x;
    for (const Interval& c : omega) x.push_back(c.lower() + uniform() * (c.upper() - c.lower()));
    const std::array<double, 3> F = FreeForceOnOmega(model, x);
    const Mat3<double> t1 = CalcRotationT1(x[6], x[7] + x[10]);
    most = std::max(most, std::fabs(t1(0, 0) * F[0] + t1(1, 0) * F[1] + t1(2, 0) * F[2]));
  }
  CHECK(most > 1.0);  // a non-trivial torque
  CHECK(most <= sup);
  SECTION("no room: INCONCLUSIVE with the bound and the best point, not REFUTED") {
    const Obligation tight = O3CompOf(0, 299.0, 300);
    CHECK(tight.verdict == Verdict::kInconclusive);
    CHECK(NumberFrom(tight.claims.at("best_point").at("abs_double")) > 1.0);
    CHECK_THAT(tight.details.at("reason").get<std::string>(), Contains("no refutation from their sum"));
  }
  SECTION("without a PROVED O3 channel there is nothing to add to") {
    Obligation none = DescribeO3Comp(MildCompensatedGroup(), MildO8(), 1, CompensationBase{});
    SearchO3Comp(BnbOptions{}, &none);
    CHECK(none.verdict == Verdict::kInconclusive);
    CHECK(none.parts.empty());
    CHECK_THAT(none.details.at("reason").get<std::string>(), Contains("neither O3.tau_q nor O3.joint_q"));
  }
  SECTION("the checker re-derives it and rejects a forged bound or verdict") {
    VerifyResult result;
    result.obligations = {MildO8(), o};
    json cert = MakeCertificate(result, {"mild", "0", "test", UtcTimestamp(), ""});
    {
      const CheckReport report = CheckCertificate(cert);
      INFO(json(report.problems).dump());
      CHECK(report.Accepted());
    }
    json& ob = cert.at("obligations")[1];
    json forged = cert;
    forged.at("obligations")[1]["claims"]["sup_bound"]["abs_upper"] = 1.0;
    CHECK_FALSE(CheckCertificate(forged).Accepted());
    ob["inputs"]["base_sup"] = 299.0;  // less room than the tree proves: its leaves fail
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
}

}  // namespace omega_test_file
}  // namespace verification
}  // namespace auvform
