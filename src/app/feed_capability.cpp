// `tdk feed`: the two-way progressive feeding device of the feeding-device paper (Hu et al. 2022).
// Verbs: limits (alias check), audit, timing, simulate, sweep (feed_sweep.cpp). The library does
// the work (tdk/feeding); this file parses flags, calls it and writes what it returns.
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

FeedSpec parse(const Invocation& inv, io::Section root, bool for_simulation) {
  FeedParseOptions opt;
  opt.for_simulation = for_simulation;
  for (const auto& [key, value] : inv.overrides) opt.overridden.push_back(key);
  return parse_feed_spec(root, opt);
}

FeedSpec read(VerbContext& ctx, bool for_simulation) {
  FeedSpec spec = parse(ctx.inv, ctx.study.root(), for_simulation);
  ctx.study.root().accept("sweep");
  ctx.study.finish();
  return spec;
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

VerbResult limits(VerbContext& ctx) {
  const LimitsResult lr = evaluate_limits(read(ctx, false));
  VerbResult r;
  r.json = {{"checks", lr.checks.to_json()},
            {"audit", lr.audit.to_json()},
            {"derived", lr.derived.to_json()},
            {"all_pass", lr.checks.all_pass()}};
  r.text = lr.checks.to_text() + lr.checks.brief("limits at the design point") + "\n";
  r.section.heading("Limits of eq. (1)–(8) at the design point");
  r.section.checks(lr.checks, "each limit: the design's value, the window, pass or fail, the margin");
  r.section.table(lr.derived, "intermediate values");
  r.section.audit(lr.audit);
  ctx.out.csv("limits.csv", lr.checks.to_table());
  ctx.out.csv("derived.csv", lr.derived);
  ctx.out.csv("audit.csv", lr.audit.to_table());
  r.outcome = lr.checks.all_pass() ? Outcome::kOk : Outcome::kFailsRequirements;
  return r;
}

VerbResult audit(VerbContext& ctx) {
  const LimitsResult lr = evaluate_limits(read(ctx, false));
  return audit_result(ctx, "feed audit", "feed_audit", "The paper's figures against its equations", lr.audit);
}

// ---- timing --------------------------------------------------------------------------------------

VerbResult timing(VerbContext& ctx) {
  const FeedSpec spec = read(ctx, true);
  const CycleTiming ct = cycle_timing(spec);
  std::vector<BlockEvent> ev;
  const LoadOutcome o = simulate_load(spec, ct, ctx.run().seed, 0, true, &ev);
  const Table events = events_table(ev), cycle = cycle_table(spec, ct, o);
  const std::string fig = timing_figure(spec, ev, ct).svg();
  const PushTrace pt = push_trace(spec, ct, spec.device.frame_rows, 0.01);
  const std::string lat = lateral_push_figure(spec, pt).svg();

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
  r.section.figure(fig, "each block's distance to the pick-up point against time; crosses: picks");
  r.section.figure(lat, "lateral displacement of the frame, one partition spacing per push");
  ctx.out.csv("timing_events.csv", events);
  ctx.out.csv("timing_cycle.csv", cycle);
  ctx.out.csv("lateral_push.csv", lateral_push_table(pt));
  ctx.out.svg("timing_diagram.svg", fig);
  ctx.out.svg("lateral_push.svg", lat);
  r.outcome = o.total.fate[0] == o.total.blocks ? Outcome::kOk : Outcome::kFailsRequirements;
  return r;
}

// ---- simulate ------------------------------------------------------------------------------------

VerbResult simulate(VerbContext& ctx) {
  const FeedSpec spec = read(ctx, true);
  const CycleTiming ct = cycle_timing(spec);
  const SimResult sr = feeding::simulate(spec, ct, ctx.run());
  if (sr.summary.status == Status::kCancelled) throw Cancelled();

  VerbResult r;
  const Table fails = failure_table(sr), per_line = line_table(sr);
  r.json = sim_json(sr);
  r.json["cycle_s"] = ct.period;
  r.json["lines"] = per_line.to_json();
  r.text = sim_text(sr);
  const std::string hist = replicate_figure(sr).svg();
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
  r.section.figure(hist, "Y1 and Y2 of each simulated load");
  ctx.out.csv("failures.csv", fails);
  ctx.out.csv("replicates.csv", replicate_table(sr));
  ctx.out.csv("lines.csv", per_line);
  ctx.out.svg("replicates.svg", hist);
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
  c.verbs = {
      {.name = "limits",
       .help = "Limits of eq. (1)-(8) at the design point: value, window, pass/fail, margin (exit 3 if one fails)",
       .flags = flags,
       .body = limits},
      {.name = "check", .help = "Same as limits", .flags = flags, .body = limits},
      {.name = "audit", .help = "The paper's printed figures against its equations", .flags = flags, .body = audit},
      {.name = "timing",
       .help = "Timing of one line with nominal blocks, and the timing diagram of one frame",
       .flags = flags,
       .body = timing},
      {.name = "simulate",
       .help = "Stochastic simulation of the whole device over replicate loads",
       .flags = flags,
       .body = simulate},
  };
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
