// The `sweep` capability: any study as a sweep over a design of experiments, run in worker
// processes (`-j N`) or across MPI ranks (`--mpi`), then collected into one table and analysed.
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "tdk/doe/regression.hpp"
#include "tdk/doe/screening.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/io/csv.hpp"
#include "tdk/io/output.hpp"
#include "tdk/plot/figure.hpp"
#include "tdk/sweep/calibrate.hpp"
#include "tdk/sweep/present.hpp"
#include "tdk/sweep/runner.hpp"

namespace tdk::app {

namespace {

using nlohmann::json;

// A switch option: `--mpi` alone gives "true".
bool is_on(const Invocation& inv, const std::string& name) { return inv.option(name).value_or("false") == "true"; }

struct Loaded {
  sweep::Plan plan;
  std::vector<sweep::RunSpec> runs;
  std::filesystem::path out;
};

// The plan key a problem of a run's study comes from: the factor that sets the key, at the level
// the run gave it ("factor[2].high"), or the plan's [set] when no factor sets it.
std::string plan_key_of(const sweep::Plan& plan, const sweep::RunSpec& run, const std::string& study_key) {
  for (std::size_t i = 0; i < plan.factors.size(); ++i) {
    const auto& f = plan.factors[i];
    if (f.key != study_key) continue;
    const double v = i < run.actual.size() ? run.actual[i] : std::nan("");
    const double tol = 1e-9 * std::max({1.0, std::abs(f.low), std::abs(f.high)});  // centre ± half: rounding
    const char* at = std::abs(v - f.low) <= tol    ? "low"
                     : std::abs(v - f.high) <= tol ? "high"
                     : f.levels.empty()            ? "base"
                                                   : "levels";
    return fmt::format("factor[{}].{}", i, at);
  }
  return "set." + study_key;
}

// Every run's resolved study through the verb's own parser, in this process, before any run starts
// (the study stops right after its checks: io::StudyChecked): a level outside a key's valid range
// is found now, with the plan key that set it, not by the first run that uses it.
void check_runs(const Loaded& l) {
  const Verb* v = find_verb(*find_capability(l.plan.noun), l.plan.verb);
  if (v->shared_output) return;  // a verb over a folder of runs (calibrate) reads no single study
  for (const auto& run : l.runs) {
    Invocation c;
    c.study = l.plan.base_study;
    c.overrides = run.overrides;
    c.write_files = false;
    c.check_only = true;
    c.run.seed = run.seed;
    try {
      run_verb(l.plan.noun, l.plan.verb, c);
    } catch (const io::StudyChecked&) {
      continue;
    } catch (const InputError& e) {
      std::vector<Problem> ps;
      for (const auto& p : e.problems())
        ps.push_back(Problem{l.plan.file, 0, 0, plan_key_of(l.plan, run, p.key),
                             fmt::format("run {} (design row {}) gives the base study a value it refuses: {}: {}",
                                         run.index + 1, run.std_order, p.key, p.message),
                             p.hint});
      throw InputError(std::move(ps));
    }
  }
}

Loaded load(const Invocation& inv) {
  if (!inv.study) throw InputError(Problem{"", 0, 0, "", "a sweep needs its plan file", "tdk sweep run PLAN.toml"});
  Loaded l;
  l.plan = sweep::load_plan(*inv.study, inv.overrides);
  // The command must name a registered verb that reads a study; a sweep of sweeps is refused.
  const Capability* c = find_capability(l.plan.noun);
  const Verb* v = c ? find_verb(*c, l.plan.verb) : nullptr;
  if (!v || !v->takes_study || l.plan.noun == "sweep")
    throw InputError(Problem{l.plan.file, 0, 0, "sweep.command",
                             fmt::format("'{} {}' is not a verb that runs a study", l.plan.noun, l.plan.verb),
                             "e.g. \"feed simulate\", \"dem run\", \"cam run\""});
  l.runs = sweep::expand(l.plan);
  l.out = inv.out_dir;
  check_runs(l);
  return l;
}

sweep::LaunchOptions launch_options(const Invocation& inv, const sweep::Plan& plan) {
  sweep::LaunchOptions o;
  std::error_code ec;
  o.executable = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw RuntimeError(fmt::format("cannot find the tdk executable (/proc/self/exe): {}", ec.message()));
  o.workers = inv.run.threads;
  o.retry_failed = is_on(inv, "retry_failed");
  // A verb that continues from a checkpoint lets an interrupted run resume where it stopped.
  if (const Capability* c = find_capability(plan.noun))
    if (const Verb* v = find_verb(*c, plan.verb))
      for (const auto& f : v->flags)
        if (f.name == "restart") {
          o.resume_flag = "restart";
          o.resume_file = "checkpoint.bin";
        }
  return o;
}

VerbResult run_sweep(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  Loaded l = load(inv);
  const bool mpi = is_on(inv, "mpi");
  if (mpi && !sweep::mpi_available())
    throw InputError(Problem{l.plan.file, 0, 0, "--mpi", "this tdk was built without MPI",
                             "install OpenMPI (./dev deps) and rebuild, or run with -j N"});
  const auto launch = launch_options(inv, l.plan);
  if (sweep::mpi_rank() == 0) sweep::claim_output(l.out, l.plan, l.runs);
  sweep::SweepSummary s = mpi ? sweep::run_mpi(l.plan, l.runs, l.out, launch, inv.run)
                              : sweep::run_local(l.plan, l.runs, l.out, launch, inv.run);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  VerbResult r;
  if (mpi && sweep::mpi_rank() != 0) return r;  // a worker rank: rank 0 reports
  if (s.summary.status == Status::kCancelled) throw Cancelled();
  r.json = sweep::summary_json(s);
  r.json["wall_s"] = wall;
  r.json["overhead_fraction"] =
      s.runs_wall_s > 0 ? std::max(0.0, wall * launch.workers - s.runs_wall_s) / (wall * launch.workers) : 0.0;
  r.text = fmt::format("sweep {}: {} runs of `{} {}`: {} done, {} failed, {} pending ({} run now, {:.1f} s)\n{}",
                       l.plan.file, s.total, l.plan.noun, l.plan.verb, s.done, s.failed, s.pending, s.started, wall,
                       sweep::failures_text(s));
  r.exit_code = s.failed > 0 || s.pending > 0 ? 3 : 0;
  r.section = report::Section("sweep-run", "Sweep: " + l.plan.noun + " " + l.plan.verb);
  r.section.paragraph(r.text);
  io::OutputDir out(l.out, csv_options(inv));
  out.write_json("summary.json", r.json);
  r.files = out.files();
  return r;
}

VerbResult run_status(const Invocation& inv) {
  Loaded l = load(inv);
  const sweep::SweepSummary s = sweep::status(l.out, l.runs);
  const double mean = s.done > 0 ? s.runs_wall_s / s.done : 0.0;
  const double eta = mean * s.pending / std::max(1, inv.run.threads);
  VerbResult r;
  r.json = sweep::summary_json(s);
  r.json["eta_s"] = eta;
  r.text = fmt::format(
      "{}: {} runs: {} done, {} failed, {} pending{}\n{}", l.plan.file, s.total, s.done, s.failed, s.pending,
      s.done > 0 && s.pending > 0 ? fmt::format("; about {:.0f} s left at -j {}", eta, inv.run.threads) : "",
      sweep::failures_text(s));
  return r;
}

// The analysis a design calls for: screening effects for Plackett-Burman, `tdk doe analyze`
// (regression or range analysis) for the others, run in place on the sweep's analysis folder.
void analyse(const Invocation& inv, const Loaded& l, const sweep::Collected& c, VerbResult& r) {
  if (l.plan.design_kind == "csv" || c.done_rows.empty()) return;
  Invocation a = inv;
  a.out_dir = l.out / "analysis";
  if (l.plan.design_kind == "plackett_burman") {
    Output files(a);
    report::StudyResult sr{r.json, r.text, r.section};
    sweep::screening_analysis(l.plan, c, sr, files);
    r.json = std::move(sr.json);
    r.section = std::move(sr.section);
    for (const auto& f : files.files()) r.files.push_back("analysis/" + f);
    return;
  }
  a.study = sweep::write_analysis_study(l.plan, c, a.out_dir);
  a.overrides.clear();
  a.options.clear();
  VerbResult ar = run_verb("doe", "analyze", a);
  r.json["analysis"] = ar.json;
  r.text += ar.text;
  for (const auto& f : ar.files) r.files.push_back("analysis/" + f);
  r.section = std::move(ar.section);
}

VerbResult run_collect(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  Loaded l = load(inv);
  const sweep::Collected c = sweep::collect(l.plan, l.runs, l.out);
  VerbResult r;
  io::OutputDir out(l.out, csv_options(inv));
  out.write_csv("results.csv", c.table);
  r.json = {{"runs", c.table.size()},
            {"complete", c.done_rows.size()},
            {"missing_responses", c.missing},
            {"results", c.table.to_json()}};
  out.write_json("collect.json", r.json);
  r.text = fmt::format("{}: {} runs, {} complete{}; results.csv\n", l.plan.file, c.table.size(), c.done_rows.size(),
                       c.missing ? fmt::format(", {} missing a response", c.missing) : "");
  r.section = report::Section("sweep-collect", "Sweep results: " + l.plan.noun + " " + l.plan.verb);
  analyse(inv, l, c, r);
  r.section.table(c.table, "every run of the sweep (failed runs are listed and left out of the analysis)");
  for (const auto& f : out.files()) r.files.push_back(f);
  r.exit_code = static_cast<std::size_t>(c.done_rows.size()) == c.table.size() ? 0 : 3;
  (void)t0;
  return r;
}

// `calibrate`: the staged calibration, written the way a calibration paper lays it out: the
// screening effects (Pareto charts), the descent path, the response surfaces, the optimum and its
// verification against the targets.
VerbResult run_calibrate(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!inv.study)
    throw InputError(Problem{"", 0, 0, "", "a calibration needs its file", "tdk dem calibrate CALIBRATION.toml"});
  const sweep::CalibrationPlan plan = sweep::load_calibration(*inv.study, inv.overrides);
  const Capability* cap = find_capability(plan.noun);
  const Verb* v = cap ? find_verb(*cap, plan.verb) : nullptr;
  if (!v || !v->takes_study)
    throw InputError(Problem{plan.file, 0, 0, "calibrate.command",
                             fmt::format("'{} {}' is not a verb that runs a study", plan.noun, plan.verb),
                             "e.g. \"dem run\""});
  sweep::Plan probe;
  probe.noun = plan.noun;
  probe.verb = plan.verb;
  const auto launch = launch_options(inv, probe);
  const sweep::CalibrationResult res = sweep::calibrate(plan, inv.out_dir, launch, inv.run);
  VerbResult r;
  for (const auto& st : res.stages) {
    io::OutputDir sd(st.dir, csv_options(inv));
    sd.write_csv("results.csv", st.data.table);
    r.files.push_back(st.dir.filename().string() + "/results.csv");
  }
  Output out(inv);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  report::StudyResult pr = sweep::present_calibration(plan, res, wall, out);
  r.json = std::move(pr.json);
  r.text = std::move(pr.text);
  r.section = std::move(pr.section);
  for (const auto& f : out.files()) r.files.push_back(f);
  r.exit_code = pr.ok ? 0 : 3;
  return r;
}

// A yes/no option that is no study key: `--mpi` alone is true.
Flag option_switch(std::string name, std::string help) {
  Flag f = option_flag(std::move(name), std::move(help));
  f.kind = Flag::Kind::kSwitch;
  return f;
}

}  // namespace

