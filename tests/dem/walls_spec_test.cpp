// dem-walls study keys: prescribed motion of meshes and plane walls (programme segments, inline and
// CSV time tables with units in the header, the old keys still working), and the closed-mesh
// insertion region (count, inside, no overlap; a mesh with holes is an input error naming the
// file and its open edges).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "common/cli.hpp"
#include "common/dem_study.hpp"
#include "common/paths.hpp"
#include "tdk/core/error.hpp"
#include "tdk/dem/engine.hpp"
#include "tdk/dem/forces.hpp"
#include "tdk/dem/insertion.hpp"
#include "tdk/dem/spec.hpp"
#include "tdk/dem/stl.hpp"
#include "tdk/io/atomic_file.hpp"

namespace tdk::dem {
namespace {

constexpr double kPi = std::numbers::pi;
const std::filesystem::path kTmp = std::filesystem::temp_directory_path();

std::string head() { return tdk::test::dem_header(); }

const char* kLattice = R"(
[[dem.particles]]
kind = "lattice"
material = "soil"
min_mm = [-3, -3, 2]
max_mm = [3, 3, 5]
radius_mm = 0.6
)";

// A cube of side s mm at the origin, outward triangles; `drop` triangles removed from the end.
std::filesystem::path write_cube(const std::string& name, double s, int drop = 0) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {s, 0, 0}, {s, s, 0}, {0, s, 0}, {0, 0, s}, {s, 0, s}, {s, s, s}, {0, s, s}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  m.triangles.resize(m.triangles.size() - static_cast<std::size_t>(drop));
  const auto f = kTmp / name;
  write_stl(f, m, /*ascii=*/true);
  return f;
}

