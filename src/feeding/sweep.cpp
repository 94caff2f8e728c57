#include "tdk/feeding/sweep.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "tdk/doe/design.hpp"
#include "tdk/feeding/push.hpp"

namespace tdk::feeding {

double SweepSpec::actual(std::size_t r, std::size_t f) const {
  return 0.5 * (low[f] + high[f]) + 0.5 * (high[f] - low[f]) * coded[r][f];
}

namespace {

// Every combination of `levels[i]` equally spaced coded levels, the last factor fastest.
std::vector<std::vector<double>> grid_runs(const std::vector<double>& levels) {
  const std::size_t k = levels.size();
  std::vector<std::vector<double>> runs;
  if (k == 0) return runs;
  std::vector<std::size_t> idx(k, 0);
  for (;;) {
    std::vector<double> run(k);
    for (std::size_t i = 0; i < k; ++i) {
      const auto n = static_cast<std::size_t>(levels[i]);
      run[i] = n <= 1 ? 0.0 : -1.0 + 2.0 * static_cast<double>(idx[i]) / static_cast<double>(n - 1);
    }
    runs.push_back(run);
    std::size_t i = k;
    while (i-- > 0) {
      if (++idx[i] < static_cast<std::size_t>(levels[i])) break;
      idx[i] = 0;
    }
    if (i == static_cast<std::size_t>(-1)) return runs;
  }
}

void read_design(io::Section s, SweepSpec& w) {
  const std::size_t k = w.keys.size();
  if (w.design == "grid") {
    std::vector<double> lv = s.numbers("levels", std::vector<double>(k, 3.0), io::Bounds::closed(1, 101));
    if (lv.size() != k) {
      s.problem("levels", "one level count per factor");
      lv.assign(k, 3.0);
    }
    w.coded = grid_runs(lv);
  } else if (w.design == "box_behnken") {
    const bool ok = k >= 3 && k <= 7;
    const long long c =
        s.integer("centre_points", ok ? doe::box_behnken_default_centre(static_cast<int>(k)) : 3, 1, 100);
    if (!ok) {
      s.problem("factors", fmt::format("a Box-Behnken design needs 3 to 7 factors, {} given", k));
      return;
    }
    const doe::Design d = doe::box_behnken(static_cast<int>(k), static_cast<int>(c));
    for (int r = 0; r < d.rows(); ++r) {
      std::vector<double> x(k);
      for (std::size_t f = 0; f < k; ++f) x[f] = d.coded(r, static_cast<Eigen::Index>(f));
      w.coded.push_back(x);
    }
  } else {
    for (io::Section run : s.sections("run")) {
      std::vector<double> x = run.numbers("coded", std::nullopt, io::Bounds::closed(-1.0, 1.0));
      if (x.size() != k) run.problem("coded", fmt::format("{} coded values expected", k));
      x.resize(k, 0.0);
      w.coded.push_back(x);
      w.paper_y1.push_back(run.number("paper_sync_rate_percent", NAN));
      w.paper_y2.push_back(run.number("paper_success_rate_percent", NAN));
    }
    if (w.coded.empty()) s.problem("run", "design = \"runs\" needs [[sweep.run]] entries");
  }
}

}  // namespace

SweepSpec parse_sweep(io::Section root) {
  io::Section s = root.section("sweep", true);
  SweepSpec w;
  w.design = s.choice("design", {"grid", "box_behnken", "runs"}, "grid");
  w.keys = s.strings("factors");
  w.compare = s.string("compare", "");
  w.labels = s.strings("labels", w.keys);
  w.low = s.numbers("low");
  w.high = s.numbers("high");
  const std::size_t k = w.keys.size();
  if (k == 0) s.problem("factors", "no factors given", "factors = [\"device.rod_height_mm\"]");
  if (w.low.size() != k || w.high.size() != k)
    s.problem("low", fmt::format("low and high need one value per factor ({})", k));
  if (w.labels.size() != k) s.problem("labels", fmt::format("one label per factor ({})", k));
  for (const auto& key : w.keys)
    if (key.rfind("device.", 0) != 0 && key.rfind("block.", 0) != 0 && key.rfind("pickup.", 0) != 0)
      s.problem("factors", fmt::format("'{}' is not a [device], [block] or [pickup] key", key));
  read_design(s, w);
  w.low.resize(k, 0.0);
  w.high.resize(k, 0.0);
  return w;
}

std::uint64_t run_seed(std::uint64_t seed, std::size_t r) {
  // Seed + golden-ratio step × (r + 1), mixed by half of SplitMix64's finaliser.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (r + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  return z ^ (z >> 31);
}

SweepResult run_sweep(const SweepSpec& w, const std::function<FeedSpec(std::size_t)>& make_spec,
                      const RunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepResult out;
  out.runs.reserve(w.coded.size());
  for (std::size_t r = 0; r < w.coded.size(); ++r) {
    if (opt.cancelled()) break;
    opt.report(static_cast<double>(r) / static_cast<double>(w.coded.size()), fmt::format("run {}", r + 1));
    const FeedSpec spec = make_spec(r);
    RunOptions ro = opt;
    ro.seed = run_seed(opt.seed, r);
    ro.progress = {};
    SimResult s = simulate(spec, cycle_timing(spec), ro);
    if (s.summary.status == Status::kCancelled) break;
    out.runs.push_back(std::move(s));
  }
  out.summary.iterations = static_cast<long>(out.runs.size());
  out.summary.status = out.runs.size() == w.coded.size() ? Status::kConverged : Status::kCancelled;
  out.summary.message = fmt::format("simulated {} of {} runs", out.runs.size(), w.coded.size());
  out.summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

const char* significance(double p) {
  if (!(p <= 0.05)) return "";
  return p < 0.01 ? "**" : "*";
}

std::vector<ResponseModel> analyze_sweep(const SweepSpec& w, const SweepResult& res) {
  const auto k = static_cast<Eigen::Index>(w.keys.size());
  const auto n = static_cast<Eigen::Index>(res.runs.size());
  Eigen::MatrixXd X(n, k);
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index f = 0; f < k; ++f) X(r, f) = w.coded[static_cast<std::size_t>(r)][static_cast<std::size_t>(f)];
  doe::RegressionSpec spec;
  for (std::size_t f = 0; f < w.keys.size(); ++f) {
    spec.factors.push_back(fmt::format("X{}", f + 1));
    spec.centre.push_back(0.5 * (w.low[f] + w.high[f]));
    spec.half.push_back(0.5 * (w.high[f] - w.low[f]));
  }
  std::vector<ResponseModel> out = {{"Y1_percent", "Y1 synchronisation (%)", {}, {}, {}, {}},
                                    {"Y2_percent", "Y2 feeding and picking success (%)", {}, {}, {}, {}}};
  for (std::size_t y = 0; y < out.size(); ++y) {
    ResponseModel& m = out[y];
    const std::vector<double>& paper = y == 0 ? w.paper_y1 : w.paper_y2;
    Eigen::VectorXd ys(n), yp(n);
    bool has_paper = static_cast<Eigen::Index>(paper.size()) == n;
    for (Eigen::Index r = 0; r < n; ++r) {
      const SimResult& s = res.runs[static_cast<std::size_t>(r)];
      ys(r) = 100 * (y == 0 ? s.sync_rate.mean : s.success_rate.mean);
      yp(r) = has_paper ? paper[static_cast<std::size_t>(r)] : NAN;
    }
    has_paper = has_paper && yp.allFinite();
    try {
      m.sim = doe::analyze_regression(X, ys, spec, m.name);
      if (has_paper) m.paper = doe::analyze_regression(X, yp, spec, m.name);
    } catch (const doe::ModelError& e) {
      m.error = e.what();
      continue;
    }
    for (std::size_t t = 0; t < m.sim->coefficients.size(); ++t) {
      const doe::CoefRow& c = m.sim->coefficients[t];
      m.terms.push_back({c.term, c.estimate, c.p, m.paper ? m.paper->coefficients[t].estimate : NAN,
                         m.paper ? m.paper->coefficients[t].p : NAN});
    }
  }
  return out;
}

}  // namespace tdk::feeding
