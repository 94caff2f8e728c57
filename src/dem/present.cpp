// What `tdk dem run` reports of a run: summary.json, the human summary, the report section and
// the figures written after the observer's frames and checkpoints.
#include "tdk/dem/present.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "tdk/dem/engine.hpp"

namespace tdk::dem {

// The summary.json of a run: the run's outcome, then the final state's figures.
nlohmann::json run_json(const DemSpec& spec, const State& s, const Summary& sum, int threads,
                        const std::vector<std::string>& warnings) {
  const Model& model = spec.model;
  const Measures me = measure(model, s);
  const TimeStepCheck tc = check_time_step(model, s, spec.impact_speed);
  const double cpp = 2.0 * static_cast<double>(me.particle_contacts) / static_cast<double>(s.size());
  const auto xyz = [](const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); };
  nlohmann::json walls = nlohmann::json::array();
  for (std::size_t q = 0; q < model.walls.size() && q < s.wall_force.size(); ++q)
    walls.push_back(
        {{"name", model.walls[q].name}, {"force_N", xyz(s.wall_force[q])}, {"torque_N_m", xyz(s.wall_torque[q])}});
  for (std::size_t q = 0; q < model.meshes.size() && q < s.mesh_walls.force.size(); ++q)
    walls.push_back({{"name", model.meshes[q].name},
                     {"force_N", xyz(s.mesh_walls.force[q])},
                     {"torque_N_m", xyz(s.mesh_walls.torque[q])}});
  const double ps = static_cast<double>(s.size()) * static_cast<double>(sum.steps()) / std::max(sum.wall_s, 1e-9);
  const char* status = sum.ok() ? "completed" : sum.status == RunStatus::kCancelled ? "interrupted" : "failed";
  nlohmann::json j = {{"status", status},
                      {"message", sum.message},
                      {"particles", s.size()},
                      {"steps", s.step},
                      {"simulated_s", sum.simulated_s},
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
                      {"bytes_per_particle", bytes_per_particle(s)},
                      {"particle_steps_per_s", ps},
                      {"threads", threads},
                      {"state_hash", fmt::format("{:016x}", state_hash(s))},
                      {"warnings", warnings}};
  if (sum.last_checkpoint_step >= 0) j["last_checkpoint_step"] = sum.last_checkpoint_step;
  return j;
}

// The bonds' part of the summary (bonds or held particles in the study).
void add_bond_json(nlohmann::json& j, const Model& model, const State& s, const DemSeries& ser) {
  long by_tension = 0, by_shear = 0;
  for (const auto& b : s.bonds.list) {
    by_tension += b.broken && b.broke_by == 1 ? 1 : 0;
    by_shear += b.broken && b.broke_by == 2 ? 1 : 0;
  }
  nlohmann::json holds = nlohmann::json::array();
  const std::vector<Vec3> hf = held_forces(model, s);
  for (std::size_t q = 0; q < hf.size(); ++q)
    holds.push_back({{"name", model.bonded.holds[q].name},
                     {"force_N", {hf[q].x, hf[q].y, hf[q].z}},
                     {"peak_force_N", peak_held_force(ser, model, q)}});
  j["bonds"] = s.bonds.list.size();
  j["broken_bonds"] = s.bonds.broken;
  j["broken_by_tension"] = by_tension;
  j["broken_by_shear"] = by_shear;
  j["held"] = holds;
}

