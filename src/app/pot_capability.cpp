// `tdk pot`: the root–soil pot extraction of the cam end-effector paper (Cui et al. 2022, §3):
// prepare a pot, extract it with the needles, and the paper's single-factor series and L9. The
// library (src/pot) parses, runs and builds every table and figure; this file writes them.
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <numbers>

#include "capabilities.hpp"
#include "tdk/core/error.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/io/vtk.hpp"
#include "tdk/pot/pot.hpp"
#include "tdk/pot/report.hpp"
#include "tdk/pot/series.hpp"

namespace tdk::app {
namespace {

using nlohmann::json;

pot::PotSpec read_spec(VerbContext& ctx, std::vector<std::string>* warnings = nullptr) {
  pot::PotSpec spec = pot::parse_pot_spec(ctx.study.root(), ctx.study.base_dir(), 1);
  std::vector<std::string> w = pot::validate(spec, ctx.study.root());
  ctx.study.finish();
  if (warnings) *warnings = std::move(w);
  return spec;
}

// ParaView frames: particles (radius, type, id), root bonds as lines, the meshes as triangles.
class Frames {
 public:
  Frames(Output& out, bool on) : out_(out), on_(on) {}
  void add(const pot::Frame& f) {
    if (!on_) return;
    const std::string stem = fmt::format("frames/pot_{:04d}", n_++);
    io::PolyData p;
    io::VtkArray rad{"radius_m", 1, {}, false}, type{"type", 1, {}, true}, id{"id", 1, {}, true};
    for (std::size_t k = 0; k < f.x.size(); ++k) {
      p.points.insert(p.points.end(), {f.x[k].x, f.x[k].y, f.x[k].z});
      rad.values.push_back(f.r[k]);
      type.values.push_back(f.type[k]);
      id.values.push_back(static_cast<double>(k));
    }
    p.point_data = {rad, type, id};
    io::PolyData b;
    b.points = p.points;
    for (const auto& e : f.bonds) b.lines.push_back({e[0], e[1]});
    if (b.lines.empty()) b.points.clear();
    io::PolyData m;
    for (const auto& mesh : f.meshes) {
      const auto base = static_cast<std::int64_t>(m.point_count());
      for (const auto& v : mesh.vertices) m.points.insert(m.points.end(), {v.x(), v.y(), v.z()});
      for (const auto& t : mesh.triangles) m.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    }
    for (auto [name, data] : {std::pair{"particles", &p}, std::pair{"roots", &b}, std::pair{"walls", &m}}) {
      const std::string file = fmt::format("{}_{}.vtp", stem, name);
      out_.text(file, io::to_vtp(*data));
      steps_[name].emplace_back(f.t, file);
    }
  }
  void finish() {
    for (const auto& [name, steps] : steps_) out_.text(fmt::format("pot_{}.pvd", name), io::to_pvd(steps));
  }

