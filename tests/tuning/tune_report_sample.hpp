#pragma once
/// @file
/// A complete typed tune.json (tuning/tune_report.hpp) for the tests: a tuned configuration
/// with a sweep of three weightings, a marked scenario without a certified e_inf, and the
/// other shapes of the file (no certified configuration, none that counts).

#include <limits>
#include <string>

#include "tuning/tune_report.hpp"

namespace auvform {
namespace test {

inline tuning::CandidateReport SampleCandidate(double e_inf, double late) {
  tuning::CandidateReport c;
  c.z = {{"kp_scale", 1.25}, {"lambda_scale", 0.5}, {"epsilon", 0.05}};
  c.certified = true;
  c.certified_e_inf_m = e_inf;
  c.ran = true;
  c.fail_time_s = std::numeric_limits<double>::quiet_NaN();
  c.late_error_m = late;
  c.seconds = 0.75;
  return c;
}

inline tuning::SolveReport SampleSolve() {
  tuning::SolveReport s;
  s.ipopt_status = "Solve_Succeeded";
  s.iterations = 31;
  s.solved = s.feasible = true;
  s.solve_seconds = 0.125;
  s.design_e_inf_m = 0.09;
  s.design_level_J = 12.5;
  s.design_rate_per_s = 0.02;
  s.c_W = 0.25;
  s.inner_starts = 3;
  s.inner_feasible_ends = 4;
  s.inner_winning_start = "warm";
  s.constants.d_f = 35.87;
  s.parameters = {{"L", -1, 1.0, 0.7, true, 0.5, 2.0, -1}, {"kp", 1, 40.0, 36.5, false, 1.0, 200.0, 1}};
  s.constraint_slacks = {{"sat_u", 0.01}, {"rho", 0.5}};
  return s;
}

/// Tuned, with a sweep: the numbers the report's table and the Pareto figure show.
inline tuning::TuneReport SampleTuneReport() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  tuning::TuneReport r;
  r.scenario = "demo";
  r.scenario_sha256 = "ab12";
  r.objective = "certified";
  r.seed = 7;
  r.w_star_fitted_before = 1.5e6;
  r.w_star_floor_argument = "the least achievable sup|tau_c,u| is 2e7";
  r.solve = SampleSolve();
  tuning::SearchStage s;
  s.solve_point = SampleCandidate(0.1, 0.5);
  s.search = {{"kp", "lambda", "epsilon"}, 1.0, "the solve's point keeps A0: no search needed", 1, std::nullopt,
              std::string("every evaluation of the search and the sweep")};
  tuning::SweepReport sweep;
  sweep.weights_from_certified_to_tracking = 3;
  sweep.evaluations = 2;
  sweep.evaluated = {{0.1, 0.5}, {0.4, 0.2}};
  sweep.front = {SampleCandidate(0.1, 0.5), SampleCandidate(0.4, 0.2)};
  sweep.optima = {{1.0, "XTOL_REACHED", 2, 1.5, SampleCandidate(0.1, 0.5)},
                  {0.5, "MAXEVAL_REACHED", 1, 0.5, SampleCandidate(0.4, 0.2)},
                  {0.0, "MAXEVAL_REACHED", 0, 0.25, SampleCandidate(0.4, 0.2)}};
  sweep.marks = {{"paper_default", "scenarios/paper_default.yaml", nan, 0.2}};
  sweep.figure = tuning::SweepReport::FigureOutcome{std::nullopt, "gnuplot not found"};
  s.sweep = sweep;
  r.searched = s;
  tuning::TunedStage t;
  t.chosen = SampleCandidate(0.1, 0.5);
  t.chosen_solve = SampleSolve();
  t.chosen_solve.rho_margin_left_for_eps_N_N = 0.75;
  t.tuned_yaml = "out/tune/tuned.yaml";
  t.verify.obligations = {{"O3.joint_q", "PROVED", "PROVED", {}, ""},
                          {"O4.ultimate_bound", "PROVED", "PROVED given A_NN, A0", {{"A_NN", "ASSUMED"}, {"A0", "ASSUMED"}}, ""}};
  t.verify.certified_e_inf_m = 0.1;
  t.simulate.late_error_max_m = 0.5;
  t.simulate.saturation_events = 3;
  t.simulate.w_star_within_W_M = false;
  t.simulate.envelope_first_violation_s = nan;
  t.simulate.bound = tuning::SimulateReport::BoundCheck{2.9, true};
  t.adversary.run = true;
  t.adversary.J_star_m2 = 2.5;
  t.adversary.ipopt_status = "Maximum_Iterations_Exceeded";
  t.adversary.max_iter = 10;
  t.adversary.iterations = 10;
  t.adversary.how = "Ipopt, one start";
  t.goal = tuning::GoalReport::Of(tuning::kTuneGoal, t.verify, t.simulate);
  t.wall_seconds = 12.5;
  r.tuned = t;
  return r;
}

}  // namespace test
}  // namespace auvform
