#include "tdk/io/step.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/core/polygon.hpp"

#ifdef TDK_HAVE_OCCT
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeSolid.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRep_Builder.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <GeomFill.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Geom_Surface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColStd_HArray1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Ax1.hxx>
#include <gp_Trsf.hxx>
#endif

namespace tdk::io {

namespace {

constexpr double kMm = 1000.0;

double signed_area(const Loop& l) {
  double a = 0.0;
  for (std::size_t k = 0; k < l.size(); ++k) {
    const auto& p = l[k];
    const auto& q = l[(k + 1) % l.size()];
    a += p[0] * q[1] - p[1] * q[0];
  }
  return 0.5 * a;
}

std::filesystem::path temp_of(const std::filesystem::path& p) {
  std::filesystem::path t = p;
  t += ".tmp";
  return t;
}

void commit(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw RuntimeError(fmt::format("cannot rename {} to {}: {}", tmp.string(), path.string(), ec.message()));
}

// The part's loops, outer counter-clockwise and holes clockwise, points closer than 0.1 µm to the
// previous one merged; refused when one crosses itself or another.
std::vector<Loop> clean_loops(const Prism& p) {
  if (p.outer.size() < 3 || !(p.thickness > 0))
    throw RuntimeError(fmt::format("part '{}' has no outline or no thickness", p.name));
  std::vector<Loop> rings;
  auto add = [&](const Loop& l, bool ccw) {
    Loop v;
    for (const auto& q : l)
      if (v.empty() || std::hypot(q[0] - v.back()[0], q[1] - v.back()[1]) > 1e-7) v.push_back(q);
    while (v.size() > 1 && std::hypot(v[0][0] - v.back()[0], v[0][1] - v.back()[1]) <= 1e-7) v.pop_back();
    if ((signed_area(v) > 0) != ccw) std::reverse(v.begin(), v.end());
    rings.push_back(std::move(v));
  };
  add(p.outer, true);
  for (const Loop& h : p.holes) add(h, false);
  if (!rings_are_simple(rings))
    throw RuntimeError(
        fmt::format("part '{}': its outline or a hole crosses itself or another, so it bounds no "
                    "solid; nothing is written for it",
                    p.name));
  return rings;
}

#ifdef TDK_HAVE_OCCT
// Open CASCADE prints transfer statistics on stdout; a library does not print.
void quiet() {
  static const bool done = [] {
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    return true;
  }();
  (void)done;
}

// One run of a loop (mm, its ends corners) as edges of the wire: a cubic B-spline through chord-length
// parameters within 0.5 µm of the points, accepted only when its midpoint between each two points
// stays within a tenth of their distance of the segment joining them (a turn below 15° per point
// bends a curve by less: a smooth run passes). A fit that swings away between sparse points (a
// plate's long straight side between dense arcs swung metres wide: an invalid solid that meshing
// never finished) fails, and the run is halved; runs of fewer than 4 points are straight edges.
void add_run(BRepBuilderAPI_MakeWire& mw, const std::vector<gp_Pnt>& pts) {
  const int n = static_cast<int>(pts.size());
  if (n < 4) {
    for (int q = 0; q + 1 < n; ++q) mw.Add(BRepBuilderAPI_MakeEdge(pts[q], pts[q + 1]).Edge());
    return;
  }
  TColgp_Array1OfPnt ap(1, n);
  TColStd_Array1OfReal u(1, n);
  double s = 0.0;
  for (int q = 0; q < n; ++q) {
    if (q) s += pts[q].Distance(pts[q - 1]);
    ap.SetValue(q + 1, pts[q]);
    u.SetValue(q + 1, s);
  }
  constexpr double kTol = 5e-4;  // mm
  GeomAPI_PointsToBSpline fit(ap, u, 3, 3, GeomAbs_C2, kTol);
  bool ok = fit.IsDone();
  if (ok) {
    const Handle(Geom_BSplineCurve) c = fit.Curve();
    for (int q = 0; ok && q + 1 < n; ++q) {
      const gp_Pnt m = c->Value(0.5 * (u(q + 1) + u(q + 2)));
      const gp_Vec ab(pts[q], pts[q + 1]), am(pts[q], m);
      const double t = std::clamp(am.Dot(ab) / ab.SquareMagnitude(), 0.0, 1.0);
      ok = m.Distance(pts[q].Translated(t * ab)) <= 0.1 * ab.Magnitude() + kTol;
    }
  }
  if (ok) {
    mw.Add(BRepBuilderAPI_MakeEdge(fit.Curve()).Edge());
    return;
  }
  const auto half = pts.begin() + n / 2;
  add_run(mw, std::vector<gp_Pnt>(pts.begin(), half + 1));
  add_run(mw, std::vector<gp_Pnt>(half, pts.end()));
}

// A closed wire in mm through the loop's points (oriented as given): the loop is cut at its corners
// (a turn of more than 15° between segments) and each run between two corners is `add_run`'s. A
// generated gear of ~2000 points becomes ~2 edges per tooth, so the solid, its STEP file and its
// checks stay small (one planar edge per point took minutes to check).
TopoDS_Wire wire_of(const Loop& v) {
  const std::size_t n = v.size();
  auto turn = [&](std::size_t k) {
    const auto& a = v[(k + n - 1) % n];
    const auto& b = v[k];
    const auto& c = v[(k + 1) % n];
    const double ux = b[0] - a[0], uy = b[1] - a[1], wx = c[0] - b[0], wy = c[1] - b[1];
    return std::abs(std::atan2(ux * wy - uy * wx, ux * wx + uy * wy));
  };
  std::vector<std::size_t> corners;
  for (std::size_t k = 0; k < n; ++k)
    if (turn(k) > 15.0 * 3.14159265358979323846 / 180.0) corners.push_back(k);
  if (corners.empty()) corners = {0, n / 3, 2 * n / 3};  // a smooth loop (a bore): three runs
  BRepBuilderAPI_MakeWire mw;
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const std::size_t k0 = corners[c], k1 = corners[(c + 1) % corners.size()];
    const std::size_t len = (k1 + n - k0) % n == 0 ? n : (k1 + n - k0) % n;
    std::vector<gp_Pnt> pts;
    for (std::size_t q = 0; q <= len; ++q) {
      const auto& p = v[(k0 + q) % n];
      const gp_Pnt g(p[0] * kMm, p[1] * kMm, 0.0);
      // Points closer than 2 µm (refinements of the generation near an undercut) are merged;
      // the run's last point (a corner) is always kept.
      if (pts.empty() || pts.back().Distance(g) > 2e-3)
        pts.push_back(g);
      else if (q == len && pts.size() > 1)
        pts.back() = g;
    }
    if (pts.size() < 2) continue;
    // A segment over 4× the run's median length (a plate's straight side between the points of its
    // round ends) is a straight edge of its own: no C² cubic follows both without swinging wide. A
    // generated tooth flank has none (its spacing varies by less).
    std::vector<double> len_of(pts.size() - 1);
    for (std::size_t q = 0; q + 1 < pts.size(); ++q) len_of[q] = pts[q].Distance(pts[q + 1]);
    std::vector<double> sorted = len_of;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    const double long_seg = 4.0 * sorted[sorted.size() / 2];
    std::size_t from = 0;
    for (std::size_t q = 0; q < len_of.size(); ++q)
      if (len_of[q] > long_seg) {
        if (q > from) add_run(mw, std::vector<gp_Pnt>(pts.begin() + from, pts.begin() + q + 1));
        mw.Add(BRepBuilderAPI_MakeEdge(pts[q], pts[q + 1]).Edge());
        from = q + 1;
      }
    if (from + 1 < pts.size()) add_run(mw, std::vector<gp_Pnt>(pts.begin() + from, pts.end()));
  }
  if (!mw.IsDone()) throw RuntimeError("STEP: the outline's edges do not make a closed wire");
  return mw.Wire();
}

TopoDS_Shape solid_of(const Prism& p) {
  const std::vector<Loop> rings = clean_loops(p);
  BRepBuilderAPI_MakeFace mf(wire_of(rings[0]), true);
  for (std::size_t k = 1; k < rings.size(); ++k) mf.Add(wire_of(rings[k]));
  if (!mf.IsDone()) throw RuntimeError(fmt::format("STEP: part '{}': the outline does not make a planar face", p.name));
  const TopoDS_Face face = mf.Face();
  BRepPrimAPI_MakePrism prism(face, gp_Vec(0.0, 0.0, p.thickness * kMm));
  if (!prism.IsDone()) throw RuntimeError(fmt::format("STEP: part '{}': the extrusion failed", p.name));
  gp_Trsf rot, mov;
  rot.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), p.rotation);
  mov.SetTranslation(gp_Vec(p.x * kMm, p.y * kMm, p.z0 * kMm));
  BRepBuilderAPI_Transform placed(prism.Shape(), mov * rot, true);
  return placed.Shape();
}
#endif

}  // namespace