std::vector<Problem> problems_of(const std::string& text) {
  io::Study st = io::Study::parse(text, "t.toml");
  parse_dem_spec(st.root(), kTmp, 1);
  try {
    st.finish();
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}
bool mentions(const std::vector<Problem>& ps, const std::string& key, const std::string& text) {
  for (const auto& p : ps)
    if (p.key.find(key) != std::string::npos && p.str().find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(WallsSpec, ProgrammesAndTimeTablesMoveMeshesAndPlanes) {
  const auto plate = write_cube("tdk_walls_spec_plate.stl", 4.0);
  io::write_file_atomic(kTmp / "tdk_walls_spec_needle.csv",
                        "t_ms,x_mm,z_mm,angle_deg\n0,0,0,0\n100,0,-10,10\n150,0,-10,10\n250,0,0,0\n");
  const std::string text = head() + kLattice + R"(
[[dem.mesh]]
name = "table_inline"
file = ")" + plate.string() +
                           R"("
material = "steel"
offset_mm = [-9, -9, 12]
pivot_mm = [0, 0, 2]
rotation_axis = [0, 1, 0]
[dem.mesh.motion_table]
t_s = [0, 0.1, 0.2]
x_mm = [0, 4, 4]
z_mm = [0, -2, -2]
angle_deg = [0, 30, 30]

[[dem.mesh]]
name = "needle_csv"
file = ")" + plate.string() +
                           R"("
material = "steel"
offset_mm = [5, -9, 12]
motion_table_file = "tdk_walls_spec_needle.csv"
rotation_axis = [0, 1, 0]

[[dem.mesh]]
name = "old_keys"
file = ")" + plate.string() +
                           R"("
material = "steel"
offset_mm = [-4, 5, 12]
velocity_mm_per_s = [0, 0, 5]

[[dem.wall]]
name = "tilting_floor"
point_mm = [0, 0, 0]
normal = [0, 0, 1]
material = "steel"
pivot_mm = [-5, 0, 0]
[[dem.wall.segment]]
duration_s = 0.1
velocity_mm_per_s = [0, 0, 10]
[[dem.wall.segment]]
duration_s = 0.5
angular_velocity_r_per_min = [0, -10, 0]

[[dem.wall]]
name = "old_plate"
point_mm = [0, 0, 10]
normal = [0, 0, -1]
material = "steel"
velocity_m_per_s = [0, 0, -0.01]
motion_stop_s = 0.5
)";
  io::Study st = io::Study::parse(text, "t.toml");
  DemSpec d = parse_dem_spec(st.root(), kTmp, 1);
  ASSERT_NO_THROW(st.finish());
  ASSERT_EQ(d.model.meshes.size(), 3u);
  ASSERT_EQ(d.model.walls.size(), 2u);

  // Inline table, halfway through its first row interval: 2 mm along x, 1 mm down, 15 degrees
  // about y through the pivot (offset + pivot_mm = (-9, -9, 14) mm).
  const PrescribedMotion& a = d.model.meshes[0].motion;
  EXPECT_NEAR(a.pivot().x(), -9e-3, 1e-15);
  EXPECT_NEAR(a.pivot().z(), 14e-3, 1e-15);
  const Pose pa = a.at(0.05);
  EXPECT_NEAR(pa.translation.x(), 2e-3, 1e-15);
  EXPECT_NEAR(pa.translation.z(), -1e-3, 1e-15);
  EXPECT_NEAR(std::atan2(pa.rotation(0, 2), pa.rotation(0, 0)), kPi / 12, 1e-12);
  EXPECT_NEAR(pa.velocity.x(), 0.04, 1e-12);       // 4 mm in 0.1 s
  EXPECT_NEAR(pa.omega.y(), kPi / 6 / 0.1, 1e-9);  // 30 degrees in 0.1 s
  // CSV in ms with no y column: held at 10 mm down during the pause, back by 250 ms.
  const Pose pb = d.model.meshes[1].motion.at(0.12);
  EXPECT_NEAR(pb.translation.z(), -10e-3, 1e-15);
  EXPECT_NEAR(pb.translation.y(), 0.0, 0.0);
  EXPECT_NEAR(std::atan2(pb.rotation(0, 2), pb.rotation(0, 0)), kPi / 18, 1e-12);
  EXPECT_NEAR(d.model.meshes[1].motion.at(0.3).translation.z(), 0.0, 1e-15);
  // The old constant-velocity keys still give a one-segment programme.
  EXPECT_NEAR(d.model.meshes[2].motion.at(0.2).translation.z(), 1e-3, 1e-15);

  // The plane: up 1 mm in 0.1 s, then turns about y through its moving pivot at 10 r/min.
  const PlaneWall& w = d.model.walls[0];
  const PlaneNow p1 = plane_at(w, 0.1);
  EXPECT_NEAR(p1.point.z, 1e-3, 1e-15);
  EXPECT_NEAR(p1.normal.z, 1.0, 1e-15);
  const double t = 0.4, angle = 10 * 2 * kPi / 60 * (t - 0.1);  // clockwise about +y (omega_y < 0)
  const PlaneNow p2 = plane_at(w, t);
  EXPECT_NEAR(p2.normal.x, -std::sin(angle), 1e-12);
  EXPECT_NEAR(p2.normal.z, std::cos(angle), 1e-12);
  EXPECT_NEAR(p2.pivot.x, -5e-3, 1e-15);
  EXPECT_NEAR(p2.pivot.z, 1e-3, 1e-15);
  // The plane still passes through the pivot's image: its point (5 mm from the pivot) turned.
  EXPECT_NEAR(dot(p2.point - p2.pivot, p2.normal), 0.0, 1e-15);
  EXPECT_NEAR(p2.omega.y, -10 * 2 * kPi / 60, 1e-12);
  // Translation keys on a plane still work.
  EXPECT_NEAR(plane_at(d.model.walls[1], 0.2).point.z, 8e-3, 1e-15);

  // And the whole thing runs.
  State s = make_state(d.model, d.particles);
  ASSERT_TRUE(advance(d.model, s, 50));
  std::filesystem::remove(plate);
  std::filesystem::remove(kTmp / "tdk_walls_spec_needle.csv");
}

TEST(WallsSpec, BadMotionKeysAreNamed) {
  const auto plate = write_cube("tdk_walls_spec_plate2.stl", 4.0);
  const std::string mesh = R"(
[[dem.mesh]]
name = "m"
file = ")" + plate.string() +
                           R"("
material = "steel"
)";
  // Both the old keys and a table.
  EXPECT_TRUE(mentions(
      problems_of(head() + kLattice + mesh + "velocity_mm_per_s = [0, 0, 5]\n[dem.mesh.motion_table]\nt_s = [0, 1]\n"),
      "velocity_mm_per_s", "not both"));
  // Times that do not increase, columns of the wrong length.
  EXPECT_TRUE(mentions(problems_of(head() + kLattice + mesh + "[dem.mesh.motion_table]\nt_s = [0, 0.2, 0.1]\n"),
                       "motion_table", "must increase"));
  EXPECT_TRUE(mentions(problems_of(head() + kLattice + mesh + "[dem.mesh.motion_table]\nt_s = [0, 0.2]\nz_mm = [1]\n"),
                       "z_mm", "one per time"));
  // A CSV without a time column names the file and what it has.
  io::write_file_atomic(kTmp / "tdk_walls_spec_bad.csv", "time,z_mm\n0,0\n1,1\n");
  EXPECT_TRUE(mentions(problems_of(head() + kLattice + mesh + "motion_table_file = \"tdk_walls_spec_bad.csv\"\n"),
                       "motion_table_file", "tdk_walls_spec_bad.csv"));
  EXPECT_TRUE(mentions(problems_of(head() + kLattice + mesh + "motion_table_file = \"tdk_walls_spec_bad.csv\"\n"),
                       "motion_table_file", "t_s or t_ms"));
  // A plane with both translation keys and a programme; a segment without a duration.
  const std::string wall = R"(
[[dem.wall]]
name = "w"
point_mm = [0, 0, 0]
normal = [0, 0, 1]
material = "steel"
)";
  EXPECT_TRUE(mentions(
      problems_of(head() + kLattice + wall + "velocity_m_per_s = [0, 0, 1]\n[[dem.wall.segment]]\nduration_s = 1\n"),
      "velocity_m_per_s", "not both"));
  EXPECT_TRUE(mentions(problems_of(head() + kLattice + wall + "[[dem.wall.segment]]\nvelocity_mm_per_s = [0, 0, 1]\n"),
                       "duration_s", ""));
  std::filesystem::remove(plate);
  std::filesystem::remove(kTmp / "tdk_walls_spec_bad.csv");
}

