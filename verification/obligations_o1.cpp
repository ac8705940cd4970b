// O1: the scalar lemmas of theory §5/§6, proved by interval branch and bound over a
// bounded core, with tails |x| ≥ X closed by monotonicity and the degenerate points
// (where both sides vanish or meet) closed by Taylor-form or monotonicity handlers.
#include <cmath>
#include <limits>

#include "lyapunov/bounds.hpp"
#include "verification/obligations.hpp"
#include "verification/predicate_util.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"
#include "verification/split_tree.hpp"

namespace auvform {
namespace verification {
namespace {

using nlohmann::json;
constexpr double kTailStart = 20.0;

Box Line(double lo, double hi) { return Box{Interval(lo, hi)}; }

/// core [−X, X] by branch and bound, tails [X, ∞) and (−∞, −X] by `tail` (even claims).
std::vector<PartSpec> WithTails(const Predicate& core, const Predicate& tail, double x) {
  return {{"core", Line(-x, x), core}, {"tail+", Line(x, kInf), tail}, {"tail-", Line(-kInf, -x), tail}};
}

/// min |x| over a tail box (both tails are handled through the evenness of the claims).
template <class I>
double TailStart(const std::vector<I>& b) { return abs(b[0]).lower(); }

/// Claim holds on all of a tail from its value at the start: s ≥ bound_at_start.
template <class I>
BoxVerdict TailFrom(const I& bound_at_start, const char* term) {
  return NonNegative(I(bound_at_start.lower(), kInf), term);
}

// Each predicate is written once, generic over the interval type I (Interval for the
// search, ArbInterval for the checker's second evaluation; SetEvaluate/SetTangent).

// ---- O1.xtanhx: x tanh x ≥ 0 --------------------------------------------------------
std::vector<PartSpec> XTanhXParts(const json& in, const json&) {
  Predicate core;
  SetEvaluate(&core, [](auto tag) {
    using I = typename decltype(tag)::type;
    return [](const std::vector<I>& b) { return NonNegative(b[0] * tanh(b[0]), "x tanh x"); };
  });
  core.point_slack = [](const Point& p) { return p[0] * std::tanh(p[0]); };
  // Near 0: x tanh x = x² · (tanh x / x) with tanh x / x ∈ [1 − δ²/3, 1] (Taylor form).
  SetTangent(&core, [](auto tag) {
    using I = typename decltype(tag)::type;
    return [](const std::vector<I>& b) -> std::optional<BoxVerdict> {
      if (!ContainsZero(b[0]) || b[0].mag() > 1.0) return std::nullopt;
      return NonNegative(square(b[0]) * TanhOverX<I>(b[0].mag()), "x² tanh(x)/x");
    };
  });
  Predicate tail;  // x tanh x is even and increasing in |x|: ≥ X tanh X on |x| ≥ X > 0
  SetEvaluate(&tail, [](auto tag) {
    using I = typename decltype(tag)::type;
    return [](const std::vector<I>& b) {
      const I a(TailStart(b));
      if (!(a.lower() > 0)) return BoxVerdict{Tribool::kUnknown, 0.0, "tail start must be > 0"};
      return TailFrom(a * tanh(a), "X tanh X");
    };
  });
  return WithTails(core, tail, in.at("tail_start").get<double>());
}

// ---- O1.lncosh: ln cosh x ≥ ½ tanh²x -------------------------------------------------
std::vector<PartSpec> LogCoshParts(const json& in, const json&) {
  Predicate core;
  SetEvaluate(&core, [](auto tag) {
    using I = typename decltype(tag)::type;
    return [](const std::vector<I>& b) {
      const I natural = math::LogCosh(b[0]) - I(0.5) * square(tanh(b[0]));
      // g is even and increasing in |x| (g' = tanh³x, sign of x; checked on the box): on a
      // box off 0 it is at least g at the end nearest 0, evaluated as a point interval.
      const I u = abs(b[0]);
      const I t = tanh(u);
      if (u.lower() > 0.0 && (t * t * t).lower() >= 0.0) {
        const I a(u.lower());
        const I at_end = math::LogCosh(a) - I(0.5) * square(tanh(a));
        return NonNegative(I(std::max(natural.lower(), at_end.lower()), natural.upper()),
                           "ln cosh x - tanh^2(x)/2");
      }
      return NonNegative(natural, "ln cosh x - tanh^2(x)/2");
    };
  });
  core.point_slack = [](const Point& p) {
    return math::LogCosh(p[0]) - 0.5 * std::tanh(p[0]) * std::tanh(p[0]);
  };
  // g = ln cosh − ½tanh², g(0) = 0, g' = tanh³ has the sign of x: on each side of 0,
  // g(x) = g'(ξ)·x with ξ between 0 and x, a product of two same-sign enclosures.
  SetTangent(&core, [](auto tag) {
    using I = typename decltype(tag)::type;
    return [](const std::vector<I>& b) -> std::optional<BoxVerdict> {
      if (!ContainsZero(b[0]) || b[0].mag() > 1.0) return std::nullopt;
      const I pos(0.0, b[0].upper()), neg(b[0].lower(), 0.0);
      // tanh has the sign of its argument; the outward widening of tanh(0) must not add a
      // sliver of the other sign.
      const I tp = Intersect(tanh(pos), I(0.0, 1.0));
      const I tn = Intersect(tanh(neg), I(-1.0, 0.0));
      return NonNegative(min(tp * tp * tp * pos, tn * tn * tn * neg), "g'(xi) x");
    };
  });
  Predicate tail;  // ln cosh increasing in |x|, tanh² ≤ 1: g ≥ ln cosh X − ½
  SetEvaluate(&tail, [](auto tag) {
    using I = typename decltype(tag)::type;
    return [](const std::vector<I>& b) {
      return TailFrom(math::LogCosh(I(TailStart(b))) - I(0.5), "ln cosh X - 1/2");
    };
  });
  return WithTails(core, tail, in.at("tail_start").get<double>());
}

// ---- O1.robust: |y| − y tanh y ≤ 0.2785 (y = x/ϵ) ------------------------------------
std::vector<PartSpec> RobustParts(const json& in, const json&) {
  const std::string constant = in.at("constant").get<std::string>();
  const double bound_mid = Interval::FromDecimal(constant).mid();
  Predicate core;
  SetEvaluate(&core, [constant](auto tag) {
    using I = typename decltype(tag)::type;
    const I bound = I::FromDecimal(constant);
    return [bound](const std::vector<I>& b) {  // |y| − y tanh y = f(|y|), f(u) = u(1 − tanh u)
      const I u = abs(b[0]);
      const I one(1.0);
      const I natural = u * (one - tanh(u));
      // Mean-value form in u: f(c) + f'(U)(U − c), f'(u) = 1 − tanh u − u(1 − tanh²u).
      const I c(SplitPoint(u.lower(), u.upper()));
      const I t = tanh(u);
      const I mean_value = c * (one - tanh(c)) + (one - t - u * (one - square(t))) * (u - c);
      return NonNegative(bound - Intersect(natural, mean_value), "0.2785 - |y|(1 - tanh|y|)");
    };
  });
  core.point_slack = [bound_mid](const Point& p) {
    return bound_mid - (std::fabs(p[0]) - p[0] * std::tanh(p[0]));
  };
  // y(1 − tanh y) = 2y/(e^{2y} + 1) < 2y e^{−2y}, decreasing for y ≥ ½.
  Predicate tail;
  SetEvaluate(&tail, [constant](auto tag) {
    using I = typename decltype(tag)::type;
    const I bound = I::FromDecimal(constant);
    return [bound](const std::vector<I>& b) {
      const I a(TailStart(b));
      if (!(a.lower() >= 0.5)) return BoxVerdict{Tribool::kUnknown, 0.0, "tail start must be >= 1/2"};
      return TailFrom(bound - I(2.0) * a * exp(I(-2.0) * a), "0.2785 - 2Y e^{-2Y}");
    };
  });
  return WithTails(core, tail, in.at("tail_start").get<double>());
}

// ---- O1.sector_e: tanh²e ≥ β(ē) ln cosh e on |e| ≤ ē ----------------------------------
std::vector<PartSpec> SectorEParts(const json& in, const json&) {
  const double e_bar = in.at("e_bar").get<double>();
  const double beta_mid = lyapunov::Beta(e_bar);
  Predicate p;
  SetEvaluate(&p, [e_bar](auto tag) {
    using I = typename decltype(tag)::type;
    const I beta = lyapunov::Beta(I(e_bar));
    return [beta](const std::vector<I>& b) {
      return NonNegative(square(tanh(b[0])) - beta * math::LogCosh(b[0]), "tanh^2 e - beta ln cosh e");
    };
  });
  p.point_slack = [beta_mid](const Point& x) {
    return std::tanh(x[0]) * std::tanh(x[0]) - beta_mid * math::LogCosh(x[0]);
  };
  SetTangent(&p, [e_bar](auto tag) {
    using I = typename decltype(tag)::type;
    const I beta = lyapunov::Beta(I(e_bar));
    return [beta, e_bar](const std::vector<I>& b) -> std::optional<BoxVerdict> {
      const I& x = b[0];
      if (ContainsZero(x) && x.mag() <= 1.0) {  // e²[(tanh e/e)² − β ln cosh e/e²] ≥ 0
        const I q = square(TanhOverX<I>(x.mag())) - beta * LogCoshOverX2<I>(x.mag());
        if (q.lower() >= 0.0) return BoxVerdict{Tribool::kTrue, 0.0, {}};
        return std::nullopt;
      }
      // At ±ē: h = tanh²/ln cosh is decreasing where 2 ln cosh e − sinh²e < 0 (h' has
      // that sign), so h(e) ≥ h(ē) = β(ē) on [a, ē] ⇒ the claim (ln cosh e > 0 there).
      const I m = abs(x);
      if (m.upper() != e_bar || !(m.lower() > 0.0)) return std::nullopt;
      const I q = I(2.0) * math::LogCosh(m) - square(sinh(m));
      if (q.upper() < 0.0) return BoxVerdict{Tribool::kTrue, 0.0, {}};
      return std::nullopt;
    };
  });
  return {{"sector", Line(-e_bar, e_bar), p}};
}

// ---- O1.sector_r: r tanh r ≥ (tanh r̄ / r̄) r² on |r| ≤ r̄ -------------------------------
std::vector<PartSpec> SectorRParts(const json& in, const json&) {
  const double r_bar = in.at("r_bar").get<double>();
  const double kappa_mid = std::tanh(r_bar) / r_bar;
  Predicate p;
  SetEvaluate(&p, [r_bar](auto tag) {
    using I = typename decltype(tag)::type;
    const I kappa = tanh(I(r_bar)) / I(r_bar);
    return [kappa](const std::vector<I>& b) {
      const I u = abs(b[0]);
      return NonNegative(u * tanh(u) - kappa * square(u), "r tanh r - kappa r^2");
    };
  });
  p.point_slack = [kappa_mid](const Point& x) {
    return x[0] * std::tanh(x[0]) - kappa_mid * x[0] * x[0];
  };
  SetTangent(&p, [r_bar](auto tag) {
    using I = typename decltype(tag)::type;
    const I kappa = tanh(I(r_bar)) / I(r_bar);
    return [kappa, r_bar](const std::vector<I>& b) -> std::optional<BoxVerdict> {
      const I& x = b[0];
      if (ContainsZero(x) && x.mag() <= 1.0) {  // r²(tanh r / r − κ) ≥ 0
        const I q = TanhOverX<I>(x.mag()) - kappa;
        if (q.lower() >= 0.0) return BoxVerdict{Tribool::kTrue, 0.0, {}};
        return std::nullopt;
      }
      // At ±r̄: tanh r / r is decreasing where 2r − sinh 2r < 0, so ≥ its value at r̄.
      const I m = abs(x);
      if (m.upper() != r_bar || !(m.lower() > 0.0)) return std::nullopt;
      const I q = I(2.0) * m - sinh(I(2.0) * m);
      if (q.upper() < 0.0) return BoxVerdict{Tribool::kTrue, 0.0, {}};
      return std::nullopt;
    };
  });
  return {{"sector", Line(-r_bar, r_bar), p}};
}

Obligation Make(const std::string& id, const std::string& statement, const std::string& method,
                const std::string& unit, json inputs) {
  Obligation o;
  o.id = id;
  o.recipe = id;
  o.statement = statement;
  o.spec_section = "docs/theory.md §5.4, §6.1 (O1)";
  o.method = method;
  o.hypothesis = "none";
  o.margin_unit = unit;
  o.inputs = std::move(inputs);
  return o;
}

Obligation FrobeniusIdentity() {
  Obligation o = Make(
      recipe::kO1Frobenius,
      "kappa tr(W~^T W^) <= -kappa/2 ||W~||_F^2 + kappa/2 ||W||_F^2 for W~ = W - W^ (likewise V, "
      "and rho~ rho^ <= -rho~^2/2 + rho^2/2)",
      "identity: ||W||^2 = ||W~ + W^||^2 = ||W~||^2 + ||W^||^2 + 2 tr(W~^T W^), so "
      "tr(W~^T W^) = (||W||^2 - ||W~||^2 - ||W^||^2)/2 <= (||W||^2 - ||W~||^2)/2; kappa >= 0",
      "slack ||W^||^2/2 >= 0", json::object());
  o.arithmetic = "exact algebra";
  o.verdict = Verdict::kProved;
  o.margin = 0.0;
  return o;
}

Expectation ExpectIdentity(const json&, const std::vector<PartSpec>&, const std::vector<ReplayedPart>&) {
  Expectation e{Verdict::kProved, 0.0, {}, {}, {}};
  e.claims = json::object();
  e.details = json::object();
  return e;
}

/// The note verify gives x tanh x >= 0, whose margin is 0.
constexpr char kTightAtZero[] = "margin 0: the claim is tight at x = 0";

Expectation ExpectXTanhX(const json& ob, const std::vector<PartSpec>& specs, const std::vector<ReplayedPart>& parts) {
  Expectation e = ExpectAllParts(ob, specs, parts);
  e.details = {{"note", kTightAtZero}};
  return e;
}

}  // namespace

void AddO1Recipes(std::vector<std::pair<std::string, Recipe>>* table) {
  table->push_back({recipe::kO1XTanhX, {XTanhXParts, ExpectXTanhX}});
  table->push_back({recipe::kO1LnCosh, {LogCoshParts, ExpectAllParts}});
  table->push_back({recipe::kO1Robust, {RobustParts, ExpectAllParts}});
  table->push_back({recipe::kO1SectorE, {SectorEParts, ExpectAllParts}});
  table->push_back({recipe::kO1SectorR, {SectorRParts, ExpectAllParts}});
  table->push_back({recipe::kO1Frobenius, {[](const json&, const json&) { return std::vector<PartSpec>{}; },
                                     ExpectIdentity}});
}

std::vector<Obligation> DescribeO1General() {
  const json tails = {{"tail_start", kTailStart}};
  const std::string tail_method =
      "interval branch and bound on |x| <= 20; tails |x| >= 20 by monotonicity (evenness)";
  std::vector<Obligation> out;
  out.push_back(Make(recipe::kO1XTanhX, "x tanh x >= 0 for all real x",
                     tail_method + "; x = 0 by the Taylor form x^2 (tanh x / x)", "1", tails));
  out.push_back(Make(recipe::kO1LnCosh, "ln cosh x >= tanh^2(x)/2 for all real x",
                     tail_method + "; x = 0 by monotonicity (g' = tanh^3 x has the sign of x)",
                     "1", tails));
  out.push_back(Make(recipe::kO1Robust,
                     "|x| - x tanh(x/eps) <= 0.2785 eps for all real x, eps > 0 (scaled: y = x/eps, "
                     "|y| - y tanh y <= 0.2785)",
                     "interval branch and bound on |y| <= 20; tail |y| >= 20 from y(1 - tanh y) < "
                     "2y e^{-2y} (decreasing for y >= 1/2); homogeneity in eps",
                     "eps", {{"tail_start", kTailStart}, {"constant", "0.2785"}}));
  out.push_back(FrobeniusIdentity());
  return out;
}

std::vector<Obligation> RunO1General(const BnbOptions& options) {
  std::vector<Obligation> out = DescribeO1General();
  BnbOptions tight = options;
  tight.slack_tightness = 0.5;
  for (auto& o : out) {
    if (o.recipe != recipe::kO1Frobenius) RunParts(FindRecipe(o.recipe)->parts(o.inputs, o.claims), tight, &o);
  }
  out.front().details["note"] = kTightAtZero;
  return out;
}

std::vector<Obligation> DescribeO1Sectors(const SectorBox& sector, const std::string& suffix) {
  const std::string src = "box from " + sector.source;
  std::vector<Obligation> out;
  out.push_back(Make(recipe::kO1SectorE, "tanh^2 e >= beta(e_bar) ln cosh e on |e| <= e_bar",
                     "interval branch and bound; e = 0 by a Taylor form, e = +-e_bar by "
                     "monotonicity of tanh^2/ln cosh",
                     "1", {{"e_bar", sector.e_bar}, {"source", src}}));
  out.push_back(Make(recipe::kO1SectorR, "r tanh r >= (tanh(r_bar)/r_bar) r^2 on |r| <= r_bar",
                     "interval branch and bound; r = 0 by a Taylor form, r = +-r_bar by "
                     "monotonicity of tanh(r)/r",
                     "m^2/s^2", {{"r_bar", sector.r_bar}, {"source", src}}));
  for (auto& o : out) o.id += suffix;
  return out;
}

std::vector<Obligation> RunO1Sectors(const SectorBox& sector, const std::string& suffix,
                                     const BnbOptions& options) {
  std::vector<Obligation> out = DescribeO1Sectors(sector, suffix);
  BnbOptions tight = options;
  tight.slack_tightness = 0.5;
  for (auto& o : out) RunParts(FindRecipe(o.recipe)->parts(o.inputs, o.claims), tight, &o);
  return out;
}

}  // namespace verification
}  // namespace auvform
