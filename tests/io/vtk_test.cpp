// The VTK XML writers, read back by an independent reader: meshio (python3-meshio) for the .vtu,
// Python's XML parser for the .vtp and .pvd structure. Values must come back bit for bit.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/cli.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/io/vtk.hpp"

namespace tdk::io {
namespace {

PolyData sample(bool lines) {
  PolyData d;
  d.points = {0.1, -0.2, 0.3, 1.0 / 3.0, 2e-7, -5.5, 1e300, 0.0, -0.0};
  d.point_data = {VtkArray{"velocity_m_per_s", 3, {1, 2, 3, 4, 5, 6, 7.25, 8, 1.0 / 7.0}, false},
                  VtkArray{"id", 1, {10, 11, 12}, true}};
  if (lines) {
    d.lines = {{0, 1}, {1, 2}};
    d.cell_data = {VtkArray{"force_N", 1, {0.5, -1e-9}, false}};
  }
  return d;
}

std::string run_python(const std::string& script, const std::filesystem::path& dir) {
  const auto py = dir / "check.py";
  write_file_atomic(py, script);
  const auto r = tdk::test::run_program("/usr/bin/python3", {py.string()});
  EXPECT_EQ(r.rc, 0) << r.out << r.err;
  return r.out + r.err;
}

TEST(VtkWriter, UnstructuredGridReadsBackThroughMeshioBitForBit) {
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  const auto dir = std::filesystem::temp_directory_path() / "tdk_vtk_test";
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "p.vtu", to_vtu(sample(false)));
  write_file_atomic(dir / "l.vtu", to_vtu(sample(true)));
  const std::string out = run_python(
      "import meshio\n"
      "p = meshio.read('" +
          (dir / "p.vtu").string() +
          "')\n"
          "print(p.points.shape[0], p.cells[0].type, len(p.cells[0].data))\n"
          "print(' '.join(repr(float(v)) for v in p.points.flatten()))\n"
          "print(' '.join(repr(float(v)) for v in p.point_data['velocity_m_per_s'].flatten()))\n"
          "print(' '.join(str(int(v)) for v in p.point_data['id'].flatten()))\n"
          "l = meshio.read('" +
          (dir / "l.vtu").string() +
          "')\n"
          "print(l.cells[0].type, l.cells[0].data.tolist(), [repr(float(v)) for v in l.cell_data['force_N'][0]])\n",
      dir);
  std::istringstream is(out);
  std::string line;
  std::getline(is, line);
  EXPECT_EQ(line, "3 vertex 3");
  std::getline(is, line);
  EXPECT_EQ(line, "0.1 -0.2 0.3 0.3333333333333333 2e-07 -5.5 1e+300 0.0 -0.0");
  std::getline(is, line);
  EXPECT_EQ(line, "1.0 2.0 3.0 4.0 5.0 6.0 7.25 8.0 0.14285714285714285");
  std::getline(is, line);
  EXPECT_EQ(line, "10 11 12");
  std::getline(is, line);
  EXPECT_EQ(line, "line [[0, 1], [1, 2]] ['0.5', '-1e-09']");
  std::filesystem::remove_all(dir);
}

TEST(VtkWriter, PolyDataAndCollectionHaveTheVtkXmlStructure) {
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  const auto dir = std::filesystem::temp_directory_path() / "tdk_vtp_test";
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "p.vtp", to_vtp(sample(false)));
  write_file_atomic(dir / "l.vtp", to_vtp(sample(true)));
  write_file_atomic(dir / "s.pvd", to_pvd({{0.0, "p.vtp"}, {0.5, "l.vtp"}}));
  const std::string out = run_python(
      "import xml.etree.ElementTree as ET\n"
      "for f in ['p.vtp', 'l.vtp']:\n"
      "    r = ET.parse('" +
          dir.string() +
          "/' + f).getroot()\n"
          "    pc = r.find('PolyData/Piece')\n"
          "    pts = [float(v) for v in pc.find('Points/DataArray').text.split()]\n"
          "    vel = [float(v) for v in pc.find(\"PointData/DataArray[@Name='velocity_m_per_s']\").text.split()]\n"
          "    cells = pc.find('Verts') if pc.get('NumberOfVerts') != '0' else pc.find('Lines')\n"
          "    conn = cells.find(\"DataArray[@Name='connectivity']\").text.split()\n"
          "    print(r.get('type'), pc.get('NumberOfPoints'), pc.get('NumberOfVerts'), pc.get('NumberOfLines'), "
          "len(pts), sum(vel), ' '.join(conn))\n"
          "c = ET.parse('" +
          dir.string() +
          "/s.pvd').getroot()\n"
          "print(c.get('type'), [(d.get('timestep'), d.get('file')) for d in c.iter('DataSet')])\n",
      dir);
  std::istringstream is(out);
  std::string line;
  std::getline(is, line);
  EXPECT_EQ(line, "PolyData 3 3 0 9 36.392857142857146 0 1 2");
  std::getline(is, line);
  EXPECT_EQ(line, "PolyData 3 0 2 9 36.392857142857146 0 1 1 2");
  std::getline(is, line);
  EXPECT_EQ(line, "Collection [('0', 'p.vtp'), ('0.5', 'l.vtp')]");
  std::filesystem::remove_all(dir);
}

TEST(VtkWriter, TriangleSurfaceReadsBackAsTrianglesInBothFormats) {
  // A tetrahedron's surface (4 points, 4 triangles) with one value per triangle: meshio must see
  // triangle cells with the same connectivity and values; the .vtp must carry them as Polys.
  if (!std::filesystem::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  const auto dir = std::filesystem::temp_directory_path() / "tdk_vtk_tri_test";
  std::filesystem::create_directories(dir);
  PolyData d;
  d.points = {0, 0, 0, 1e-3, 0, 0, 0, 1e-3, 0, 0, 0, 1e-3};
  d.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  d.cell_data = {VtkArray{"area_m2", 1, {0.5e-6, 0.5e-6, 0.8660254037844386e-6, 0.5e-6}, false}};
  ASSERT_EQ(d.cell_count(), 4u);
  write_file_atomic(dir / "t.vtu", to_vtu(d));
  write_file_atomic(dir / "t.vtp", to_vtp(d));
  const std::string out = run_python(
      "import meshio\n"
      "import xml.etree.ElementTree as ET\n"
      "m = meshio.read('" +
          (dir / "t.vtu").string() +
          "')\n"
          "print(m.cells[0].type, m.cells[0].data.tolist(), [repr(float(v)) for v in m.cell_data['area_m2'][0]])\n"
          "pc = ET.parse('" +
          (dir / "t.vtp").string() +
          "').getroot().find('PolyData/Piece')\n"
          "polys = pc.find('Polys')\n"
          "print(pc.get('NumberOfPolys'), pc.get('NumberOfVerts'), "
          "polys.find(\"DataArray[@Name='connectivity']\").text.split(),"
          " polys.find(\"DataArray[@Name='offsets']\").text.split())\n",
      dir);
  std::istringstream is(out);
  std::string line;
  std::getline(is, line);
  EXPECT_EQ(
      line,
      "triangle [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]] ['5e-07', '5e-07', '8.660254037844386e-07', '5e-07']");
  std::getline(is, line);
  EXPECT_EQ(line, "4 0 ['0', '2', '1', '0', '1', '3', '1', '2', '3', '0', '3', '2'] ['3', '6', '9', '12']");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tdk::io
