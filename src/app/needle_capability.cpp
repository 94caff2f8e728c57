// `tdk needle`: the seedling-picking finger of seed 001 against tray cells (seed 001, eq. (6); seed 001, eq. (7); seed
// 001, eq. (8); seed 001, eq. (9); seed 001, eq. (10)).
#include <cmath>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "tdk/core/units.hpp"
#include "tdk/io/output.hpp"
#include "tdk/tray/study.hpp"

namespace tdk::app {
namespace {

using nlohmann::json;
namespace u = tdk::units;
using u::to_deg;
using u::to_mm;

struct NeedleStudy {
  tray::Finger finger;
  tray::NeedleOptions options;
  std::vector<const tray::Tray*> trays;
  std::vector<tray::Tray> user;  // owns the user trays the pointers may refer to
};

// `family`: every tray with cell geometry (user trays first); otherwise needle.trays.
NeedleStudy parse_needle_study(io::Study& st, bool family) {
  NeedleStudy n;
  io::Section root = st.root();
  n.user = tray::parse_user_trays(root);
  n.finger = tray::parse_finger(root.section("finger"));
  io::Section s = root.section("needle");
  n.options = tray::parse_needle_options(s);
  if (family) {
    s.accept("trays");  // `fit` takes every tray with cell geometry; a check's list is not an error here
    for (const auto& t : n.user)
      if (t.has_cell_geometry()) n.trays.push_back(&t);
    for (const auto& t : tray::catalogue())
      if (t.has_cell_geometry()) n.trays.push_back(&t);
  } else {
    for (const auto& name : s.strings("trays", std::vector<std::string>{"seed001_72", "seed001_128"})) {
      const tray::Tray* t = tray::resolve_tray(s, "trays", name, n.user);
      if (t && !t->has_cell_geometry()) {
        s.problem("trays", fmt::format("tray '{}' has no cell top, bottom and depth", name),
                  "add a [[tray]] with cell_top_mm, cell_bottom_mm and depth_mm (measured)");
        continue;
      }
      if (t) n.trays.push_back(t);
    }
  }
  return n;
}

json fit_json(const tray::NeedleFit& f, bool ok) {
  return {{"tray", f.tray},
          {"fits", ok},
          {"ridge_angle_deg", to_deg(f.theta)},
          {"ridge_angle_eq7_deg", to_deg(f.theta_computed)},
          {"beta_deg", to_deg(f.beta)},
          {"beta_min_deg", to_deg(f.range.beta_min)},
          {"beta_max_deg", to_deg(f.range.beta_max)},
          {"l_AC_mm", to_mm(f.range.l_AC)},
          {"tip_opening_mm", to_mm(f.tip_opening)},
          {"alpha_for_tip_deg", to_deg(f.alpha_for_tip)},
          {"wall_contact_depth_mm",
           std::isfinite(f.wall_contact_depth) ? json(to_mm(f.wall_contact_depth)) : json(nullptr)},
          {"length_limit_mm", to_mm(f.length_limit)},
          {"d3_window_mm", {to_mm(f.d3_lo), to_mm(f.d3_hi)}},
          {"d3_window_at_beta_mm", {to_mm(f.d3_lo_beta), to_mm(f.d3_hi_beta)}},
          {"checks", f.checks.to_json()}};
}

// Every constraint of every tray, as one table, one check list (ids "<tray>.<id>") and one fit row per tray.
struct NeedleTables {
  Table constraints = Table({"tray", "id", "requirement", "unit", "value", "lower", "upper", "pass", "margin", "note"});
  Table fit = Table({"tray", "fits", "failures", "theta_deg", "beta_min_deg", "beta_max_deg", "tip_opening_mm",
                     "length_limit_mm", "d3_lo_mm", "d3_hi_mm"});
  CheckList all;
  json trays = json::array();
  std::size_t fitting = 0;
};

NeedleTables needle_tables(const std::vector<tray::NeedleFit>& fits) {
  NeedleTables n;
  for (const auto& f : fits) {
    std::string failed;
    for (const auto& c : f.checks.checks) {
      n.constraints.add_row({f.tray, c.id, c.name, c.unit, c.value, c.lower, c.upper,
                             std::string(c.pass ? "pass" : "FAIL"), c.margin, c.note});
      Check cc = c;
      cc.id = f.tray + "." + c.id;
      cc.name = f.tray + ": " + c.name;
      n.all.add(cc);
      if (!c.pass) failed += (failed.empty() ? "" : ", ") + c.id.substr(7);
    }
    const bool ok = f.checks.all_pass();
    n.fitting += ok;
    n.fit.add_row({f.tray, std::string(ok ? "yes" : "no"), failed, to_deg(f.theta), to_deg(f.range.beta_min),
                   to_deg(f.range.beta_max), to_mm(f.tip_opening), to_mm(f.length_limit), to_mm(f.d3_lo),
                   to_mm(f.d3_hi)});
    n.trays.push_back(fit_json(f, ok));
  }
  return n;
}

VerbResult needle_verb(VerbContext& ctx, bool family) {
  NeedleStudy n = parse_needle_study(ctx.study, family);
  ctx.study.finish();
  // Re-point at the study's own trays (the vector was moved into `n`): find by name.
  std::vector<tray::NeedleFit> fits;
  for (const tray::Tray* t : n.trays)
    fits.push_back(tray::check_needle(n.finger, *tray::find_tray(t->name, n.user), n.options));
  const NeedleTables tb = needle_tables(fits);

  VerbResult out;
  out.json = {{"capability", family ? "needle fit" : "needle check"},
              {"entry_angle_from", tray::to_string(n.finger.convention)},
              {"trays", tb.trays},
              {"fitting", tb.fitting},
              {"pass", tb.all.all_pass()}};
  out.text =
      fmt::format("finger d1 = {:.1f} mm, α = {:.1f}°, entry {:.1f}° from the {}, d3 = {:.1f} mm, ε = {:.1f} mm\n",
                  to_mm(n.finger.root_opening), to_deg(n.finger.included_angle), to_deg(n.finger.entry_angle),
                  tray::to_string(n.finger.convention), to_mm(n.finger.needle_spacing), to_mm(n.finger.edge_distance));
  if (family) {
    for (const auto& f : fits)
      out.text += fmt::format("  {:<14} {}\n", f.tray, f.checks.all_pass() ? "fits" : "does not fit");
    out.text += fmt::format("fits {} of {} trays", tb.fitting, fits.size());
  } else {
    for (const auto& f : fits) out.text += f.tray + ":\n" + f.checks.to_text();
    out.text += tb.all.brief("constraints");
  }
  out.section = report::Section(family ? "needle_fit" : "needle_check",
                                family ? "Which trays the finger fits" : "Finger and needles against the cells");
  out.section.table(tb.fit, "Fit per tray (θ, β range from the horizontal, eq. 9 and 10 bounds)", 5);
  if (!family) out.section.checks(tb.all, "Constraints of eq. (6)–(10), each with its margin");
  ctx.out.csv("constraints.csv", tb.constraints);
  ctx.out.csv("fit.csv", tb.fit);
  out.outcome = tb.all.all_pass() ? Outcome::kOk : Outcome::kFailsRequirements;
  return out;
}

// The audit of the study's finger on the study's two trays (needle.trays; the paper's 72- and
// 128-cell trays by default).
VerbResult needle_audit(VerbContext& ctx) {
  io::Study& st = ctx.study;
  NeedleStudy n = parse_needle_study(st, false);
  if (n.trays.size() != 2)
    st.root().section("needle").problem(
        "trays", fmt::format("the audit compares two trays (the paper's 72- and 128-cell), {} given", n.trays.size()),
        "needle.trays = [\"seed001_72\", \"seed001_128\"]");
  st.finish();
  const Audit a = tray::seed001_needle_audit(n.finger, tray::find_tray(n.trays[0]->name, n.user),
                                             tray::find_tray(n.trays[1]->name, n.user));
  return audit_result(ctx, "needle audit", "needle_audit",
                      "Audit of the cam end-effector paper (Cui et al. 2022), §2.2: finger and needles", a);
}

std::vector<Flag> needle_flags() {
  return {key_flag("finger.entry_angle_deg", "Entry angle of the needles (deg)"),
          key_flag("finger.entry_angle_from", "Convention of the entry angle: horizontal, vertical or wall"),
          key_flag("finger.included_angle_deg", "Included angle α of the needles (deg)"),
          key_flag("finger.needle_length_mm", "Needle length l (mm)"),
          key_flag("needle.ridge", "Ridge angle: computed (eq. 7) or measured")};
}

}  // namespace

Capability make_needle_capability() {
  Capability c;
  c.name = "needle";
  c.help =
      "Seedling-picking finger of the cam end-effector paper (Cui et al. 2022) against tray cells: eq. (6)-(10) with "
      "margins";
  c.report_title = "The cam end-effector paper (Cui et al. 2022): the picking finger and its needles";
  c.verbs = {
      {.name = "check",
       .help = "Every constraint of eq. (6)-(10) for the finger on the listed trays, with margins",
       .flags = needle_flags(),
       .body = [](VerbContext& x) { return needle_verb(x, false); }},
      {.name = "fit",
       .help = "Which trays (every tray with cell geometry) the finger fits",
       .flags = needle_flags(),
       .body = [](VerbContext& x) { return needle_verb(x, true); }},
      {.name = "audit",
       .help = "The paper's §2.2 figures next to tdk's, with the difference and the reason",
       .flags = needle_flags(),
       .body = needle_audit},
  };
  c.demo = {{"check", "seed001_needle.toml", "seed001_needle"},
            {"fit", "seed001_needle.toml", "seed001_needle_fit"},
            {"audit", "seed001_needle.toml", "seed001_needle_audit"}};
  return c;
}

}  // namespace tdk::app