#ifdef TDK_HAVE_OCCT
bool occt_available() { return true; }

void write_step(const std::filesystem::path& path, const std::vector<Prism>& parts) {
  quiet();
  STEPControl_Writer w;
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  Interface_Static::SetCVal("write.step.unit", "MM");
  for (const Prism& p : parts) {
    Interface_Static::SetCVal("write.step.product.name", p.name.c_str());
    if (w.Transfer(solid_of(p), STEPControl_AsIs) != IFSelect_RetDone)
      throw RuntimeError(fmt::format("STEP: part '{}' could not be transferred", p.name));
  }
  const auto tmp = temp_of(path);
  if (w.Write(tmp.string().c_str()) != IFSelect_RetDone)
    throw RuntimeError(fmt::format("STEP: cannot write {}", path.string()));
  commit(tmp, path);
}

namespace {
// The sewn faces as one closed solid, written as a one-product STEP file.
void write_sewn(const std::filesystem::path& path, BRepBuilderAPI_Sewing& sew, const std::string& name) {
  sew.Perform();
  const TopoDS_Shape sewn = sew.SewedShape();
  TopoDS_Shell shell;
  int shells = 0;
  for (TopExp_Explorer e(sewn, TopAbs_SHELL); e.More(); e.Next(), ++shells) shell = TopoDS::Shell(e.Current());
  if (shells != 1 || sew.NbFreeEdges() > 0)
    throw RuntimeError(fmt::format("STEP: the faces of '{}' do not close into one shell ({} shells, {} free edges)",
                                   name, shells, sew.NbFreeEdges()));
  BRepBuilderAPI_MakeSolid ms(shell);
  TopoDS_Solid solid = ms.Solid();
  BRepLib::OrientClosedSolid(solid);
  STEPControl_Writer w;
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  Interface_Static::SetCVal("write.step.unit", "MM");
  Interface_Static::SetCVal("write.step.product.name", name.c_str());
  if (w.Transfer(solid, STEPControl_AsIs) != IFSelect_RetDone)
    throw RuntimeError(fmt::format("STEP: '{}' could not be transferred", name));
  const auto tmp = temp_of(path);
  if (w.Write(tmp.string().c_str()) != IFSelect_RetDone)
    throw RuntimeError(fmt::format("STEP: cannot write {}", path.string()));
  commit(tmp, path);
}
}  // namespace

