// Typed obligation results (verification/results.hpp): every struct
// survives ToJson → FromJson unchanged, a renamed or missing key fails at parse time with
// the key named, and the typed views of a stored obligation refuse another recipe.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "verification/obligation.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace results_test_file {

using nlohmann::json;

O3Inputs SampleO3Inputs() {
  O3Inputs in;
  in.theta_max = 1.2;
  in.L = 0.8;
  in.channel = 2;
  in.variant = "joint";
  in.tau_limit = 150.0;
  in.kp = {5.0, 6.0, 7.0};
  in.kd = {8.0, 9.0, 10.0};
  in.w_max = 20.0;
  in.hidden = 10;
  in.rho_max = 60.0;
  in.nn_enabled = true;
  in.robust_enabled = false;
  return in;
}

O4Claims SampleO4Claims(bool with_bounds) {
  O4Claims c;
  c.c = {1.5, 1.75};
  c.threshold = {2.0, 2.25};
  c.criterion = Tribool::kTrue;
  c.v_bar0 = {3.0, 3.5};
  c.m1 = {10.0, 10.5};
  c.m2 = {40.0, 41.0};
  if (with_bounds) {
    c.v_bar_star = 4.0;
    c.v_bar = std::numeric_limits<double>::infinity();  // stored as "inf"
    c.level_certified = true;
    c.alpha = IntervalClaim{0.1, 0.2};
    c.e_bar = IntervalClaim{0.3, 0.4};
    c.r_bar = IntervalClaim{0.5, 0.6};
    c.r_inf = IntervalClaim{0.7, 0.8};
    c.e_inf = std::array<IntervalClaim, 3>{IntervalClaim{1, 2}, IntervalClaim{3, 4}, IntervalClaim{5, 6}};
  }
  return c;
}

void RequireSame(const IntervalClaim& a, const IntervalClaim& b) {
  REQUIRE(a.lo == b.lo);
  REQUIRE(a.hi == b.hi);
}

TEST_CASE("O3 inputs, claims, details and witness round-trip through JSON", "[verification][results]") {
  const O3Inputs in = SampleO3Inputs();
  const O3Inputs back = O3Inputs::FromJson(in.ToJson());
  REQUIRE(back.ToJson() == in.ToJson());
  REQUIRE(back.channel == 2);
  REQUIRE(back.variant == "joint");
  REQUIRE(back.kd[2] == 10.0);
  REQUIRE_FALSE(back.robust_enabled);

  O3Claims c;
  c.certified_sup = 120.5;
  c.attained = 119.25;
  c.attained_lower = 119.0;
  c.attained_attitude = {0.25, -1.5};
  const O3Claims cb = O3Claims::FromJson(c.ToJson());
  REQUIRE(cb.certified_sup == 120.5);
  REQUIRE(cb.attained_attitude[1] == -1.5);

  O3Details d;
  d.tau_limit = 150;
  d.sup_certified = true;
  d.certified_sup = 120.5;
  d.attained = 119.25;
  d.tightness = 119.25 / 120.5;
  d.weights_T = {1, 2, 3};
  d.nn_ball = 4;
  d.crude_closed_form = 5;
  REQUIRE(O3Details::FromJson(d.ToJson()).ToJson() == d.ToJson());

  O3Witness w;
  w.attitude = {0.5, 0.25};
  w.tau_zeta = {1, -2, 3};
  w.tau_c = 200;
  w.attained_lower = 199.5;
  REQUIRE(O3Witness::FromJson(w.ToJson()).ToJson() == w.ToJson());
}

TEST_CASE("O4 claims keep exactly the optional bounds they have", "[verification][results]") {
  for (const bool with_bounds : {false, true}) {
    const O4Claims c = SampleO4Claims(with_bounds);
    const json j = c.ToJson();
    const O4Claims back = O4Claims::FromJson(j);
    REQUIRE(back.ToJson() == j);
    RequireSame(back.c, c.c);
    REQUIRE(back.criterion == Tribool::kTrue);
    REQUIRE(back.HasUltimateBounds() == with_bounds);
    REQUIRE(j.contains("e_inf") == with_bounds);
    if (with_bounds) {
      REQUIRE(j.at("v_bar") == "inf");
      REQUIRE(std::isinf(*back.v_bar));
      RequireSame((*back.e_inf)[2], IntervalClaim{5, 6});
    }
  }
  O4Details d;
  d.reason = "criterion fails";
  d.double_figures.c = 1;
  d.double_figures.threshold = 2;
  d.double_figures.v_bar0 = 3;
  d.double_figures.e_inf = std::array<double, 3>{4, 5, 6};
  const O4Details db = O4Details::FromJson(d.ToJson());
  REQUIRE(db.reason == "criterion fails");
  REQUIRE(db.note.empty());
  REQUIRE((*db.double_figures.e_inf)[1] == 5);
  REQUIRE_FALSE(db.double_figures.v_bar.has_value());
}

