// `tdk dem`: run a DEM study (particles, plane walls, Hertz–Mindlin + CDT) and the peer benchmark.
// Parse (src/dem/spec.cpp) -> step (src/dem/engine.cpp) -> VTP/PVD frames, time-series CSV, plots,
// checkpoints -> report section.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <optional>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "dem_measures.hpp"
#include "tdk/core/error.hpp"
#include "tdk/dem/bench_case.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/spec.hpp"
#include "tdk/io/output.hpp"
#include "tdk/io/vtk.hpp"
#include "tdk/plot/figure.hpp"

namespace tdk::app {
namespace {

using dem::State;
using dem::Vec3;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double load_average() {
  std::ifstream f("/proc/loadavg");
  double l = -1.0;
  f >> l;
  return l;
}

// The checkpoint's tag: what a state must match to continue this study.
std::uint64_t checkpoint_tag(const dem::DemSpec& d) {
  std::string key = fmt::format("{}|{}|{}|{}|{}", d.particles.size(), d.model.dt, d.model.skin,
                                d.model.materials.size(), d.model.walls.size());
  for (const auto& p : d.particles) key += fmt::format("|{}", p.radius);
  key += fmt::format("|bonds {}|holds {}", d.bonds.size(), d.model.bonded.holds.size());  // dem-bonds
  for (const auto& m : d.model.meshes) key += "|mesh " + m.name;  // dem-walls: mesh histories are keyed by index
  return io::fnv1a64(key);
}

io::PolyData particle_frame(const State& s) {
  io::PolyData d;
  const std::size_t n = s.size();
  io::VtkArray vel{"velocity_m_per_s", 3, {}, false}, om{"angular_velocity_rad_per_s", 3, {}, false},
      frc{"force_N", 3, {}, false}, rad{"radius_m", 1, {}, false}, typ{"type", 1, {}, true}, id{"id", 1, {}, true};
  const auto put = [](std::vector<double>& v, const Vec3& a) { v.insert(v.end(), {a.x, a.y, a.z}); };
  for (std::size_t p = 0; p < n; ++p) {
    put(d.points, s.x[p]);
    put(vel.values, s.v[p]);
    put(om.values, s.w[p]);
    put(frc.values, s.f[p]);
    rad.values.push_back(s.r[p]);
    typ.values.push_back(s.type[p]);
    id.values.push_back(s.id[p]);
  }
  d.point_data = {vel, om, frc, rad, typ, id};
  return d;
}

io::PolyData contact_frame(const dem::Model& m, const State& s) {
  io::PolyData d;
  io::VtkArray frc{"force_N", 3, {}, false}, mag{"force_magnitude_N", 1, {}, false};
  for (const auto& c : dem::contact_list(m, s)) {
    const std::int64_t k = static_cast<std::int64_t>(d.point_count());
    for (auto q : {c.i, c.j}) d.points.insert(d.points.end(), {s.x[q].x, s.x[q].y, s.x[q].z});
    d.lines.push_back({k, k + 1});
    frc.values.insert(frc.values.end(), {c.force.x, c.force.y, c.force.z});
    mag.values.push_back(dem::norm(c.force));
  }
  d.cell_data = {frc, mag};
  return d;
}

// dem-bonds: bonds as VTP lines (elastic force, axial force > 0 in tension, the two breakage
// stresses, broken flag); broken bonds stay in the file with zero loads so ParaView can filter them.
// A triangle-mesh wall where it is at time t (world frame, m), one triangle per cell, with each
// triangle's world normal: the tool as ParaView should draw it next to the particles.
io::PolyData mesh_frame(const dem::MeshWall& mw, double t) {
  io::PolyData d;
  const dem::TriangleMesh& mesh = mw.geometry->mesh;
  const dem::Pose pose = mw.motion.at(t);
  d.points.reserve(3 * mesh.vertices.size());
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d x = mw.motion.to_world(pose, v);
    d.points.insert(d.points.end(), {x.x(), x.y(), x.z()});
  }
  io::VtkArray normal{"normal", 3, {}, false};
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const auto& tri = mesh.triangles[k];
    d.triangles.push_back({tri[0], tri[1], tri[2]});
    const Eigen::Vector3d n = pose.rotation * mw.geometry->topo.normals[k];
    normal.values.insert(normal.values.end(), {n.x(), n.y(), n.z()});
  }
  d.cell_data = {std::move(normal)};
  return d;
}

