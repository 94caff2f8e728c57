#include "tdk/gears/animation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include <fmt/format.h>

namespace tdk::gears {

namespace {

std::string path_of(const std::vector<P2>& outline, const std::vector<P2>& hole) {
  std::string d;
  auto loop = [&](const std::vector<P2>& v) {
    for (std::size_t k = 0; k < v.size(); ++k)
      d += fmt::format("{}{:.4f} {:.4f} ", k ? "L" : "M", v[k].x * 1e3, v[k].y * 1e3);
    d += "Z ";
  };
  loop(outline);
  if (!hole.empty()) loop(hole);
  return d;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

}  // namespace

std::string mesh_animation_svg(const MeshedPair& m, const AnimationSpec& a, double tolerance) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const int z1 = m.count.teeth, z2 = m.driven_teeth;
  const double pitch = m.centrodes[0].length() / z1;
  const double cycle = pitch * std::lcm(z1, z2);
  const int nf = std::max(2, a.frames);
  // Frames: rotations from the transmission function, status from the collision test.
  std::vector<double> rot1(nf), rot2(nf), depth(nf);
  std::vector<P2> A, B;
  for (int f = 0; f < nf; ++f) {
    const double s = cycle * f / nf;
    double t1, t2;
    m.angles(s, t1, t2);
    rot1[f] = -t1 * kDeg;
    rot2[f] = 180.0 + t2 * kDeg;
    pose_pair(m, s, A, B);
    const double r1 = m.centrodes[0].radius(t1);
    depth[f] = penetration(A, {0, 0}, B, {m.center_distance, 0}, {r1, 0}, 2.0 * pitch);
  }
  // Extent: both gears' largest radii.
  double R1 = 0, R2 = 0;
  for (const P2& q : m.driver.outline) R1 = std::max(R1, std::hypot(q.x, q.y));
  for (const P2& q : m.driven.outline) R2 = std::max(R2, std::hypot(q.x, q.y));
  const double xmin = -R1 * 1e3 - 5, xmax = (m.center_distance + R2) * 1e3 + 5, ymax = std::max(R1, R2) * 1e3 + 5;
  const double w = xmax - xmin, h = 2 * ymax + 14;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"{:.2f} {:.2f} {:.2f} {:.2f}\" width=\"{:.0f}\" "
      "height=\"{:.0f}\">\n",
      xmin, -ymax - 8, w, h, std::min(900.0, w * 4), std::min(900.0, w * 4) * h / w);
  svg += fmt::format("<title>{}</title>\n", escape(a.title));
  svg += fmt::format(
      "<defs><path id=\"g1\" d=\"{}\" fill-rule=\"evenodd\"/><path id=\"g2\" d=\"{}\" fill-rule=\"evenodd\"/></defs>\n",
      path_of(m.driver.outline, m.driver_bore), path_of(m.driven_body(), m.driven_bore));
  svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"4\" font-family=\"sans-serif\">{}</text>\n", xmin + 2,
                     -ymax - 3, escape(a.title));
  const std::string dur = fmt::format("{:.3f}s", a.seconds);
  auto values = [&](const std::vector<double>& v) {
    std::string s;
    for (int f = 0; f < nf; ++f) s += fmt::format("{}{:.4f}", f ? ";" : "", v[f]);
    return s;
  };
  svg += "<g transform=\"scale(1,-1)\">\n";
  svg += fmt::format(
      "<g><use href=\"#g1\" fill=\"#9ecae1\" stroke=\"#08519c\" stroke-width=\"0.08\"/>"
      "<animateTransform attributeName=\"transform\" type=\"rotate\" values=\"{}\" calcMode=\"discrete\" "
      "dur=\"{}\" repeatCount=\"indefinite\"/></g>\n",
      values(rot1), dur);
  svg += fmt::format(
      "<g transform=\"translate({:.4f},0)\"><g><use href=\"#g2\" fill=\"#fdd0a2\" stroke=\"#a63603\" "
      "stroke-width=\"0.08\"/><animateTransform attributeName=\"transform\" type=\"rotate\" values=\"{}\" "
      "calcMode=\"discrete\" dur=\"{}\" repeatCount=\"indefinite\"/></g></g>\n",
      m.center_distance * 1e3, values(rot2), dur);
  // The pitch point, coloured by the frame's collision test.
  std::string colours;
  for (int f = 0; f < nf; ++f)
    colours += fmt::format("{}{}", f ? ";" : "", depth[f] > tolerance ? "#d7301f" : "#238b45");
  svg +=
      "<circle cx=\"0\" cy=\"0\" r=\"0.8\" fill=\"#238b45\"><animateTransform attributeName=\"transform\" "
      "type=\"translate\" values=\"";
  for (int f = 0; f < nf; ++f) {
    double t1, t2;
    m.angles(cycle * f / nf, t1, t2);
    svg += fmt::format("{}{:.4f} 0", f ? ";" : "", m.centrodes[0].radius(t1) * 1e3);
  }
  svg += fmt::format(
      "\" calcMode=\"discrete\" dur=\"{}\" repeatCount=\"indefinite\"/><animate attributeName=\"fill\" "
      "values=\"{}\" calcMode=\"discrete\" dur=\"{}\" repeatCount=\"indefinite\"/></circle>\n",
      dur, colours, dur);
  svg += "</g>\n";
  // One caption per frame, shown in its frame only.
  for (int f = 0; f < nf; ++f) {
    std::string vis;
    for (int q = 0; q < nf; ++q) vis += fmt::format("{}{}", q ? ";" : "", q == f ? "visible" : "hidden");
    const std::string msg = depth[f] > tolerance
                                ? fmt::format("frame {}/{}: INTERFERENCE {:.1f} µm", f + 1, nf, depth[f] * 1e6)
                                : fmt::format("frame {}/{}: clear (penetration {:.2f} µm ≤ {:.2f} µm)", f + 1, nf,
                                              depth[f] * 1e6, tolerance * 1e6);
    svg += fmt::format(
        "<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"3.5\" font-family=\"sans-serif\" visibility=\"hidden\" "
        "fill=\"{}\">{}<animate attributeName=\"visibility\" values=\"{}\" calcMode=\"discrete\" dur=\"{}\" "
        "repeatCount=\"indefinite\"/></text>\n",
        xmin + 2, ymax + 4, depth[f] > tolerance ? "#d7301f" : "#238b45", escape(msg), vis, dur);
  }
  svg += fmt::format(
      "<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"3\" font-family=\"sans-serif\" text-anchor=\"end\">{} "
      "(z = {}) · {} (z = {})</text>\n",
      xmax - 2, -ymax - 3, escape(a.driver_label), z1, escape(a.driven_label), z2);
  svg += "</svg>\n";
  return svg;
}

}  // namespace tdk::gears
