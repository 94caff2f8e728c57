#include <algorithm>
#include <chrono>
#include <cstdlib>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "figure_style.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/io/output.hpp"
#include "tdk/plot/style.hpp"
#include "tdk/version.hpp"

namespace tdk::app {

const std::vector<Capability>& registry() {
  // Report order: the cam end-effector paper (cam, tray, needle; doe holds its L9 and the feeding-device
  // paper's BBD; dem), the planting-mechanism paper (planetary), the feeding-device paper (feed).
  static const std::vector<Capability> r = {
      make_cam_capability(),  make_tray_capability(),  make_needle_capability(),    make_thin_capability(),
      make_doe_capability(),  make_dem_capability(),   make_planetary_capability(), make_gear_capability(),
      make_feed_capability(), make_sweep_capability(), make_pot_capability(),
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

// ---- Flags ----------------------------------------------------------------------------------

namespace {
std::string last_part(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}
}  // namespace

Flag Flag::named(std::string flag_name) const {
  Flag f = *this;
  f.name = std::move(flag_name);
  return f;
}

Flag key_flag(std::string key, std::string help) {
  Flag f;
  f.name = last_part(key);
  f.help = std::move(help);
  f.key = std::move(key);
  return f;
}

Flag list_flag(std::string key, std::string help) {
  Flag f = key_flag(std::move(key), std::move(help));
  f.kind = Flag::Kind::kList;
  f.value_name = "A,B,...";
  return f;
}

Flag switch_flag(std::string key, std::string help) {
  Flag f = key_flag(std::move(key), std::move(help));
  f.kind = Flag::Kind::kSwitch;
  f.value_name.clear();
  return f;
}

Flag option_flag(std::string name, std::string help, std::string value_name) {
  Flag f;
  f.name = std::move(name);
  f.help = std::move(help);
  f.value_name = std::move(value_name);
  return f;
}

std::string list_value_to_toml(const std::string& value) {
  const auto first = value.find_first_not_of(' ');
  if (first != std::string::npos && value[first] == '[') return value;
  std::string out = "[";
  std::size_t start = 0;
  while (start <= value.size()) {
    const auto comma = value.find(',', start);
    std::string item = value.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto a = item.find_first_not_of(' '), b = item.find_last_not_of(' ');
    item = a == std::string::npos ? std::string() : item.substr(a, b - a + 1);
    // A number (or true/false) stays bare; anything else becomes a TOML string.
    char* end = nullptr;
    const bool number = !item.empty() && (std::strtod(item.c_str(), &end), end == item.c_str() + item.size());
    const bool literal = number || item == "true" || item == "false";
    if (out.size() > 1) out += ", ";
    out += literal ? item : nlohmann::json(item).dump();
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out + "]";
}

// ---- The verb skeleton ----------------------------------------------------------------------

io::CsvOptions csv_options(const Invocation& inv) {
  return io::CsvOptions{.bom = inv.bom && !inv.no_bom, .bom_when_non_ascii = !inv.no_bom};
}

VerbResult verb_result(report::StudyResult r, Outcome fail) {
  VerbResult v;
  v.json = std::move(r.json);
  v.text = std::move(r.text);
  v.section = std::move(r.section);
  v.outcome = r.ok ? Outcome::kOk : fail;
  return v;
}

Output::Output(const Invocation& inv) : capture_(inv.capture), png_(inv.png) {
  if (inv.write_files) dir_.emplace(inv.out_dir, csv_options(inv));
}

void Output::csv(const std::string& name, const Table& t) {
  if (capture_) capture_->tables.emplace_back(name, t);
  if (dir_) dir_->write_csv(name, t);
}

void Output::svg(const std::string& name, const std::string& svg) {
  if (capture_) capture_->svgs.emplace_back(name, svg);
  if (dir_) dir_->write_svg(name, svg, png_, plot::house_style().png_dpi / 96.0);
}

void Output::text(const std::string& name, std::string_view content) {
  if (dir_) dir_->write_text(name, content);
}

void Output::json(const std::string& name, const nlohmann::json& j) {
  if (dir_) dir_->write_json(name, j);
}

const std::vector<std::string>& Output::files() const { return dir_ ? dir_->files() : none_; }

io::Study load_study(const Invocation& inv) {
  io::Study st = inv.study_text
                     ? io::Study::parse(*inv.study_text, inv.study ? inv.study->string() : "(text)", inv.overrides)
                 : inv.study ? io::Study::load(*inv.study, inv.overrides)
                             : io::Study::empty(inv.overrides);
  st.check_only(inv.check_only);
  apply_figure_section(st);  // every capability's [figure] section, read in one place
  return st;
}

std::filesystem::path examples_dir() {
  if (const char* e = std::getenv("TDK_EXAMPLES_DIR"); e && *e) return e;
  return std::filesystem::path(kSourceDir) / "examples";
}

namespace {

int exit_code(Outcome o) { return o == Outcome::kOk ? 0 : 3; }

// The skeleton around a verb's body: load the study, run the body, time it, write the standard
// files and map the outcome to the exit code.
VerbResult run_body(const std::string& capability_verb, const Verb& v, const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  VerbContext ctx{inv, load_study(inv), Output(inv)};
  VerbResult r = v.body(ctx);
  r.files = ctx.out.files();
  r.exit_code = exit_code(r.outcome);
  write_standard_files(inv, capability_verb, ctx.study, r,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return r;
}

}  // namespace

VerbResult run_verb(const std::string& capability, const std::string& verb, const Invocation& inv) {
  const Capability* c = find_capability(capability);
  if (!c) throw InputError(Problem{"", 0, 0, "", fmt::format("unknown capability '{}'", capability), "see tdk --help"});
  const Verb* v = find_verb(*c, verb);
  if (!v)
    throw InputError(Problem{"", 0, 0, "", fmt::format("unknown verb '{} {}'", capability, verb),
                             fmt::format("see tdk {} --help", capability)});
  // Where no inner step named what it was building when memory ran out, the verb is named.
  VerbResult r =
      building(fmt::format("the results of `tdk {} {}` (the study needs more memory than there is)", capability, verb),
               [&] { return v->body ? run_body(capability + " " + verb, *v, inv) : v->run(inv); });
  if (inv.report && inv.write_files) {  // --report: every verb's folder can hold its own page
    io::OutputDir out(inv.out_dir);
    out.write_text("report.html", verb_report_html(capability + " " + verb, r));
    r.files.push_back("report.html");
  }
  return r;
}

void write_standard_files(const Invocation& inv, const std::string& capability_verb, const io::Study& st, VerbResult& r,
                          double wall_s) {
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

VerbResult audit_result(VerbContext& ctx, const std::string& capability_verb, const std::string& section_id,
                        const std::string& section_title, const Audit& a) {
  VerbResult out;
  out.json = {{"capability", capability_verb}, {"audit", a.to_json()}};
  out.text = a.to_text() + a.brief();
  out.section = report::Section(section_id, section_title);
  out.section.audit(a);
  ctx.out.csv("audit.csv", a.to_table());
  return out;
}

// ---- Command-line checks --------------------------------------------------------------------

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string joined(const std::vector<std::string>& v, const std::string& prefix = "") {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + prefix + x;
  return s;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates,
                       const std::string& prefix = "") {
  const auto near = did_you_mean(word, candidates);
  return near.empty() ? std::string() : fmt::format("; did you mean '{}{}'?", prefix, near.front());
}

}  // namespace

std::vector<std::string> did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    const bool prefix = !word.empty() && c.rfind(word, 0) == 0;
    if (d <= limit || prefix) scored.emplace_back(prefix ? 0 : d, c);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (const auto& [d, c] : scored) out.push_back(c);
  return out;
}

const std::vector<GlobalFlag>& global_flags() {
  static const std::vector<GlobalFlag> g = {
      {"out", "o", "Output folder (default out/<study>/<noun>-<verb>)", "DIR"},
      {"json", "", "Print results as one JSON document on stdout", ""},
      {"seed", "", "Seed of every random stream (default 1)", "N"},
      {"threads", "j", "Worker threads (results identical at any count)", "N"},
      {"quiet", "q", "No logs or progress on stderr", ""},
      {"verbose", "v", "More logs on stderr", ""},
      {"progress", "", "Progress on stderr: auto (bar on a terminal), json, none", "MODE"},
      {"png", "", "Also write a PNG beside every SVG (needs rsvg-convert)", ""},
      {"bom", "", "Always write CSV with a UTF-8 byte-order mark", ""},
      {"no-bom", "", "Never write the byte-order mark (default: when a CSV header holds non-ASCII text)", ""},
      {"report", "", "Also write report.html (figures, tables, verdicts) into the output folder", ""},
      {"set", "", "Override any study key: --set section.key=value (repeatable)", "KEY=VALUE"},
      {"help", "h", "Print this help and exit", ""},
  };
  return g;
}

std::optional<std::string> check_command_line(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a == "--version" || a == "--help" || a == "-h") return std::nullopt;
  // `tdk <noun> <verb> ...`: anything else (no noun, a flag first) is left to the parser's own message.
  std::vector<std::string> words;
  for (std::size_t i = 0; i < std::min<std::size_t>(args.size(), 2); ++i) {
    if (args[i].empty() || args[i][0] == '-') break;
    words.push_back(args[i]);
  }
  std::vector<std::string> globals;
  for (const auto& g : global_flags()) globals.push_back(g.name);
  std::vector<std::string> longs;  // long flags, without dashes and "=value"
  for (std::size_t i = words.size(); i < args.size(); ++i)
    if (args[i].rfind("--", 0) == 0 && args[i].size() > 2) longs.push_back(args[i].substr(2, args[i].find('=') - 2));
  std::vector<std::string> nouns;
  for (const auto& c : registry()) nouns.push_back(c.name);
  nouns.push_back("demo");
  nouns.push_back("report");
  if (words.empty()) return std::nullopt;  // CLI11 says what is missing
  const std::string& noun = words[0];
  if (std::find(nouns.begin(), nouns.end(), noun) == nouns.end())
    return fmt::format("unknown noun '{}'{}\nnouns: {}\n(tdk --help lists them)", noun, suggestion(noun, nouns),
                       joined(nouns));
  std::vector<std::string> flags = globals;
  if (noun == "report") {
    // tdk report DIR: the globals only
  } else if (noun == "demo") {
    flags.push_back("quick");
  } else {
    const Capability& c = *find_capability(noun);
    std::vector<std::string> verbs;
    for (const auto& v : c.verbs) verbs.push_back(v.name);
    if (words.size() < 2)
      return fmt::format("'tdk {}' needs a verb: {}\n(tdk {} --help describes them)", noun, joined(verbs), noun);
    const std::string& verb = words[1];
    const Verb* v = find_verb(c, verb);
    if (!v)
      return fmt::format("unknown verb '{} {}'{}\nverbs of {}: {}", noun, verb, suggestion(verb, verbs), noun,
                         joined(verbs));
    for (const auto& f : v->flags) flags.push_back(f.name);
  }
  for (const auto& l : longs)
    if (std::find(flags.begin(), flags.end(), l) == flags.end())
      return fmt::format("unknown flag '--{}'{}\nflags: {}", l, suggestion(l, flags, "--"), joined(flags, "--"));
  return std::nullopt;
}

namespace {

std::string demo_report(const std::vector<report::Section>& sections, std::size_t studies, double wall, bool quick) {
  return report::render_html(
      sections, "tdk demo: the built-in studies of the three papers",
      fmt::format("Transplanter Design Kit {}. Every figure below was computed by tdk from the study files in "
                  "examples/; where a paper's printed figure does not follow from its own equations, the audit "
                  "tables say so and by how much. {} studies, {:.1f} s.{}",
                  kVersion, studies, wall,
                  quick ? " QUICK RUN (tdk demo --quick): search budgets and run lengths were cut for a smoke "
                          "test; the figures are not the built-in studies' results."
                        : ""));
}

}  // namespace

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
      sub.report = false;  // the demo writes one report for all
      sub.study = examples_dir() / d.study;
      sub.out_dir = inv.out_dir / d.out_name;
      sub.json = false;
      if (inv.quick) sub.overrides.insert(sub.overrides.end(), d.quick.begin(), d.quick.end());
      nlohmann::json entry = {{"capability", c.name}, {"verb", d.verb}, {"study", d.study}, {"out", d.out_name}};
      try {
        VerbResult r = run_verb(c.name, d.verb, sub);
        r.section.files(d.out_name, r.files);
        for (const auto& f : r.files) all.files.push_back((std::filesystem::path(d.out_name) / f).string());
        sec.append(r.section, d.out_name);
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
  const std::string html = demo_report(sections, done, wall, inv.quick);
  io::OutputDir out(inv.out_dir);
  out.write_text("report.html", html);
  all.json = {{"report", (inv.out_dir / "report.html").string()},
              {"studies", studies},
              {"failures", failures},
              {"wall_s", wall},
              {"quick", inv.quick}};
  for (const auto& f : out.files()) all.files.push_back(f);
  all.text += fmt::format("report: {}\n", (inv.out_dir / "report.html").string());
  all.exit_code = failures ? 1 : 0;
  return all;
}

}  // namespace tdk::app