void write_step(const std::filesystem::path& path, const Mesh& m) {
  quiet();
  BRepBuilderAPI_Sewing sew(1e-6);  // mm: the triangles share their vertices exactly
  auto pt = [&](std::uint32_t i) {
    const auto& v = m.vertices.at(i);
    return gp_Pnt(v[0] * kMm, v[1] * kMm, v[2] * kMm);
  };
  for (const auto& t : m.triangles) {
    BRepBuilderAPI_MakePolygon poly(pt(t[0]), pt(t[1]), pt(t[2]), true);
    BRepBuilderAPI_MakeFace face(poly.Wire(), true);
    if (!face.IsDone()) throw RuntimeError(fmt::format("STEP: '{}' has a degenerate triangle", m.name));
    sew.Add(face.Face());
  }
  write_sewn(path, sew, m.name);
}

void write_step(const std::filesystem::path& path, const Loft& l) {
  quiet();
  const std::size_t n = l.rings.empty() ? 0 : l.rings[0].size();
  if (l.rings.size() < 3 || n < 3)
    throw RuntimeError(fmt::format("STEP: '{}' needs at least 3 rings of at least 3 points", l.name));
  // Each ring a periodic cubic B-spline through its points at the parameters 2πi/n (2π closes it).
  Handle(TColStd_HArray1OfReal) u = new TColStd_HArray1OfReal(1, static_cast<int>(n) + 1);
  for (std::size_t i = 0; i <= n; ++i)
    u->SetValue(static_cast<int>(i) + 1,
                2.0 * 3.14159265358979323846 * static_cast<double>(i) / static_cast<double>(n));
  std::vector<Handle(Geom_BSplineCurve)> ring;
  for (const auto& r : l.rings) {
    if (r.size() != n) throw RuntimeError(fmt::format("STEP: the rings of '{}' differ in size", l.name));
    Handle(TColgp_HArray1OfPnt) p = new TColgp_HArray1OfPnt(1, static_cast<int>(n));
    for (std::size_t i = 0; i < n; ++i)
      p->SetValue(static_cast<int>(i) + 1, gp_Pnt(r[i][0] * kMm, r[i][1] * kMm, r[i][2] * kMm));
    GeomAPI_Interpolate ip(p, u, Standard_True, 1e-9);
    ip.Perform();
    if (!ip.IsDone()) throw RuntimeError(fmt::format("STEP: a ring of '{}' cannot be interpolated", l.name));
    ring.push_back(ip.Curve());
  }
  // Each band the ruled surface between two neighbouring rings; neighbouring bands share a ring curve.
  BRepBuilderAPI_Sewing sew(1e-4);  // mm: the shared rings are the same curves
  for (std::size_t j = 0; j < ring.size(); ++j) {
    const Handle(Geom_Surface) band = GeomFill::Surface(ring[j], ring[(j + 1) % ring.size()]);
    BRepBuilderAPI_MakeFace face(band, 1e-7);
    if (!face.IsDone()) throw RuntimeError(fmt::format("STEP: a band of '{}' makes no face", l.name));
    sew.Add(face.Face());
  }
  write_sewn(path, sew, l.name);
}

