// Triangle meshes: STL reading (hand-made ASCII, binary round trip, corrupt files), closedness,
// volume and winding number, sphere–triangle contacts without double counting, prescribed motion.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <functional>
#include <numbers>

#include "common/paths.hpp"
#include "tdk/core/error.hpp"
#include "tdk/dem/mesh.hpp"
#include "tdk/dem/mesh_motion.hpp"
#include "tdk/dem/stl.hpp"
#include "tdk/io/atomic_file.hpp"

using namespace tdk::dem;
using Eigen::Vector3d;

namespace {
const std::string kData = TDK_TESTDATA_DIR;

// A unit cube (side s, corner at the origin) with outward triangles; `skip` drops one face (0..5).
TriangleMesh cube(double s, int skip = -1) {
  TriangleMesh m;
  m.name = "cube";
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back(s * (k & 1), s * ((k >> 1) & 1), s * ((k >> 2) & 1));
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; ++f) {
    if (f == skip) continue;
    const auto& q = faces[f];
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}
// A flat n x n grid of squares in z = 0, side h, each split into two triangles (alternating diagonals).
TriangleMesh flat_grid(int n, double h) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.emplace_back(i * h, j * h, 0.0);
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0) {
        m.triangles.push_back({a, b, c});
        m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d});
        m.triangles.push_back({b, c, d});
      }
    }
  return m;
}
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const tdk::InputError& e) {
    std::string s;
    for (const auto& p : e.problems()) s += p.str() + "\n";
    return s;
  }
  return "(no error)";
}
}  // namespace

TEST(Stl, ReadsAHandMadeAsciiTetrahedronInMillimetres) {
  const TriangleMesh m = read_stl(kData + "/tetra_mm.stl", 1e-3);
  EXPECT_EQ(m.vertices.size(), 4u);  // 12 facet vertices welded to 4
  EXPECT_EQ(m.triangles.size(), 4u);
  const MeshTopology t = build_topology(m);
  EXPECT_EQ(t.edges.size(), 6u);
  EXPECT_TRUE(check_closed(m, t).closed);
  // Volume of the corner tetrahedron with 10 mm legs: 1000/6 mm^3 (exact in binary up to rounding).
  EXPECT_NEAR(mesh_volume(m), 1e3 / 6.0 * 1e-9, 1e-20);
  EXPECT_NEAR(winding_number(m, Vector3d(1e-3, 1e-3, 1e-3)), 1.0, 1e-12);
  EXPECT_NEAR(winding_number(m, Vector3d(5e-3, 5e-3, 5e-3)), 0.0, 1e-12);
}

TEST(Stl, BinaryAndAsciiRoundTripsKeepTheMesh) {
  const TriangleMesh c = cube(0.02);
  for (bool ascii : {false, true}) {
    const std::string bytes = ascii ? stl_ascii(c, 1e-3) : stl_binary(c, 1e-3);
    const TriangleMesh r = parse_stl(bytes, "roundtrip.stl", 1e-3);
    ASSERT_EQ(r.vertices.size(), 8u) << ascii;
    ASSERT_EQ(r.triangles.size(), 12u);
    // float32 keeps 20 mm to ~1e-6 mm; shortest-round-trip ASCII is exact.
    for (std::size_t k = 0; k < 12; ++k)
      for (int v = 0; v < 3; ++v)
        EXPECT_NEAR((r.vertices[r.triangles[k][v]] - c.vertices[c.triangles[k][v]]).norm(), 0.0, 1e-9);
    EXPECT_NEAR(mesh_volume(r), 8e-6, 1e-12);
  }
  // A binary file that happens to begin with "solid" is still read as binary (size rule).
  std::string b = stl_binary(c);
  b.replace(0, 5, "solid");
  EXPECT_EQ(parse_stl(b, "solid_header.stl").triangles.size(), 12u);
}

