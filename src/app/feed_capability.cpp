// `tdk feed`: the two-way progressive feeding device of the feeding-device paper (Hu et al. 2022).
// Verbs: limits (alias check), audit, timing, simulate, sweep (feed_sweep.cpp). The library does
// the work (tdk/feeding); this file parses flags, calls it and writes what it returns.
#include <chrono>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "feed_common.hpp"
#include "tdk/feeding/figures.hpp"
#include "tdk/feeding/limits.hpp"
#include "tdk/feeding/push.hpp"
#include "tdk/feeding/study.hpp"
#include "tdk/feeding/tables.hpp"
#include "tdk/io/output.hpp"

namespace tdk::app {
namespace feed {

using namespace tdk::feeding;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

FeedSpec parse(const Invocation& inv, io::Section root, bool for_simulation) {
  FeedParseOptions opt;
  opt.for_simulation = for_simulation;
  for (const auto& [key, value] : inv.overrides) opt.overridden.push_back(key);
  return parse_feed_spec(root, opt);
}

Loaded load(const Invocation& inv, bool for_simulation) {
  io::Study st = load_study(inv);
  FeedSpec spec = parse(inv, st.root(), for_simulation);
  st.root().accept("sweep");
  st.finish();
  return {std::move(st), spec};
}

std::vector<Flag> common_flags() {
  auto f = [](const char* name, const char* section, const char* help) {
    return key_flag(std::string(section) + "." + name, help);
  };
  return {f("frame_bottom_height_mm", "device", "frame bottom height d, mm"),
          f("rod_height_mm", "device", "upper guide-rod height L_s, mm"),
          f("conveyor_speed_mm_per_s", "device", "conveyor speed v2, mm/s"),
          f("interval_s", "device", "lateral push interval t, s"),
          f("tilt_deg", "device", "device tilt α, deg"),
          f("blocks_per_row", "device", "blocks per row n"),
          f("lateral_acceleration_mm_per_s2", "device", "peak lateral push acceleration, mm/s²"),
          f("lateral_acceleration_m_per_s2", "device", "peak lateral push acceleration, m/s²"),
          f("push_law", "device", "motion law of the lateral push"),
          f("friction_belt", "block", "block–belt friction μ2"),
          f("replicates", "simulate", "replicate loads")};
}

namespace {

// ---- limits / audit ------------------------------------------------------------------------------

// "24 figures: 10 agree, 12 differ, 2 derived", then the ids of those that differ.
std::string audit_counts(const Audit& a) {
  std::string s = fmt::format("{} figures: {} agree, {} differ, {} derived\n", a.rows.size(), a.count(Verdict::kAgrees),
                              a.count(Verdict::kDiffers), a.count(Verdict::kDerived));
  for (const AuditRow& row : a.rows)
    if (row.verdict == Verdict::kDiffers) s += "  differs: " + row.id + "\n";
  return s;
}

VerbResult run_limits(const Invocation& inv, bool audit_only) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto [st, spec] = load(inv, false);
  const LimitsResult lr = evaluate_limits(spec);