TEST(WallsSpec, ClosedMeshRegionFillsInsideWithoutOverlap) {
  const auto cube = write_cube("tdk_walls_spec_cube.stl", 8.0);
  const std::string fill = R"(
[[dem.particles]]
kind = "random"
material = "soil"
region = "mesh"
mesh_file = ")" + cube.string() +
                           R"("
offset_mm = [-4, -4, 0]
radius_mm = 0.6
count = 120
)";
  io::Study st = io::Study::parse(head() + fill, "t.toml");
  DemSpec d = parse_dem_spec(st.root(), kTmp, 3);
  ASSERT_NO_THROW(st.finish());
  ASSERT_EQ(d.particles.size(), 120u);
  // All inside the (offset) cube, none overlapping (exact tests, no tolerance needed).
  for (std::size_t i = 0; i < d.particles.size(); ++i) {
    const ParticleInit& p = d.particles[i];
    EXPECT_TRUE(sphere_inside(Region::box({-4e-3, -4e-3, 0}, {4e-3, 4e-3, 8e-3}), p.x, p.radius)) << i;
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE(norm(p.x - d.particles[j].x), p.radius + d.particles[j].radius) << i << " " << j;
  }
  // The hand-made tetrahedron of the STL tests (10 mm legs, mm): inside means clear of its faces
  // and a winding number of 1.
  const std::filesystem::path tetra = std::filesystem::path(TDK_TESTDATA_DIR) / "tetra_mm.stl";
  std::string t = fill;
  t.replace(t.find(cube.string()), cube.string().size(), tetra.string());
  t.replace(t.find("offset_mm = [-4, -4, 0]"), 23, "offset_mm = [0, 0, 0]");
  t.replace(t.find("count = 120"), 11, "count = 12");
  t.replace(t.find("radius_mm = 0.6"), 15, "radius_mm = 0.5");
  io::Study st2 = io::Study::parse(head() + t, "t.toml");
  DemSpec d2 = parse_dem_spec(st2.root(), kTmp, 3);
  ASSERT_NO_THROW(st2.finish());
  ASSERT_EQ(d2.particles.size(), 12u);
  TriangleMesh tm = read_stl(tetra, 1e-3);
  const MeshTopology topo = build_topology(tm);
  const MeshIndex idx(tm, 1e-3);
  for (const auto& p : d2.particles) {
    EXPECT_TRUE(sphere_inside(Region::closed_mesh(&tm), p.x, p.radius, &topo, &idx));
    // Independent check: the plane x + y + z = 10 mm and the three coordinate planes.
    EXPECT_GE(std::min({p.x.x, p.x.y, p.x.z}), p.radius);
    EXPECT_LE((p.x.x + p.x.y + p.x.z - 10e-3) / std::sqrt(3.0), -p.radius);
  }
  std::filesystem::remove(cube);
}