 private:
  Output& out_;
  bool on_;
  int n_ = 0;
  std::map<std::string, std::vector<std::pair<double, std::string>>> steps_;
};

// The prepared pot: the study's checkpoint, or prepared here and saved as prepared.bin.
pot::Prepared prepared_pot(VerbContext& ctx, const pot::PotSpec& spec, const pot::Hooks& hooks) {
  if (!spec.prepared.empty()) {
    if (!std::filesystem::exists(spec.prepared))
      throw InputError(Problem{ctx.study.file(), 0, 0, "pot.prepared",
                               fmt::format("no prepared pot {}", spec.prepared.string()),
                               "run `tdk pot prepare` first, or leave pot.prepared out"});
    return pot::adopt_prepared(spec,
                               dem::load_checkpoint(spec.prepared, pot::prepared_tag(spec), pot::rest_model(spec)));
  }
  return pot::prepare(spec, ctx.run(), hooks);
}

// Saves a state a run hands over: the prepared pot (prepared.bin) or a stopped run (interrupted.bin).
pot::Hooks hooks_for(VerbContext& ctx, const pot::PotSpec& spec, Frames& frames) {
  pot::Hooks h;
  h.frame = [&frames](pot::Frame&& f) { frames.add(f); };
  if (!ctx.inv.write_files) return h;
  const std::filesystem::path dir = ctx.inv.out_dir;
  const std::uint64_t tag = pot::prepared_tag(spec);
  h.checkpoint = [dir, tag](const dem::Model&, const dem::State& s, const std::string& stage) {
    if (stage != "prepared" && stage != "extracted") {
      std::filesystem::create_directories(dir);
      dem::save_checkpoint(dir / "interrupted.bin", s, tag);
    } else if (stage == "prepared") {
      std::filesystem::create_directories(dir);
      dem::save_checkpoint(dir / "prepared.bin", s, tag);
    }
  };
  return h;
}

void stop_unless_done(const dem::Summary& s) {
  if (s.status == dem::RunStatus::kCancelled) throw Cancelled();
  if (!s.ok()) throw RuntimeError(s.message);
}

VerbResult pot_prepare(VerbContext& ctx) {
  const pot::PotSpec spec = read_spec(ctx);
  Frames frames(ctx.out, spec.output.write_frames);
  const pot::Prepared p = pot::prepare(spec, ctx.run(), hooks_for(ctx, spec, frames));
  frames.finish();
  stop_unless_done(p.summary);
  VerbResult r;
  r.json = {{"capability", "pot prepare"},
            {"status", "completed"},
            {"substrate_spheres", p.substrate},
            {"root_spheres", p.root_spheres},
            {"bonds", p.bonds},
            {"surface_mm", p.surface * 1e3},
            {"solid_fraction", p.solid_fraction},
            {"plate_force_N", p.plate_force},
            {"plate_height_mm", p.plate_height * 1e3},
            {"checkpoint", "prepared.bin"},
            {"warnings", p.summary.warnings}};
  ctx.out.csv("stages.csv", pot::stage_table(p.stages, {}));
  r.text = p.summary.message + "\n";
  for (const auto& w : p.summary.warnings) r.text += "  warning: " + w + "\n";
  return r;
}

VerbResult pot_extract(VerbContext& ctx) {
  std::vector<std::string> warnings;
  const pot::PotSpec spec = read_spec(ctx, &warnings);
  Frames frames(ctx.out, spec.output.write_frames);
  std::map<std::string, pot::Frame> kept;  // the before and after pictures
  pot::Hooks hooks = hooks_for(ctx, spec, frames);
  hooks.frame = [&](pot::Frame&& f) {
    frames.add(f);
    if (f.stage == "start" || f.stage == "lift" || f.stage == "final") kept[f.stage] = f;
  };
  const pot::Prepared p = prepared_pot(ctx, spec, hooks);
  stop_unless_done(p.summary);
  const pot::Extraction e = pot::extract(spec, p, ctx.run(), hooks);
  frames.finish();
  if (e.summary.status == dem::RunStatus::kCancelled) {
    ctx.out.json("summary.json", pot::to_json(spec, p, e));
    throw Cancelled();
  }
  stop_unless_done(e.summary);
  VerbResult r;
  r.json = pot::to_json(spec, p, e);
  r.json["capability"] = "pot extract";
  r.text = pot::summary_text(spec, p, e);
  for (const auto& w : warnings) {
    r.text += "  warning: " + w + "\n";
    r.json["warnings"].push_back(w);
  }
  const std::string forces = pot::force_figure(e).svg();
  const Table stages = pot::stage_table(p.stages, e.stages);
  ctx.out.csv("forces.csv", pot::force_table(e));
  ctx.out.svg("forces.svg", forces);
  ctx.out.csv("stages.csv", stages);
  // The report section: the headline measures, the force on the needles, the pot before and after.
  const pot::Measures& m = e.after_extraction;
  r.section = report::Section("pot_extract", "One extraction of the pot");
  r.section.paragraph(fmt::format(
      "{} substrate spheres and {} root spheres ({} bonds) in a {:g}/{:g}/{:g} mm cell; four needles at α {:g}°, "
      "β {:g}°, d3 {:g} mm, {:g} mm deep.",
      p.substrate, p.root_spheres, p.bonds, spec.cell.top * 1e3, spec.cell.bottom * 1e3, spec.cell.depth * 1e3,
      spec.needle.included_angle * 180.0 / std::numbers::pi, spec.needle.entry_angle * 180.0 / std::numbers::pi,
      spec.needle.spacing * 1e3, pot::insertion_depth(spec.needle, spec.cell, p.surface) * 1e3));
  r.section.headline({
      {"mass retained after the lift",
       fmt::format("{:.1f} % ({} the paper's ≥ {:g} % rule)", 100.0 * m.retained_fraction,
                   m.success ? "meets" : "fails", 100.0 * spec.success_fraction)},
      {"upper / lateral deformation (§3.3)",
       fmt::format("{:.2f} / {:.2f} mm", m.edges.upper * 1e3, m.edges.lateral * 1e3)},
      {"the same against the start",
       fmt::format("{:.2f} / {:.2f} mm", m.edges_from_start.upper * 1e3, m.edges_from_start.lateral * 1e3)},
      {"peak pull on the needles", fmt::format("{:.3g} N", e.forces.peak_total_pull)},
      {"particles left in the cell", fmt::format("{}", m.left_in_cell)},
      {"root bonds broken", fmt::format("{}", m.bonds_broken)},
  });
  r.section.figure(forces, "Force on each needle against time (N, from the particles)");
  if (kept.count("start")) {
    const std::string svg =
        pot::section_figure(spec, kept["start"], "The pot before the needles (section y = 0)").svg();
    ctx.out.svg("section_before.svg", svg);
    r.section.figure(svg, "Before: particles within a radius of the section y = 0");
  }
  if (kept.count("lift")) {
    const std::string svg = pot::section_figure(spec, kept["lift"], "The pot lifted out (section y = 0)").svg();
    ctx.out.svg("section_after.svg", svg);
    r.section.figure(svg, "After the lift: what the needles carry and what stays in the cell");
  }
  r.section.table(stages, "Stages: simulated time, steps and wall time");
  r.outcome = e.after_extraction.success ? Outcome::kOk : Outcome::kFailsRequirements;
  return r;
}

// A factor series or the L9: one prepared pot, the runs over processes (sweep), the figures.
VerbResult pot_series(VerbContext& ctx, pot::SeriesKind kind) {
  const pot::PotSpec spec = read_spec(ctx);
  if (!ctx.inv.study)
    throw InputError(Problem{"", 0, 0, "STUDY", "a series needs a study file", "tdk pot series STUDY.toml"});
  const std::filesystem::path out = ctx.inv.out_dir;
  std::filesystem::create_directories(out);
  // The prepared pot every run branches from.
  std::filesystem::path prepared = spec.prepared;
  if (prepared.empty()) {
    prepared = out / "prepared.bin";
    if (!std::filesystem::exists(prepared)) {
      Frames none(ctx.out, false);
      const pot::Prepared p = pot::prepare(spec, ctx.run(), hooks_for(ctx, spec, none));
      stop_unless_done(p.summary);
    }
  }
  const pot::SeriesPlan plan = pot::series_plan(kind, std::filesystem::absolute(*ctx.inv.study), prepared);
  std::error_code ec;
  sweep::LaunchOptions launch;
  launch.executable = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw RuntimeError("cannot find the tdk executable (/proc/self/exe): " + ec.message());
  launch.workers = std::max(1, ctx.run().threads);
  const auto runs = sweep::expand(plan.plan);
  sweep::claim_output(out, plan.plan, runs);
  tdk::RunOptions child = ctx.run();
  child.threads = 1;
  const sweep::SweepSummary ss = sweep::run_local(plan.plan, runs, out, launch, child);
  if (ss.summary.status == Status::kCancelled) throw Cancelled();
  const pot::SeriesResult res = pot::collect_series(plan, runs, out);
  VerbResult r;
  r.json = res.json;
  r.json["capability"] = kind == pot::SeriesKind::kL9 ? "pot l9" : "pot series";
  r.json["runs"] = {{"total", ss.total}, {"done", ss.done}, {"failed", ss.failed}, {"started", ss.started}};
  r.text = res.text + fmt::format("  runs: {} done, {} failed, {} started by this call (-j {})\n", ss.done, ss.failed,
                                  ss.started, launch.workers);
  ctx.out.csv(kind == pot::SeriesKind::kL9 ? "l9.csv" : "series.csv", res.table);
  for (const auto& [name, fig] : res.figures) ctx.out.svg(name, fig.svg());
  for (const auto& [name, t] : res.tables) ctx.out.csv(name, t);
  ctx.out.text(kind == pot::SeriesKind::kL9 ? "l9_report.md" : "series_report.md", res.report);
  r.outcome = ss.failed > 0 ? Outcome::kNotConverged : Outcome::kOk;
  return r;
}

std::vector<Flag> pot_flags() {
  return {
      key_flag("pot.tray", "Cell from the tray catalogue (seed001_72, seed001_128, ...)"),
      key_flag("pot.time_step_s", "DEM time step (s)"),
      key_flag("pot.seed", "The pot's own seed: fill and root generator (--seed is the global flag)").named("pot_seed"),
      key_flag("pot.prepared", "A prepared pot (prepared.bin of `tdk pot prepare`) to branch from"),
      key_flag("pot.substrate.count", "Substrate spheres (the paper: 20000)"),
      key_flag("pot.substrate.radius_mm", "Substrate sphere radius (mm; the paper: 0.6)"),
      key_flag("pot.root.source", "generated, rsml or none"),
      key_flag("pot.root.file", "RSML file of the root system (source = rsml)"),
      key_flag("pot.needle.included_angle_deg", "Needle included angle α (deg)"),
      key_flag("pot.needle.entry_angle_deg",
               "Needle entry angle β (deg), from the cell wall by default (pot.needle.entry_angle_from)"),
      key_flag("pot.needle.spacing_mm", "Needle spacing d3 (mm)"),
      key_flag("pot.needle.root_opening_mm", "Needle root opening d1 (mm)"),
      key_flag("pot.needle.edge_distance_mm", "Insertion edge distance ε (mm)"),
      key_flag("pot.needle.transfer_speed_mm_per_s", "Spacing-change speed, factor D (mm/s)"),
      switch_flag("pot.output.write_frames", "Write VTP/PVD frames"),
  };
}

}  // namespace

Capability make_pot_capability() {
  Capability c;
  c.name = "pot";
  c.help = "Root–soil pot extraction (Cui et al. 2022, §3): DEM pot with roots, needles, deformation and mass retained";
  c.report_title = "The cam end-effector paper (Cui et al. 2022), §3: the root–soil pot extraction";
  // The demo: the small pot through every stage (a few seconds on one core; --quick: no frames).
  c.demo = {{"extract", "seed001_pot_small.toml", "seed001_pot_small", {{"pot.output.write_frames", "false"}}}};
  c.verbs = {
      {.name = "prepare",
       .help = "Fill, settle, compact and relax a pot; save prepared.bin",
       .flags = pot_flags(),
       .body = pot_prepare},
      {.name = "extract",
       .help = "One extraction: needles in, hold, lift, transfer; deformation (§3.3), mass retained, forces, frames",
       .flags = pot_flags(),
       .body = pot_extract},
      {.name = "series",
       .help =
           "The paper's three single-factor series (Table 4, Fig. 13): 15 runs from one prepared pot (-j, resumable)",
       .flags = pot_flags(),
       .body = [](VerbContext& x) { return pot_series(x, pot::SeriesKind::kTable4); },
       .shared_output = true},
      {.name = "l9",
       .help = "The L9 of Table 5 (α, β, d3, speed) with range analysis beside Tables 6–8 (-j, resumable)",
       .flags = pot_flags(),
       .body = [](VerbContext& x) { return pot_series(x, pot::SeriesKind::kL9); },
       .shared_output = true},
  };
  return c;
}

}  // namespace tdk::app
