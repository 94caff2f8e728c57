#include "tdk/io/output.hpp"

#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>
#include <unistd.h>

#include "tdk/core/error.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/version.hpp"

namespace tdk::io {

OutputDir::OutputDir(std::filesystem::path dir, CsvOptions csv) : dir_(std::move(dir)), csv_(csv) {}

void OutputDir::write_text(const std::string& name, std::string_view content) {
  write_file_atomic(dir_ / name, content);
  files_.push_back(name);
}

void OutputDir::write_csv(const std::string& name, const Table& t) { write_text(name, to_csv(t, csv_)); }

void OutputDir::write_json(const std::string& name, const nlohmann::json& j) { write_text(name, j.dump(2) + "\n"); }

void OutputDir::write_svg(const std::string& name, const std::string& svg, bool png) {
  write_text(name, svg);
  if (png) {
    std::filesystem::path p = std::filesystem::path(name).replace_extension(".png");
    svg_to_png(svg, dir_ / p);
    files_.push_back(p.string());
  }
}

nlohmann::json to_json(const Provenance& p) {
  return {{"tdk_version", kVersion},
          {"git_revision", kGitRevision},
          {"capability", p.capability},
          {"study_file", p.study_file},
          {"study_hash", fmt::format("{:016x}", p.study_hash)},
          {"seed", p.seed},
          {"threads", p.threads},
          {"wall_s", p.wall_s}};
}

void svg_to_png(const std::string& svg, const std::filesystem::path& png, double scale) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (png.has_parent_path()) fs::create_directories(png.parent_path(), ec);
  const fs::path tmp_svg = png.string() + fmt::format(".{}.svg.tmp", static_cast<long>(::getpid()));
  const fs::path tmp_png = png.string() + fmt::format(".{}.png.tmp", static_cast<long>(::getpid()));
  write_file_atomic(tmp_svg, svg);
  const std::string cmd = fmt::format("rsvg-convert --zoom={} --background-color=white -f png -o '{}' '{}' 2>/dev/null",
                                      scale, tmp_png.string(), tmp_svg.string());
  const int rc = std::system(cmd.c_str());
  fs::remove(tmp_svg, ec);
  if (rc != 0) {
    fs::remove(tmp_png, ec);
    throw RuntimeError("rsvg-convert failed or is not installed (Debian package librsvg2-bin); PNG not written: " +
                       png.string());
  }
  fs::rename(tmp_png, png, ec);
  if (ec) {
    const std::string why = ec.message();  // before remove() reuses ec
    fs::remove(tmp_png, ec);
    throw RuntimeError(fmt::format("cannot write {}: {}", png.string(), why));
  }
}

}  // namespace tdk::io
