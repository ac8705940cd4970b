/// @file
/// tune's constraint model (tuning/tune_problem.hpp) against the verification, re-run from
/// scratch on the configuration of the inner solve's optimum on the default scenario at its
/// own L, with the functions `auvform verify` runs (RunO3, RunO4, RunNnBudget):
///   - e_∞, the level and the rate against O4's e_∞, V̄* and α(V̄*);
///   - each sat_k row's sup|τ_c,k| against O3.joint_k's attained and certified sup;
///   - each nn_budget_start_p row's F_free,p(λ) = a_p + B_p λ against O4.nn_budget's F_free at
///     that start state, and the row against the slack it gives.
/// Where the model is exact (the sup of §4.8, F_free affine in λ, the §5.7 formulas at the
/// root of α(V̄)V̄ = c) the agreement is tight; O3's certified sup is an upper bound from its
/// branch and bound, so that one is one-sided. A constant scaled by 1 % in the model breaks it.
/// Also: the multi-start keeps the best feasible end, deterministically; O3 refutes H_sat
/// exactly where a joint channel is REFUTED.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "tests/common/cli_support.hpp"
#include "tuning/search.hpp"
#include "tuning/tune.hpp"
#include "verification/inputs.hpp"
#include "verification/obligations.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace tuning {
namespace tune_agreement_test_file {

/// The verification of a configuration from scratch: one vehicle group's O3, O4, O4.nn_budget.
struct Verified {
  std::vector<verification::Obligation> o3;
  verification::Obligation o4;
  verification::Obligation nn_budget;
};

/// Without O3 (`with_o3` false) `o3` stays empty: O4's e_∞, V̄* and α(V̄*) do not depend on
/// O3's verdicts (they only decide O4's), and O4.nn_budget does not read O3.
Verified VerifyFromScratch(const Scenario& sc, const TuneResult& r, bool with_o3 = true) {
  Scenario tuned = sc;
  tuned.formation.vehicles = r.tuned;
  const auto in = verification::MakeVerificationInputs(tuned.fleet, tuned.formation, tuned.integrator.theta_max);
  REQUIRE(in.groups.size() == 1);
  const auto& group = in.groups[0];
  Verified v;
  verification::BnbOptions bnb;
  bnb.time_budget = 2.0;
  if (with_o3) v.o3 = verification::RunO3(in, group, bnb);
  bool joint_proved = true;
  for (const auto& o : v.o3) {
    if (o.recipe == verification::recipe::kO3Joint) joint_proved = joint_proved && o.verdict == Verdict::kProved;
  }
  v.o4 = verification::RunO4(group, joint_proved);
  v.nn_budget = verification::RunNnBudget(group);
  return v;
}

/// The solve's design point as a variable vector (tune_problem.hpp's order), aux included.
Eigen::VectorXd PointOf(const TuneResult& r) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(var::kCount);
  for (const auto& p : r.parameters) {
    if (p.variable >= 0) x[p.variable] = p.new_value;
  }
  x[var::kLevel] = r.level;
  x[var::kRate] = r.rate;
  x[var::kBound] = r.design_e_inf;
  return x;
}

/// How far the model at (x, k) is from the verification, each as a relative gap; the
/// tolerances the test holds them to are in the TEST_CASE.
struct Gaps {
  double e_inf{0.0};          ///< |t − max_k e_∞,k(O4)| / e_∞
  double level{0.0};          ///< |v − V̄*| / V̄*
  double rate{0.0};           ///< |a − α(V̄*)| / α
  double sup_attained{0.0};   ///< max_k |sup_model,k − attained_k| / attained_k
  double sup_certified{0.0};  ///< max_k (certified_k − sup_model,k) / sup_model,k (≥ 0 expected)
  double sup_below{0.0};      ///< max_k (sup_model,k − certified_k) / sup_model,k (≤ 0 expected)
  double f_free{0.0};         ///< max_p ‖F_model,p − F_free,p‖ / ‖F_free,p‖
  double budget_row{0.0};     ///< |min_p (row_p + m ‖F_p‖) − O4.nn_budget's margin| / (1 + |margin|)
  int start_points{0};
};

