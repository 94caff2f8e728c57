#include "svg_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "tdk/plot/figure.hpp"

namespace tdk::plot {

// A white outline behind text on data. Round joins: mitred joins of the glyph outlines are the
// spikes that showed around labels in rsvg and Chromium.
constexpr const char* kHalo = " stroke=\"#ffffff\" stroke-width=\"3\" stroke-linejoin=\"round\" paint-order=\"stroke\"";

// Fixed precision keeps files small and byte-identical across runs.
std::string f2(double v) {
  if (!std::isfinite(v)) v = 0;
  std::string s = fmt::format("{:.2f}", v);
  if (s == "-0.00") s = "0.00";
  return s;
}

namespace {
// Advance widths of DejaVu Sans (the first font of the default family) in em, by glyph class: a
// font-metrics approximation that errs wide, so boxes computed from it are not smaller than drawn.
double ascii_advance(char c) {
  if (c >= '0' && c <= '9') return 0.64;
  switch (c) {
    case ' ': return 0.32;
    case 'i':
    case 'j':
    case 'l':
    case '.':
    case ',':
    case ':':
    case ';':
    case '\'':
    case '!':
    case '|': return 0.29;
    case 'I':
    case 'J':
    case 'f':
    case 't':
    case '(':
    case ')':
    case '[':
    case ']':
    case '/':
    case '-':
    case '{':
    case '}':
    case '`': return 0.40;
    case 'r': return 0.42;
    case 'm':
    case 'M':
    case 'W':
    case '%':
    case '@': return 0.99;
    case 'w': return 0.82;
    case '+':
    case '=':
    case '<':
    case '>':
    case '~':
    case '#': return 0.84;
    default: break;
  }
  if (c >= 'A' && c <= 'Z') return 0.74;
  return 0.62;
}
}  // namespace

double text_width(const std::string& s, double size) {
  double w = 0;
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      w += ascii_advance(static_cast<char>(c)) * size;
      i += 1;
    } else if ((c >> 5) == 6) {  // Latin-1, Greek, Cyrillic: about a lowercase letter
      w += 0.66 * size;
      i += 2;
    } else if ((c >> 4) == 14) {
      // U+2000..U+2FFF (punctuation, arrows, maths such as ≤ ± ·): 0.84 em; CJK and the rest of the
      // BMP above it: full width.
      const unsigned cp = (static_cast<unsigned>(c & 0x0f) << 12) |
                          (i + 1 < s.size() ? (static_cast<unsigned>(s[i + 1]) & 0x3f) << 6 : 0);
      w += (cp < 0x3000 ? 0.84 : 1.0) * size;
      i += 3;
    } else {
      w += 1.0 * size;
      i += 4;
    }
  }
  return w;
}

std::vector<std::string> title_lines(const std::string& title, double avail, double& size) {
  const double bold = 1.08;
  if (text_width(title, size) * bold <= avail) return {title};
  // Two lines of about equal width, split at the space that balances them.
  std::size_t best = std::string::npos;
  double best_d = 1e300;
  for (std::size_t p = title.find(' '); p != std::string::npos; p = title.find(' ', p + 1)) {
    const double d = std::fabs(text_width(title.substr(0, p), 1) - text_width(title.substr(p + 1), 1));
    if (d < best_d) best_d = d, best = p;
  }
  std::vector<std::string> lines = {title};
  if (best != std::string::npos) lines = {title.substr(0, best), title.substr(best + 1)};
  double w = 0;
  for (const auto& l : lines) w = std::max(w, text_width(l, 1) * bold);
  size = std::min(size, avail / w);
  return lines;
}

void draw_title(SvgWriter& w, const std::vector<std::string>& lines, double x, double y0, double size) {
  for (const auto& line : lines) {
    w.text(x, y0, line, size, "middle", "#000000", false, true);
    y0 += 1.25 * size;
  }
}

SvgWriter::SvgWriter(double w, double h, std::string font) {
  out_ = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "font-family=\"{2}\">\n",
      f2(w), f2(h), xml_escape(font));
}

void SvgWriter::rect(double x, double y, double w, double h, const std::string& fill, const std::string& stroke,
                     double sw, double opacity) {
  out_ += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\" stroke=\"{}\"", f2(x), f2(y),
                      f2(w), f2(h), fill, stroke);
  if (sw > 0) out_ += fmt::format(" stroke-width=\"{}\"", f2(sw));
  if (opacity < 1) out_ += fmt::format(" fill-opacity=\"{}\"", f2(opacity));
  out_ += "/>\n";
}

void SvgWriter::line(double x0, double y0, double x1, double y1, const std::string& stroke, double sw,
                     const std::string& dash) {
  out_ += fmt::format("<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{}\"", f2(x0), f2(y0),
                      f2(x1), f2(y1), stroke, f2(sw));
  if (!dash.empty()) out_ += fmt::format(" stroke-dasharray=\"{}\"", dash);
  out_ += "/>\n";
}

void SvgWriter::polyline(const Transform& T, const std::vector<double>& x, const std::vector<double>& y,
                         const std::string& stroke, double sw, const std::string& dash, double opacity) {
  // NaN breaks the line into pieces.
  std::string pts;
  auto flush = [&] {
    if (pts.empty()) return;
    out_ += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"", stroke,
                        f2(sw));
    if (!dash.empty()) out_ += fmt::format(" stroke-dasharray=\"{}\"", dash);
    if (opacity < 1) out_ += fmt::format(" stroke-opacity=\"{}\"", f2(opacity));
    out_ += " points=\"" + pts + "\"/>\n";
    pts.clear();
  };
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    const double X = T.px(x[i]), Y = T.py(y[i]);
    if (!std::isfinite(X) || !std::isfinite(Y)) {
      flush();
      continue;
    }
    pts += f2(X) + "," + f2(Y) + " ";
  }
  flush();
}

