// `tdk gear`: teeth on the noncircular gears of a planetary design (the design.toml that
// `tdk planetary synth` writes, or any planetary study with a [design] section), by simulated
// generation, with every tooth check, the outline DXF, the meshing animations and the STEP/STL solids.
//   teeth  profiles (CSV, DXF), checks, animations
//   check  the checks only (exit 3 when a tooth check fails)
//   cad    everything, plus train.step and train.stl (carrier, arm and the four gears as one assembly)
#include <chrono>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "tdk/core/units.hpp"
#include "tdk/io/output.hpp"
#include "tdk/planetary/study.hpp"
#include "tdk/planetary/teeth.hpp"

namespace tdk::app {

namespace {

using namespace planetary;

enum class Mode { kTeeth, kCheck, kCad };

VerbResult run_gear(const Invocation& inv, Mode mode) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  if (!st.root().has("design"))
    st.root().problem("design", "tdk gear needs a planetary design: a [design] section",
                      "run `tdk planetary synth STUDY.toml` and give the design.toml it writes");
  const planetary::StudySpec spec = planetary::parse_study(st);  // [teeth] too
  const DesignTeeth dt = design_teeth(spec);
  const TrainTeeth& tt = dt.teeth;
  const TeethSpec& teeth = spec.teeth;
  VerbResult r;
  r.json = tt.json;
  r.text = tt.text;
  r.section = report::Section(
      "gear-teeth",
      "Teeth on the noncircular gears of the planting mechanism (Chen et al. 2026), by simulated generation");
  r.section.paragraph(tt.text);
  teeth_report(tt, teeth, r.section);
  if (inv.write_files) {
    io::OutputDir out(inv.out_dir, csv_options(inv));
    out.write_csv("tooth_checks.csv", tt.checks.to_checks().to_table());
    std::vector<std::string> extra;
    if (mode != Mode::kCheck) write_teeth_files(tt, dt.build.design, teeth, out, mode == Mode::kCad, extra);
    for (const auto& f : out.files()) r.files.push_back(f);
    for (const auto& f : extra) {
      if (f.find(' ') == std::string::npos)
        r.files.push_back(f);
      else
        r.text += "note: " + f + "\n";
    }
  }
  r.exit_code = tt.checks.all_pass() ? 0 : 3;
  r.text += tt.checks.all_pass() ? "teeth: every tooth check passes\n"
                                 : "teeth: the design FAILS its tooth checks (exit 3)\n";
  write_standard_files(inv,
                       mode == Mode::kTeeth   ? "gear teeth"
                       : mode == Mode::kCheck ? "gear check"
                                              : "gear cad",
                       st, r, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return r;
}

}  // namespace

Capability make_gear_capability() {
  Capability c;
  c.name = "gear";
  c.help = "Teeth on noncircular gears by simulated generation (rack or shaper cutter), tooth checks, DXF/STEP/STL";
  c.report_title = "Noncircular gear teeth (Litvin et al. 2009)";
  const std::vector<Flag> flags = {
      key_flag("teeth.cutter", "rack (hob, default) | shaper"),
      key_flag("teeth.shaper_teeth", "teeth of the shaper cutter (≥ 12)"),
      key_flag("teeth.profile_shift", "profile shift coefficient x of the driver gears (the driven get −x)"),
      key_flag("teeth.backlash_mm", "circumferential backlash allowance per mesh"),
      key_flag("teeth.closure",
               "module (adjust the module to close the tooth count, default) | scale (scale the curves)"),
      key_flag("teeth.face_width_mm", "gear face width (CAD)"),
      key_flag("teeth.bore_diameter_mm", "bore of every gear (0: none)"),
      key_flag("gears.module_mm", "nominal module")};
  c.verbs.push_back({.name = "teeth",
                     .help =
                         "Generate the tooth profiles of the design's four gears, check them, write CSV/DXF and the "
                         "meshing animations",
                     .flags = flags,
                     .run = [](const Invocation& i) { return run_gear(i, Mode::kTeeth); }});
  c.verbs.push_back({.name = "check",
                     .help = "Tooth checks only: outline, undercut, pointed teeth, concave parts, rim, interference, "
                             "contact ratio (exit 3 when one fails)",
                     .flags = flags,
                     .run = [](const Invocation& i) { return run_gear(i, Mode::kCheck); }});
  c.verbs.push_back(
      {.name = "cad",
       .help = "Everything of `teeth`, plus train.step (AP214) and train.stl: the four gears, carrier and arm",
       .flags = flags,
       .run = [](const Invocation& i) { return run_gear(i, Mode::kCad); }});
  return c;
}

}  // namespace tdk::app