Gaps GapsOf(const Eigen::VectorXd& x, const TuneConstants& k, const Verified& v) {
  Gaps g;
  const verification::O4Claims c4 = verification::O4Claims::FromJson(v.o4.claims);
  REQUIRE(c4.e_inf.has_value());
  REQUIRE(c4.alpha_star.has_value());
  REQUIRE(c4.v_bar_star.has_value());
  double e = 0.0;
  for (const auto& ek : *c4.e_inf) e = std::max(e, ek.hi);
  g.e_inf = std::fabs(x[var::kBound] - e) / e;
  g.level = std::fabs(x[var::kLevel] - *c4.v_bar_star) / *c4.v_bar_star;
  g.rate = std::fabs(x[var::kRate] - c4.alpha_star->hi) / c4.alpha_star->hi;
  g.sup_below = -1.0;
  for (const auto& o : v.o3) {
    if (o.recipe != verification::recipe::kO3Joint) continue;
    const int ch = o.id == "O3.joint_u" ? 0 : o.id == "O3.joint_q" ? 1 : 2;
    const verification::O3Claims c3 = verification::O3Claims::FromJson(o.claims);
    const double model = TorqueSup(x, k, ch);
    g.sup_attained = std::max(g.sup_attained, std::fabs(model - c3.attained) / c3.attained);
    g.sup_certified = std::max(g.sup_certified, (c3.certified_sup - model) / model);
    g.sup_below = std::max(g.sup_below, (model - c3.certified_sup) / model);
  }
  Eigen::VectorXd rows;
  EvalConstraints(x, k, &rows);
  const std::vector<std::string> names = ConstraintNames();
  const auto first = std::find(names.begin(), names.end(), "nn_budget_start_0") - names.begin();
  const auto& points = v.nn_budget.inputs.at("start_forces");
  g.start_points = static_cast<int>(points.size());
  REQUIRE(k.start_points == std::min<int>(g.start_points, TuneConstants::kStartPoints));
  double least = 1e300;
  for (int p = 0; p < k.start_points; ++p) {
    Eigen::Vector3d model, verified;
    for (int r = 0; r < 3; ++r) {
      model[r] = k.start_a[p][r];
      for (int j = 0; j < 3; ++j) model[r] += k.start_b[p][r][j] * x[var::kLambda + j];
      verified[r] = points[static_cast<std::size_t>(p)].at("F_free_double")[static_cast<std::size_t>(r)].get<double>();
    }
    g.f_free = std::max(g.f_free, (model - verified).norm() / verified.norm());
    least = std::min(least, rows[first + p] + k.rho_margin * model.norm());
  }
  g.budget_row = std::fabs(least - v.nn_budget.margin) / (1.0 + std::fabs(v.nn_budget.margin));
  return g;
}

}  // namespace tune_agreement_test_file

using namespace tune_agreement_test_file;  // NOLINT(build/namespaces)