// A file-name-safe form of a mesh's name.
std::string file_stem(const std::string& name) {
  std::string o;
  for (char c : name) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return o.empty() ? std::string("mesh") : o;
}

io::PolyData bond_frame(const dem::Model& m, const State& s) {
  io::PolyData d;
  io::VtkArray frc{"force_N", 3, {}, false}, ax{"axial_force_N", 1, {}, false}, sg{"sigma_Pa", 1, {}, false},
      ta{"tau_Pa", 1, {}, false}, br{"broken", 1, {}, true};
  for (const auto& b : dem::bond_records(m, s)) {
    const std::int64_t k = static_cast<std::int64_t>(d.point_count());
    for (auto q : {b.i, b.j}) d.points.insert(d.points.end(), {s.x[q].x, s.x[q].y, s.x[q].z});
    d.lines.push_back({k, k + 1});
    frc.values.insert(frc.values.end(), {b.force.x, b.force.y, b.force.z});
    ax.values.push_back(b.axial_force);
    sg.values.push_back(b.sigma);
    ta.values.push_back(b.tau);
    br.values.push_back(b.broken ? 1.0 : 0.0);
  }
  d.cell_data = {frc, ax, sg, ta, br};
  return d;
}

struct Series {
  Table table;
  std::vector<double> t, ke, rot, pe, el, tot, cpp;
  bool bonded = false;                    // dem-bonds: bonds or held particles in the study
  std::vector<double> broken;             // broken bonds
  std::vector<std::vector<double>> held;  // |force| on each held particle (N)
  std::vector<std::vector<Vec3>> mesh_force;  ///< dem-walls: per mesh, the force on it at each row (N)
};

Series make_series(const dem::Model& m, const State& st) {
  std::vector<std::string> cols = {"t_s",      "kinetic_J", "rotational_J",        "potential_J",      "elastic_J",
                                   "total_J",  "particle_contacts", "wall_contacts", "contacts_per_particle"};
  for (const auto& w : m.walls)
    for (const char* c : {"fx_N", "fy_N", "fz_N", "tx_N_m", "ty_N_m", "tz_N_m"}) cols.push_back(w.name + "_" + c);
  for (const auto& w : m.meshes)  // dem-models: load on each mesh wall, torque about its moving pivot
    for (const char* c : {"fx_N", "fy_N", "fz_N", "tx_N_m", "ty_N_m", "tz_N_m"}) cols.push_back(w.name + "_" + c);
  Series s;
  s.bonded = !st.bonds.list.empty() || !m.bonded.holds.empty();
  if (s.bonded) {  // dem-bonds: broken bonds, force on each held particle
    cols.push_back("broken_bonds");
    for (const auto& h : m.bonded.holds)
      for (const char* c : {"fx_N", "fy_N", "fz_N"}) cols.push_back(h.name + "_" + c);
    s.held.resize(m.bonded.holds.size());
  }
  s.table = Table(cols);
  return s;
}