StepReadBack read_step(const std::filesystem::path& path) {
  quiet();
  StepReadBack r;
  STEPControl_Reader rd;
  if (rd.ReadFile(path.string().c_str()) != IFSelect_RetDone)
    throw RuntimeError(fmt::format("STEP: cannot read {}", path.string()));
  rd.TransferRoots();
  TopoDS_Compound c;
  BRep_Builder b;
  b.MakeCompound(c);
  for (int k = 1; k <= rd.NbShapes(); ++k) b.Add(c, rd.Shape(k));
  r.valid = BRepCheck_Analyzer(c).IsValid();
  // Volumes from a fine triangulation of the solids (deflection 1 um): BRepGProp's integration over
  // B-spline side faces, plain Gauss or its adaptive rule, is off by 5-11 % on a gear's sides (seen
  // against face width x outline area); the triangulated volume is within 1e-4 there.
  BRepMesh_IncrementalMesh mesh(c, 1e-3, false, 0.2, false);
  for (TopExp_Explorer e(c, TopAbs_SOLID); e.More(); e.Next()) {
    GProp_GProps g;
    BRepGProp::VolumeProperties(e.Current(), g, Standard_True, Standard_False, Standard_True);
    r.solid_volumes.push_back(g.Mass() * 1e-9);  // mm³ -> m³
    r.volume += g.Mass() * 1e-9;
    ++r.solids;
  }
  return r;
}
#else
bool occt_available() { return false; }
void write_step(const std::filesystem::path&, const std::vector<Prism>&) {
  throw RuntimeError("STEP export needs Open CASCADE: this tdk was built without it (TDK_WITH_OCCT)");
}
void write_step(const std::filesystem::path&, const Mesh&) {
  throw RuntimeError("STEP export needs Open CASCADE: rebuild with TDK_WITH_OCCT=ON (Debian libocct-*-dev)");
}
void write_step(const std::filesystem::path&, const Loft&) {
  throw RuntimeError("STEP export needs Open CASCADE: rebuild with TDK_WITH_OCCT=ON (Debian libocct-*-dev)");
}
StepReadBack read_step(const std::filesystem::path&) {
  throw RuntimeError("reading STEP needs Open CASCADE: this tdk was built without it (TDK_WITH_OCCT)");
}
#endif

