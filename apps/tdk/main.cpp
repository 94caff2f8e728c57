// tdk: the command line. Thin: builds CLI11 subcommands from the capability registry, turns flags
// into an Invocation, runs the verb, prints the summary (or JSON) and maps errors to exit codes:
// 0 ok, 1 runtime or I/O error, 2 usage or input error, 3 finished but not converged / design
// fails its requirements, 130 interrupted.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "tdk/app/capability.hpp"
#include "tdk/core/error.hpp"
#include "tdk/report/section.hpp"
#include "tdk/version.hpp"

namespace {

std::atomic<bool> g_cancel{false};
std::atomic<bool> g_bar_open{false};  // a progress bar line is on stderr without its newline

// First Ctrl-C: ask the run to stop at its next check (results so far are complete files, as every
// write is atomic). Second: stop now (only async-signal-safe calls here).
extern "C" void on_sigint(int) {
  if (g_cancel.exchange(true)) ::_exit(130);
  static const char msg[] = "\ntdk: interrupting at the next step (Ctrl-C again to stop at once)\n";
  [[maybe_unused]] const auto n = ::write(STDERR_FILENO, msg, sizeof msg - 1);
}

struct Globals {
  std::string out;
  bool json = false;
  std::uint64_t seed = 1;
  int threads = 1;
  bool quiet = false;
  int verbose = 0;
  std::string progress = "auto";
  bool png = false;
  bool bom = false;
  bool no_bom = false;
  bool report = false;
  std::vector<std::string> sets;
};

// Progress on stderr: a bar on a terminal, JSON lines on request, nothing otherwise.
tdk::ProgressFn make_progress(const std::string& mode, bool quiet) {
  if (quiet || mode == "none") return {};
  if (mode == "json")
    return [](double f, std::string_view msg) {
      // The message through a JSON encoder: quotes, backslashes and control characters escaped.
      const std::string m =
          nlohmann::json(std::string(msg)).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      std::fprintf(stderr, "{\"progress\": %.4f, \"message\": %s}\n", std::clamp(f, 0.0, 1.0), m.c_str());
    };
  if (!::isatty(STDERR_FILENO)) return {};
  auto start = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  auto last = std::make_shared<double>(-1.0);
  return [start, last](double f, std::string_view msg) {
    if (f - *last < 0.002 && f < 1.0) return;
    *last = f;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - *start).count();
    const double eta = f > 1e-6 ? el * (1 - f) / f : 0.0;
    const int w = 30, n = static_cast<int>(f * w);
    std::string bar(static_cast<std::size_t>(n), '#');
    bar.resize(w, '.');
    std::fprintf(stderr, "\r[%s] %5.1f%% ETA %6.1fs %-40.40s", bar.c_str(), 100 * f, eta, std::string(msg).c_str());
    g_bar_open = true;
    if (f >= 1.0) std::fprintf(stderr, "\n"), g_bar_open = false;
    std::fflush(stderr);
  };
}

// The global flags, bound by name to `g` (their names and help are the library's global_flags()).
void add_globals(CLI::App& app, Globals& g) {
  for (const auto& f : tdk::app::global_flags()) {
    if (f.name == "help") continue;  // CLI11's own
    const std::string names = (f.short_name.empty() ? "" : "-" + f.short_name + ",") + "--" + f.name;
    CLI::Option* o = nullptr;
    if (f.name == "out")
      o = app.add_option(names, g.out, f.help);
    else if (f.name == "json")
      o = app.add_flag(names, g.json, f.help);
    // A negative seed would wrap to 2^64 - 1 silently: refused.
    else if (f.name == "seed")
      o = app.add_option(names, g.seed, f.help)->check(CLI::NonNegativeNumber);
    else if (f.name == "threads")
      o = app.add_option(names, g.threads, f.help)->check(CLI::Range(1, 1024));
    else if (f.name == "quiet")
      o = app.add_flag(names, g.quiet, f.help);
    else if (f.name == "verbose")
      o = app.add_flag(names, g.verbose, f.help);
    else if (f.name == "progress")
      o = app.add_option(names, g.progress, f.help)->check(CLI::IsMember({"auto", "json", "none"}));
    else if (f.name == "png")
      o = app.add_flag(names, g.png, f.help);
    else if (f.name == "bom")
      o = app.add_flag(names, g.bom, f.help);
    else if (f.name == "no-bom")
      o = app.add_flag(names, g.no_bom, f.help);
    else if (f.name == "report")
      o = app.add_flag(names, g.report, f.help);
    else if (f.name == "set")
      o = app.add_option(names, g.sets, f.help);
    if (o && !f.value_name.empty()) o->type_name(f.value_name);
  }
}