Verb calibrate_verb() {
  return Verb{.name = "calibrate",
              .help =
                  "Calibrate a simulation's parameters to measured targets: Plackett-Burman screening, steepest "
                  "descent, response surface, desirability optimum, verification runs",
              .run = run_calibrate,
              .shared_output = true};
}

Capability make_sweep_capability() {
  Capability c;
  c.name = "sweep";
  c.help =
      "Run any study as a sweep over a design of experiments, on all cores (-j N) or across MPI ranks (--mpi); "
      "resumable; collected into one table and analysed";
  c.report_title = "Sweeps: the feeding-device paper's Box-Behnken experiment as 17 runs of the feeding line";
  c.demo = {DemoStudy{"run", "sweep_seed003_bbd.toml", "sweep_seed003_bbd"},
            DemoStudy{"collect", "sweep_seed003_bbd.toml", "sweep_seed003_bbd"}};
  c.verbs.push_back(Verb{.name = "run",
                         .help = "Run every pending run of a plan (-j N worker processes, or --mpi under mpirun)",
                         .flags = {option_switch("mpi", "Run across the ranks of mpirun (rank 0 hands out runs)"),
                                   option_switch("retry_failed", "Rerun runs that failed earlier")},
                         .run = run_sweep,
                         .shared_output = true});
  c.verbs.push_back(Verb{.name = "status",
                         .help = "Runs done, failed and pending, and the time left",
                         .run = run_status,
                         .shared_output = true});
  c.verbs.push_back(calibrate_verb());
  c.verbs.push_back(Verb{.name = "collect",
                         .help = "The results table (CSV with units) and its analysis (screening or tdk doe analyze)",
                         .run = run_collect,
                         .shared_output = true});
  return c;
}

}  // namespace tdk::app