void record(Series& ser, const dem::Model& m, const State& s) {
  const dem::Measures me = dem::measure(m, s);
  const double t = static_cast<double>(s.step) * m.dt;
  const double cpp = 2.0 * static_cast<double>(me.particle_contacts) / static_cast<double>(std::max<std::size_t>(1, s.size()));
  std::vector<Cell> row = {t, me.kinetic, me.rotational, me.potential, me.elastic, me.total(),
                           static_cast<double>(me.particle_contacts), static_cast<double>(me.wall_contacts), cpp};
  for (std::size_t q = 0; q < m.walls.size(); ++q) {
    const Vec3 f = q < s.wall_force.size() ? s.wall_force[q] : Vec3{}, tq = q < s.wall_torque.size() ? s.wall_torque[q] : Vec3{};
    for (double v : {f.x, f.y, f.z, tq.x, tq.y, tq.z}) row.push_back(v);
  }
  for (std::size_t q = 0; q < m.meshes.size(); ++q) {
    const auto& mw = s.mesh_walls;
    const Vec3 f = q < mw.force.size() ? mw.force[q] : Vec3{}, tq = q < mw.torque.size() ? mw.torque[q] : Vec3{};
    for (double v : {f.x, f.y, f.z, tq.x, tq.y, tq.z}) row.push_back(v);
    ser.mesh_force.resize(m.meshes.size());
    ser.mesh_force[q].push_back(f);
  }
  if (ser.bonded) {
    row.push_back(static_cast<double>(s.bonds.broken));
    ser.broken.push_back(static_cast<double>(s.bonds.broken));
    const std::vector<Vec3> hf = dem::held_forces(m, s);
    for (std::size_t q = 0; q < hf.size(); ++q) {
      for (double v : {hf[q].x, hf[q].y, hf[q].z}) row.push_back(v);
      ser.held[q].push_back(dem::norm(hf[q]));
    }
  }
  ser.table.add_row(row);
  ser.t.push_back(t);
  ser.ke.push_back(me.kinetic);
  ser.rot.push_back(me.rotational);
  ser.pe.push_back(me.potential);
  ser.el.push_back(me.elastic);
  ser.tot.push_back(me.total());
  ser.cpp.push_back(cpp);
}

plot::Figure energy_figure(const Series& s) {
  plot::Figure f;
  f.title = "Energies";
  f.xlabel = "time (s)";
  f.ylabel = "energy (mJ)";
  const auto mj = [](std::vector<double> v) {
    for (auto& x : v) x *= 1e3;
    return v;
  };
  // Potential energy relative to its final value, so all curves share one scale.
  std::vector<double> pe = s.pe;
  const double pe_end = pe.empty() ? 0.0 : pe.back();
  for (auto& x : pe) x -= pe_end;
  f.line(s.t, mj(s.ke), "kinetic");
  f.line(s.t, mj(s.rot), "rotational");
  f.line(s.t, mj(pe), "potential (rel. to end)");
  f.line(s.t, mj(s.el), "elastic (contacts)");
  return f;
}

plot::Figure contacts_figure(const Series& s) {
  plot::Figure f;
  f.title = "Coordination";
  f.xlabel = "time (s)";
  f.ylabel = "particle contacts per particle";
  f.line(s.t, s.cpp, "contacts per particle");
  f.legend = plot::LegendPos::kNone;
  return f;
}

plot::Figure held_figure(const dem::Model& m, const Series& s) {
  plot::Figure f;
  f.title = "Force on the held spheres";
  f.xlabel = "time (s)";
  f.ylabel = "force magnitude (N)";
  for (std::size_t q = 0; q < s.held.size(); ++q) f.line(s.t, s.held[q], m.bonded.holds[q].name);
  return f;
}

plot::Figure broken_figure(const Series& s) {
  plot::Figure f;
  f.title = "Broken bonds";
  f.xlabel = "time (s)";
  f.ylabel = "bonds broken";
  f.line(s.t, s.broken, "broken bonds");
  f.legend = plot::LegendPos::kNone;
  return f;
}