Mesh prism_mesh(const Prism& p) {
  const std::vector<Loop> rings = clean_loops(p);
  const std::vector<Loop> holes(rings.begin() + 1, rings.end());
  const auto caps = triangulate(rings[0], holes);
  Mesh m;
  m.name = p.name;
  // Bottom ring (z0) then top ring (z0 + thickness), turned by `rotation` and moved to (x, y).
  const double c = std::cos(p.rotation), s = std::sin(p.rotation);
  for (const double z : {p.z0, p.z0 + p.thickness})
    for (const Loop& r : rings)
      for (const auto& q : r) m.vertices.push_back({p.x + c * q[0] - s * q[1], p.y + s * q[0] + c * q[1], z});
  const auto top = static_cast<std::uint32_t>(m.vertices.size() / 2);
  // Sides: the outer ring runs counter-clockwise and the holes clockwise, so the material is on the
  // left of every edge and (a, b, b', a') faces outwards.
  std::uint32_t o = 0;
  for (const Loop& r : rings) {
    const auto n = static_cast<std::uint32_t>(r.size());
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t a = o + k, b = o + (k + 1) % n;
      m.triangles.push_back({a, b, b + top});
      m.triangles.push_back({a, b + top, a + top});
    }
    o += n;
  }
  for (const auto& t : caps) {
    m.triangles.push_back({t[0] + top, t[1] + top, t[2] + top});  // top, normal +z
    m.triangles.push_back({t[0], t[2], t[1]});                    // bottom, normal −z
  }
  return m;
}

void write_stl(const std::filesystem::path& path, const std::vector<Prism>& parts) {
  Mesh all;
  all.name = "tdk parts";
  for (const Prism& p : parts) {
    const Mesh m = prism_mesh(p);
    const auto base = static_cast<std::uint32_t>(all.vertices.size());
    all.vertices.insert(all.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const auto& t : m.triangles) all.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  }
  write_stl(path, all);
}

