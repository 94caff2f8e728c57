// tdk._tdk.Simulation: a DEM model and state built from a study's [dem] section, stepped from
// Python with the GIL released, its particle arrays exposed as NumPy views.
//
// Memory: State keeps particles as structures of arrays (std::vector<Vec3>, 24 B per entry, so an
// (N, 3) float64 array with strides (24, 8) is the vector itself). The neighbour-list rebuild
// re-sorts particles in place (dem/neighbor.cpp), so these buffers stay where they are for the
// life of the Simulation: positions, velocities, angular velocities, radii, masses, ids and
// material indices are zero-copy views, each holding a reference to the Simulation (`base`).
// The force and torque buffers are re-allocated with their overflow slots at each rebuild, so
// forces, torques, wall loads and contact lists are copies.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "tdk/dem/bulk_spec.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/run.hpp"
#include "tdk/dem/spec.hpp"
#include "tdk/io/study.hpp"

namespace py = pybind11;

namespace tdk::python {
namespace {

struct Simulation {
  dem::DemSpec spec;
  dem::State state;
  std::uint64_t tag = 0;
  int threads = 1;
  std::vector<std::string> warnings;
};

// The study is read exactly as `tdk dem run` reads it (spec, checks, bulk measures, unknown keys).
Simulation make_simulation(const std::string& text, const std::string& name, const io::Overrides& overrides,
                           std::uint64_t seed, int threads) {
  io::Study st = io::Study::parse(text, name, overrides);
  Simulation sim;
  sim.spec = dem::parse_dem_spec(st.root(), st.base_dir(), seed);
  sim.warnings = dem::validate_dem_spec(sim.spec, st.root());
  (void)dem::parse_bulk_measures(st.root());
  st.finish();
  sim.threads = std::max(1, threads);
  sim.tag = dem::checkpoint_tag(sim.spec);
  sim.state = dem::make_state(sim.spec.model, sim.spec.particles, sim.threads, sim.spec.bonds);
  return sim;
}

template <class T>
py::array view(std::vector<T>& v, std::size_t n, std::size_t cols, py::handle owner, bool writeable) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(n)}, strides{static_cast<py::ssize_t>(cols * sizeof(T))};
  if (cols > 1) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(sizeof(T));
  }
  py::array a(py::dtype::of<T>(), shape, strides, static_cast<const void*>(v.data()), owner);
  if (!writeable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array vec3_view(std::vector<dem::Vec3>& v, std::size_t n, py::handle owner, bool writeable) {
  static_assert(sizeof(dem::Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(n), 3};
  std::vector<py::ssize_t> strides{sizeof(dem::Vec3), sizeof(double)};
  py::array a(py::dtype::of<double>(), shape, strides, static_cast<const void*>(v.data()), owner);
  if (!writeable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array_t<double> vec3_copy(const std::vector<dem::Vec3>& v, std::size_t n) {
  py::array_t<double> a({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  std::memcpy(a.mutable_data(), v.data(), n * sizeof(dem::Vec3));
  return a;
}

// Hands frames and records to Python callables (with the GIL) and keeps checkpoints in one file.
class PyObserver final : public dem::Observer {
 public:
  PyObserver(py::object self, py::object on_frame, py::object on_record, std::optional<std::string> checkpoint,
             std::uint64_t tag)
      : self_(std::move(self)),
        on_frame_(std::move(on_frame)),
        on_record_(std::move(on_record)),
        checkpoint_(std::move(checkpoint)),
        tag_(tag) {}
  void record(const dem::Model&, const dem::State&) override { call(on_record_); }
  void frame(const dem::Model&, const dem::State&) override { call(on_frame_); }
  std::string checkpoint(const dem::Model&, const dem::State& s) override {
    if (!checkpoint_) return {};
    dem::save_checkpoint(*checkpoint_, s, tag_);
    return *checkpoint_;
  }

 private:
  void call(const py::object& f) {
    if (f.is_none()) return;
    py::gil_scoped_acquire gil;
    f(self_);
  }
  py::object self_, on_frame_, on_record_;
  std::optional<std::string> checkpoint_;
  std::uint64_t tag_;
};

py::dict summary_dict(const dem::Summary& s) {
  py::dict d;
  d["status"] = dem::to_string(s.status);
  d["message"] = s.message;
  d["first_step"] = s.first_step;
  d["last_step"] = s.last_step;
  d["steps"] = s.steps();
  d["simulated_s"] = s.simulated_s;
  d["wall_s"] = s.wall_s;
  d["records"] = s.records;
  d["frames"] = s.frames;
  d["checkpoints"] = s.checkpoints;
  d["last_checkpoint"] = s.last_checkpoint;
  d["warnings"] = s.warnings;
  return d;
}

}  // namespace

void bind_dem(py::module_& root) {
  py::module_ m = root.def_submodule("dem", "The DEM engine (dem/engine.hpp, dem/run.hpp)");
  py::class_<Simulation>(m, "Simulation",
                         "A DEM model and state from a study's [dem] section. SI units: m, s, kg, N, rad.")
      .def(py::init(&make_simulation), py::arg("text"), py::arg("name"), py::arg("overrides"), py::arg("seed") = 1,
           py::arg("threads") = 1)
      .def_property_readonly(
          "n", [](const Simulation& s) { return s.state.size(); }, "Particle count.")
      .def_property_readonly(
          "step", [](const Simulation& s) { return s.state.step; }, "Steps taken since t = 0.")
      .def_property_readonly(
          "time_s", [](const Simulation& s) { return static_cast<double>(s.state.step) * s.spec.model.dt; },
          "Simulated time (s).")
      .def_property_readonly(
          "dt_s", [](const Simulation& s) { return s.spec.model.dt; }, "Time step (s).")
      .def_property_readonly(
          "duration_s", [](const Simulation& s) { return s.spec.duration; }, "The study's simulated time (s).")
      .def_property_readonly(
          "schedule",
          [](const Simulation& s) {
            const dem::RunOptions o = dem::run_options(s.spec, {});
            py::dict d;
            d["end_step"] = o.end_step;
            d["record_every"] = o.record_every;
            d["frame_every"] = o.frame_every;
            d["checkpoint_every"] = o.checkpoint_every;
            return d;
          },
          "The study's schedule in steps: end_step, record_every, frame_every, checkpoint_every.")
      .def_property_readonly(
          "warnings", [](const Simulation& s) { return s.warnings; }, "The study's checks' warnings.")
      .def_readwrite("threads", &Simulation::threads,
                     "Worker threads of the force pass (results identical at any count).")
      .def_property_readonly("checkpoint_tag", [](const Simulation& s) { return s.tag; })
      .def(
          "advance",
          [](Simulation& s, long steps) {
            if (steps < 0) throw InputError(Problem{"", 0, 0, "steps", "must be >= 0", ""});
            py::gil_scoped_release nogil;
            return dem::advance(s.spec.model, s.state, steps, std::max(1, s.threads));
          },
          py::arg("steps") = 1,
          "Takes `steps` velocity-Verlet steps without the GIL; False when a value became non-finite.")
      .def(
          "run",
          [](py::object self, std::optional<long> end_step, std::optional<long> record_every,
             std::optional<long> frame_every, std::optional<long> checkpoint_every,
             std::optional<std::string> checkpoint, py::object on_frame, py::object on_record) {
            Simulation& s = self.cast<Simulation&>();
            dem::RunOptions o = dem::run_options(s.spec, {});  // the study's schedule, then what is given
            o.threads = std::max(1, s.threads);
            if (end_step) o.end_step = *end_step;
            if (record_every) o.record_every = std::max(1L, *record_every);
            if (frame_every) o.frame_every = std::max(0L, *frame_every);
            if (checkpoint_every) o.checkpoint_every = std::max(0L, *checkpoint_every);
            o.checkpoint_at_end = checkpoint.has_value();
            PyObserver obs(self, std::move(on_frame), std::move(on_record), std::move(checkpoint), s.tag);
            dem::Summary sum;
            {
              py::gil_scoped_release nogil;
              sum = dem::run(s.spec.model, s.state, o, obs);
            }
            return summary_dict(sum);
          },
          py::arg("end_step") = py::none(), py::arg("record_every") = py::none(), py::arg("frame_every") = py::none(),
          py::arg("checkpoint_every") = py::none(), py::arg("checkpoint") = py::none(),
          py::arg("on_frame") = py::none(), py::arg("on_record") = py::none(),
          "dem::run (the time loop of `tdk dem run`) to end_step, GIL released; the schedule defaults to the study's "
          "(duration_s, output_interval_s, record_interval_s), in steps. on_frame / on_record get the Simulation; "
          "checkpoint: a file kept at every checkpoint and at the end. Returns the run's summary.")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            auto& s = self.cast<Simulation&>();
            return vec3_view(s.state.x, s.state.size(), self, true);
          },
          "Centres (m), (N, 3) float64 view.")
      .def_property_readonly(
          "velocities",
          [](py::object self) {
            auto& s = self.cast<Simulation&>();
            return vec3_view(s.state.v, s.state.size(), self, true);
          },
          "Velocities (m/s), (N, 3) float64 view.")
      .def_property_readonly(
          "angular_velocities",
          [](py::object self) {
            auto& s = self.cast<Simulation&>();
            return vec3_view(s.state.w, s.state.size(), self, true);
          },
          "Angular velocities (rad/s), (N, 3) float64 view.")
      .def_property_readonly(
          "radii",
          [](py::object self) {
            auto& s = self.cast<Simulation&>();
            return view(s.state.r, s.state.size(), 1, self, false);
          },
          "Radii (m), read-only view.")
      .def_property_readonly(
          "masses",
          [](py::object self) {
            auto& s = self.cast<Simulation&>();
            return view(s.state.m, s.state.size(), 1, self, false);
          },
          "Masses (kg), read-only view.")
      .def_property_readonly(
          "ids",
          [](py::object self) {
            auto& s = self.cast<Simulation&>();
            return view(s.state.id, s.state.size(), 1, self, false);
          },
          "Creation index of each particle (uint32), read-only view: the particle at row i changes when the engine "
          "re-sorts.")
      .def_property_readonly(
          "materials",
          [](py::object self) {
            auto& s = self.cast<Simulation&>();
            return view(s.state.type, s.state.size(), 1, self, false);
          },
          "Material index of each particle (uint16), read-only view.")
      .def_property_readonly(
          "forces", [](const Simulation& s) { return vec3_copy(s.state.f, s.state.size()); },
          "Force on each particle (N) at the last step, (N, 3) copy.")
      .def_property_readonly(
          "torques", [](const Simulation& s) { return vec3_copy(s.state.t, s.state.size()); },
          "Torque on each particle (N m) at the last step, (N, 3) copy.")
      .def_property_readonly(
          "wall_forces", [](const Simulation& s) { return vec3_copy(s.state.wall_force, s.state.wall_force.size()); },
          "Load on each plane wall (N), (walls, 3) copy.")
      .def(
          "contacts",
          [](const Simulation& s) {
            const auto c = dem::contact_list(s.spec.model, s.state);
            py::array_t<std::uint32_t> i(static_cast<py::ssize_t>(c.size())), j(static_cast<py::ssize_t>(c.size()));
            py::array_t<double> f({static_cast<py::ssize_t>(c.size()), py::ssize_t{3}});
            auto *pi = i.mutable_data(), *pj = j.mutable_data();
            auto* pf = f.mutable_data();
            for (std::size_t k = 0; k < c.size(); ++k) {
              pi[k] = c[k].i;
              pj[k] = c[k].j;
              pf[3 * k] = c[k].force.x;
              pf[3 * k + 1] = c[k].force.y;
              pf[3 * k + 2] = c[k].force.z;
            }
            return py::make_tuple(i, j, f);
          },
          "Touching particle pairs (i, j row indices, force on i in N), copies.")
      .def(
          "measure",
          [](const Simulation& s) {
            const dem::Measures q = dem::measure(s.spec.model, s.state);
            py::dict d;
            d["kinetic_J"] = q.kinetic;
            d["rotational_J"] = q.rotational;
            d["potential_J"] = q.potential;
            d["elastic_J"] = q.elastic;
            d["total_J"] = q.total();
            d["particle_contacts"] = q.particle_contacts;
            d["wall_contacts"] = q.wall_contacts;
            d["list_entries"] = q.list_entries;
            return d;
          },
          "Energies (J) and contact counts.")
      .def(
          "recompute_forces",
          [](Simulation& s) {
            py::gil_scoped_release nogil;
            dem::compute_forces(s.spec.model, s.state, std::max(1, s.threads));
          },
          "Forces, torques and wall loads at the current positions and velocities (after editing them).")
      .def(
          "state_hash", [](const Simulation& s) { return dem::state_hash(s.state); },
          "FNV-1a 64 of x, v, w in creation order (equal hashes: equal states).")
      .def(
          "save_checkpoint",
          [](const Simulation& s, const std::string& path) { dem::save_checkpoint(path, s.state, s.tag); },
          py::arg("path"), "Writes the whole state (atomically) for a bit-identical continuation.")
      .def(
          "restored",
          [](const Simulation& s, const std::string& path) {
            Simulation c;
            c.spec = s.spec;
            c.tag = s.tag;
            c.threads = s.threads;
            c.warnings = s.warnings;
            c.state = dem::load_checkpoint(path, s.tag, c.spec.model);
            return c;
          },
          py::arg("path"), "A new Simulation of the same study continued from a checkpoint file.");
}

}  // namespace tdk::python