TEST(Stl, CorruptFilesGiveAClearErrorNamingTheFile) {
  const std::string bad = kData + "/corrupt_number.stl";
  const std::string msg = message_of([&] { read_stl(bad); });
  EXPECT_NE(msg.find("corrupt_number.stl:12"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'O' is not a finite number"), std::string::npos) << msg;

  std::string bin = stl_binary(cube(1.0));
  const std::string trunc = message_of([&] { parse_stl(bin.substr(0, bin.size() - 7), "trunc.stl"); });
  EXPECT_NE(trunc.find("trunc.stl"), std::string::npos) << trunc;
  EXPECT_NE(trunc.find("announces 12 facets"), std::string::npos) << trunc;

  const std::string four =
      "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
      "vertex 0 1 0\nendloop\nendfacet\nendsolid q\n";
  EXPECT_NE(message_of([&] { parse_stl(four, "quad.stl"); }).find("more than 3 vertices"), std::string::npos);
  const std::string open =
      "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nendfacet\n";
  EXPECT_NE(message_of([&] { parse_stl(open, "noend.stl"); }).find("without 'endsolid'"), std::string::npos);
  EXPECT_NE(message_of([&] { parse_stl("hello", "tiny.stl"); }).find("too short"), std::string::npos);
  std::string nan = stl_binary(cube(1.0));
  const float q = NAN;
  std::memcpy(nan.data() + 84 + 12, &q, 4);
  EXPECT_NE(message_of([&] { parse_stl(nan, "nan.stl"); }).find("non-finite"), std::string::npos);
}

TEST(Mesh, HolesAreReportedWhereAClosedMeshIsNeeded) {
  const TriangleMesh open = cube(1e-2, /*skip=*/1);
  const MeshTopology t = build_topology(open);
  const ClosedCheck c = check_closed(open, t);
  EXPECT_FALSE(c.closed);
  EXPECT_EQ(c.boundary_edges, 4);  // the square rim of the missing face
  const std::string msg = message_of([&] { require_closed(open, t, "dem.mesh.container"); });
  EXPECT_NE(msg.find("cube"), std::string::npos) << msg;
  EXPECT_NE(msg.find("4 boundary edges (holes)"), std::string::npos) << msg;
  // A flipped triangle is found too.
  TriangleMesh flipped = cube(1e-2);
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_GT(check_closed(flipped, build_topology(flipped)).misoriented_edges, 0);
}

TEST(MeshContact, FlatMeshGivesExactlyOneContactEverywhere) {
  // A sphere at height z over a flat triangulated plane touches it exactly once wherever it is:
  // over a face, a shared diagonal, a grid edge or a vertex shared by up to eight triangles.
  const double h = 1e-3, r = 0.4e-3, z = 0.3e-3;
  const TriangleMesh m = flat_grid(6, h);
  const MeshTopology t = build_topology(m);
  const MeshIndex idx(m, 2 * r);
  std::vector<MeshContact> out;
  std::vector<int> scratch;
  int faces = 0, edges = 0, vertices = 0;
  for (int j = 0; j <= 40; ++j)
    for (int i = 0; i <= 40; ++i) {
      const Vector3d p(1e-3 + 4e-3 * i / 40.0, 1e-3 + 4e-3 * j / 40.0, z);
      sphere_mesh_contacts(m, t, idx, p, r, out, scratch);
      ASSERT_EQ(out.size(), 1u) << p.transpose();
      EXPECT_NEAR(out[0].overlap, r - z, 1e-15);
      EXPECT_NEAR(out[0].normal.z(), 1.0, 1e-12);
      faces += out[0].feature == Feature::kFace;
      edges += out[0].feature == Feature::kEdge;
      vertices += out[0].feature == Feature::kVertex;
    }
  // The sampling hits grid vertices (every 10th point each way) and edges, so all three kinds occur.
  EXPECT_GT(faces, 0);
  EXPECT_GT(edges, 0);
  EXPECT_GT(vertices, 0);
}

TEST(MeshContact, ConvexEdgeAndCornerAreOneContactConcaveCornerIsThree) {
  const double s = 1e-2, r = 1e-3;
  const TriangleMesh c = cube(s);
  const MeshTopology t = build_topology(c);
  const MeshIndex idx(c);
  std::vector<MeshContact> out;
  std::vector<int> scratch;
  // Outside the edge x = s, z = s at 45 degrees: one edge contact along the bisector.
  const double d = 0.7e-3;
  sphere_mesh_contacts(c, t, idx, Vector3d(s + d / std::sqrt(2.0), 0.5 * s, s + d / std::sqrt(2.0)), r, out, scratch);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].feature, Feature::kEdge);
  EXPECT_NEAR(out[0].overlap, r - d, 1e-15);
  EXPECT_NEAR(out[0].normal.dot(Vector3d(1, 0, 1).normalized()), 1.0, 1e-12);
  // Outside the corner (s, s, s) along the diagonal: one vertex contact.
  sphere_mesh_contacts(c, t, idx, Vector3d::Constant(s + d / std::sqrt(3.0)), r, out, scratch);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].feature, Feature::kVertex);
  EXPECT_NEAR(out[0].overlap, r - d, 1e-15);
  // Inside, in the corner at the origin: floor and two walls, three face contacts.
  sphere_mesh_contacts(c, t, idx, Vector3d::Constant(0.8e-3), r, out, scratch);
  ASSERT_EQ(out.size(), 3u);
  Vector3d sum = Vector3d::Zero();
  for (const auto& k : out) {
    // The point lies over each face's diagonal, so a face may report its diagonal edge: still one
    // contact per face, with the face's normal.
    EXPECT_NEAR(k.overlap, 0.2e-3, 1e-15);
    EXPECT_NEAR(k.normal.cwiseAbs().maxCoeff(), 1.0, 1e-12);
    sum += k.normal;
  }
  EXPECT_NEAR((sum - Vector3d::Ones()).norm(), 0.0, 1e-12);  // floor and the two walls, once each
  // Far away: none.
  sphere_mesh_contacts(c, t, idx, Vector3d(3 * s, 0, 0), r, out, scratch);
  EXPECT_TRUE(out.empty());
}

