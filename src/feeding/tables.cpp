#include "tdk/feeding/tables.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "tdk/core/units.hpp"
#include "tdk/feeding/limits.hpp"

namespace tdk::feeding {

namespace u = units;

namespace {
std::string fate_name(int f) { return to_string(static_cast<Fate>(f)); }
double percent(const Spread& s) { return 100 * s.mean; }
}  // namespace

nlohmann::json sim_json(const SimResult& r) {
  auto sp = [](const Spread& s) {
    return nlohmann::json{{"mean", 100 * s.mean}, {"sd", 100 * s.sd}, {"min", 100 * s.min}, {"max", 100 * s.max}};
  };
  nlohmann::json fails = nlohmann::json::object();
  for (int f = 0; f < kFateCount; ++f)
    fails[fate_name(f)] = {{"blocks", r.total.fate[f]}, {"percent", sp(r.fate_rate[static_cast<std::size_t>(f)])}};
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
    t.add_row({fate_name(f), static_cast<long long>(r.total.fate[f]),
               100 * r.fate_rate[static_cast<std::size_t>(f)].mean, 100 * r.fate_rate[static_cast<std::size_t>(f)].sd});
  t.add_row({std::string("empty_pick (per cycle)"), static_cast<long long>(r.total.empty_picks),
             100 * r.empty_pick_rate.mean, 100 * r.empty_pick_rate.sd});
  return t;
}

Table replicate_table(const SimResult& r) {
  std::vector<std::string> cols = {"replicate", "sync_rate_percent", "success_rate_percent", "first_finish_s",
                                   "last_finish_s"};
  for (int f = 0; f < kFateCount; ++f) cols.push_back(fate_name(f) + "_blocks");
  cols.emplace_back("empty_picks");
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
  for (int f = 1; f < kFateCount; ++f) cols.push_back(fate_name(f) + "_blocks");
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

std::string sim_text(const SimResult& r) {
  std::string s = fmt::format(
      "simulated: Y1 (synchronisation) = {:.2f} ± {:.2f} %, Y2 (feeding and picking success) = {:.2f} ± {:.2f} % "
      "over {} loads\n",
      100 * r.sync_rate.mean, 100 * r.sync_rate.sd, 100 * r.success_rate.mean, 100 * r.success_rate.sd,
      r.replicates.size());
  for (int f = 1; f < kFateCount; ++f)
    if (r.total.fate[f])
      s += fmt::format("  {}: {} blocks ({:.2f} %)\n", fate_name(f), r.total.fate[f],
                       percent(r.fate_rate[static_cast<std::size_t>(f)]));
  s += fmt::format("  empty pick-up cycles: {:.2f} %\n", percent(r.empty_pick_rate));
  return s;
}

Table cycle_table(const FeedSpec& spec, const CycleTiming& ct, const LoadOutcome& o) {
  const double T = spec.pick_period();
  const double a1 = belt_acceleration(spec.block.mu_belt, spec.device.tilt, spec.device.gravity);
  Table t({"quantity", "unit", "value"});
  auto add = [&t](const char* q, const char* unit, Cell v) { t.add_row({std::string(q), std::string(unit), v}); };
  add("lateral push time", "s", ct.push_time);
  add("peak lateral acceleration", "m/s²", ct.peak_accel);
  add("push cycle P", "s", ct.period);
  add("pick-up cycle T", "s", T);
  add("blocks delivered per pick-up cycle n·T/P", "", spec.device.blocks_per_row * T / ct.period);
  add("travel stop bar to pick point t2", "s", feed_time(spec.device.conveyor_length, a1, spec.device.conveyor_speed));
  add("queued block closes the gap L in", "s", feed_time(spec.block.edge, a1, spec.device.conveyor_speed));
  add("empty pick-up cycles in the load", "", static_cast<long long>(o.total.empty_picks));
  add("last block picked", "s", o.last_finish);
  return t;
}

Table events_table(const std::vector<BlockEvent>& ev) {
  Table t({"line", "row", "block", "fate", "start_s", "start_distance_mm", "ready_s", "leave_s", "queued"});
  for (const auto& e : ev)
    t.add_row({static_cast<long long>(e.line), static_cast<long long>(e.row), static_cast<long long>(e.index),
               std::string(to_string(e.fate)), e.start, u::to_mm(e.y0), e.ready, e.leave,
               std::string(e.queued ? "yes" : "no")});
  return t;
}

std::vector<Path> block_paths(const FeedSpec& spec, const std::vector<BlockEvent>& ev, int line, double period,
                              double dt) {
  const double v2 = spec.device.conveyor_speed;
  std::vector<const BlockEvent*> blocks;
  for (const auto& e : ev)
    if (e.line == line) blocks.push_back(&e);
  std::vector<Path> paths(blocks.size());
  double t_end = 0.0;
  for (const BlockEvent* e : blocks) t_end = std::max(t_end, e->leave);
  const auto steps = static_cast<std::size_t>(std::ceil(t_end / dt)) + 1;
  std::vector<double> y_prev(steps, 0.0), y_cur(steps, 0.0);
  const BlockEvent* prev = nullptr;  // the last block ahead that was on the belt
  const double a1 = belt_acceleration(spec.block.mu_belt, spec.device.tilt, spec.device.gravity);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const BlockEvent& e = *blocks[b];
    if (std::isnan(e.ready)) continue;  // never on the belt
    double held = NAN, last = e.y0;
    for (auto k = static_cast<std::size_t>(std::ceil(e.row * period / dt)); k < steps; ++k) {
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
      y_cur[k] = last = std::max(y, 0.0);
      paths[b].first.push_back(t);
      paths[b].second.push_back(u::to_mm(last));
    }
    std::swap(y_prev, y_cur);
    prev = &e;
  }
  return paths;
}

namespace {
std::string short_key(const std::string& key) { return key.substr(key.find('.') + 1); }
}  // namespace

Table sweep_runs_table(const SweepSpec& w, const SweepResult& res) {
  std::vector<std::string> cols = {"run"};
  for (std::size_t f = 0; f < w.keys.size(); ++f) cols.push_back(fmt::format("X{}_coded", f + 1));
  for (const auto& key : w.keys) cols.push_back(short_key(key));
  for (const char* c : {"sim_sync_rate_percent", "sim_sync_rate_sd_percent", "sim_success_rate_percent",
                        "sim_success_rate_sd_percent", "paper_sync_rate_percent", "paper_success_rate_percent"})
    cols.emplace_back(c);
  for (int f = 1; f < kFateCount; ++f) cols.push_back(fate_name(f) + "_percent");
  cols.emplace_back("empty_pick_percent_of_cycles");
  Table table(cols);
  for (std::size_t r = 0; r < res.runs.size(); ++r) {
    const SimResult& s = res.runs[r];
    std::vector<Cell> row = {static_cast<long long>(r + 1)};
    for (double x : w.coded[r]) row.emplace_back(x);
    for (std::size_t f = 0; f < w.keys.size(); ++f) row.emplace_back(w.actual(r, f));
    for (double v : {100 * s.sync_rate.mean, 100 * s.sync_rate.sd, 100 * s.success_rate.mean, 100 * s.success_rate.sd})
      row.emplace_back(v);
    row.emplace_back(r < w.paper_y1.size() ? w.paper_y1[r] : NAN);
    row.emplace_back(r < w.paper_y2.size() ? w.paper_y2[r] : NAN);
    for (int f = 1; f < kFateCount; ++f) row.emplace_back(percent(s.fate_rate[static_cast<std::size_t>(f)]));
    row.emplace_back(percent(s.empty_pick_rate));
    table.add_row(std::move(row));
  }
  return table;
}

std::string sweep_runs_text(const SweepSpec& w, const SweepResult& res) {
  std::string s = fmt::format("simulated {} runs × {} loads ({} design); responses are simulated, not measured\n",
                              res.runs.size(), res.runs.empty() ? 0 : res.runs.front().replicates.size(), w.design);
  for (std::size_t r = 0; r < res.runs.size(); ++r) {
    std::string f;
    for (std::size_t k = 0; k < w.keys.size(); ++k)
      f += fmt::format(" {}={:.4g}", short_key(w.keys[k]), w.actual(r, k));
    s += fmt::format("  run {:2d}:{}  Y1 {:6.2f} %  Y2 {:6.2f} %\n", r + 1, f, 100 * res.runs[r].sync_rate.mean,
                     100 * res.runs[r].success_rate.mean);
  }
  return s;
}

Table sweep_doe_table(const SweepSpec& w, const SweepResult& res) {
  std::vector<std::string> cols = {"run"};
  for (std::size_t f = 0; f < w.keys.size(); ++f) cols.push_back(fmt::format("X{}", f + 1));
  cols.emplace_back("Y1_percent");
  cols.emplace_back("Y2_percent");
  Table t(cols);
  for (std::size_t r = 0; r < res.runs.size(); ++r) {
    std::vector<Cell> row = {static_cast<long long>(r + 1)};
    for (double x : w.coded[r]) row.emplace_back(x);
    row.emplace_back(percent(res.runs[r].sync_rate));
    row.emplace_back(percent(res.runs[r].success_rate));
    t.add_row(std::move(row));
  }
  return t;
}

std::string sweep_doe_study(const SweepSpec& w, const std::string& data_file) {
  std::string names, lows, highs, units;
  for (std::size_t f = 0; f < w.keys.size(); ++f) {
    const std::string sep = f ? ", " : "";
    names += sep + fmt::format("\"X{}\"", f + 1);
    lows += sep + fmt::format("{:.17g}", w.low[f]);
    highs += sep + fmt::format("{:.17g}", w.high[f]);
    const std::string key = short_key(w.keys[f]);
    units += sep + "\"" + key.substr(key.rfind('_') + 1) + "\"";
  }
  return fmt::format(
      "# Written by tdk feed sweep: the SIMULATED responses, for `tdk doe analyze sweep_doe.toml`.\n"
      "title = \"Simulated feeding line ({} design)\"\nmethod = \"regression\"\n"
      "data = \"{}\"\nfactors = [{}]\nunits = [{}]\ncoded = true\n"
      "low = [{}]\nhigh = [{}]\nresponses = [\"Y1_percent\", \"Y2_percent\"]\n"
      "model = \"quadratic\"\nss = \"partial\"\n",
      w.design, data_file, names, units, lows, highs);
}

Table comparison_table(const ResponseModel& m) {
  Table t({"term", "simulated_estimate", "simulated_p", "simulated_significance", "paper_estimate", "paper_p",
           "paper_significance", "same_sign", "same_significance"});
  const bool paper = m.paper.has_value();
  for (const TermComparison& c : m.terms)
    t.add_row({c.term, c.sim_estimate, c.sim_p, std::string(significance(c.sim_p)), c.paper_estimate, c.paper_p,
               std::string(paper ? significance(c.paper_p) : ""),
               std::string(!paper          ? ""
                           : c.same_sign() ? "yes"
                                           : "no"),
               std::string(!paper                  ? ""
                           : c.same_significance() ? "yes"
                                                   : "no")});
  return t;
}

std::string comparison_text(const ResponseModel& m, std::size_t runs, std::size_t replicates) {
  if (!m.sim) return fmt::format("{}: no quadratic model ({})\n", m.label, m.error);
  const bool paper = m.paper.has_value();
  std::string s = fmt::format("{}: quadratic model of {} runs × {} loads, coded units{}\n", m.label, runs, replicates,
                              paper ? ", beside the same model of the paper's Table 3" : "");
  s += paper ? fmt::format("  {:<6} {:>10} {:>9} {:>10} {:>9}  {:<5} {}\n", "term", "simulated", "p", "paper", "p",
                           "sign", "significance (α = 0.05)")
             : fmt::format("  {:<6} {:>10} {:>9}\n", "term", "simulated", "p");
  int sign_ok = 0, sig_ok = 0, n = 0;
  for (const TermComparison& c : m.terms) {
    if (c.term == "Intercept") continue;
    ++n;
    std::string line =
        fmt::format("  {:<6} {:>+10.3f} {:>9.2g}{:<2}", c.term, c.sim_estimate, c.sim_p, significance(c.sim_p));
    if (paper) {
      sign_ok += c.same_sign();
      sig_ok += c.same_significance();
      line += fmt::format(" {:>+8.3f} {:>9.2g}{:<2}  {:<5} {}", c.paper_estimate, c.paper_p, significance(c.paper_p),
                          c.same_sign() ? "same" : "DIFF", c.same_significance() ? "same" : "DIFF");
    }
    s += line + "\n";
  }
  if (paper) s += fmt::format("  {} of {} terms have the paper's sign, {} its significance\n", sign_ok, n, sig_ok);
  return s;
}

}  // namespace tdk::feeding