TEST_CASE("tune's constraint model agrees with O3, O4 and O4.nn_budget at its optimum, re-verified from scratch",
          "[tuning]") {
  Scenario sc = LoadBuiltinScenario(std::nullopt);
  sc.tune.starts = 1;  // the model is what is tested, not the search
  const TuneConstants k = ConstantsOf(sc, 0.0);
  const TuneResult r = SolveAtL(sc, k);
  INFO(r.ipopt_status);
  REQUIRE((r.solved && r.feasible));
  const Verified v = VerifyFromScratch(sc, r);
  TuneConstants at = k;
  at.branch = r.constants.branch;
  const Eigen::VectorXd x = PointOf(r);
  const Gaps g = GapsOf(x, at, v);
  WARN("branch " << at.branch << ": e_inf " << r.design_e_inf << " m; gaps e_inf " << g.e_inf << ", level "
                 << g.level << ", rate " << g.rate << ", sup attained " << g.sup_attained << ", sup certified "
                 << g.sup_certified << ", F_free " << g.f_free << ", budget row " << g.budget_row << " ("
                 << g.start_points << " start points)");
  CHECK(g.start_points >= 1);
  // Exact formulas at the root of α(V̄)V̄ = c: only Ipopt's tolerances (tol 1e-10, constraint
  // tolerance 1e-9 on rows of the scale of c) separate the solve's t, v, a from O4's (measured
  // 9e-10, 1.2e-8, 6e-10).
  CHECK(g.e_inf < 1e-6);
  CHECK(g.level < 1e-6);
  CHECK(g.rate < 1e-6);
  // The sup of §4.8 is exact: O3's attained value is the same function at its best attitude
  // (measured 2e-16). Its certified sup is a branch-and-bound upper bound: never below the
  // model, above it by the search's gap (measured 1e-6).
  CHECK(g.sup_attained < 1e-9);
  CHECK(g.sup_below <= 1e-12);
  CHECK(g.sup_certified < 1e-4);
  // F_free is affine in λ, so a_p + B_p λ is F_free up to rounding (measured 0), and the row
  // is O4.nn_budget's slack less the margin term (measured 4e-13).
  CHECK(g.f_free < 1e-9);
  CHECK(g.budget_row < 1e-9);

  SECTION("a constant of a row scaled by 1 % shows") {
    TuneConstants wrong = at;
    wrong.L *= 1.01;  // the moment arm of sat_q and sat_r
    CHECK(GapsOf(x, wrong, v).sup_attained > 1e-3);
    wrong = at;
    for (auto& row : wrong.start_b[0]) {
      for (double& b : row) b *= 1.01;  // ∂F_free/∂λ of nn_budget_start_0
    }
    CHECK(GapsOf(x, wrong, v).f_free > 1e-4);
    CHECK(GapsOf(x, wrong, v).budget_row > 1e-6);
    wrong = at;
    wrong.m2 *= 0.99;  // the k_d rate row's inertia bound: the solve's rate no longer O4's
    // Solved from the model's optimum (a warm start, about a third of the time of a start
    // from the scenario's values): it must move to the optimum of the wrong row. Re-verified
    // by O4 from scratch; O3, whose sups this check does not read, is left out.
    const TuneResult re = SolveAtL(sc, wrong, &r);
    REQUIRE((re.solved && re.feasible));
    CHECK(re.winning_start == "warm");
    const Gaps shifted = GapsOf(PointOf(re), wrong, VerifyFromScratch(sc, re, false));
    WARN("m2 scaled by 0.99: gaps e_inf " << shifted.e_inf << ", rate " << shifted.rate);
    CHECK(std::max(shifted.e_inf, shifted.rate) > 1e-4);
  }
}

TEST_CASE("the inner multi-start keeps the best feasible end and is deterministic", "[tuning]") {
  Scenario sc = LoadBuiltinScenario(std::nullopt);
  sc.tune.starts = 1;
  const TuneResult one = SolveAtL(sc, 0.0);
  sc.tune.starts = 3;
  const TuneResult three = SolveAtL(sc, 0.0, &one);
  const TuneResult again = SolveAtL(sc, 0.0, &one);
  REQUIRE((one.solved && one.feasible && three.solved && three.feasible));
  CHECK(one.starts == 1);
  CHECK(one.winning_start == "scenario");
  CHECK(three.starts == 3);
  CHECK(three.feasible_starts >= 1);
  CHECK(three.winning_start != "none");
  // The single start is one of the three: the best of three is no worse.
  CHECK(three.design_e_inf <= one.design_e_inf * (1.0 + 1e-9));
  CHECK(again.design_e_inf == three.design_e_inf);
  CHECK(again.winning_start == three.winning_start);
}

TEST_CASE("O3 refutes H_sat in the outer search exactly where an O3.joint channel is REFUTED", "[tuning]") {
  const std::string dir = std::string(AUVFORM_SOURCE_DIR) + "/scenarios/";
  const Scenario refuted = LoadScenarioFile(dir + "paper_default.yaml", std::nullopt);
  const Scenario proved = LoadScenarioFile(dir + "o3_proved.yaml", std::nullopt);
  auto inputs = [](const Scenario& s) {
    return verification::MakeVerificationInputs(s.fleet, s.formation, s.integrator.theta_max);
  };
  const SaturationRefutation bad = RefutedSaturation(inputs(refuted));
  INFO(bad.id << " by " << bad.excess << " " << bad.unit);
  CHECK(bad.excess > 0.0);
  CHECK(bad.id.rfind("O3.joint_", 0) == 0);
  CHECK_FALSE(bad.unit.empty());
  CHECK(RefutedSaturation(inputs(proved)).excess == 0.0);
}

}  // namespace tuning
}  // namespace auvform
