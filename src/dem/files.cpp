// The files of `tdk dem run` (dem_output.hpp): frames, the streamed time series, checkpoints, figures.
#include "tdk/dem/files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/forces.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/io/csv.hpp"
#include "tdk/io/vtk.hpp"

namespace tdk::dem {
namespace {

using dem::State;
using dem::Vec3;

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

// The plane walls where they are at time t: each a square quad about the particles' centre
// projected onto it, wide enough to hold them (a plane has no edges of its own), with its normal.
io::PolyData wall_frame(const dem::Model& m, const State& s, double t) {
  io::PolyData d;
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300}, c{};
  double rmax = 0;
  for (std::size_t p = 0; p < s.size(); ++p) {
    lo = {std::min(lo.x, s.x[p].x), std::min(lo.y, s.x[p].y), std::min(lo.z, s.x[p].z)};
    hi = {std::max(hi.x, s.x[p].x), std::max(hi.y, s.x[p].y), std::max(hi.z, s.x[p].z)};
    c = c + s.x[p];
    rmax = std::max(rmax, s.r[p]);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, s.size()));
  c = s.size() ? Vec3{c.x / n, c.y / n, c.z / n} : Vec3{};
  const double half = s.size() ? 0.6 * dem::norm(hi - lo) + 4 * rmax : 0.1;
  io::VtkArray normal{"normal", 3, {}, false}, id{"wall", 1, {}, true};
  const auto walls = dem::walls_at(m, t);
  for (std::size_t q = 0; q < walls.size(); ++q) {
    const dem::WallNow& w = walls[q];
    const Vec3 p = c - w.normal * dem::dot(c - w.point, w.normal);  // the centre on the plane
    const Vec3 a = std::fabs(w.normal.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    Vec3 u = dem::cross(w.normal, a);
    u = u * (1.0 / dem::norm(u));
    const Vec3 v = dem::cross(w.normal, u);
    const std::int64_t k = static_cast<std::int64_t>(d.point_count());
    for (const auto& [su, sv] :
         {std::pair{-1.0, -1.0}, std::pair{1.0, -1.0}, std::pair{1.0, 1.0}, std::pair{-1.0, 1.0}}) {
      const Vec3 x = p + u * (su * half) + v * (sv * half);
      d.points.insert(d.points.end(), {x.x, x.y, x.z});
    }
    d.quads.push_back({k, k + 1, k + 2, k + 3});
    normal.values.insert(normal.values.end(), {w.normal.x, w.normal.y, w.normal.z});
    id.values.push_back(static_cast<double>(q));
  }
  d.cell_data = {normal, id};
  return d;
}

// Bonds as VTP lines (elastic force, axial force > 0 in tension, the two breakage stresses, broken
// flag); broken bonds stay in the file with zero loads so ParaView can filter them.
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

// A file-name-safe form of a mesh's name.
std::string file_stem(const std::string& name) {
  std::string o;
  for (char c : name) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return o.empty() ? std::string("mesh") : o;
}

std::vector<std::string> series_columns(const dem::Model& m, bool bonded) {
  std::vector<std::string> cols = {"t_s",     "kinetic_J",         "rotational_J",  "potential_J",          "elastic_J",
                                   "total_J", "particle_contacts", "wall_contacts", "contacts_per_particle"};
  const auto loads = [&](const std::string& name) {
    for (const char* c : {"fx_N", "fy_N", "fz_N", "tx_N_m", "ty_N_m", "tz_N_m"}) cols.push_back(name + "_" + c);
  };
  for (const auto& w : m.walls) loads(w.name);
  for (const auto& w : m.meshes) loads(w.name);  // load on each mesh wall, torque about its moving pivot
  if (bonded) {                                  // broken bonds, force on each held particle
    cols.push_back("broken_bonds");
    for (const auto& h : m.bonded.holds)
      for (const char* c : {"fx_N", "fy_N", "fz_N"}) cols.push_back(h.name + "_" + c);
  }
  return cols;
}

// The CSV text of rows alone (no header), as io::to_csv writes them.
std::string rows_text(const std::vector<std::string>& columns, const std::vector<std::vector<double>>& rows) {
  Table t(columns);
  for (const auto& r : rows) t.add_row(std::vector<Cell>(r.begin(), r.end()));
  const std::string all = io::to_csv(t);
  return all.substr(all.find('\n') + 1);
}

// Where the loads of mesh q and the force on held particle q start (series_columns' order; by
// position, as two objects may share a name).
constexpr std::size_t kFirstLoad = 9;
std::size_t mesh_column(const dem::Model& m, std::size_t q) { return kFirstLoad + 6 * (m.walls.size() + q); }
std::size_t hold_column(const dem::Model& m, std::size_t q) {
  return kFirstLoad + 6 * (m.walls.size() + m.meshes.size()) + 1 + 3 * q;
}

// Column c over the rows, and |(c, c + 1, c + 2)|.
std::vector<double> column_at(const DemSeries& s, std::size_t c) {
  std::vector<double> v;
  for (const auto& r : s.rows) v.push_back(c < r.size() ? r[c] : 0.0);
  return v;
}
std::vector<double> magnitude(const DemSeries& s, std::size_t c) {
  std::vector<double> m;
  for (const auto& r : s.rows) m.push_back(c + 2 < r.size() ? dem::norm(Vec3{r[c], r[c + 1], r[c + 2]}) : 0.0);
  return m;
}

}  // namespace

