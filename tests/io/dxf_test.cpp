// DXF R12 and XYZ writers, read back by an independent reader (ezdxf, Debian python3-ezdxf).
#include "tdk/io/dxf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "tdk/core/error.hpp"
#include "tdk/io/atomic_file.hpp"

namespace {

namespace fs = std::filesystem;
using tdk::io::DxfWriter;

bool have_ezdxf() { return tdk::test::run_program("/usr/bin/python3", {"-c", "import ezdxf"}).rc == 0; }

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / fs::path("tdk_io_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// Reads a DXF with ezdxf (strict readfile, not the recover mode) and returns its entities as JSON.
nlohmann::json read_with_ezdxf(const fs::path& file) {
  const std::string py =
      "import ezdxf, json, sys\n"
      "from ezdxf.lldxf.encoding import decode_dxf_unicode\n"
      "doc = ezdxf.readfile(sys.argv[1])\n"
      "out = {'version': doc.dxfversion, 'layers': sorted(l.dxf.name for l in doc.layers), 'entities': []}\n"
      "for e in doc.modelspace():\n"
      "    d = {'type': e.dxftype(), 'layer': e.dxf.layer}\n"
      "    t = e.dxftype()\n"
      "    if t == 'LINE': d['p'] = list(e.dxf.start) + list(e.dxf.end)\n"
      "    elif t in ('CIRCLE', 'ARC'):\n"
      "        d['p'] = list(e.dxf.center) + [e.dxf.radius]\n"
      "        if t == 'ARC': d['a'] = [e.dxf.start_angle, e.dxf.end_angle]\n"
      "    elif t == 'POINT': d['p'] = list(e.dxf.location)\n"
      "    elif t == 'TEXT': d['p'] = list(e.dxf.insert) + [e.dxf.height]; d['text'] = decode_dxf_unicode(e.dxf.text)\n"
      "    elif t == 'POLYLINE':\n"
      "        d['closed'] = e.is_closed; d['is3d'] = e.is_3d_polyline\n"
      "        d['v'] = [list(v.dxf.location) for v in e.vertices]\n"
      "    out['entities'].append(d)\n"
      "print(json.dumps(out))\n";
  const fs::path script = file.parent_path() / "read_dxf.py";
  tdk::io::write_file_atomic(script, py);
  const auto r = tdk::test::run_program("/usr/bin/python3", {script.string(), file.string()});
  const std::string& out = r.out;
  EXPECT_EQ(r.rc, 0) << out << r.err;
  return nlohmann::json::parse(out);
}

}  // namespace

TEST(DxfWriter, EzdxfReadsBackEveryEntityInMillimetres) {
  if (!have_ezdxf()) GTEST_SKIP() << "python3-ezdxf not installed";
  // A closed cam-like profile (r = 30 mm + 5 mm cos 2θ), an open 2-D path, a 3-D helix, and the rest.
  std::vector<double> px, py, hx, hy, hz;
  const int n = 72;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n, r = 0.030 + 0.005 * std::cos(2 * t);
    px.push_back(r * std::cos(t));
    py.push_back(r * std::sin(t));
    hx.push_back(0.02 * std::cos(t));
    hy.push_back(0.02 * std::sin(t));
    hz.push_back(0.001 * i);
  }
  DxfWriter dxf;
  dxf.layer("PROFILE", 1);
  dxf.polyline("PROFILE", px, py, true);
  dxf.polyline("PATH", {0.0, 0.010, 0.020}, {0.0, 0.005, 0.0});
  dxf.polyline("HELIX", hx, hy, hz);
  dxf.line("AXES", -0.040, 0.0, 0.040, 0.0);
  dxf.line("AXES", 0.0, 0.0, 0.0, 0.0, 0.0, 0.050);
  dxf.circle("BORE", 0.001, -0.002, 0.0105);
  dxf.arc("BORE", 0.0, 0.0, 0.015, 0.0, std::numbers::pi / 2);
  dxf.point("PTS", 0.0123456, 0.0, 0.001);
  dxf.text("NOTE", 0.0, -0.045, 0.0035, "凸轮 cam");
  EXPECT_EQ(dxf.entity_count(), 9u);

  const fs::path dir = temp_dir("dxf");
  const fs::path file = dir / "t.dxf";
  dxf.write(file);
  const auto j = read_with_ezdxf(file);
  EXPECT_EQ(j["version"], "AC1009");
  const auto& e = j["entities"];
  ASSERT_EQ(e.size(), 9u);
  // Coordinates are written with 6 decimals in mm: 1e-6 mm is the rounding bound.
  const double tol = 1.0e-6;

