#include <chrono>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/io/output.hpp"
#include "tdk/version.hpp"

namespace tdk::app {

const std::vector<Capability>& registry() {
  // Report order: seed 001 (cam, tray, needle; doe holds the L9 of seed 001 and the BBD of seed 003; dem),
  // seed 002 (planetary), seed 003 (feed).
  static const std::vector<Capability> r = {
      make_cam_capability(),
      make_tray_capability(),
      make_needle_capability(),
      make_doe_capability(),
      make_dem_capability(),
      make_planetary_capability(),
      make_gear_capability(),
      make_feed_capability(),
  };
  return r;
}

const Capability* find_capability(const std::string& name) {
  for (const auto& c : registry())
    if (c.name == name) return &c;
  return nullptr;
}

const Verb* find_verb(const Capability& c, const std::string& name) {
  for (const auto& v : c.verbs)
    if (v.name == name) return &v;
  return nullptr;
}

std::optional<std::string> Invocation::option(const std::string& name) const {
  auto it = options.find(name);
  if (it == options.end()) return std::nullopt;
  return it->second;
}

io::Study load_study(const Invocation& inv) {
  if (inv.study) return io::Study::load(*inv.study, inv.overrides);
  return io::Study::empty(inv.overrides);
}

std::filesystem::path examples_dir() {
  if (const char* e = std::getenv("TDK_EXAMPLES_DIR"); e && *e) return e;
  return std::filesystem::path(TDK_SOURCE_DIR) / "examples";
}

VerbResult run_verb(const std::string& capability, const std::string& verb, const Invocation& inv) {
  const Capability* c = find_capability(capability);
  if (!c) throw InputError(Problem{"", 0, 0, "", fmt::format("unknown capability '{}'", capability), "see tdk --help"});
  const Verb* v = find_verb(*c, verb);
  if (!v)
    throw InputError(Problem{"", 0, 0, "", fmt::format("unknown verb '{} {}'", capability, verb),
                             fmt::format("see tdk {} --help", capability)});
  return v->run(inv);
}

void write_standard_files(const Invocation& inv, const std::string& capability_verb, const io::Study& st,
                          VerbResult& r, double wall_s) {
  if (!inv.write_files) return;
  io::OutputDir out(inv.out_dir);
  out.write_json("summary.json", r.json);
  io::Provenance p;
  p.capability = capability_verb;
  p.study_file = inv.study ? inv.study->string() : "";
  p.study_hash = st.hash();
  p.seed = inv.run.seed;
  p.threads = inv.run.threads;
  p.wall_s = wall_s;
  out.write_json("run.json", io::to_json(p));
  for (const auto& f : out.files()) r.files.push_back(f);
}

VerbResult audit_result(const Invocation& inv, const io::Study& st, const std::string& capability_verb,
                        const std::string& section_id, const std::string& section_title, const Audit& a,
                        std::chrono::steady_clock::time_point t0) {
  VerbResult out;
  out.json = {{"capability", capability_verb}, {"audit", a.to_json()}};
  out.text = a.to_text();
  out.section = report::Section(section_id, section_title);
  out.section.audit(a);
  if (inv.write_files) {
    io::OutputDir o(inv.out_dir, {.bom = inv.bom});
    o.write_csv("audit.csv", a.to_table());
    out.files = o.files();
  }
  write_standard_files(inv, capability_verb, st, out,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return out;
}

VerbResult run_demo(const Invocation& inv) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::vector<report::Section> sections;
  VerbResult all;
  nlohmann::json studies = nlohmann::json::array();
  int failures = 0;
  std::size_t total = 0, done = 0;
  for (const auto& c : registry()) total += c.demo.size();
  for (const auto& c : registry()) {
    if (c.demo.empty()) continue;
    report::Section sec(c.name, c.report_title.empty() ? c.help : c.report_title);
    for (const auto& d : c.demo) {
      if (inv.run.cancelled()) throw Cancelled();
      inv.run.report(static_cast<double>(done) / static_cast<double>(std::max<std::size_t>(total, 1)),
                     fmt::format("{} {} {}", c.name, d.verb, d.study));
      Invocation sub = inv;
      sub.study = examples_dir() / d.study;
      sub.out_dir = inv.out_dir / d.out_name;
      sub.json = false;
      if (inv.quick) sub.overrides.insert(sub.overrides.end(), d.quick.begin(), d.quick.end());
      nlohmann::json entry = {{"capability", c.name}, {"verb", d.verb}, {"study", d.study}, {"out", d.out_name}};
      try {
        VerbResult r = run_verb(c.name, d.verb, sub);
        r.section.files(d.out_name, r.files);
        for (const auto& f : r.files) all.files.push_back((std::filesystem::path(d.out_name) / f).string());
        sec.append(r.section);
        entry["exit_code"] = r.exit_code;
        entry["summary"] = r.text;
        all.text += fmt::format("== {} {} ({})\n{}\n", c.name, d.verb, d.study, r.text);
      } catch (const std::exception& e) {
        ++failures;
        entry["exit_code"] = 1;
        entry["error"] = e.what();
        sec.note(fmt::format("{} {} {} failed: {}", c.name, d.verb, d.study, e.what()));
        all.text += fmt::format("== {} {} ({}) FAILED: {}\n", c.name, d.verb, d.study, e.what());
      }
      studies.push_back(entry);
      ++done;
    }
    sections.push_back(std::move(sec));
  }
  // An interrupt during the last study still means no report: it would describe a partial run.
  if (inv.run.cancelled()) throw Cancelled();
  inv.run.report(1.0, "report");
  const double wall = std::chrono::duration<double>(clock::now() - t0).count();
  const std::string html = report::render_html(
      sections, "tdk demo: the built-in studies of seeds 001, 002 and 003",
      fmt::format("Transplanter Design Kit {}. Every figure below was computed by tdk from the study files in "
                  "examples/; where a paper's printed figure does not follow from its own equations, the audit "
                  "tables say so and by how much. {} studies, {:.1f} s.{}",
                  kVersion, done, wall,
                  inv.quick ? " QUICK RUN (tdk demo --quick): search budgets and run lengths were cut for a smoke "
                              "test; the figures are not the built-in studies' results."
                            : ""));
  io::OutputDir out(inv.out_dir);
  out.write_text("report.html", html);
  all.json = {{"report", (inv.out_dir / "report.html").string()}, {"studies", studies}, {"failures", failures},
              {"wall_s", wall}, {"quick", inv.quick}};
  for (const auto& f : out.files()) all.files.push_back(f);
  all.text += fmt::format("report: {}\n", (inv.out_dir / "report.html").string());
  all.exit_code = failures ? 1 : 0;
  return all;
}

}  // namespace tdk::app