double mesh_volume(const Mesh& m) {
  double v6 = 0.0;
  for (const auto& t : m.triangles) {
    const auto& a = m.vertices.at(t[0]);
    const auto& b = m.vertices.at(t[1]);
    const auto& c = m.vertices.at(t[2]);
    v6 += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v6 / 6.0;
}

void write_stl(const std::filesystem::path& path, const Mesh& m) {
  std::string out(80, '\0');
  const std::string head = "tdk binary STL, mm: " + m.name;
  std::memcpy(out.data(), head.data(), std::min<std::size_t>(head.size(), 80));
  auto put = [&out](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  const auto count = static_cast<std::uint32_t>(m.triangles.size());
  put(&count, 4);
  for (const auto& t : m.triangles) {
    float f[12];
    const auto& a = m.vertices.at(t[0]);
    const auto& b = m.vertices.at(t[1]);
    const auto& c = m.vertices.at(t[2]);
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double wx = c[0] - a[0], wy = c[1] - a[1], wz = c[2] - a[2];
    double nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
    const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (len > 0) nx /= len, ny /= len, nz /= len;
    const double* p[3] = {a.data(), b.data(), c.data()};
    f[0] = static_cast<float>(nx), f[1] = static_cast<float>(ny), f[2] = static_cast<float>(nz);
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) f[3 + 3 * k + d] = static_cast<float>(p[k][d] * kMm);
    put(f, sizeof f);
    const std::uint16_t attr = 0;
    put(&attr, 2);
  }
  const auto tmp = temp_of(path);
  {
    std::ofstream f(tmp, std::ios::binary);
    f.write(out.data(), static_cast<std::streamsize>(out.size()));
    if (!f) throw RuntimeError(fmt::format("STL: cannot write {}", path.string()));
  }
  commit(tmp, path);
}

StlCheck check_stl(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RuntimeError(fmt::format("STL: cannot open {}", path.string()));
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  using V3 = std::array<float, 3>;
  std::vector<std::array<V3, 3>> tri;
  const bool ascii = data.compare(0, 5, "solid") == 0 && data.find("facet") != std::string::npos;
  if (ascii) {
    std::istringstream s(data);
    std::string w;
    std::array<V3, 3> t{};
    int k = 0;
    while (s >> w)
      if (w == "vertex") {
        s >> t[k][0] >> t[k][1] >> t[k][2];
        if (++k == 3) tri.push_back(t), k = 0;
      }
  } else {
    if (data.size() < 84) throw RuntimeError(fmt::format("STL: {} is too short", path.string()));
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() < 84 + 50ull * n) throw RuntimeError(fmt::format("STL: {} is truncated", path.string()));
    for (std::uint32_t i = 0; i < n; ++i) {
      std::array<V3, 3> t;
      for (int k = 0; k < 3; ++k) std::memcpy(t[k].data(), data.data() + 84 + 50ull * i + 12 + 12 * k, 12);
      tri.push_back(t);
    }
  }
  StlCheck c;
  c.triangles = tri.size();
  std::map<V3, std::uint32_t> id;
  auto vid = [&](const V3& v) { return id.emplace(v, static_cast<std::uint32_t>(id.size())).first->second; };
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  double vol = 0.0;
  for (const auto& t : tri) {
    const std::uint32_t a = vid(t[0]), b = vid(t[1]), d = vid(t[2]);
    if (a == b || b == d || a == d) continue;  // degenerate sliver: no edges
    directed[{a, b}]++;
    directed[{b, d}]++;
    directed[{d, a}]++;
    const double x0 = t[0][0], y0 = t[0][1], z0 = t[0][2], x1 = t[1][0], y1 = t[1][1], z1 = t[1][2], x2 = t[2][0],
                 y2 = t[2][1], z2 = t[2][2];
    vol += (x0 * (y1 * z2 - z1 * y2) - y0 * (x1 * z2 - z1 * x2) + z0 * (x1 * y2 - y1 * x2)) / 6.0;
  }
  for (const auto& [e, n] : directed) {
    const auto it = directed.find({e.second, e.first});
    const int back = it == directed.end() ? 0 : it->second;
    if (n == 1 && back == 0) ++c.open_edges;
    if (n > 1 || (n == 1 && back > 1)) ++c.bad_edges;
  }
  c.watertight = c.triangles > 0 && c.open_edges == 0 && c.bad_edges == 0;
  c.volume = vol * 1e-9;
  return c;
}

}  // namespace tdk::io
