// `tdk cam`: the cylindrical cam of the cam end-effector paper (run, schedule, audit): the figures,
// tables, files and summary of a cam study (src/cam/study.cpp parses and runs it).
#include <chrono>
#include <filesystem>

#include "capabilities.hpp"
#include "tdk/cam/paper_audit.hpp"
#include "tdk/cam/present.hpp"
#include "tdk/cam/solid.hpp"
#include "tdk/cam/study.hpp"
#include "tdk/io/step.hpp"

namespace tdk::app {
namespace {

using cam::CamSpec;

VerbResult cam_verb(VerbContext& ctx, bool schedule_only) {
  const CamSpec c = cam::parse_spec(ctx.study);
  ctx.study.finish();
  if (schedule_only && c.schedules.empty())
    throw InputError(
        Problem{ctx.study.file(), 0, 0, "schedule", "no [[schedule]] in the study", "add a [[schedule]] table"});
  return verb_result(cam::present_run(c, cam::run(c), schedule_only, ctx.out));
}

// `tdk cam cad`: the groove for CAD (groove.dxf) and the barrel with its grooves as a solid
// (cam.stl, and cam.step where Open CASCADE is built in).
VerbResult cam_cad(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  const CamSpec c = cam::parse_spec(st);
  const cam::BarrelSpec bs = cam::parse_barrel(st.root().section("solid"));
  st.finish();
  const cam::Barrel barrel = cam::barrel_solid(c.geometry, bs);
  VerbResult r = verb_result(cam::present_cad(c, barrel));
  if (inv.write_files) {
    Output out(inv);
    out.text("groove.dxf", cam::groove_dxf(c.geometry, cam::groove_curves(c.geometry, 721)));
    r.files = out.files();
    std::filesystem::create_directories(inv.out_dir);
    io::write_stl(inv.out_dir / "cam.stl", barrel.mesh);
    r.files.push_back("cam.stl");
    if (io::occt_available()) {
      io::write_step(inv.out_dir / "cam.step", barrel.loft);
      r.files.push_back("cam.step");
    } else {
      r.text += "note: cam.step not written: this tdk was built without Open CASCADE\n";
    }
  }
  write_standard_files(inv, "cam cad", st, r,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return r;
}

VerbResult cam_audit(VerbContext& ctx) {
  const CamSpec c = cam::parse_spec(ctx.study);
  ctx.study.finish();
  return audit_result(ctx, "cam audit", "cam_audit",
                      "Audit of the cam end-effector paper (Cui et al. 2022), §2.1: cam and forces",
                      cam::seed001_cam_audit(c));
}

std::vector<Flag> cam_flags() {
  return {
      key_flag("cam.outer_diameter_mm", "Cam outer diameter D (mm)"),
      key_flag("cam.lift_mm", "Follower lift h (mm)"),
      key_flag("cam.rise_law", "Motion law of the rise: harmonic, cycloidal, poly345, ..."),
      key_flag("drive.speed_r_per_min", "Cam speed (r/min)"),
      key_flag("drive.safety_factor", "Safety factor of the drive check"),
      key_flag("forces.slope_angle", "arctan (default) or legacy_arcsin (the paper's 38.7°)"),
      key_flag("forces.acceleration_m_per_s2", "Acceleration of the carried mass for inertia and contact (m/s²)"),
      // --model alone would not say whose model; the key is contact.model.
      key_flag("contact.model", "hertz_point (default) or legacy_line (Table 2)").named("contact_model"),
  };
}

}  // namespace

Capability make_cam_capability() {
  Capability c;
  c.name = "cam";
  c.help =
      "Cylindrical cam of the adjustable-spacing end-effector (Cui et al. 2022): profile, schedules, forces, stress";
  c.report_title = "The cam end-effector paper (Cui et al. 2022): the cylindrical-cam spacing mechanism";
  c.verbs = {
      {.name = "run",
       .help = "Cam geometry, groove (CSV, SVG, DXF), pressure angles, schedules, forces, contact stress, drive",
       .flags = cam_flags(),
       .body = [](VerbContext& x) { return cam_verb(x, false); }},
      {.name = "schedule",
       .help = "Spacing schedules only: follower positions, cam angles, time histories (Fig. 4 and 6)",
       .flags = cam_flags(),
       .body = [](VerbContext& x) { return cam_verb(x, true); }},
      {.name = "audit",
       .help = "The paper's figures (§2.1) next to tdk's, with the difference and the reason",
       .flags = cam_flags(),
       .body = cam_audit},
      {.name = "cad",
       .help = "The cam for CAD: groove.dxf (developed groove and 3-D centreline on their own layers) and the barrel "
               "with its grooves as a solid, cam.stl and (with Open CASCADE) cam.step",
       .flags = {key_flag("solid.bore_diameter_mm", "Shaft bore of the barrel (mm)"),
                 key_flag("solid.land_mm", "Axial land at the ends and between grooves (mm)"),
                 key_flag("solid.stations", "Cam angles round the barrel (facets of the solid)")},
       .run = cam_cad},
  };
  c.demo = {{"run", "seed001_cam.toml", "seed001_cam"},
            {"schedule", "seed001_cam_128_72.toml", "seed001_cam_128_72"},
            {"audit", "seed001_cam.toml", "seed001_cam_audit"}};
  return c;
}

}  // namespace tdk::app