std::vector<double> DemSeries::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) return {};
  const std::size_t c = static_cast<std::size_t>(it - columns.begin());
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[c]);
  return v;
}

Table DemSeries::table() const {
  Table t(columns);
  for (const auto& r : rows) t.add_row(std::vector<Cell>(r.begin(), r.end()));
  return t;
}

DemFiles::DemFiles(const dem::DemSpec& spec, io::OutputDir& out, bool write_files, std::uint64_t tag,
                   const State& start)
    : spec_(spec), out_(out), write_(write_files), tag_(tag) {
  bonds_ = !start.bonds.list.empty();
  bonded_ = bonds_ || !spec.model.bonded.holds.empty();
  series_.columns = series_columns(spec.model, bonded_);
  pvds_.push_back({"particles", {}});
  if (spec.write_contacts) pvds_.push_back({"contacts", {}});
  for (std::size_t q = 0; q < spec.model.meshes.size(); ++q)
    pvds_.push_back({fmt::format("mesh{}_{}", q, file_stem(spec.model.meshes[q].name)), {}});
  if (bonds_) pvds_.push_back({"bonds", {}});
  if (!spec.model.walls.empty()) pvds_.push_back({"walls", {}});
  if (write_) continue_series(start.step);
}

DemFiles::~DemFiles() {
  if (fd_ >= 0) ::close(fd_);
}

void DemFiles::continue_series(long start_step) {
  const std::filesystem::path file = out_.dir() / "timeseries.csv";
  const double dt = spec_.model.dt;
  // --- A restart keeps the rows an earlier run wrote here before the checkpoint's step (the file is
  // this observer's own: the same header line, then plain numbers) ---
  const std::string header = io::to_csv(Table(series_.columns));
  if (start_step > 0) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(file, ec)) {
      const std::string text = io::read_file(file);
      if (text.compare(0, header.size(), header) == 0) {
        std::size_t at = header.size();
        while (at < text.size()) {
          const std::size_t eol = text.find('\n', at);
          if (eol == std::string::npos) break;  // a last line cut short by a kill
          std::vector<double> row;
          const char* p = text.data() + at;
          while (p < text.data() + eol) {
            char* q = nullptr;
            row.push_back(std::strtod(p, &q));
            if (q == p) break;
            p = q + (q < text.data() + eol && *q == ',' ? 1 : 0);
          }
          if (row.size() != series_.columns.size() || std::llround(row[0] / dt) >= start_step) break;
          series_.rows.push_back(std::move(row));
          at = eol + 1;
        }
      }
    }
    kept_ = static_cast<long>(series_.rows.size());
    if (kept_ == 0)
      note_ = fmt::format(
          "timeseries.csv starts at the checkpoint (t = {:.6g} s): this folder holds no earlier series of "
          "this study; its first rows are in the first run's folder",
          static_cast<double>(start_step) * dt);
    // Frames of the earlier run that are in this folder stay in the PVD collections.
    const dem::RunOptions o = dem::run_options(spec_, {});
    const long fe = o.frame_every > 0 ? o.frame_every : std::max(1L, o.end_step);
    for (Pvd& p : pvds_)
      for (long k = 0; k * fe < start_step; ++k) {
        const std::string name = fmt::format("{}_{:06d}.{}", p.stem, k, spec_.vtk_unstructured ? "vtu" : "vtp");
        if (std::filesystem::exists(out_.dir() / name, ec))
          p.frames.emplace_back(static_cast<double>(std::min(k * fe, o.end_step)) * dt, name);
      }
  }
  // --- The file so far, atomically, then appended row by row ---
  io::write_file_atomic(file,
                        header + (series_.rows.empty() ? std::string() : rows_text(series_.columns, series_.rows)));
  fd_ = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw RuntimeError(fmt::format("cannot append to {}: {}", file.string(), std::strerror(errno)));
}

