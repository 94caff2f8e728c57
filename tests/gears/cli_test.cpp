// `tdk gear` end to end: the DXF read by ezdxf (zero audit errors, one closed outline per gear layer),
// STEP/STL written and read back, bad input caught with nothing written.
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/cli.hpp"
#include "common/paths.hpp"
#include "tdk/io/step.hpp"

namespace fs = std::filesystem;
using tdk::test::CliRun;
using tdk::test::run_program;
using tdk::test::run_tdk;

namespace {
fs::path tmp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("tdk_gear_cli_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}
const std::string kDesign = std::string(TDK_TESTDATA_DIR) + "/seed002_requirements_design.toml";
const std::string kCoarse = " --set buildable.final_samples=720";
}  // namespace

// `gear cad` on the seed-002 design. A gear whose outline crosses itself (gear 3: its concave centrode
// parts cannot be cut by a rack, see docs/gears.md) is left out of the solids with a note, so the
// assembly holds only valid solids. About 5 s on the 2-core machine, most of it the read-back's
// 1 µm triangulation of the B-spline solids (the STL is the outline's polygon extruded).
TEST(GearCli, CadWritesADxfEzdxfAuditsCleanAndSolidsThatReadBack) {
  const fs::path out = tmp("cad");
  const CliRun r = run_tdk("gear cad " + kDesign + kCoarse + " -q -o " + out.string());
  ASSERT_TRUE(r.rc == 0 || r.rc == 3) << r.out << r.err;
  ASSERT_TRUE(fs::exists(out / "gear_outlines.dxf")) << r.err;
  EXPECT_TRUE(fs::exists(out / "mesh_stage1.svg"));
  EXPECT_TRUE(fs::exists(out / "teeth_planet4.csv"));
  if (run_program("/usr/bin/python3", {"-c", "import ezdxf"}).rc == 0) {
    const std::string py =
        "import ezdxf, sys\n"
        "doc = ezdxf.readfile(sys.argv[1])\n"
        "a = doc.audit()\n"
        "layers = {}\n"
        "for e in doc.modelspace().query('POLYLINE'):\n"
        "    layers.setdefault(e.dxf.layer, []).append(e.is_closed)\n"
        "print(len(a.errors), sorted(layers), [len(v) for k, v in sorted(layers.items())], all(all(v) for v in "
        "layers.values()))\n";
    std::ofstream(out / "audit.py") << py;
    const CliRun a =
        run_program("/usr/bin/python3", {(out / "audit.py").string(), (out / "gear_outlines.dxf").string()});
    ASSERT_EQ(a.rc, 0) << a.out << a.err;
    // Zero audit errors; four gear layers; per layer the outline and the bore loop, both closed.
    EXPECT_EQ(a.out, "0 ['GEAR2', 'GEAR3', 'PLANET4', 'SUN1'] [2, 2, 2, 2] True\n");
  }
  if (tdk::io::occt_available()) {
    std::ifstream js(out / "summary.json");
    const auto j = nlohmann::json::parse(js);
    int crossing = 0;
    for (const auto& c : j["checks"])
      if (c["id"].get<std::string>().find(".outline") != std::string::npos) crossing += !c["pass"].get<bool>();
    const auto rb = tdk::io::read_step(out / "train.step");
    EXPECT_EQ(rb.solids, 6 - crossing);  // four gears, carrier, arm; a self-crossing gear left out
    EXPECT_TRUE(rb.valid);
    ASSERT_EQ(rb.solid_volumes.size(), 6u - crossing);
    // The STL is the same parts, its volume the sum of face width × outline area of each; the STEP's
    // B-splines follow the curves between the polygon's points, within the 0.1 %.
    const auto stl = tdk::io::check_stl(out / "train.stl");
    EXPECT_TRUE(stl.watertight) << stl.open_edges << " open, " << stl.bad_edges << " bad edges";
    EXPECT_NEAR(rb.volume, stl.volume, 1e-3 * stl.volume);
    if (crossing > 0) {
      EXPECT_NE((r.out + r.err).find("left out of train.step"), std::string::npos) << r.out << r.err;
    }
  }
}

TEST(GearCli, AStudyWithoutADesignIsAnInputErrorAndWritesNothing) {
  const fs::path out = tmp("bad");
  const fs::path study = out.parent_path() / "nodesign.toml";
  std::ofstream(study) << "[teeth]\ncutter = \"rack\"\nface_width_mm = -3\n";
  const CliRun r = run_tdk("gear check " + study.string() + " -o " + out.string());
  EXPECT_EQ(r.rc, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("face_width_mm"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("design"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
