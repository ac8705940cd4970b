// The JSON form of the typed obligation results (verification/results.hpp): the one place,
// besides the obligation that writes them, that names the keys of "inputs", "claims",
// "details" and "witness".
#include "verification/results.hpp"

#include <limits>
#include <stdexcept>

#include "verification/obligation.hpp"
#include "verification/split_tree.hpp"

namespace auvform {
namespace verification {

using nlohmann::json;

namespace {

std::array<double, 3> Triple(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

json TripleJson(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

/// A plain double of the details, which nlohmann-json writes as null when not finite.
double DetailNumber(const json& j) {
  return j.is_number() ? j.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

const char* TriboolName(Tribool t) {
  return t == Tribool::kTrue ? "true" : t == Tribool::kFalse ? "false" : "unknown";
}

Tribool TriboolFrom(const json& j) {
  const std::string s = j.get<std::string>();
  if (s == "true") return Tribool::kTrue;
  if (s == "false") return Tribool::kFalse;
  if (s == "unknown") return Tribool::kUnknown;
  throw std::invalid_argument("expected \"true\", \"false\" or \"unknown\", got " + j.dump());
}

void RequireRecipe(const StoredObligation& o, bool ok, const char* what) {
  if (!ok) {
    throw std::invalid_argument(o.id + ": not an " + std::string(what) + " obligation (recipe '" +
                                o.recipe + "')");
  }
}

}  // namespace

json IntervalClaim::ToJson() const { return {NumberJson(lo), NumberJson(hi)}; }

IntervalClaim IntervalClaim::FromJson(const json& j) {
  if (!j.is_array() || j.size() != 2) {
    throw std::invalid_argument("an enclosure must be [lo, hi], got " + j.dump());
  }
  return {NumberFrom(j[0]), NumberFrom(j[1])};
}

// ---- O3 ----

json O3Inputs::ToJson() const {
  return {{"theta_max", theta_max}, {"L", L}, {"channel", channel}, {"variant", variant},
          {"tau_limit", tau_limit}, {"kp", TripleJson(kp)}, {"kd", TripleJson(kd)},
          {"w_max", w_max}, {"hidden", hidden}, {"rho_max", rho_max},
          {"nn_enabled", nn_enabled}, {"robust_enabled", robust_enabled}};
}

O3Inputs O3Inputs::FromJson(const json& j) {
  O3Inputs in;
  in.theta_max = j.at("theta_max").get<double>();
  in.L = j.at("L").get<double>();
  in.channel = j.at("channel").get<int>();
  in.variant = j.at("variant").get<std::string>();
  in.tau_limit = j.at("tau_limit").get<double>();
  in.kp = Triple(j.at("kp"));
  in.kd = Triple(j.at("kd"));
  in.w_max = j.at("w_max").get<double>();
  in.hidden = j.at("hidden").get<int>();
  in.rho_max = j.at("rho_max").get<double>();
  in.nn_enabled = j.at("nn_enabled").get<bool>();
  in.robust_enabled = j.at("robust_enabled").get<bool>();
  return in;
}

json O3Claims::ToJson() const {
  return {{"certified_sup", certified_sup}, {"attained", attained},
          {"attained_lower", attained_lower},
          {"attained_attitude", {attained_attitude[0], attained_attitude[1]}}};
}

O3Claims O3Claims::FromJson(const json& j) {
  O3Claims c;
  c.certified_sup = NumberFrom(j.at("certified_sup"));
  c.attained = NumberFrom(j.at("attained"));
  c.attained_lower = NumberFrom(j.at("attained_lower"));
  const json& att = j.at("attained_attitude");
  c.attained_attitude = {att.at(0).get<double>(), att.at(1).get<double>()};
  return c;
}

json O3Details::ToJson() const {
  return {{"tau_limit", tau_limit}, {"sup_certified", sup_certified},
          {"certified_sup", certified_sup}, {"attained", attained}, {"tightness", tightness},
          {"weights_T", TripleJson(weights_T)}, {"nn_ball", nn_ball},
          {"crude_closed_form", crude_closed_form}};
}

O3Details O3Details::FromJson(const json& j) {
  O3Details d;
  d.tau_limit = j.at("tau_limit").get<double>();
  d.sup_certified = j.at("sup_certified").get<bool>();
  d.certified_sup = j.at("certified_sup").get<double>();
  d.attained = j.at("attained").get<double>();
  d.tightness = DetailNumber(j.at("tightness"));
  d.weights_T = Triple(j.at("weights_T"));
  d.nn_ball = j.at("nn_ball").get<double>();
  d.crude_closed_form = j.at("crude_closed_form").get<double>();
  return d;
}

json O3Witness::ToJson() const {
  return {{"attitude", {attitude[0], attitude[1]}}, {"tau_zeta", TripleJson(tau_zeta)},
          {"tau_c", tau_c}, {"attained_lower", attained_lower}};
}

O3Witness O3Witness::FromJson(const json& j) {
  O3Witness w;
  const json& att = j.at("attitude");
  w.attitude = {att.at(0).get<double>(), att.at(1).get<double>()};
  w.tau_zeta = Triple(j.at("tau_zeta"));
  w.tau_c = j.at("tau_c").get<double>();
  w.attained_lower = NumberFrom(j.at("attained_lower"));
  return w;
}

// ---- O4 ----

json O4Claims::ToJson() const {
  json j = {{"c", c.ToJson()}, {"threshold", threshold.ToJson()},
            {"criterion_c_below_threshold", TriboolName(criterion)}, {"v_bar0", v_bar0.ToJson()},
            {"m1", m1.ToJson()}, {"m2", m2.ToJson()}};
  if (v_bar_star) j["v_bar_star"] = NumberJson(*v_bar_star);
  if (v_bar) j["v_bar"] = NumberJson(*v_bar);
  if (level_certified) j["level_certified"] = *level_certified;
  if (alpha) j["alpha"] = alpha->ToJson();
  if (alpha_star) j["alpha_star"] = alpha_star->ToJson();
  if (e_bar) j["e_bar"] = e_bar->ToJson();
  if (r_bar) j["r_bar"] = r_bar->ToJson();
  if (r_inf) j["r_inf"] = r_inf->ToJson();
  if (e_inf) j["e_inf"] = {(*e_inf)[0].ToJson(), (*e_inf)[1].ToJson(), (*e_inf)[2].ToJson()};
  if (e_inf_at_v_bar) {
    j["e_inf_at_v_bar"] = {(*e_inf_at_v_bar)[0].ToJson(), (*e_inf_at_v_bar)[1].ToJson(),
                           (*e_inf_at_v_bar)[2].ToJson()};
  }
  if (e_bound_window) j["e_bound_window"] = e_bound_window->ToJson();
  return j;
}

O4Claims O4Claims::FromJson(const json& j) {
  O4Claims c;
  c.c = IntervalClaim::FromJson(j.at("c"));
  c.threshold = IntervalClaim::FromJson(j.at("threshold"));
  c.criterion = TriboolFrom(j.at("criterion_c_below_threshold"));
  c.v_bar0 = IntervalClaim::FromJson(j.at("v_bar0"));
  c.m1 = IntervalClaim::FromJson(j.at("m1"));
  c.m2 = IntervalClaim::FromJson(j.at("m2"));
  if (j.contains("v_bar_star")) c.v_bar_star = NumberFrom(j.at("v_bar_star"));
  if (j.contains("v_bar")) c.v_bar = NumberFrom(j.at("v_bar"));
  if (j.contains("level_certified")) c.level_certified = j.at("level_certified").get<bool>();
  if (j.contains("alpha")) c.alpha = IntervalClaim::FromJson(j.at("alpha"));
  if (j.contains("alpha_star")) c.alpha_star = IntervalClaim::FromJson(j.at("alpha_star"));
  if (j.contains("e_bar")) c.e_bar = IntervalClaim::FromJson(j.at("e_bar"));
  if (j.contains("r_bar")) c.r_bar = IntervalClaim::FromJson(j.at("r_bar"));
  if (j.contains("r_inf")) c.r_inf = IntervalClaim::FromJson(j.at("r_inf"));
  if (j.contains("e_inf")) {
    const json& e = j.at("e_inf");
    c.e_inf = std::array<IntervalClaim, 3>{IntervalClaim::FromJson(e.at(0)),
                                           IntervalClaim::FromJson(e.at(1)),
                                           IntervalClaim::FromJson(e.at(2))};
  }
  if (j.contains("e_inf_at_v_bar")) {
    const json& e = j.at("e_inf_at_v_bar");
    c.e_inf_at_v_bar = std::array<IntervalClaim, 3>{IntervalClaim::FromJson(e.at(0)),
                                                    IntervalClaim::FromJson(e.at(1)),
                                                    IntervalClaim::FromJson(e.at(2))};
  }
  if (j.contains("e_bound_window")) c.e_bound_window = IntervalClaim::FromJson(j.at("e_bound_window"));
  return c;
}

json O4Details::ToJson() const {
  json j = json::object();
  if (!note.empty()) j["note"] = note;
  if (!reason.empty()) j["reason"] = reason;
  const O4DoubleFigures& d = double_figures;
  json dbl = {{"c", d.c}, {"threshold", d.threshold}, {"v_bar0", d.v_bar0}};
  if (d.v_bar) dbl["v_bar"] = *d.v_bar;
  if (d.alpha) dbl["alpha"] = *d.alpha;
  if (d.r_inf) dbl["r_inf"] = *d.r_inf;
  if (d.e_inf) dbl["e_inf"] = TripleJson(*d.e_inf);
  j["double"] = std::move(dbl);
  return j;
}

O4Details O4Details::FromJson(const json& j) {
  O4Details d;
  if (j.contains("note")) d.note = j.at("note").get<std::string>();
  if (j.contains("reason")) d.reason = j.at("reason").get<std::string>();
  const json& dbl = j.at("double");
  O4DoubleFigures& f = d.double_figures;
  f.c = DetailNumber(dbl.at("c"));
  f.threshold = DetailNumber(dbl.at("threshold"));
  f.v_bar0 = DetailNumber(dbl.at("v_bar0"));
  if (dbl.contains("v_bar")) f.v_bar = DetailNumber(dbl.at("v_bar"));
  if (dbl.contains("alpha")) f.alpha = DetailNumber(dbl.at("alpha"));
  if (dbl.contains("r_inf")) f.r_inf = DetailNumber(dbl.at("r_inf"));
  if (dbl.contains("e_inf")) {
    const json& e = dbl.at("e_inf");
    f.e_inf = std::array<double, 3>{DetailNumber(e.at(0)), DetailNumber(e.at(1)), DetailNumber(e.at(2))};
  }
  return d;
}

// ---- O7 ----

json O7Inputs::ToJson() const {
  return {{"axis", axis}, {"kp", kp}, {"kd", kd}, {"lambda", lambda}, {"d_bar", d_bar},
          {"mass_m2", mass_m2}, {"mass_m1", mass_m1}, {"m11", m11}, {"m55", m55}, {"m66", m66},
          {"L", L}, {"e_box", e_box}, {"r_box", r_box}};
}

O7Inputs O7Inputs::FromJson(const json& j) {
  O7Inputs in;
  in.axis = j.at("axis").get<std::string>();
  in.kp = j.at("kp").get<double>();
  in.kd = j.at("kd").get<double>();
  in.lambda = j.at("lambda").get<double>();
  in.d_bar = j.at("d_bar").get<double>();
  in.mass_m2 = j.at("mass_m2").get<double>();
  in.mass_m1 = j.at("mass_m1").get<double>();
  in.m11 = j.at("m11").get<double>();
  in.m55 = j.at("m55").get<double>();
  in.m66 = j.at("m66").get<double>();
  in.L = j.at("L").get<double>();
  in.e_box = j.at("e_box").get<double>();
  in.r_box = j.at("r_box").get<double>();
  return in;
}

json O7Level::ToJson() const {
  json j = {{"level", level}, {"level_box", level_box}, {"error_bound", error_bound},
            {"certified", certified}};
  if (!bisection_cut_short.empty()) j["bisection_cut_short"] = bisection_cut_short;
  return j;
}

O7Level O7Level::FromJson(const json& j) {
  O7Level l;
  l.level = NumberFrom(j.at("level"));
  l.level_box = NumberFrom(j.at("level_box"));
  l.error_bound = NumberFrom(j.at("error_bound"));
  if (j.contains("bisection_cut_short")) {
    l.bisection_cut_short = j.at("bisection_cut_short").get<std::string>();
  }
  l.certified = j.at("certified").get<bool>();
  return l;
}

json O7Claims::ToJson() const { return {{"m2", m2.ToJson()}, {"m1", m1.ToJson()}}; }

O7Claims O7Claims::FromJson(const json& j) {
  return {O7Level::FromJson(j.at("m2")), O7Level::FromJson(j.at("m1"))};
}

json O7Replay::ToJson() const {
  return {{"e0", e0}, {"r0", r0}, {"d", d}, {"dt", dt}, {"steps", steps},
          {"e_final", e_final}, {"r_final", r_final}};
}

O7Replay O7Replay::FromJson(const json& j) {
  O7Replay r;
  r.e0 = j.at("e0").get<double>();
  r.r0 = j.at("r0").get<double>();
  r.d = j.at("d").get<double>();
  r.dt = j.at("dt").get<double>();
  r.steps = j.at("steps").get<long>();
  r.e_final = DetailNumber(j.at("e_final"));
  r.r_final = DetailNumber(j.at("r_final"));
  return r;
}

// ---- stored obligations ----

bool StoredObligation::IsO3() const {
  return recipe == recipe::kO3Box || recipe == recipe::kO3Joint;
}

bool StoredObligation::IsUngroupedO3() const {
  return IsO3() && id.find('/') == std::string::npos;
}

O3Inputs StoredObligation::o3_inputs() const {
  RequireRecipe(*this, IsO3(), "O3");
  return O3Inputs::FromJson(entry.at("inputs"));
}

O3Claims StoredObligation::o3_claims() const {
  RequireRecipe(*this, IsO3(), "O3");
  return O3Claims::FromJson(entry.at("claims"));
}

O3Details StoredObligation::o3_details() const {
  RequireRecipe(*this, IsO3(), "O3");
  return O3Details::FromJson(entry.at("details"));
}

std::optional<O3Witness> StoredObligation::o3_witness() const {
  RequireRecipe(*this, IsO3(), "O3");
  const json& w = entry.at("witness");
  if (!w.is_object() || !w.contains("tau_c")) return std::nullopt;
  return O3Witness::FromJson(w);
}

std::string StoredObligation::NotProvedReason() const {
  const json d = entry.value("details", json::object());
  auto text = [&](const char* key) {
    return d.contains(key) && d.at(key).is_string() ? d.at(key).get<std::string>() : std::string();
  };
  if (!text("reason").empty()) return text("reason");
  if (!text("blocking").empty()) return "blocking: " + text("blocking");
  if (!text("note").empty()) return text("note");
  for (const json& p : entry.value("parts", json::array())) {
    if (p.contains("blocking")) return "blocking term: " + p.at("blocking").value("term", std::string());
  }
  return "";
}

O4Claims StoredObligation::o4_claims() const {
  RequireRecipe(*this, recipe == recipe::kO4UltimateBound, "O4");
  return O4Claims::FromJson(entry.at("claims"));
}

O4Details StoredObligation::o4_details() const {
  RequireRecipe(*this, recipe == recipe::kO4UltimateBound, "O4");
  return O4Details::FromJson(entry.at("details"));
}

O7Inputs StoredObligation::o7_inputs() const {
  RequireRecipe(*this, recipe == recipe::kO7Core, "O7");
  return O7Inputs::FromJson(entry.at("inputs"));
}

O7Claims StoredObligation::o7_claims() const {
  RequireRecipe(*this, recipe == recipe::kO7Core, "O7");
  return O7Claims::FromJson(entry.at("claims"));
}

std::optional<O7Replay> StoredObligation::o7_replay() const {
  RequireRecipe(*this, recipe == recipe::kO7Core, "O7");
  const json& w = entry.at("witness");
  if (!w.is_object() || !w.contains("replay")) return std::nullopt;
  return O7Replay::FromJson(w.at("replay"));
}

std::optional<StoredPart> StoredObligation::Part(const std::string& name) const {
  for (const json& p : entry.at("parts")) {
    if (p.at("name").get<std::string>() != name) continue;
    StoredPart part;
    part.name = name;
    part.verdict = ParseVerdict(p.at("verdict").get<std::string>());
    part.domain = BoxFrom(p.at("domain"));
    if (!p.contains("boxes")) {
      part.leaves = ReplayTree(part.domain, p.at("tree").get<std::string>());
      return part;
    }
    for (const json& b : p.at("boxes")) {
      Leaf leaf;
      leaf.box = BoxFrom(b.at("box"));
      const std::string kind = b.at("kind").get<std::string>();
      if (kind.size() != 1) throw std::invalid_argument("leaf kind '" + kind + "' is not one letter");
      leaf.kind = static_cast<LeafKind>(kind[0]);
      part.leaves.push_back(std::move(leaf));
    }
    return part;
  }
  return std::nullopt;
}

StoredObligation StoredObligationFrom(const json& entry) {
  StoredObligation o;
  o.id = entry.at("id").get<std::string>();
  o.recipe = entry.at("recipe").get<std::string>();
  o.verdict = ParseVerdict(entry.at("verdict").get<std::string>());
  const json margin = entry.value("margin", json());
  o.margin = margin.is_null() ? std::numeric_limits<double>::quiet_NaN() : NumberFrom(margin);
  auto text = [&](const char* key) {
    return entry.contains(key) && entry.at(key).is_string() ? entry.at(key).get<std::string>()
                                                            : std::string();
  };
  o.margin_unit = text("margin_unit");
  o.hypothesis = text("hypothesis");
  o.verdict_text = text("verdict_text");
  if (o.verdict_text.empty()) o.verdict_text = VerdictName(o.verdict);
  o.statement = text("statement");
  o.spec_section = text("spec_section");
  o.method = text("method");
  o.arithmetic = text("arithmetic");
  o.seconds = entry.value("seconds", 0.0);
  o.entry = entry;
  return o;
}

std::vector<StoredObligation> StoredObligationsOf(const json& certificate) {
  std::vector<StoredObligation> out;
  for (const json& entry : certificate.at("obligations")) out.push_back(StoredObligationFrom(entry));
  return out;
}

}  // namespace verification
}  // namespace auvform