void SvgWriter::marker(double x, double y, const std::string& kind, double r, const std::string& color) {
  if (kind == "s") {
    rect(x - r, y - r, 2 * r, 2 * r, color, "none", 0);
  } else if (kind == "^") {
    out_ += fmt::format("<polygon points=\"{},{} {},{} {},{}\" fill=\"{}\"/>\n", f2(x), f2(y - r * 1.2), f2(x - r),
                        f2(y + r * 0.8), f2(x + r), f2(y + r * 0.8), color);
  } else if (kind == "d") {
    out_ += fmt::format("<polygon points=\"{},{} {},{} {},{} {},{}\" fill=\"{}\"/>\n", f2(x), f2(y - r * 1.3),
                        f2(x + r), f2(y), f2(x), f2(y + r * 1.3), f2(x - r), f2(y), color);
  } else if (kind == "x") {
    line(x - r, y - r, x + r, y + r, color, 1.4);
    line(x - r, y + r, x + r, y - r, color, 1.4);
  } else if (kind == "+") {
    line(x - r, y, x + r, y, color, 1.4);
    line(x, y - r, x, y + r, color, 1.4);
  } else {
    out_ += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\"/>\n", f2(x), f2(y), f2(r), color);
  }
}

void SvgWriter::text(double x, double y, const std::string& s, double size, const std::string& anchor,
                     const std::string& color, bool halo, bool bold) {
  out_ += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{}\" fill=\"{}\"", f2(x), f2(y), f2(size),
                      anchor, color);
  if (halo) out_ += kHalo;
  if (bold) out_ += " font-weight=\"bold\"";
  out_ += ">" + xml_escape(s) + "</text>\n";
}

void SvgWriter::text_rotated(double x, double y, const std::string& s, double size, const std::string& color) {
  out_ += fmt::format(
      "<text x=\"0\" y=\"0\" font-size=\"{}\" text-anchor=\"middle\" fill=\"{}\" "
      "transform=\"translate({},{}) rotate(-90)\">{}</text>\n",
      f2(size), color, f2(x), f2(y), xml_escape(s));
}

void SvgWriter::text_angle(double x, double y, const std::string& s, double size, double angle_deg,
                           const std::string& color, bool halo) {
  out_ += fmt::format(
      "<text x=\"0\" y=\"0\" font-size=\"{}\" text-anchor=\"middle\" dominant-baseline=\"central\" fill=\"{}\"",
      f2(size), color);
  if (halo) out_ += kHalo;
  out_ += fmt::format(" transform=\"translate({},{}) rotate({})\">{}</text>\n", f2(x), f2(y), f2(-angle_deg),
                      xml_escape(s));
}

void SvgWriter::path(const std::string& d, const std::string& fill, const std::string& stroke, double sw,
                     double opacity) {
  out_ += fmt::format("<path fill=\"{}\"", fill);
  if (!stroke.empty())
    out_ += fmt::format(" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"", stroke, f2(sw));
  if (opacity < 1) out_ += fmt::format(" fill-opacity=\"{}\"", f2(opacity));
  out_ += " d=\"" + d + "\"/>\n";
}

void SvgWriter::polyline_px(const std::vector<double>& x, const std::vector<double>& y, bool closed,
                            const std::string& stroke, double sw, const std::string& dash) {
  if (x.size() < 2) return;
  out_ += fmt::format("<{} fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"",
                      closed ? "polygon" : "polyline", stroke, f2(sw));
  if (!dash.empty()) out_ += fmt::format(" stroke-dasharray=\"{}\"", dash);
  out_ += " points=\"";
  for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (i) out_ += ' ';
    out_ += f2(x[i]) + "," + f2(y[i]);
  }
  out_ += "\"/>\n";
}

void SvgWriter::raw(const std::string& markup) { out_ += markup; }

void SvgWriter::begin_clip(const std::string& id_base, double x, double y, double w, double h) {
  // The id gets a hash of the document in finish(), so that figures inlined in one HTML page or
  // combined into panels never share a clip id (and the bytes stay deterministic).
  const std::string id = id_base + "-@ID@";
  clip_id_ = id;
  out_ +=
      fmt::format("<defs><clipPath id=\"{}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath></defs>\n",
                  id, f2(x), f2(y), f2(w), f2(h));
  // The page background goes outside the clip; plot content inside.
  out_ += fmt::format("<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n");
  out_ += fmt::format("<g clip-path=\"url(#{})\">\n", id);
}

void SvgWriter::end_clip() { out_ += "</g>\n"; }

std::string SvgWriter::finish() {
  out_ += "</svg>\n";
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64
  for (unsigned char c : out_) h = (h ^ c) * 0x100000001b3ULL;
  const std::string tag = fmt::format("{:08x}", static_cast<std::uint32_t>(h ^ (h >> 32)));
  for (std::size_t p = out_.find("@ID@"); p != std::string::npos; p = out_.find("@ID@", p)) out_.replace(p, 4, tag);
  return out_;
}

}  // namespace tdk::plot