  VerbResult r;
  if (audit_only) {
    r.json = {{"audit", lr.audit.to_json()}};
    r.text = lr.audit.to_text() + audit_counts(lr.audit);
    r.section.heading("The paper's figures against its equations");
  } else {
    r.json = {{"checks", lr.checks.to_json()},
              {"audit", lr.audit.to_json()},
              {"derived", lr.derived.to_json()},
              {"all_pass", lr.checks.all_pass()}};
    r.text = lr.checks.to_text() + fmt::format("{} of {} limits pass at the design point\n",
                                               lr.checks.checks.size() - lr.checks.failures(), lr.checks.checks.size());
    r.section.heading("Limits of eq. (1)–(8) at the design point");
    r.section.checks(lr.checks, "each limit: the design's value, the window, pass or fail, the margin");
    r.section.table(lr.derived, "intermediate values");
  }
  r.section.audit(lr.audit);
  if (inv.write_files) {
    io::OutputDir out(inv.out_dir, {.bom = inv.bom});
    if (!audit_only) {
      out.write_csv("limits.csv", lr.checks.to_table());
      out.write_csv("derived.csv", lr.derived);
    }
    out.write_csv("audit.csv", lr.audit.to_table());
    r.files = out.files();
  }
  r.exit_code = audit_only || lr.checks.all_pass() ? 0 : 3;
  write_standard_files(inv, audit_only ? "feed audit" : "feed limits", st, r, seconds_since(t0));
  return r;
}

// ---- timing --------------------------------------------------------------------------------------

VerbResult run_timing(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto [st, spec] = load(inv, true);
  const CycleTiming ct = cycle_timing(spec);
  std::vector<BlockEvent> ev;
  const LoadOutcome o = simulate_load(spec, ct, inv.run.seed, 0, true, &ev);
  const Table events = events_table(ev), cycle = cycle_table(spec, ct, o);
  const plot::Figure fig = timing_figure(spec, ev, ct);
  const PushTrace pt = push_trace(spec, ct, spec.device.frame_rows, 0.01);
  const plot::Figure lat = lateral_push_figure(spec, pt);

  VerbResult r;
  r.json = {{"cycle", cycle.to_json()},
            {"events", events.to_json()},
            {"empty_picks", o.total.empty_picks},
            {"success_rate_percent", 100 * o.success_rate},
            {"sync_rate_percent", 100 * o.sync_rate}};
  const double T = spec.pick_period();
  r.text = fmt::format(
      "push {:.3f} s, cycle P = {:.3f} s against {} picks × T = {:.3f} s; last block picked at "
      "{:.2f} s; {} of {} nominal blocks picked, {} empty pick-up cycles\n",
      ct.push_time, ct.period, spec.device.blocks_per_row, spec.device.blocks_per_row * T, o.last_finish,
      o.total.fate[0], o.total.blocks, o.total.empty_picks);
  r.section.heading("Timing of one line");
  r.section.table(cycle, "the push cycle against the pick-up cycle (nominal blocks)");
  r.section.figure(fig.svg(), "each block's distance to the pick-up point against time; crosses: picks");
  r.section.figure(lat.svg(), "lateral displacement of the frame, one partition spacing per push");
  if (inv.write_files) {
    io::OutputDir out(inv.out_dir, {.bom = inv.bom});
    out.write_csv("timing_events.csv", events);
    out.write_csv("timing_cycle.csv", cycle);
    out.write_csv("lateral_push.csv", lateral_push_table(pt));
    out.write_svg("timing_diagram.svg", fig.svg(), inv.png);
    out.write_svg("lateral_push.svg", lat.svg(), inv.png);
    r.files = out.files();
  }
  r.exit_code = o.total.fate[0] == o.total.blocks ? 0 : 3;
  write_standard_files(inv, "feed timing", st, r, seconds_since(t0));
  return r;
}

// ---- simulate ------------------------------------------------------------------------------------

VerbResult run_simulate(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto [st, spec] = load(inv, true);
  const CycleTiming ct = cycle_timing(spec);
  const SimResult sr = simulate(spec, ct, inv.run);
  if (sr.summary.status == Status::kCancelled) throw Cancelled();

  VerbResult r;
  const Table fails = failure_table(sr), per_line = line_table(sr);
  r.json = sim_json(sr);
  r.json["cycle_s"] = ct.period;
  r.json["lines"] = per_line.to_json();
  r.text = sim_text(sr);
  const plot::Figure hist = replicate_figure(sr);
  r.section.heading("The feeding line, simulated");
  r.section.note(
      "Simulated responses: a discrete-event model with blocks drawn from the study's distributions, "
      "not the paper's bench measurements.");
  r.section.headline(
      {{"Y1 synchronisation", fmt::format("{:.2f} ± {:.2f} %", 100 * sr.sync_rate.mean, 100 * sr.sync_rate.sd)},
       {"Y2 feeding and picking success",
        fmt::format("{:.2f} ± {:.2f} %", 100 * sr.success_rate.mean, 100 * sr.success_rate.sd)},
       {"replicate loads", std::to_string(sr.replicates.size())}});
  r.section.table(fails, "failures by mode (blocks; percent of blocks, mean and sd over loads)");
  r.section.table(per_line, "per line: its own synchronisation (blocks fed when the first line finished) and success");
  r.section.figure(hist.svg(), "Y1 and Y2 of each simulated load");
  if (inv.write_files) {
    io::OutputDir out(inv.out_dir, {.bom = inv.bom});
    out.write_csv("failures.csv", fails);
    out.write_csv("replicates.csv", replicate_table(sr));
    out.write_csv("lines.csv", per_line);
    out.write_svg("replicates.svg", hist.svg(), inv.png);
    r.files = out.files();
  }
  write_standard_files(inv, "feed simulate", st, r, seconds_since(t0));
  return r;
}

}  // namespace
}  // namespace feed

Capability make_feed_capability() {
  using namespace feed;
  Capability c;
  c.name = "feed";
  c.help =
      "The feeding-device paper (Hu et al. 2022): the two-way progressive feeding device (limits, audit, timing, "
      "simulation, sweeps)";
  c.report_title = "The two-way progressive feeding device (Hu et al. 2022)";
  const auto flags = common_flags();
  c.verbs.push_back(
      {"limits", "Limits of eq. (1)-(8) at the design point: value, window, pass/fail, margin (exit 3 if one fails)",
       flags, [](const Invocation& i) { return run_limits(i, false); }});
  c.verbs.push_back({"check", "Same as limits", flags, [](const Invocation& i) { return run_limits(i, false); }});
  c.verbs.push_back({"audit", "The paper's printed figures against its equations", flags,
                     [](const Invocation& i) { return run_limits(i, true); }});
  c.verbs.push_back(
      {"timing", "Timing of one line with nominal blocks, and the timing diagram of one frame", flags, run_timing});
  c.verbs.push_back(
      {"simulate", "Stochastic simulation of the whole device over replicate loads", flags, run_simulate});
  c.verbs.push_back(sweep_verb());
  c.demo = {{"limits", "seed003_feed.toml", "seed003_feed_limits"},
            {"audit", "seed003_feed.toml", "seed003_feed_audit"},
            {"timing", "seed003_feed.toml", "seed003_feed_timing"},
            {"simulate", "seed003_feed.toml", "seed003_feed_simulate"},
            {"sweep", "seed003_feed_bbd.toml", "seed003_feed_bbd"},
            {"sweep", "seed003_feed_fig10.toml", "seed003_feed_fig10"},
            {"sweep", "seed003_feed_fig11.toml", "seed003_feed_fig11"},
            {"sweep", "seed003_feed_fig12.toml", "seed003_feed_fig12"}};
  return c;
}

}  // namespace tdk::app