// dem-walls: the load the particles put on each mesh (a needle's insertion and pull-out force).
plot::Figure mesh_loads_figure(const Series& s, const dem::Model& m) {
  plot::Figure f;
  f.title = "Loads on the meshes";
  f.xlabel = "time (s)";
  f.ylabel = "force on the mesh (N)";
  for (std::size_t q = 0; q < m.meshes.size() && q < s.mesh_force.size(); ++q) {
    std::vector<double> fz, mag;
    for (const Vec3& v : s.mesh_force[q]) {
      fz.push_back(v.z);
      mag.push_back(dem::norm(v));
    }
    fz.resize(s.t.size(), 0.0);
    mag.resize(s.t.size(), 0.0);
    f.line(s.t, fz, m.meshes[q].name + " F_z");
    f.line(s.t, mag, m.meshes[q].name + " |F|");
  }
  return f;
}

VerbResult run_dem(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  dem::DemSpec spec = dem::parse_dem_spec(st.root(), st.base_dir(), inv.run.seed);
  const std::vector<std::string> warnings = dem::validate_dem_spec(spec, st.root());
  const dem::BulkMeasureSpec bulk_spec = dem::parse_bulk_measures(st.root());  // dem-valid: [dem.measure]
  st.finish();
  const dem::Model& model = spec.model;
  const int threads = std::max(1, inv.run.threads);
  const std::uint64_t tag = checkpoint_tag(spec);

  // --- State: fresh, or continued from a checkpoint ---
  State s;
  if (auto rs = inv.option("restart")) {
    s = dem::load_checkpoint(*rs, tag);
  } else {
    s = dem::make_state(model, spec.particles, threads, spec.bonds);
  }
  const long total = static_cast<long>(std::llround(spec.duration / model.dt));
  const long rec_every = std::max(1L, static_cast<long>(std::llround(spec.record_interval / model.dt)));
  const long frame_every =
      spec.output_interval > 0 ? std::max(1L, static_cast<long>(std::llround(spec.output_interval / model.dt))) : total;
  const std::filesystem::path ckpt = inv.out_dir / "checkpoint.bin";

  io::OutputDir out(inv.out_dir);
  std::vector<std::pair<double, std::string>> frames, cframes, bframes;
  std::vector<std::vector<std::pair<double, std::string>>> mframes(model.meshes.size());
  const auto write_frame = [&] {
    if (!inv.write_files) return;
    const std::string name = fmt::format("particles_{:06d}.vtp", frames.size());
    out.write_text(name, io::to_vtp(particle_frame(s)));
    frames.emplace_back(static_cast<double>(s.step) * model.dt, name);
    out.write_text("particles.pvd", io::to_pvd(frames));
    if (spec.write_contacts) {
      const std::string cn = fmt::format("contacts_{:06d}.vtp", cframes.size());
      out.write_text(cn, io::to_vtp(contact_frame(model, s)));
      cframes.emplace_back(static_cast<double>(s.step) * model.dt, cn);
      out.write_text("contacts.pvd", io::to_pvd(cframes));
    }
    for (std::size_t q = 0; q < model.meshes.size(); ++q) {  // each mesh where it is now
      const std::string stem = fmt::format("mesh{}_{}", q, file_stem(model.meshes[q].name));
      const std::string mn = fmt::format("{}_{:06d}.vtp", stem, mframes[q].size());
      const double t = static_cast<double>(s.step) * model.dt;
      out.write_text(mn, io::to_vtp(mesh_frame(model.meshes[q], t)));
      mframes[q].emplace_back(t, mn);
      out.write_text(stem + ".pvd", io::to_pvd(mframes[q]));
    }
    if (!s.bonds.list.empty()) {  // dem-bonds
      const std::string bn = fmt::format("bonds_{:06d}.vtp", bframes.size());
      out.write_text(bn, io::to_vtp(bond_frame(model, s)));
      bframes.emplace_back(static_cast<double>(s.step) * model.dt, bn);
      out.write_text("bonds.pvd", io::to_pvd(bframes));
    }
  };
  long last_ckpt = -1;
  const auto checkpoint = [&] {
    if (!inv.write_files) return;
    dem::save_checkpoint(ckpt, s, tag);
    last_ckpt = s.step;
  };

  // --- Time loop: advance to the next event (record, frame, checkpoint, cancel check) ---
  Series ser = make_series(model, s);
  record(ser, model, s);
  write_frame();
  const double w0 = seconds_since(t0);
  const long start_step = s.step;
  constexpr long kCancelCheck = 2000;
  while (s.step < total) {
    long next = std::min(total, (s.step / rec_every + 1) * rec_every);
    next = std::min(next, (s.step / frame_every + 1) * frame_every);
    if (spec.checkpoint_every > 0) next = std::min(next, (s.step / spec.checkpoint_every + 1) * spec.checkpoint_every);
    next = std::min(next, s.step + kCancelCheck);
    if (!dem::advance(model, s, next - s.step, threads)) {
      throw RuntimeError(fmt::format(
          "dem run: a position or velocity became non-finite by t = {:.6g} s (step {}); the run stopped. {}", 
          static_cast<double>(s.step) * model.dt, s.step,
          last_ckpt >= 0 ? fmt::format("Last good checkpoint: {} (step {}); restart with --restart.", ckpt.string(), last_ckpt)
                         : std::string("No checkpoint was written (set checkpoint_every_steps).")));
    }
    if (s.step % rec_every == 0 || s.step == total) record(ser, model, s);
    if (s.step % frame_every == 0 || s.step == total) write_frame();
    if (spec.checkpoint_every > 0 && s.step % spec.checkpoint_every == 0) checkpoint();
    if (inv.run.cancelled()) {
      checkpoint();
      throw Cancelled();
    }
    inv.run.report(static_cast<double>(s.step) / static_cast<double>(total),
                   fmt::format("t = {:.4f} s of {:.4g} s", static_cast<double>(s.step) * model.dt, spec.duration));
  }
  checkpoint();
  const double loop_s = seconds_since(t0) - w0;

  // --- Result ---
  const dem::Measures me = dem::measure(model, s);
  const dem::TimeStepCheck tc = dem::check_time_step(model, s, spec.impact_speed);
  const double cpp = 2.0 * static_cast<double>(me.particle_contacts) / static_cast<double>(s.size());
  VerbResult r;
  nlohmann::json walls = nlohmann::json::array();
  for (std::size_t q = 0; q < model.walls.size(); ++q)
    walls.push_back({{"name", model.walls[q].name},
                     {"force_N", {s.wall_force[q].x, s.wall_force[q].y, s.wall_force[q].z}},
                     {"torque_N_m", {s.wall_torque[q].x, s.wall_torque[q].y, s.wall_torque[q].z}}});
  for (std::size_t q = 0; q < model.meshes.size() && q < s.mesh_walls.force.size(); ++q)
    walls.push_back({{"name", model.meshes[q].name},
                     {"force_N", {s.mesh_walls.force[q].x, s.mesh_walls.force[q].y, s.mesh_walls.force[q].z}},
                     {"torque_N_m", {s.mesh_walls.torque[q].x, s.mesh_walls.torque[q].y, s.mesh_walls.torque[q].z}}});
  const double ps = static_cast<double>(s.size()) * static_cast<double>(s.step - start_step) / std::max(loop_s, 1e-9);
  r.json = {{"status", "converged"},
            {"particles", s.size()},
            {"steps", s.step},
            {"simulated_s", static_cast<double>(s.step) * model.dt},
            {"time_step_s", model.dt},
            {"rayleigh_time_s", tc.rayleigh_s},
            {"time_step_fraction_of_rayleigh", tc.fraction},
            {"hertz_steps_per_collision", tc.steps_per_collision},
            {"kinetic_J", me.kinetic},
            {"rotational_J", me.rotational},
            {"elastic_J", me.elastic},
            {"particle_contacts", me.particle_contacts},
            {"wall_contacts", me.wall_contacts},
            {"contacts_per_particle", cpp},
            {"walls", walls},
            {"neighbor_list_builds", s.nl.builds},
            {"bytes_per_particle", dem::bytes_per_particle(s)},
            {"particle_steps_per_s", ps},
            {"threads", threads},
            {"state_hash", fmt::format("{:016x}", dem::state_hash(s))},
            {"warnings", warnings}};
  if (ser.bonded) {  // dem-bonds
    long by_tension = 0, by_shear = 0;
    for (const auto& b : s.bonds.list) {
      by_tension += b.broken && b.broke_by == 1 ? 1 : 0;
      by_shear += b.broken && b.broke_by == 2 ? 1 : 0;
    }
    nlohmann::json holds = nlohmann::json::array();
    const std::vector<Vec3> hf = dem::held_forces(model, s);
    for (std::size_t q = 0; q < hf.size(); ++q)
      holds.push_back({{"name", model.bonded.holds[q].name},
                       {"force_N", {hf[q].x, hf[q].y, hf[q].z}},
                       {"peak_force_N", ser.held[q].empty() ? 0.0 : *std::max_element(ser.held[q].begin(), ser.held[q].end())}});
    r.json["bonds"] = s.bonds.list.size();
    r.json["broken_bonds"] = s.bonds.broken;
    r.json["broken_by_tension"] = by_tension;
    r.json["broken_by_shear"] = by_shear;
    r.json["held"] = holds;
  }
  r.text = fmt::format("dem run: {} particles, {:.4g} s simulated in {} steps ({:.2f} s wall, {:.3g} particle-steps/s, {} threads)\n"
                       "  contacts per particle {:.2f}, wall contacts {}, kinetic energy {:.3g} J, dt = {:.1f} % of Rayleigh time\n",
                       s.size(), static_cast<double>(s.step) * model.dt, s.step, loop_s, ps, threads, cpp, me.wall_contacts,
                       me.kinetic, 100 * tc.fraction);
  // dem-valid: bulk measures of the final state ([dem.measure]).
  const BulkMeasures bulk = bulk_spec.any() ? take_bulk_measures(bulk_spec, s) : BulkMeasures{};
  if (bulk_spec.any()) {
    r.json["measures"] = bulk.json;
    r.text += bulk.text;
  }
  if (ser.bonded) {
    r.text += fmt::format("  bonds {}, broken {} ({} in tension, {} in shear)\n", s.bonds.list.size(), s.bonds.broken,
                          r.json["broken_by_tension"].get<long>(), r.json["broken_by_shear"].get<long>());
    for (const auto& h : r.json["held"])
      r.text += fmt::format("  held '{}': peak force {:.4g} N\n", h["name"].get<std::string>(), h["peak_force_N"].get<double>());
  }
  for (const auto& w : warnings) r.text += "  warning: " + w + "\n";

  const plot::Figure fe = energy_figure(ser), fc = contacts_figure(ser);
  r.section = report::Section("dem_run", "DEM run");
  r.section.headline({{"particles", fmt::format("{}", s.size())},
                      {"simulated", fmt::format("{:.3g} s", static_cast<double>(s.step) * model.dt)},
                      {"contacts per particle", fmt::format("{:.2f}", cpp)},
                      {"speed", fmt::format("{:.3g} particle-steps/s ({} thr.)", ps, threads)}});
  r.section.paragraph(fmt::format(
      "{} spheres under gravity, Hertz–Mindlin (no slip) contacts with damping from restitution, dt = {:g} s "
      "({:.1f} % of the Rayleigh time, {:.0f} steps per Hertz collision at {:g} m/s).",
      s.size(), model.dt, 100 * tc.fraction, tc.steps_per_collision, spec.impact_speed));
  r.section.figure(fe.svg(), "Energies over time: the kinetic energy of the falling spheres is dissipated by the contacts.");
  r.section.figure(fc.svg(), "Particle–particle contacts per particle (coordination number) over time.");
  const bool meshes = !model.meshes.empty();
  const plot::Figure fm = meshes ? mesh_loads_figure(ser, model) : plot::Figure{};
  if (meshes)
    r.section.figure(fm.svg(), "Force the particles put on each mesh over time (z component and magnitude); the "
                               "torques, about each mesh's moving pivot, are in timeseries.csv.");
  if (bulk.heap_figure)
    r.section.figure(bulk.heap_figure->svg(), "Free surface of the heap (highest particle top per bin) and the Theil–Sen "
                                              "fit of its flank between the toe and the crest.");
  const plot::Figure fh = held_figure(model, ser), fb = broken_figure(ser);
  if (ser.bonded) {
    r.section.paragraph(fmt::format(
        "{} parallel bonds (Potyondy & Cundall 2004: normal, shear, bending and twisting springs from the bond moduli, "
        "breakage by tensile and shear strength), {} broken by the end ({} in tension, {} in shear); {} held spheres.",
        s.bonds.list.size(), s.bonds.broken, r.json["broken_by_tension"].get<long>(), r.json["broken_by_shear"].get<long>(),
        model.bonded.holds.size()));
    if (!ser.held.empty()) r.section.figure(fh.svg(), "Force on the held (clamped or driven) spheres over time.");
    if (!s.bonds.list.empty()) r.section.figure(fb.svg(), "Bonds broken over time (Potyondy & Cundall 2004 strengths).");
  }
  if (inv.write_files) {
    out.write_csv("timeseries.csv", ser.table);
    out.write_svg("energy.svg", fe.svg(), inv.png);
    out.write_svg("contacts.svg", fc.svg(), inv.png);
    if (meshes) out.write_svg("mesh_loads.svg", fm.svg(), inv.png);
    if (bulk.heap_table) out.write_csv("heap_profile.csv", *bulk.heap_table);
    if (bulk.heap_figure) out.write_svg("heap.svg", bulk.heap_figure->svg(), inv.png);
    if (ser.bonded && !ser.held.empty()) out.write_svg("held.svg", fh.svg(), inv.png);
    if (ser.bonded && !s.bonds.list.empty()) out.write_svg("bonds.svg", fb.svg(), inv.png);
    r.files = out.files();
  }
  write_standard_files(inv, "dem run", st, r, seconds_since(t0));
  return r;
}