// `tdk --help`: every noun with one line (CLI11 lists them), then the global flags.
std::string root_footer() {
  std::string s = "\nGlobal flags (every verb takes them):\n";
  for (const auto& f : tdk::app::global_flags()) {
    std::string names = (f.short_name.empty() ? "    " : "-" + f.short_name + ", ") + "--" + f.name;
    if (!f.value_name.empty()) names += " " + f.value_name;
    s += fmt::format("  {:<24} {}\n", names, f.help);
  }
  s += "\ntdk <noun> --help lists a noun's verbs; tdk <noun> <verb> --help its flags.";
  return s;
}

// What the chosen verb needs, filled while CLI11 parses.
struct Chosen {
  std::string cap, verb;
  std::string study;
  std::map<std::string, std::string> values;                                 // value flags: name -> value as typed
  std::map<const tdk::app::Flag*, std::pair<bool*, CLI::Option*>> switches;  // switch flags of every verb
  const tdk::app::Verb* spec = nullptr;
  std::vector<std::unique_ptr<std::string>> storage;
  std::vector<std::unique_ptr<bool>> switch_values;
  bool demo = false, demo_quick = false;
  bool report = false;
  std::string report_dir;
};

// One CLI11 subcommand per noun and verb of the registry, each verb with its flag table.
void add_verbs(CLI::App& app, Globals& g, Chosen& chosen) {
  for (const auto& cap : tdk::app::registry()) {
    CLI::App* noun = app.add_subcommand(cap.name, cap.help);
    noun->require_subcommand(1);
    for (const auto& verb : cap.verbs) {
      CLI::App* v = noun->add_subcommand(verb.name, verb.help);
      add_globals(*v, g);
      if (verb.takes_study) v->add_option("study", chosen.study, "Study file (TOML)");
      for (const auto& f : verb.flags) {
        if (f.kind == tdk::app::Flag::Kind::kSwitch) {
          // `--coded` alone is true; `--coded=false` is false. A switch never takes the next word.
          chosen.switch_values.push_back(std::make_unique<bool>(false));
          bool* b = chosen.switch_values.back().get();
          chosen.switches[&f] = {b, v->add_flag("--" + f.name, *b, f.help)};
        } else {
          chosen.storage.push_back(std::make_unique<std::string>());
          v->add_option("--" + f.name, *chosen.storage.back(), f.help)
              ->type_name(f.value_name)
              ->each([&chosen, name = f.name](const std::string& s) { chosen.values[name] = s; });
        }
      }
      v->callback([&chosen, c = &cap, vb = &verb] {
        chosen.cap = c->name;
        chosen.verb = vb->name;
        chosen.spec = vb;
      });
    }
  }
  CLI::App* demo = app.add_subcommand("demo", "Run every built-in study of the three papers and write one HTML report");
  add_globals(*demo, g);
  demo->add_flag("--quick", chosen.demo_quick,
                 "Smoke run: every study with cut search budgets and run lengths (same code paths; not the "
                 "studies' results)");
  demo->callback([&chosen] { chosen.demo = true; });
  CLI::App* rep = app.add_subcommand("report", "Write report.html into an output folder of any verb (from its files)");
  add_globals(*rep, g);
  rep->add_option("dir", chosen.report_dir, "Output folder of a tdk run")->required();
  rep->callback([&chosen] { chosen.report = true; });
}

// The chosen verb's flags as study-key overrides (then --set, in order) and plain options.
// Returns false on a --set without '='.
bool apply_flags(const Chosen& chosen, const Globals& g, tdk::app::Invocation& inv) {
  for (const auto& f : chosen.spec->flags) {
    std::string value;
    if (auto sw = chosen.switches.find(&f); sw != chosen.switches.end()) {
      if (sw->second.second->count() == 0) continue;
      value = *sw->second.first ? "true" : "false";
    } else if (auto it = chosen.values.find(f.name); it != chosen.values.end()) {
      value = it->second;
    } else {
      continue;
    }
    if (f.kind == tdk::app::Flag::Kind::kList) value = tdk::app::list_value_to_toml(value);
    if (!f.key.empty())
      inv.overrides.emplace_back(f.key, value);
    else
      inv.options[f.name] = value;
  }
  for (const auto& s : g.sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::fprintf(stderr, "tdk: --set needs key=value, got '%s'\n", s.c_str());
      return false;
    }
    inv.overrides.emplace_back(s.substr(0, eq), s.substr(eq + 1));
  }
  return true;
}