TEST_CASE("O7 inputs, levels and replay round-trip through JSON", "[verification][results]") {
  O7Inputs in;
  in.axis = "y";
  in.kp = 5;
  in.kd = 6;
  in.lambda = 0.5;
  in.d_bar = 35.87;
  in.mass_m2 = 240;
  in.mass_m1 = 120;
  in.e_box = 2;
  in.r_box = 3;
  const O7Inputs ib = O7Inputs::FromJson(in.ToJson());
  REQUIRE(ib.ToJson() == in.ToJson());
  REQUIRE(ib.MassOf("m1") == 120);
  REQUIRE(ib.MassOf("m2") == 240);

  O7Claims c;
  c.m2 = {25.06, 40.0, 1.239, "", true};
  c.m1 = {12.5, 20.0, 0.711, "time budget", false};
  const O7Claims cb = O7Claims::FromJson(c.ToJson());
  REQUIRE(cb.ToJson() == c.ToJson());
  REQUIRE(cb.Of("m2").certified);
  REQUIRE(cb.Of("m1").bisection_cut_short == "time budget");
  REQUIRE_FALSE(c.ToJson().at("m2").contains("bisection_cut_short"));

  const O7Replay r{2.0, 0.0, -40.0, 0.01, 100000, 55.0, 1.5};
  REQUIRE(O7Replay::FromJson(r.ToJson()).ToJson() == r.ToJson());
}

TEST_CASE("a renamed or missing claim fails when it is read, naming the key", "[verification][results]") {
  json j = SampleO4Claims(true).ToJson();
  j["c_upper"] = j.at("c");
  j.erase("c");
  REQUIRE_THROWS_WITH(O4Claims::FromJson(j), Catch::Contains("'c'"));
  json o7 = O7Claims{}.ToJson();
  o7.at("m1").erase("error_bound");
  REQUIRE_THROWS_WITH(O7Claims::FromJson(o7), Catch::Contains("error_bound"));
  json bad_interval = SampleO4Claims(false).ToJson();
  bad_interval["threshold"] = 2.0;  // a number where [lo, hi] belongs
  REQUIRE_THROWS_AS(O4Claims::FromJson(bad_interval), std::invalid_argument);
}

TEST_CASE("a stored obligation gives the typed view of its own recipe only", "[verification][results]") {
  Obligation o;
  o.id = "O3.tau_r";
  o.recipe = recipe::kO3Joint;
  o.verdict = Verdict::kRefuted;
  o.margin = -50.0;
  o.margin_unit = "N*m";
  o.inputs = SampleO3Inputs().ToJson();
  O3Claims claims;
  claims.certified_sup = 201;
  claims.attained = 200;
  claims.attained_lower = 199.5;
  claims.attained_attitude = {0.5, 0.25};
  o.claims = claims.ToJson();
  O3Witness w;
  w.attitude = {0.5, 0.25};
  w.tau_c = 200;
  w.attained_lower = 199.5;
  o.witness = w.ToJson();
  const StoredObligation s = StoredObligationFrom(ToJson(o, 0));
  REQUIRE(s.IsO3());
  REQUIRE(s.IsUngroupedO3());
  REQUIRE(s.verdict == Verdict::kRefuted);
  REQUIRE(s.margin == -50.0);
  REQUIRE(s.o3_inputs().tau_limit == 150.0);
  REQUIRE(s.o3_claims().attained == 200);
  REQUIRE(s.o3_witness()->tau_c == 200);
  REQUIRE_THROWS_WITH(s.o4_claims(), Catch::Contains("not an O4 obligation"));
  REQUIRE_THROWS_WITH(s.o7_inputs(), Catch::Contains("not an O7 obligation"));
  REQUIRE_FALSE(s.Part("m2").has_value());

  o.id = "O3.tau_r/followers";
  REQUIRE_FALSE(StoredObligationFrom(ToJson(o, 0)).IsUngroupedO3());
}

}  // namespace results_test_file
}  // namespace verification
}  // namespace auvform