TEST(MeshMotion, TableInterpolatesAndProgrammeRotatesAboutThePivot) {
  const auto tab = PrescribedMotion::table({{0.0, Vector3d::Zero(), 0.0}, {2.0, Vector3d(0, 0, -0.01), 1.0}},
                                           Vector3d::UnitZ(), Vector3d::Zero());
  EXPECT_TRUE(tab.validate().empty());
  const Pose p = tab.at(0.5);
  EXPECT_NEAR(p.translation.z(), -0.0025, 1e-15);
  EXPECT_NEAR(p.velocity.z(), -0.005, 1e-15);
  EXPECT_NEAR(p.omega.z(), 0.5, 1e-15);
  EXPECT_NEAR(tab.at(9.0).translation.z(), -0.01, 1e-15);  // held after the last row
  EXPECT_FALSE(PrescribedMotion::table({{1.0, Vector3d::Zero(), 0.0}, {1.0, Vector3d::Zero(), 0.0}}, Vector3d::UnitZ(),
                                       Vector3d::Zero())
                   .validate()
                   .empty());

  // Programme: 1 s at 2 rad/s about z through pivot (0.1, 0, 0) while moving up 0.01 m/s.
  const Vector3d pivot(0.1, 0, 0);
  const auto prog = PrescribedMotion::programme({{1.0, Vector3d(0, 0, 0.01), Vector3d(0, 0, 2.0)}}, pivot);
  const Vector3d xb(0.2, 0, 0);
  const double t = 0.4, h = 1e-6;
  const Pose q = prog.at(t);
  const Vector3d xw = prog.to_world(q, xb);
  EXPECT_NEAR((xw - Vector3d(0.1 + 0.1 * std::cos(0.8), 0.1 * std::sin(0.8), 0.004)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((prog.to_body(q, xw) - xb).norm(), 0.0, 1e-15);
  // Point velocity against a central difference of the world position (error ~ h^2 * 0.4 m/s^3).
  const Vector3d fd = (prog.to_world(prog.at(t + h), xb) - prog.to_world(prog.at(t - h), xb)) / (2 * h);
  EXPECT_NEAR((prog.point_velocity(q, xw) - fd).norm(), 0.0, 1e-8);
  // After the programme the wall stays put.
  EXPECT_EQ(prog.at(5.0).velocity.norm(), 0.0);
  EXPECT_NEAR(prog.to_world(prog.at(5.0), xb).z(), 0.01, 1e-15);
}

TEST(WallLoad, SumsForceAndTorqueAboutTheReference) {
  WallLoad w;
  w.reference = Vector3d(1, 0, 0);
  w.add(Vector3d(1, 1, 0), Vector3d(1, 0, 0));
  w.add(Vector3d(1, -1, 0), Vector3d(-1, 0, 0));
  EXPECT_EQ(w.force.norm(), 0.0);
  EXPECT_NEAR((w.torque - Vector3d(0, 0, -2)).norm(), 0.0, 1e-15);  // a pure couple
}