// The human summary and the report section of a finished (or interrupted) run.
void describe_run(report::StudyResult& r, const DemSpec& spec, const State& s, const Summary& sum, const DemSeries& ser,
                  const BulkMeasures& bulk, bool bonded) {
  const Model& model = spec.model;
  const nlohmann::json& j = r.json;
  const double cpp = j["contacts_per_particle"].get<double>(), ps = j["particle_steps_per_s"].get<double>();
  const double frac = j["time_step_fraction_of_rayleigh"].get<double>(), sim = j["simulated_s"].get<double>();
  const int threads = j["threads"].get<int>();
  r.text = fmt::format(
      "dem run: {} particles, {:.4g} s simulated in {} steps ({:.2f} s wall, {:.3g} particle-steps/s, {} threads)\n"
      "  contacts per particle {:.2f}, wall contacts {}, kinetic energy {:.3g} J, dt = {:.1f} % of Rayleigh time\n",
      s.size(), sim, s.step, sum.wall_s, ps, threads, cpp, j["wall_contacts"].get<long>(), j["kinetic_J"].get<double>(),
      100 * frac);
  r.text += bulk.text;
  if (bonded) {
    r.text += fmt::format("  bonds {}, broken {} ({} in tension, {} in shear)\n", s.bonds.list.size(), s.bonds.broken,
                          j["broken_by_tension"].get<long>(), j["broken_by_shear"].get<long>());
    for (const auto& h : j["held"])
      r.text += fmt::format("  held '{}': peak force {:.4g} N\n", h["name"].get<std::string>(),
                            h["peak_force_N"].get<double>());
  }
  for (const auto& w : j["warnings"]) r.text += "  warning: " + w.get<std::string>() + "\n";

  r.section = report::Section("dem_run", "DEM run");
  r.section.headline({{"particles", fmt::format("{}", s.size())},
                      {"simulated", fmt::format("{:.3g} s", sim)},
                      {"contacts per particle", fmt::format("{:.2f}", cpp)},
                      {"speed", fmt::format("{:.3g} particle-steps/s ({} thr.)", ps, threads)}});
  r.section.paragraph(fmt::format(
      "{} spheres under gravity, Hertz-Mindlin (no slip) contacts with damping from restitution, dt = {:g} s "
      "({:.1f} % of the Rayleigh time, {:.0f} steps per Hertz collision at {:g} m/s).",
      s.size(), model.dt, 100 * frac, j["hertz_steps_per_collision"].get<double>(), spec.impact_speed));
  r.section.figure(energy_figure(ser).svg(),
                   "Energies over time on a log scale: kinetic, rotational, potential (relative to the last frame) "
                   "and the elastic energy stored in the contacts.");
  r.section.figure(contacts_figure(ser).svg(),
                   "Particle–particle contacts per particle (coordination number) over time.");
  if (!model.meshes.empty())
    r.section.figure(mesh_loads_figure(ser, model).svg(),
                     "Force the particles put on each mesh over time (z component and magnitude); the "
                     "torques, about each mesh's moving pivot, are in timeseries.csv.");
  if (bulk.heap_figure)
    r.section.figure(bulk.heap_figure->svg(),
                     "Free surface of the heap (highest particle top per bin) and the Theil–Sen "
                     "fit of its flank between the toe and the crest.");
  if (bonded) {
    r.section.paragraph(fmt::format(
        "{} parallel bonds (Potyondy & Cundall 2004: normal, shear, bending and twisting springs from the bond moduli, "
        "breakage by tensile and shear strength), {} broken by the end ({} in tension, {} in shear); {} held spheres.",
        s.bonds.list.size(), s.bonds.broken, j["broken_by_tension"].get<long>(), j["broken_by_shear"].get<long>(),
        model.bonded.holds.size()));
    if (!model.bonded.holds.empty())
      r.section.figure(held_figure(ser, model).svg(), "Force on the held (clamped or driven) spheres over time.");
    if (!s.bonds.list.empty())
      r.section.figure(broken_figure(ser).svg(), "Bonds broken over time (Potyondy & Cundall 2004 strengths).");
  }
}

// The figures and tables of a run as files (after the frames and checkpoints the observer wrote).
void write_run_files(io::OutputDir& out, bool png, const Model& model, const State& s, const DemSeries& ser,
                     const BulkMeasures& bulk, bool bonded) {
  out.write_svg("energy.svg", energy_figure(ser).svg(), png);
  out.write_svg("contacts.svg", contacts_figure(ser).svg(), png);
  if (!model.meshes.empty()) out.write_svg("mesh_loads.svg", mesh_loads_figure(ser, model).svg(), png);
  if (bulk.heap_table) out.write_csv("heap_profile.csv", *bulk.heap_table);
  if (bulk.heap_figure) out.write_svg("heap.svg", bulk.heap_figure->svg(), png);
  if (bonded && !model.bonded.holds.empty()) out.write_svg("held.svg", held_figure(ser, model).svg(), png);
  if (bonded && !s.bonds.list.empty()) out.write_svg("bonds.svg", broken_figure(ser).svg(), png);
}

}  // namespace tdk::dem