tdk::app::Invocation invocation(const Globals& g) {
  tdk::app::Invocation inv;
  inv.json = g.json;
  inv.png = g.png;
  inv.bom = g.bom;
  inv.no_bom = g.no_bom;
  inv.report = g.report;
  inv.verbosity = g.quiet ? -1 : g.verbose;
  inv.run.seed = g.seed;
  inv.run.threads = g.threads;
  inv.run.cancel = &g_cancel;
  inv.run.progress = make_progress(g.progress, g.quiet);
  return inv;
}

// `tdk --man` and `tdk --completion bash|zsh` (written at build time, installed by cmake --install).
std::optional<int> print_docs(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--man") {
    std::cout << tdk::app::man_page();
    return 0;
  }
  if (argc == 3 && std::string(argv[1]) == "--completion") {
    const std::string shell = argv[2];
    if (shell != "bash" && shell != "zsh") {
      std::fprintf(stderr, "tdk: --completion takes bash or zsh\n");
      return 2;
    }
    std::cout << (shell == "bash" ? tdk::app::bash_completion() : tdk::app::zsh_completion());
    return 0;
  }
  return std::nullopt;
}

// Ends an unfinished progress bar line so that what follows starts on its own line.
void close_bar() {
  if (g_bar_open.exchange(false)) std::fprintf(stderr, "\n");
}

// Runs what was chosen and prints it; maps errors to exit codes.
int run(const Chosen& chosen, const Globals& g) {
  tdk::app::Invocation inv = invocation(g);
  try {
    tdk::app::VerbResult r;
    if (chosen.demo) {
      inv.out_dir = g.out.empty() ? std::filesystem::path("out/demo") : std::filesystem::path(g.out);
      inv.quick = chosen.demo_quick;
      r = tdk::app::run_demo(inv);
    } else if (chosen.report) {
      inv.out_dir = chosen.report_dir;
      r = tdk::app::run_report(chosen.report_dir, inv);
    } else {
      if (!chosen.study.empty()) inv.study = chosen.study;
      if (!apply_flags(chosen, g, inv)) return 2;
      // Default out/<study>/<noun>-<verb>/: two verbs on one study never overwrite each other's files.
      const std::string stem = inv.study ? inv.study->stem().string() : chosen.cap;
      const std::string sub = chosen.spec->shared_output ? chosen.cap : chosen.cap + "-" + chosen.verb;
      inv.out_dir = g.out.empty() ? std::filesystem::path("out") / stem / sub : std::filesystem::path(g.out);
      r = tdk::app::run_verb(chosen.cap, chosen.verb, inv);
    }
    close_bar();
    if (inv.json)
      std::cout << r.json.dump(2) << "\n";
    else
      std::cout << tdk::report::cite_papers(r.text) << (r.text.empty() || r.text.back() == '\n' ? "" : "\n");
    if (!inv.json && !r.files.empty() && inv.verbosity >= 0)
      std::fprintf(stderr, "tdk: %zu files in %s\n", r.files.size(), inv.out_dir.string().c_str());
    return r.exit_code;
  } catch (const tdk::InputError& e) {
    close_bar();
    std::fprintf(stderr, "tdk: input error:\n");
    for (const auto& p : e.problems()) std::fprintf(stderr, "  %s\n", p.str().c_str());
    return 2;
  } catch (const tdk::Cancelled&) {
    close_bar();
    std::fprintf(stderr, "tdk: interrupted\n");
    return 130;
  } catch (const std::exception& e) {
    close_bar();
    std::fprintf(stderr, "tdk: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  if (const auto rc = print_docs(argc, argv)) return *rc;
  // Unknown nouns, verbs and flags: a did-you-mean and the list, before CLI11's own messages.
  if (const auto problem = tdk::app::check_command_line(std::vector<std::string>(argv + 1, argv + argc))) {
    std::fprintf(stderr, "tdk: %s\n", problem->c_str());
    return 2;
  }

  CLI::App app{
      fmt::format("tdk {} — Transplanter Design Kit: design, simulate and test seedling transplanting "
                  "machines.\nUsage: tdk <noun> <verb> [STUDY.toml] [flags]",
                  tdk::kVersion)};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(tdk::kVersion) + " (" + tdk::kGitRevision + ")");
  app.footer(root_footer());
  Globals g;
  Chosen chosen;
  add_verbs(app, g, chosen);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  return run(chosen, g);
}