  // Closed profile: every vertex in mm.
  EXPECT_EQ(e[0]["type"], "POLYLINE");
  EXPECT_EQ(e[0]["layer"], "PROFILE");
  EXPECT_TRUE(e[0]["closed"].get<bool>());
  EXPECT_FALSE(e[0]["is3d"].get<bool>());
  ASSERT_EQ(e[0]["v"].size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(e[0]["v"][i][0].get<double>(), px[i] * 1000, tol);
    EXPECT_NEAR(e[0]["v"][i][1].get<double>(), py[i] * 1000, tol);
  }
  EXPECT_FALSE(e[1]["closed"].get<bool>());
  EXPECT_NEAR(e[1]["v"][1][0].get<double>(), 10.0, tol);
  EXPECT_NEAR(e[1]["v"][1][1].get<double>(), 5.0, tol);
  // 3-D polyline keeps z.
  EXPECT_TRUE(e[2]["is3d"].get<bool>());
  EXPECT_NEAR(e[2]["v"][50][2].get<double>(), 50.0, tol);
  EXPECT_NEAR(e[2]["v"][50][0].get<double>(), hx[50] * 1000, tol);
  // Lines.
  EXPECT_EQ(e[3]["type"], "LINE");
  EXPECT_NEAR(e[3]["p"][0].get<double>(), -40.0, tol);
  EXPECT_NEAR(e[3]["p"][3].get<double>(), 40.0, tol);
  EXPECT_NEAR(e[4]["p"][5].get<double>(), 50.0, tol);
  // Circle and arc (angles in degrees).
  EXPECT_EQ(e[5]["type"], "CIRCLE");
  EXPECT_NEAR(e[5]["p"][0].get<double>(), 1.0, tol);
  EXPECT_NEAR(e[5]["p"][1].get<double>(), -2.0, tol);
  EXPECT_NEAR(e[5]["p"][3].get<double>(), 10.5, tol);
  EXPECT_EQ(e[6]["type"], "ARC");
  EXPECT_NEAR(e[6]["a"][1].get<double>(), 90.0, tol);
  // Point, rounded to 6 decimals of a mm.
  EXPECT_NEAR(e[7]["p"][0].get<double>(), 12.3456, tol);
  EXPECT_NEAR(e[7]["p"][2].get<double>(), 1.0, tol);
  // Text: height in mm; Chinese characters survive as AutoCAD's \U+XXXX escapes (decoded by ezdxf's decoder).
  EXPECT_EQ(e[8]["type"], "TEXT");
  EXPECT_NEAR(e[8]["p"][3].get<double>(), 3.5, tol);
  EXPECT_EQ(e[8]["text"], "凸轮 cam");
  // Layers: "0" plus every layer used.
  const auto layers = j["layers"].get<std::vector<std::string>>();
  for (const char* l : {"0", "PROFILE", "PATH", "HELIX", "AXES", "BORE", "PTS", "NOTE"})
    EXPECT_NE(std::find(layers.begin(), layers.end(), l), layers.end()) << l;
  fs::remove_all(dir);
}

TEST(DxfWriter, SaysItIsInMillimetresAndIsDeterministic) {
  DxfWriter a, b;
  for (auto* d : {&a, &b}) d->line("L", 0, 0, 0.001, 0.002).circle("C", 0, 0, 0.5);
  EXPECT_EQ(a.str(), b.str());
  const std::string s = a.str();
  EXPECT_EQ(s.rfind("999\n", 0), 0u);  // the first group is the units comment
  EXPECT_NE(s.find("millimetres"), std::string::npos);
  EXPECT_NE(s.find("AC1009"), std::string::npos);
  EXPECT_NE(s.find("\n500\n"), std::string::npos);  // 0.5 m radius written as 500 mm
  EXPECT_EQ(s.substr(s.size() - 8), "  0\nEOF\n");
}

TEST(DxfWriter, LayerNamesAreCleanedToR12Characters) {
  EXPECT_EQ(tdk::io::dxf_layer_name("cam profile/1"), "cam_profile_1");
  EXPECT_EQ(tdk::io::dxf_layer_name(""), "0");
  EXPECT_EQ(tdk::io::dxf_layer_name("A-B_$9"), "A-B_$9");
}

TEST(DxfWriter, RefusesNonFiniteCoordinates) {
  DxfWriter d;
  d.line("L", 0, 0, std::nan(""), 1);
  EXPECT_THROW((void)d.str(), tdk::RuntimeError);
}

TEST(XyzPoints, WritesMillimetresOnePointPerLine) {
  const std::string s = tdk::io::xyz_text({0.001, -0.0025}, {0.0, 0.1}, {0.0125, 0.0});
  EXPECT_EQ(s, "1 0 12.5\n-2.5 100 0\n");
  EXPECT_EQ(tdk::io::xyz_text({0.001}, {0.002}, {}, true), "# x_mm y_mm z_mm\n1 2 0\n");
  EXPECT_THROW((void)tdk::io::xyz_text({std::nan("")}, {0.0}), tdk::RuntimeError);
  // The file round-trips through a plain reader.
  const fs::path dir = temp_dir("xyz");
  tdk::io::write_xyz(dir / "p.xyz", {0.0105, 0.02}, {0.0, -0.001}, {0.003, 0.004});
  std::istringstream in(tdk::io::read_file(dir / "p.xyz"));
  double x, y, z;
  in >> x >> y >> z;
  EXPECT_DOUBLE_EQ(x, 10.5);
  EXPECT_DOUBLE_EQ(z, 3.0);
  in >> x >> y >> z;
  EXPECT_DOUBLE_EQ(y, -1.0);
  fs::remove_all(dir);
}
