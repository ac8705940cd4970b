// O7's branch-and-bound boxes in the (e, r) plane with the level sets of V_core
// (theory §6 O7, the simplified core loop).
#include <algorithm>
#include <cmath>

#include "common/math.hpp"
#include "reports/figures.hpp"
#include "reports/report_facts.hpp"
#include "verification/obligation.hpp"
#include "verification/split_tree.hpp"

namespace auvform {
namespace report {
namespace {

namespace ver = verification;

constexpr std::size_t kMaxBoxes = 30000;

struct Category {
  const char* name;
  const char* color;
  double density;
};
// 0 proved, 1 outside the annulus, 2 tangent, 3 undecided, 4 refuted.
const Category kCategories[5] = {{"decided: sup_d dV_{core}/dt < 0 proved", "#1a9850", 0.75},
                                 {"decided: outside ℓ ≤ V_{core} ≤ ℓ_{box} (nothing to prove)", "#bdbdbd", 0.5},
                                 {"decided: tangent argument", "#66c2a5", 0.75},
                                 {"UNDECIDED (budget or width exhausted)", "#fd8d3c", 0.9},
                                 {"refuted: dV_{core}/dt ≥ 0 somewhere", "#d73027", 0.9}};

struct CoreLevels {
  double kp, m, level, level_box;
};

/// V_core = ½ m r² + k_p ln cosh e over a box, in floating point, to sort proved boxes.
int Classify(const ver::Leaf& leaf, const CoreLevels& c) {
  if (leaf.kind == ver::LeafKind::kUndecided) return 3;
  if (leaf.kind == ver::LeafKind::kRefuted) return 4;
  if (leaf.kind == ver::LeafKind::kTangent) return 2;
  auto abs_range = [](const Interval& x, double* lo, double* hi) {
    *lo = x.lower() <= 0.0 && x.upper() >= 0.0 ? 0.0 : std::min(std::fabs(x.lower()), std::fabs(x.upper()));
    *hi = std::max(std::fabs(x.lower()), std::fabs(x.upper()));
  };
  double e_lo, e_hi, r_lo, r_hi;
  abs_range(leaf.box[0], &e_lo, &e_hi);
  abs_range(leaf.box[1], &r_lo, &r_hi);
  const double v_lo = 0.5 * c.m * r_lo * r_lo + c.kp * math::LogCosh(e_lo);
  const double v_hi = 0.5 * c.m * r_hi * r_hi + c.kp * math::LogCosh(e_hi);
  return v_hi < c.level || v_lo > c.level_box ? 1 : 0;
}

/// The closed curve V_core = level: r = ±√(2(level − k_p ln cosh e)/m).
std::string LevelCurve(const CoreLevels& c, double level) {
  DataWriter w("e[m] r[m/s] on V_core = " + Num(level, 10) + " J");
  const double e_max = std::acosh(std::exp(level / c.kp));
  const int n = 200;
  for (int side : {1, -1}) {
    for (int i = 0; i <= n; ++i) {
      const double e = side * e_max * std::cos(M_PI * i / n);
      const double rr = std::max(0.0, 2.0 * (level - c.kp * std::log(std::cosh(e))) / c.m);
      w.Row({e, side * std::sqrt(rr)});
    }
  }
  return w.text();
}

/// The boxes by category as data files and plot clauses; counts[k] boxes of category k.
/// Category 1 (outside the annulus, most leaves) is the complement of the others in B and
/// is drawn as B's background with a key entry, not box by box.
std::string BoxPlots(const std::vector<ver::Leaf>& leaves, const CoreLevels& c, Figure* f, std::vector<int>* counts) {
  std::vector<DataWriter> blocks;
  for (const Category& cat : kCategories) blocks.emplace_back(std::string("x y xlow xhigh ylow yhigh: ") + cat.name);
  const bool all = leaves.size() <= kMaxBoxes;
  counts->assign(5, 0);
  for (const auto& leaf : leaves) {
    const int k = Classify(leaf, c);
    if (k == 1 || all || k >= 3) (*counts)[static_cast<std::size_t>(k)]++;
    if (k == 1 || (!all && k < 3)) continue;
    const Interval& e = leaf.box[0];
    const Interval& r = leaf.box[1];
    blocks[static_cast<std::size_t>(k)].Row({0.5 * (e.lower() + e.upper()), 0.5 * (r.lower() + r.upper()), e.lower(),
                                             e.upper(), r.lower(), r.upper()});
  }
  std::string plot;
  if ((*counts)[1] > 0) {
    plot += "keyentry with boxes fs solid " + Num(kCategories[1].density) + " fc rgb '" + kCategories[1].color +
            "' title " + Enh(std::string(kCategories[1].name) + " (" + std::to_string((*counts)[1]) + " boxes, shown as the background)");
  }
  for (int k = 0; k < 5; ++k) {
    const int n = (*counts)[static_cast<std::size_t>(k)];
    if (k == 1 || n == 0) continue;
    const std::string file = f->id + "-" + std::to_string(k) + ".dat";
    f->data_files.push_back({file, blocks[static_cast<std::size_t>(k)].text()});
    plot += std::string(plot.empty() ? "" : ", \\\n  ") + "'" + file + "' using 1:2:3:4:5:6 with boxxyerror fs solid " +
            Num(kCategories[k].density) + " border lc rgb '#ffffff' lw 0.3 fc rgb '" + kCategories[k].color +
            "' title " + Enh(std::string(kCategories[k].name) + " (" + std::to_string(n) + ")");
  }
  if (!all) f->caption += " Only undecided and refuted boxes are drawn one by one (too many boxes for one figure).";
  return plot;
}

/// The level curves ℓ_box and ℓ and the divergence witness, as plot clauses.
std::string LevelPlots(const ver::StoredObligation& o, const CoreLevels& c, Figure* f) {
  const ver::O7Level claims = o.o7_claims().m2;
  f->data_files.push_back({f->id + "-levelbox.dat", LevelCurve(c, c.level_box)});
  std::string plot = ", \\\n  '" + f->id + "-levelbox.dat' using 1:2 with lines lw 2.2 lc rgb '#000000' title " +
                     Enh("V_{core} = ℓ_{box} = " + Num(c.level_box) + " J: " +
                         (o.verdict == Verdict::kProved ? "certified region of attraction" : "largest level set in B (not certified)"));
  if (claims.certified) {
    f->data_files.push_back({f->id + "-level.dat", LevelCurve(c, c.level)});
    plot += ", \\\n  '" + f->id + "-level.dat' using 1:2 with lines lw 2.2 dt 2 lc rgb '#000000' title " +
            Enh("V_{core} = ℓ = " + Num(c.level) + " J: ultimately |e| ≤ " + Num(claims.error_bound) + " m");
  }
  if (const auto rp = o.o7_replay()) {
    f->data_files.push_back({f->id + "-witness.dat", DataWriter("e0[m] r0[m/s] of the divergence witness")
                                                         .Row({rp->e0, rp->r0})
                                                         .text()});
    plot += ", \\\n  '" + f->id + "-witness.dat' using 1:2 with points pt 9 ps 2.5 lc rgb '#67001f' title " +
            Enh("divergence witness start (d ≡ " + Num(rp->d) + " N diverges)");
  }
  return plot;
}

std::string Ranges(double e, double r) {
  return "set xrange [" + Num(-1.02 * e, 8) + ":" + Num(1.02 * e, 8) + "]\nset yrange [" + Num(-1.02 * r, 8) + ":" +
         Num(1.02 * r, 8) + "]\n";
}

/// The whole box B, and a second panel enlarging the ultimate set {V_core ≤ ℓ} when it is
/// small in B.
std::string O7Script(const ver::StoredObligation& o, const CoreLevels& c, const std::string& plot, bool background,
                     Figure* f) {
  const ver::O7Inputs in = o.o7_inputs();
  const double e_box = in.e_box, r_box = in.r_box;
  std::string s = "set multiplot title " + Enh(f->title) + " font ',12'\nset xlabel 'e [m]'\nset ylabel 'r [m/s]'\nset grid front\n";
  if (background) {
    s += "set object 1 rect from " + Num(-e_box, 10) + "," + Num(-r_box, 10) + " to " + Num(e_box, 10) + "," +
         Num(r_box, 10) + " behind fc rgb '" + kCategories[1].color + "' fs solid " + Num(kCategories[1].density) +
         " noborder\n";
  }
  const double e_zoom = std::min(e_box, 3.0 * std::acosh(std::exp(c.level / c.kp)));
  const double r_zoom = std::min(r_box, 3.0 * std::sqrt(2.0 * c.level / c.m));
  if (o.o7_claims().m2.certified && e_zoom < 0.3 * e_box) {
    f->width = 1400;
    return s + "set origin 0, 0.2\nset size 0.5, 0.74\nset title 'the whole box B' font ',11'\n" + Ranges(e_box, r_box) +
           "set key at screen 0.5, screen 0.19 center top box opaque font ',10' maxrows 3\nplot " + plot +
           "\nset origin 0.5, 0.2\nset size 0.5, 0.74\nunset key\n"
           "set title 'enlarged: the ultimate set V_{core} ≤ ℓ (dashed)' font ',11'\n" + Ranges(e_zoom, r_zoom) +
           "plot " + plot + "\nunset multiplot\n";
  }
  return s + Ranges(e_box, r_box) + "set key outside below box opaque font ',10' maxrows 4\nplot " + plot + "\nunset multiplot\n";
}

FigureSlot O7Figure(const ver::StoredObligation& o, int index) {
  const std::string id = "o7_boxes" + (index ? "-" + std::to_string(index) : std::string());
  FigureSlot slot{id, "O7: decided and undecided boxes in the (e, r) plane (" + o.id + ")", Absence{}};
  const std::optional<ver::StoredPart> part = o.Part("m2");
  if (!part) {
    slot.content = Absence{"auvform verify", "the O7 obligation has no part m2"};
    return slot;
  }
  const ver::O7Inputs in = o.o7_inputs();
  const ver::O7Level claims = o.o7_claims().m2;
  const CoreLevels c{in.kp, in.mass_m2, claims.level, claims.level_box};
  Figure f;
  f.id = id;
  const std::string axis = in.axis;
  f.title = "O7 (SIMPLIFIED core loop, " + (axis == "all" ? std::string("every ζ axis (equal gains)") : "ζ axis " + axis) +
            ", m = m_2 = " + Num(c.m) + " kg): branch-and-bound boxes — " + VerdictName(o.verdict);
  f.axis_labels = {"e [m]", "r [m/s]"};
  f.width = 1100;
  f.height = 720;
  f.caption = "The box B = {|e| ≤ ē, |r| ≤ r̄} of the simplified core loop of O7 (one ζ axis, nominal "
              "model, NN off, ρ̂ = 0, the worst disturbance |d| ≤ d̄ — not the full closed loop), split "
              "by the interval branch and bound of the final bisection step. Green boxes are where "
              "sup_d dV_core/dt < 0 was proved, grey ones lie outside the annulus ℓ ≤ V_core ≤ ℓ_box "
              "that needs proving, orange ones stayed undecided. Solid curve: the largest level set "
              "inside B; dashed: the smallest level ℓ certified (the ultimate set), enlarged in the right "
              "panel when it is small.";
  std::vector<int> counts;
  const std::string plot = BoxPlots(part->leaves, c, &f, &counts) + LevelPlots(o, c, &f);
  f.script = O7Script(o, c, plot, counts[1] > 0, &f);
  f.source = "certificate.json: " + HtmlEscape(o.id) + ", part m2, its boxes or split tree";
  slot.content = std::move(f);
  return slot;
}

}  // namespace

std::vector<FigureSlot> MakeO7Figures(const ReportData& data) {
  std::vector<FigureSlot> out;
  if (!data.certificate) {
    out.push_back({"o7_boxes", "O7: decided and undecided boxes in the (e, r) plane", data.certificate_absence});
    return out;
  }
  int index = 0;
  for (const auto& o : CertificateObligations(data, ver::recipe::kO7Core)) out.push_back(O7Figure(o, index++));
  if (out.empty()) {
    out.push_back({"o7_boxes", "O7: decided and undecided boxes in the (e, r) plane",
                   Absence{"auvform verify", "the certificate has no O7 obligation"}});
  }
  return out;
}

}  // namespace report
}  // namespace auvform