VerbResult bench_dem(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  // The case: a study file (default examples/dem_peer_bed.toml, the case bench/peer.py compares with
  // LIGGGHTS-PUBLIC), optionally with another bed of spheres (--bed) and tiled (--tile).
  const std::filesystem::path study = inv.study ? *inv.study : dem::default_bench_study();
  io::Study st = io::Study::load(study, inv.overrides);
  dem::DemSpec spec = dem::parse_dem_spec(st.root(), st.base_dir(), inv.run.seed);
  dem::validate_dem_spec(spec, st.root());
  st.finish();
  const std::optional<std::filesystem::path> bed =
      inv.option("bed") ? std::optional<std::filesystem::path>(*inv.option("bed")) : std::nullopt;
  long steps = 20000;
  if (auto o = inv.option("steps")) {
    try {
      steps = std::stol(*o);
    } catch (const std::exception&) {
      steps = 0;
    }
    if (steps <= 0) throw InputError(Problem{"", 0, 0, "steps", fmt::format("'{}' is not a positive step count", *o), "--steps 20000"});
  }
  long tiles = 1;
  if (auto o = inv.option("tile")) {
    try {
      tiles = std::stol(*o);
    } catch (const std::exception&) {
      tiles = 0;
    }
    if (tiles < 1 || tiles > 64)
      throw InputError(Problem{"", 0, 0, "tile", fmt::format("'{}' is not a tile count from 1 to 64", *o), "--tile 7"});
  }
  const int threads = std::max(1, inv.run.threads);
  dem::BenchCase bc{std::move(spec.model), bed ? dem::read_particle_csv(*bed) : std::move(spec.particles)};
  bc = dem::tile_bench_case(std::move(bc), static_cast<int>(tiles));
  State s = dem::make_state(bc.model, bc.particles, threads);
  const dem::Measures m0 = dem::measure(bc.model, s);

  // --- The timed loop (set-up excluded, as the peer's figure) ---
  const double load0 = load_average();
  const double c0 = cpu_seconds();
  const auto w0 = std::chrono::steady_clock::now();
  const bool ok = dem::advance(bc.model, s, steps, threads);
  const double wall = seconds_since(w0);
  const double cpu = cpu_seconds() - c0;
  if (!ok) throw RuntimeError("dem bench: the benchmark state became non-finite");
  const double n = static_cast<double>(s.size());
  const double ps = n * static_cast<double>(steps) / wall;
  const double cpp = 2.0 * static_cast<double>(m0.particle_contacts) / n;

  VerbResult r;
  r.json = {{"particle_steps_per_s", ps},
            {"threads", threads},
            {"tiles", tiles},
            {"steps", steps},
            {"particles", s.size()},
            {"contacts_per_particle", cpp},
            {"wall_contacts", m0.wall_contacts},
            {"wall_s", wall},
            {"cpu_s", cpu},
            {"particle_steps_per_cpu_s", n * static_cast<double>(steps) / cpu},
            {"ns_per_particle_step", 1e9 * wall / (n * static_cast<double>(steps))},
            {"bytes_per_particle", dem::bytes_per_particle(s)},
            {"neighbor_list_builds", s.nl.builds},
            {"load_average_1min", load0},
            {"study", study.string()},
            {"bed", bed ? bed->string() : std::string("(the study's)")},
            {"conventions", bc.model.pairs.empty() || bc.model.pairs[0].conventions == dem::Conventions::kTdk ? "tdk" : "liggghts"},
            {"state_hash", fmt::format("{:016x}", dem::state_hash(s))}};
  r.text = fmt::format("dem bench: {} particles, {} steps, {} thread(s): {:.3g} particle-steps/s ({:.1f} ns per particle-step; "
                       "{:.3g} per CPU-second)\n  contacts per particle {:.2f}, {:.0f} B per particle, load average {:.1f}\n",
                       s.size(), steps, threads, ps, 1e9 * wall / (n * static_cast<double>(steps)),
                       n * static_cast<double>(steps) / cpu, cpp, dem::bytes_per_particle(s), load0);
  r.section = report::Section("dem_bench", "DEM peer benchmark");
  r.section.paragraph(r.text);
  write_standard_files(inv, "dem bench", st, r, seconds_since(t0));
  return r;
}

}  // namespace