TEST(WallsSpec, AMeshWithHolesWhereAClosedOneIsNeededIsNamed) {
  const auto open = write_cube("tdk_walls_spec_open.stl", 8.0, /*drop=*/1);
  const std::string fill = R"(
[[dem.particles]]
kind = "random"
material = "soil"
region = "mesh"
mesh_file = ")" + open.string() +
                           R"("
radius_mm = 0.6
count = 10
)";
  const auto ps = problems_of(head() + fill);
  // One triangle missing: its three edges are open.
  EXPECT_TRUE(mentions(ps, "mesh_file", "tdk_walls_spec_open.stl")) << (ps.empty() ? "" : ps[0].str());
  EXPECT_TRUE(mentions(ps, "mesh_file", "3 boundary edges (holes)")) << (ps.empty() ? "" : ps[0].str());
  EXPECT_TRUE(mentions(ps, "mesh_file", "closed one is needed")) << (ps.empty() ? "" : ps[0].str());
  std::filesystem::remove(open);
}

// The z coordinates of the Points of a .vtp written by io::to_vtp (ASCII, x y z per point).
static std::vector<double> vtp_point_z(const std::string& text) {
  const std::size_t a = text.find("<Points>");
  const std::size_t b = text.find('>', text.find("<DataArray", a)) + 1;
  const std::size_t e = text.find("</DataArray>", b);
  std::istringstream is(text.substr(b, e - b));
  std::vector<double> z;
  double x = 0, y = 0, zz = 0;
  while (is >> x >> y >> zz) z.push_back(zz);
  return z;
}

TEST(WallsCli, RunWritesEachMeshWhereItIsAtEveryFrame) {
  // A cube plate moving up at 5 mm/s over a few spheres, 0.002 s with a frame every 0.001 s: three
  // frames of the mesh (12 triangles each, with normals) whose points rise by 5 um per frame, and a
  // .pvd that strings them together.
  const auto plate = write_cube("tdk_walls_cli_plate.stl", 4.0);
  const auto dir = kTmp / "tdk_walls_cli";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  io::write_file_atomic(dir / "s.toml", head() + kLattice + R"(
[[dem.mesh]]
name = "plate"
file = ")" + plate.string() + R"("
material = "steel"
offset_mm = [-2, -2, 12]
velocity_mm_per_s = [0, 0, 5]
)");
  const auto out = dir / "out";
  const auto run = tdk::test::run_tdk({"dem", "run", (dir / "s.toml").string(), "--set", "dem.duration_s=0.002",
                                       "--set", "dem.output_interval_s=0.001", "-q", "-o", out.string()});
  ASSERT_EQ(run.rc, 0) << run.err;
  const std::string pvd = io::read_file(out / "mesh0_plate.pvd");
  EXPECT_NE(pvd.find("mesh0_plate_000002.vtp"), std::string::npos) << pvd;
  const std::string f0 = io::read_file(out / "mesh0_plate_000000.vtp");
  const std::string f2 = io::read_file(out / "mesh0_plate_000002.vtp");
  EXPECT_NE(f0.find("NumberOfPolys=\"12\""), std::string::npos);
  EXPECT_NE(f0.find("Name=\"normal\""), std::string::npos);
  const std::vector<double> z0 = vtp_point_z(f0), z2 = vtp_point_z(f2);
  ASSERT_EQ(z0.size(), 8u);
  ASSERT_EQ(z2.size(), 8u);
  // 12 mm offset + 0 or 4 mm at t = 0; 10 um higher at t = 0.002 s (5 mm/s). 1e-12 m: rounding.
  for (std::size_t k = 0; k < 8; ++k) {
    EXPECT_TRUE(std::abs(z0[k] - 0.012) < 1e-12 || std::abs(z0[k] - 0.016) < 1e-12) << z0[k];
    EXPECT_NEAR(z2[k] - z0[k], 1e-5, 1e-12) << k;
  }
  std::filesystem::remove_all(dir);
  std::filesystem::remove(plate);
}

}  // namespace tdk::dem