void DemFiles::append(const std::vector<double>& row) {
  series_.rows.push_back(row);
  if (fd_ < 0) return;
  const std::string line = rows_text(series_.columns, {row});
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t w = ::write(fd_, line.data() + done, line.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      const int err = errno;
      throw RuntimeError(
          fmt::format("cannot append to {}: {}", (out_.dir() / "timeseries.csv").string(), std::strerror(err)));
    }
    done += static_cast<std::size_t>(w);
  }
}

void DemFiles::record(const dem::Model& m, const State& s) {
  const dem::Measures me = dem::measure(m, s);
  const double t = static_cast<double>(s.step) * m.dt;
  const double cpp =
      2.0 * static_cast<double>(me.particle_contacts) / static_cast<double>(std::max<std::size_t>(1, s.size()));
  std::vector<double> row = {t,
                             me.kinetic,
                             me.rotational,
                             me.potential,
                             me.elastic,
                             me.total(),
                             static_cast<double>(me.particle_contacts),
                             static_cast<double>(me.wall_contacts),
                             cpp};
  const auto loads = [&](const std::vector<Vec3>& f, const std::vector<Vec3>& tq, std::size_t q) {
    const Vec3 a = q < f.size() ? f[q] : Vec3{}, b = q < tq.size() ? tq[q] : Vec3{};
    row.insert(row.end(), {a.x, a.y, a.z, b.x, b.y, b.z});
  };
  for (std::size_t q = 0; q < m.walls.size(); ++q) loads(s.wall_force, s.wall_torque, q);
  for (std::size_t q = 0; q < m.meshes.size(); ++q) loads(s.mesh_walls.force, s.mesh_walls.torque, q);
  if (bonded_) {
    row.push_back(static_cast<double>(s.bonds.broken));
    for (const Vec3& f : dem::held_forces(m, s)) row.insert(row.end(), {f.x, f.y, f.z});
  }
  append(row);
}

void DemFiles::frame(const dem::Model& m, const State& s) {
  if (!write_) return;
  const double t = static_cast<double>(s.step) * m.dt;
  // Frame k of the schedule is named k, so a restart continues the numbering of the first run.
  const dem::RunOptions o = dem::run_options(spec_, {});
  const long fe = o.frame_every > 0 ? o.frame_every : std::max(1L, o.end_step);
  const long k = (s.step + fe - 1) / fe;
  const auto put = [&](Pvd& p, const io::PolyData& d) {
    // .vtp for ParaView (binary appended on request); .vtu for readers without PolyData (meshio).
    const std::string name = fmt::format("{}_{:06d}.{}", p.stem, k, spec_.vtk_unstructured ? "vtu" : "vtp");
    out_.write_text(name, spec_.vtk_unstructured ? io::to_vtu(d)
                                                 : io::to_vtp(d, spec_.vtk_binary ? io::VtkEncoding::kAppendedBinary
                                                                                  : io::VtkEncoding::kAscii));
    p.frames.emplace_back(t, name);
    out_.write_text(p.stem + ".pvd", io::to_pvd(p.frames));
  };
  std::size_t at = 0;
  put(pvds_[at++], particle_frame(s));
  if (spec_.write_contacts) put(pvds_[at++], contact_frame(m, s));
  for (const auto& mw : m.meshes) put(pvds_[at++], mesh_frame(mw, t));
  if (bonds_) put(pvds_[at++], bond_frame(m, s));
  if (!m.walls.empty()) put(pvds_[at], wall_frame(m, s, t));
}