Capability make_dem_capability() {
  Capability c;
  c.name = "dem";
  c.help = "Discrete element simulation of spheres (Hertz–Mindlin, rolling friction, plane walls)";
  c.report_title = "Discrete element engine";
  c.verbs.push_back(Verb{"run", "Run a DEM study: VTP/PVD frames, time series, checkpoints",
                         {FlagSpec{"restart", "Continue from a checkpoint file written by an earlier run", "", false, false, "FILE"},
                          FlagSpec{"duration_s", "Simulated time (s)", "dem.duration_s"}},
                         run_dem});
  c.verbs.push_back(Verb{"bench", "Time a DEM study's stepping loop (default examples/dem_peer_bed.toml, the peer bed) and print particle-steps/s",
                         {FlagSpec{"steps", "Time steps to time (default 20000)", "", false, false, "N"},
                          FlagSpec{"bed", "Another bed of spheres: CSV with x_m, y_m, z_m, radius_m (default: the study's particles)", "", false, false, "FILE"},
                          FlagSpec{"tile", "Lay N x N copies of the bed side by side (N = 7: 980,000 spheres)", "", false, false, "N"}},
                         bench_dem});
  // --quick: the first 0.1 s of the 0.6 s settling run.
  c.demo = {DemoStudy{"run", "dem_settle.toml", "dem_settle", {{"dem.duration_s", "0.1"}}},
            DemoStudy{"run", "dem_root_pull.toml", "dem_root_pull"}};
  return c;
}

}  // namespace tdk::app
