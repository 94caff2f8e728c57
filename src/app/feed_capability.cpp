// `tdk feed`: the two-way progressive feeding device of seed 003. Verbs: limits (alias check),
// audit, timing, simulate, sweep (feed_sweep.cpp).
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "feed_common.hpp"
#include "tdk/core/units.hpp"
#include "tdk/feeding/limits.hpp"
#include "tdk/feeding/push.hpp"
#include "tdk/feeding/study.hpp"
#include "tdk/io/output.hpp"
#include "tdk/plot/figure.hpp"

namespace tdk::app {
namespace feed {

using namespace tdk::feeding;
namespace u = tdk::units;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

FeedSpec parse(io::Section root, bool for_simulation) {
  FeedSpec s = parse_feed_spec(root);
  if (!for_simulation) return s;
  // What makes a simulation impossible is an input error here (the limits verb reports the
  // same conditions as failed limits instead).
  io::Section dev = root.section("device");
  const double a1 = belt_acceleration(s.block.mu_belt, s.device.tilt, s.device.gravity);
  if (a1 <= 0.0)
    dev.problem("tilt_deg",
                fmt::format("the belt cannot carry a block at {:.4g}°: a1 = g(μ2 cos α − sin α) = {:.4g} m/s² (eq. 8)",
                            u::to_deg(s.device.tilt), a1),
                fmt::format("keep the tilt below arctan μ2 = {:.4g}° or raise block.friction_belt",
                            u::to_deg(tilt_max(s.block.mu_belt))));
  const double row = s.device.blocks_per_row * s.block.edge_max;
  if (row > s.device.tray_length * (1.0 + 1e-12))
    dev.problem("blocks_per_row",
                fmt::format("{} blocks of up to {:.4g} mm need {:.4g} mm; the tray is {:.4g} mm long (eq. 3)",
                            s.device.blocks_per_row, u::to_mm(s.block.edge_max), u::to_mm(row),
                            u::to_mm(s.device.tray_length)),
                fmt::format("at most {} blocks per row", static_cast<int>(s.device.tray_length / s.block.edge_max)));
  if (s.block.edge_max > s.device.partition_spacing)
    dev.problem("partition_spacing_mm",
                fmt::format("blocks up to {:.4g} mm do not fit between partitions {:.4g} mm apart",
                            u::to_mm(s.block.edge_max), u::to_mm(s.device.partition_spacing)),
                "eq. (1): L ≤ L_G ≤ √2·L");
  const auto laws = push_law_names();
  if (std::find(laws.begin(), laws.end(), s.device.push_law) == laws.end()) {
    std::string all;
    for (const auto& l : laws) all += (all.empty() ? "" : ", ") + l;
    dev.problem("push_law", fmt::format("'{}' is not a push law", s.device.push_law), "one of: " + all);
  }
  return s;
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

nlohmann::json sim_json(const SimResult& r) {
  auto sp = [](const Spread& s) {
    return nlohmann::json{{"mean", 100 * s.mean}, {"sd", 100 * s.sd}, {"min", 100 * s.min}, {"max", 100 * s.max}};
  };
  nlohmann::json fails = nlohmann::json::object();
  for (int f = 0; f < kFateCount; ++f)
    fails[to_string(static_cast<Fate>(f))] = {{"blocks", r.total.fate[f]},
                                              {"percent", sp(r.fate_rate[static_cast<std::size_t>(f)])}};
  return {{"simulated", true},
          {"replicates", r.replicates.size()},
          {"blocks", r.total.blocks},
          {"sync_rate_percent", sp(r.sync_rate)},
          {"success_rate_percent", sp(r.success_rate)},
          {"empty_pick_percent_of_cycles", sp(r.empty_pick_rate)},
          {"empty_picks", r.total.empty_picks},
          {"pick_cycles", r.total.pick_cycles},
          {"fates", fails}};
}

Table failure_table(const SimResult& r) {
  Table t({"mode", "blocks", "percent_mean", "percent_sd"});
  for (int f = 0; f < kFateCount; ++f)
    t.add_row({std::string(to_string(static_cast<Fate>(f))), static_cast<long long>(r.total.fate[f]),
               100 * r.fate_rate[static_cast<std::size_t>(f)].mean, 100 * r.fate_rate[static_cast<std::size_t>(f)].sd});
  t.add_row({std::string("empty_pick (per cycle)"), static_cast<long long>(r.total.empty_picks),
             100 * r.empty_pick_rate.mean, 100 * r.empty_pick_rate.sd});
  return t;
}

Table replicate_table(const SimResult& r) {
  std::vector<std::string> cols = {"replicate", "sync_rate_percent", "success_rate_percent", "first_finish_s",
                                   "last_finish_s"};
  for (int f = 0; f < kFateCount; ++f) cols.push_back(std::string(to_string(static_cast<Fate>(f))) + "_blocks");
  cols.push_back("empty_picks");
  Table t(cols);
  for (std::size_t i = 0; i < r.replicates.size(); ++i) {
    const LoadOutcome& o = r.replicates[i];
    std::vector<Cell> row = {static_cast<long long>(i), 100 * o.sync_rate, 100 * o.success_rate, o.first_finish,
                             o.last_finish};
    for (int f = 0; f < kFateCount; ++f) row.emplace_back(static_cast<long long>(o.total.fate[f]));
    row.emplace_back(static_cast<long long>(o.total.empty_picks));
    t.add_row(std::move(row));
  }
  return t;
}

Table line_table(const SimResult& r) {
  std::vector<std::string> cols = {"line", "sync_rate_percent", "success_rate_percent"};
  for (int f = 1; f < kFateCount; ++f) cols.push_back(std::string(to_string(static_cast<Fate>(f))) + "_blocks");
  cols.emplace_back("empty_picks");
  Table t(cols);
  const std::size_t lines = r.replicates.empty() ? 0 : r.replicates.front().lines.size();
  for (std::size_t l = 0; l < lines; ++l) {
    double sync = 0.0;
    Counts c;
    for (const auto& o : r.replicates) {
      sync += o.line_sync[l];
      c += o.lines[l];
    }
    std::vector<Cell> row = {static_cast<long long>(l + 1), 100 * sync / static_cast<double>(r.replicates.size()),
                             100 * static_cast<double>(c.fate[0]) / static_cast<double>(std::max(1L, c.blocks))};
    for (int f = 1; f < kFateCount; ++f) row.emplace_back(static_cast<long long>(c.fate[f]));
    row.emplace_back(static_cast<long long>(c.empty_picks));
    t.add_row(std::move(row));
  }
  return t;
}

std::string sim_brief(const SimResult& r) {
  return fmt::format("simulated: Y1 (synchronisation) = {:.2f} ± {:.2f} %, Y2 (feeding and picking success) = {:.2f} "
                     "± {:.2f} % over {} loads",
                     100 * r.sync_rate.mean, 100 * r.sync_rate.sd, 100 * r.success_rate.mean, 100 * r.success_rate.sd,
                     r.replicates.size());
}

namespace {

// ---- limits / audit ------------------------------------------------------------------------------

VerbResult run_limits(const Invocation& inv, bool audit_only) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  const FeedSpec spec = parse(st.root(), false);
  st.root().accept("sweep");
  st.finish();
  const LimitsResult lr = evaluate_limits(spec);

  VerbResult r;
  r.json = {{"checks", lr.checks.to_json()}, {"audit", lr.audit.to_json()}, {"derived", lr.derived.to_json()},
            {"all_pass", lr.checks.all_pass()}};
  if (audit_only) {
    r.json = {{"audit", lr.audit.to_json()}};
    r.text = lr.audit.to_text();
    r.text += fmt::format("{} figures: {} agree, {} differ, {} derived\n", lr.audit.rows.size(),
                          lr.audit.count(Verdict::kAgrees), lr.audit.count(Verdict::kDiffers),
                          lr.audit.count(Verdict::kDerived));
  } else {
    r.text = lr.checks.to_text();
    r.text += fmt::format("{} of {} limits pass at the design point\n", lr.checks.checks.size() - lr.checks.failures(),
                          lr.checks.checks.size());
  }
  r.section.heading(audit_only ? "Seed 003: the paper's figures against its equations"
                               : "Seed 003: limits of eq. (1)–(8) at the design point");
  if (!audit_only) {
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

// Each block's distance to the pick point against time, replayed from its events: free run from
// release, held behind the block ahead while it waits, restarting from rest when it leaves.
std::vector<std::pair<std::vector<double>, std::vector<double>>> block_paths(const FeedSpec& spec,
                                                                             const std::vector<BlockEvent>& ev, int line,
                                                                             double period, double dt) {
  const double v2 = spec.device.conveyor_speed;
  std::vector<const BlockEvent*> blocks;
  for (const auto& e : ev)
    if (e.line == line) blocks.push_back(&e);
  std::vector<std::pair<std::vector<double>, std::vector<double>>> paths(blocks.size());
  const double t_end = blocks.empty() ? 0.0 : std::max_element(blocks.begin(), blocks.end(), [](auto* a, auto* b) {
                                                 return a->leave < b->leave;
                                               })[0]->leave;
  const auto steps = static_cast<std::size_t>(std::ceil(t_end / dt)) + 1;
  std::vector<double> y_prev(steps, 0.0), y_cur(steps, 0.0);
  const BlockEvent* prev = nullptr;  // the last block ahead that was on the belt
  const double a1 = belt_acceleration(spec.block.mu_belt, spec.device.tilt, spec.device.gravity);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const BlockEvent& e = *blocks[b];
    if (std::isnan(e.ready)) continue;  // never on the belt
    const double from = e.row * period;  // its row's push cycle begins
    double held = NAN, last = e.y0;
    for (std::size_t k = static_cast<std::size_t>(std::ceil(from / dt)); k < steps; ++k) {
      const double t = static_cast<double>(k) * dt;
      if (t > e.leave + 1e-12) break;
      double y = e.y0;
      if (t > e.start) {
        y = e.y0 - feed_distance(t - e.start, a1, v2);
        if (prev && t < prev->leave) {
          y = std::max(y, y_prev[k] + prev->edge);  // held behind the block ahead
        } else if (prev && prev->leave > e.start) {
          if (std::isnan(held)) held = last;  // restarts from rest when the block ahead leaves
          y = std::min(y, held - feed_distance(t - prev->leave, a1, v2));
        }
      }
      y = std::max(y, 0.0);
      y_cur[k] = last = y;
      paths[b].first.push_back(t);
      paths[b].second.push_back(u::to_mm(y));
    }
    std::swap(y_prev, y_cur);
    prev = &e;
  }
  return paths;
}

VerbResult run_timing(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  FeedSpec spec = parse(st.root(), true);
  st.root().accept("sweep");
  st.finish();
  const CycleTiming ct = cycle_timing(spec);
  std::vector<BlockEvent> ev;
  const LoadOutcome o = simulate_load(spec, ct, inv.run.seed, 0, true, &ev);

  // Events of every block of line 0 (all lines are identical with nominal blocks).
  Table events({"line", "row", "block", "fate", "start_s", "start_distance_mm", "ready_s", "leave_s", "queued"});
  for (const auto& e : ev)
    events.add_row({static_cast<long long>(e.line), static_cast<long long>(e.row), static_cast<long long>(e.index),
                    std::string(to_string(e.fate)), e.start, u::to_mm(e.y0), e.ready, e.leave,
                    std::string(e.queued ? "yes" : "no")});
  const double T = spec.pick_period();
  const double a1 = belt_acceleration(spec.block.mu_belt, spec.device.tilt, spec.device.gravity);
  Table cycle({"quantity", "unit", "value"});
  cycle.add_row({std::string("lateral push time"), std::string("s"), ct.push_time});
  cycle.add_row({std::string("peak lateral acceleration"), std::string("m/s²"), ct.peak_accel});
  cycle.add_row({std::string("push cycle P"), std::string("s"), ct.period});
  cycle.add_row({std::string("pick-up cycle T"), std::string("s"), T});
  cycle.add_row({std::string("blocks delivered per pick-up cycle n·T/P"), std::string(""),
                 spec.device.blocks_per_row * T / ct.period});
  cycle.add_row({std::string("travel stop bar to pick point t2"), std::string("s"),
                 feed_time(spec.device.conveyor_length, a1, spec.device.conveyor_speed)});
  cycle.add_row({std::string("queued block closes the gap L in"), std::string("s"),
                 feed_time(spec.block.edge, a1, spec.device.conveyor_speed)});
  cycle.add_row({std::string("empty pick-up cycles in the load"), std::string(""),
                 static_cast<long long>(o.total.empty_picks)});
  cycle.add_row({std::string("last block picked"), std::string("s"), o.last_finish});

  // The timing diagram: each block's distance to the pick point, one colour per row.
  plot::Figure fig;
  fig.title = fmt::format("One line, one frame ({} rows × {} blocks), nominal blocks", spec.device.frame_rows,
                          spec.device.blocks_per_row);
  fig.xlabel = "time (s)";
  fig.ylabel = "distance to the pick-up point (mm)";
  fig.width = 820;
  fig.height = 480;
  fig.legend = plot::LegendPos::kOutsideRight;
  const auto paths = block_paths(spec, ev, 0, ct.period, 0.04);
  std::vector<double> px, py;
  int b = 0;
  for (const auto& e : ev) {
    if (e.line != 0) continue;
    const auto& p = paths[static_cast<std::size_t>(b++)];
    plot::Style s;
    s.color = plot::palette()[static_cast<std::size_t>(e.row) % plot::palette().size()];
    s.width = 1.2;
    if (!p.first.empty()) fig.line(p.first, p.second, e.index == 0 ? fmt::format("row {}", e.row + 1) : "", s);
    if (e.fate != Fate::kDoubleFeed && !std::isnan(e.ready)) px.push_back(e.leave), py.push_back(0.0);
  }
  plot::Style ms;
  ms.color = "#000000";
  ms.marker = "x";
  fig.scatter(px, py, "pick", ms);
  plot::Style bar;
  bar.color = "#555555";
  bar.width = 1.0;
  bar.dash = "5 3";
  fig.hline(u::to_mm(spec.device.conveyor_length), "stop bar", bar);

  const PushTrace pt = push_trace(spec, ct, spec.device.frame_rows, 0.01);
  plot::Figure lat;
  lat.title = fmt::format("Lateral push of the frame ({} law)", spec.device.push_law);
  lat.xlabel = "time (s)";
  lat.ylabel = "frame displacement (mm)";
  std::vector<double> xmm(pt.x.size());
  std::transform(pt.x.begin(), pt.x.end(), xmm.begin(), [](double x) { return u::to_mm(x); });
  lat.line(pt.t, xmm, "displacement");
  lat.legend = plot::LegendPos::kNone;

  VerbResult r;
  r.json = {{"cycle", cycle.to_json()}, {"events", events.to_json()}, {"empty_picks", o.total.empty_picks},
            {"success_rate_percent", 100 * o.success_rate}, {"sync_rate_percent", 100 * o.sync_rate}};
  r.text = fmt::format("push {:.3f} s, cycle P = {:.3f} s against {} picks × T = {:.3f} s; last block picked at "
                       "{:.2f} s; {} of {} nominal blocks picked, {} empty pick-up cycles\n",
                       ct.push_time, ct.period, spec.device.blocks_per_row, spec.device.blocks_per_row * T,
                       o.last_finish, o.total.fate[0], o.total.blocks, o.total.empty_picks);
  r.section.heading("Seed 003: timing of one line");
  r.section.table(cycle, "the push cycle against the pick-up cycle (nominal blocks)");
  r.section.figure(fig.svg(), "each block's distance to the pick-up point against time; crosses: picks");
  r.section.figure(lat.svg(), "lateral displacement of the frame, one partition spacing per push");
  if (inv.write_files) {
    io::OutputDir out(inv.out_dir, {.bom = inv.bom});
    out.write_csv("timing_events.csv", events);
    out.write_csv("timing_cycle.csv", cycle);
    out.write_csv("lateral_push.csv", Table::from_columns({"time_s", "displacement_mm", "speed_mm_per_s",
                                                           "acceleration_m_per_s2"},
                                                          {pt.t, xmm, [&] {
                                                             std::vector<double> v(pt.v);
                                                             for (auto& x : v) x = u::to_mm(x);
                                                             return v;
                                                           }(),
                                                           pt.a}));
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
  io::Study st = load_study(inv);
  const FeedSpec spec = parse(st.root(), true);
  st.root().accept("sweep");
  st.finish();
  const CycleTiming ct = cycle_timing(spec);
  const SimResult sr = simulate(spec, ct, inv.run);

  VerbResult r;
  r.json = sim_json(sr);
  r.json["cycle_s"] = ct.period;
  r.text = sim_brief(sr) + "\n";
  for (int f = 1; f < kFateCount; ++f)
    if (sr.total.fate[f])
      r.text += fmt::format("  {}: {} blocks ({:.2f} %)\n", to_string(static_cast<Fate>(f)), sr.total.fate[f],
                            100 * sr.fate_rate[static_cast<std::size_t>(f)].mean);
  r.text += fmt::format("  empty pick-up cycles: {:.2f} %\n", 100 * sr.empty_pick_rate.mean);

  const Table fails = failure_table(sr);
  const Table per_line = line_table(sr);
  r.json["lines"] = per_line.to_json();
  plot::Figure hist;
  hist.title = "Simulated success rate over replicate loads";
  hist.xlabel = "replicate";
  hist.ylabel = "rate (%)";
  std::vector<double> i, y1, y2;
  for (std::size_t k = 0; k < sr.replicates.size(); ++k) {
    i.push_back(static_cast<double>(k + 1));
    y1.push_back(100 * sr.replicates[k].sync_rate);
    y2.push_back(100 * sr.replicates[k].success_rate);
  }
  plot::Style m1, m2;
  m1.marker = "o";
  m2.marker = "s";
  m1.marker_size = m2.marker_size = 2.5;
  hist.scatter(i, y1, "Y1 synchronisation", m1);
  hist.scatter(i, y2, "Y2 feeding and picking success", m2);
  r.section.heading("Seed 003: the feeding line, simulated");
  r.section.note("Simulated responses: a discrete-event model with blocks drawn from the study's distributions, "
                 "not the paper's bench measurements.");
  r.section.headline({{"Y1 synchronisation", fmt::format("{:.2f} ± {:.2f} %", 100 * sr.sync_rate.mean, 100 * sr.sync_rate.sd)},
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
  c.help = "Seed 003: the two-way progressive feeding device (limits, audit, timing, simulation, sweeps)";
  c.report_title = "Seed 003: the two-way progressive feeding device";
  const auto flags = common_flags();
  c.verbs.push_back({"limits", "Limits of eq. (1)-(8) at the design point: value, window, pass/fail, margin (exit 3 if one fails)",
                     flags, [](const Invocation& i) { return run_limits(i, false); }});
  c.verbs.push_back({"check", "Same as limits", flags, [](const Invocation& i) { return run_limits(i, false); }});
  c.verbs.push_back({"audit", "The paper's printed figures against its equations", flags,
                     [](const Invocation& i) { return run_limits(i, true); }});
  c.verbs.push_back({"timing", "Timing of one line with nominal blocks, and the timing diagram of one frame", flags,
                     run_timing});
  c.verbs.push_back({"simulate", "Stochastic simulation of the whole device over replicate loads", flags, run_simulate});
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