std::string DemFiles::checkpoint(const dem::Model&, const State& s) {
  if (!write_) return {};
  // The series first: on disk it is never behind the checkpoint a restart continues from.
  if (fd_ >= 0 && ::fsync(fd_) != 0)
    throw RuntimeError(
        fmt::format("cannot flush {}: {}", (out_.dir() / "timeseries.csv").string(), std::strerror(errno)));
  const std::filesystem::path file = out_.dir() / "checkpoint.bin";
  dem::save_checkpoint(file, s, tag_);
  return file.string();
}

void DemFiles::finish() {
  if (!write_) return;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  out_.write_csv("timeseries.csv", series_.table());
}

plot::Figure energy_figure(const DemSeries& s) {
  plot::Figure f;
  f.title = "Energies";
  f.xlabel = "time (s)";
  f.ylabel = "energy (mJ)";
  f.ylog = true;  // energies span decades: settling shows only on a log scale
  const auto mj = [](std::vector<double> v) {
    for (auto& x : v) x *= 1e3;
    return v;
  };
  // Potential energy relative to its final value, so all curves share one scale.
  std::vector<double> pe = s.column("potential_J");
  const double pe_end = pe.empty() ? 0.0 : pe.back();
  for (auto& x : pe) x -= pe_end;
  const std::vector<double> t = s.column("t_s");
  f.line(t, mj(s.column("kinetic_J")), "kinetic");
  f.line(t, mj(s.column("rotational_J")), "rotational");
  f.line(t, mj(pe), "potential (rel. to end)");
  f.line(t, mj(s.column("elastic_J")), "elastic (contacts)");
  return f;
}

namespace {
// One column of the series against time, without a legend.
plot::Figure column_figure(const DemSeries& s, const char* title, const char* ylabel, const char* column,
                           const char* label) {
  plot::Figure f;
  f.title = title;
  f.xlabel = "time (s)";
  f.ylabel = ylabel;
  f.line(s.column("t_s"), s.column(column), label);
  f.legend = plot::LegendPos::kNone;
  return f;
}
}  // namespace

plot::Figure contacts_figure(const DemSeries& s) {
  return column_figure(s, "Coordination", "particle contacts per particle", "contacts_per_particle",
                       "contacts per particle");
}

plot::Figure held_figure(const DemSeries& s, const dem::Model& m) {
  plot::Figure f;
  f.title = "Force on the held spheres";
  f.xlabel = "time (s)";
  f.ylabel = "force magnitude (N)";
  for (std::size_t q = 0; q < m.bonded.holds.size(); ++q)
    f.line(s.column("t_s"), magnitude(s, hold_column(m, q)), m.bonded.holds[q].name);
  return f;
}

plot::Figure broken_figure(const DemSeries& s) {
  return column_figure(s, "Broken bonds", "bonds broken", "broken_bonds", "broken bonds");
}

double peak_held_force(const DemSeries& s, const dem::Model& m, std::size_t q) {
  const std::vector<double> f = magnitude(s, hold_column(m, q));
  return f.empty() ? 0.0 : *std::max_element(f.begin(), f.end());
}

// The load the particles put on each mesh (a needle's insertion and pull-out force).
plot::Figure mesh_loads_figure(const DemSeries& s, const dem::Model& m) {
  plot::Figure f;
  f.title = "Loads on the meshes";
  f.xlabel = "time (s)";
  f.ylabel = "force on the mesh (N)";
  for (std::size_t q = 0; q < m.meshes.size(); ++q) {
    f.line(s.column("t_s"), column_at(s, mesh_column(m, q) + 2), m.meshes[q].name + " F_z");
    f.line(s.column("t_s"), magnitude(s, mesh_column(m, q)), m.meshes[q].name + " |F|");
  }
  return f;
}

}  // namespace tdk::dem
