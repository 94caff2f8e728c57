#include "tdk/sweep/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"
#include "tdk/doe/catalogue.hpp"
#include "tdk/doe/desirability.hpp"

namespace tdk::sweep {

namespace {

using tdk::units::kNaN;

}  // namespace

double misfit(const std::vector<Target>& targets, const std::vector<double>& y) {
  double j = 0;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    if (k >= y.size() || !std::isfinite(y[k])) return kNaN;
    const double e = (y[k] - targets[k].value) / targets[k].uncertainty;
    j += e * e;
  }
  return j;
}

CalibrationPlan load_calibration(const std::filesystem::path& file, const io::Overrides& overrides) {
  io::Study st = io::Study::load(file, overrides);
  io::Section root = st.root();
  CalibrationPlan c;
  c.file = st.file();
  io::Section cal = root.section("calibrate", true);
  const std::string study = cal.string("study");
  const std::string command = cal.string("command", "dem run");
  c.seed = static_cast<std::uint64_t>(cal.integer("seed", 1, 0));
  c.screen_alpha = cal.number("screen_alpha", 0.10, io::Bounds::open(0.0, 0.5));
  c.max_parameters = static_cast<int>(cal.integer("max_parameters", 3, 1, 3));
  c.ascent_steps = static_cast<int>(cal.integer("ascent_steps", 4, 1, 20));
  c.verify_runs = static_cast<int>(cal.integer("verify_runs", 3, 1, 100));
  c.timeout_s = cal.number("timeout_s", 0.0, io::Bounds::non_negative());
  const auto sp = command.find(' ');
  if (sp == std::string::npos || sp == 0 || sp + 1 >= command.size())
    cal.problem("command", fmt::format("'{}' is not 'NOUN VERB'", command));
  else {
    c.noun = command.substr(0, sp);
    c.verb = command.substr(sp + 1);
  }
  toml::table base;
  if (!study.empty()) {
    std::filesystem::path b(study);
    if (b.is_relative()) b = st.base_dir() / b;
    c.base_study = std::filesystem::absolute(b).lexically_normal();
    if (!std::filesystem::is_regular_file(c.base_study))
      cal.problem("study", fmt::format("the test study '{}' is not found", c.base_study.string()));
    else {
      try {
        base = toml::parse_file(c.base_study.string());
      } catch (const toml::parse_error& e) {
        cal.problem("study", fmt::format("the test study does not parse: {}", e.description()));
      }
    }
  }
  std::set<std::string> names;
  for (auto t : root.sections("target")) {
    Target x{t.string("name"), t.string("path"), t.string("unit", ""), t.number("value"),
             t.number("uncertainty", std::nullopt, io::Bounds::positive())};
    if (!x.path.empty() && x.path.front() != '/') t.problem("path", fmt::format("'{}' is not a JSON pointer", x.path));
    if (!names.insert(x.name).second) t.problem("name", fmt::format("'{}' is named twice", x.name));
    c.targets.push_back(std::move(x));
  }
  if (c.targets.empty()) root.problem("target", "a calibration needs at least one [[target]]");
  for (auto p : root.sections("parameter")) {
    Factor f;
    f.name = p.string("name");
    f.key = p.string("key");
    f.unit = p.string("unit", "");
    f.low = p.number("low");
    f.high = p.number("high");
    if (std::isfinite(f.low) && std::isfinite(f.high) && !(f.high > f.low))
      p.problem("high", fmt::format("high = {:g} must exceed low = {:g}", f.high, f.low));
    if (!f.key.empty() && !base.at_path(f.key))
      p.problem("key", fmt::format("'{}' is not a key of the test study", f.key),
                "write the key into the test study so the calibration can vary it");
    if (!names.insert(f.name).second) p.problem("name", fmt::format("'{}' is named twice", f.name));
    c.parameters.push_back(std::move(f));
  }
  if (c.parameters.empty()) root.problem("parameter", "a calibration needs at least one [[parameter]]");
  if (c.parameters.size() > 23) root.problem("parameter", "at most 23 parameters (a 24-run Plackett-Burman screening)");
  if (root.has("set")) {
    io::Section fixed = root.section("set");
    for (const auto& k : fixed.keys()) {
      fixed.accept(k);
      const toml::table t = toml::parse_file(st.file());
      const toml::node* n = t["set"].as_table()->get(k);
      if (const auto* d = n->as_floating_point())
        c.fixed.emplace_back(k, value_text(d->get(), false));
      else if (const auto* i = n->as_integer())
        c.fixed.emplace_back(k, std::to_string(i->get()));
      else if (const auto* s = n->as_string())
        c.fixed.emplace_back(k, nlohmann::json(s->get()).dump());
      else if (const auto* b = n->as_boolean())
        c.fixed.emplace_back(k, b->get() ? "true" : "false");
      else
        fixed.problem(k, "a fixed key takes one number, string or boolean");
    }
  }
  st.finish();
  return c;
}

namespace {

// A stage's sweep plan: the calibration's test with these factors and this design.
Plan stage_plan(const CalibrationPlan& c, const std::string& name, std::vector<Factor> factors) {
  Plan p;
  p.file = c.file + "#" + name;
  p.base_study = c.base_study;
  p.noun = c.noun;
  p.verb = c.verb;
  p.factors = std::move(factors);
  for (const auto& t : c.targets) p.responses.push_back(Response{t.name, t.path, t.unit});
  p.fixed = c.fixed;
  p.seed = c.seed;
  p.timeout_s = c.timeout_s;
  return p;
}

Stage run_stage(Plan p, const std::string& name, const std::filesystem::path& out, const LaunchOptions& launch,
                const RunOptions& opt) {
  Stage s;
  s.name = name;
  s.dir = out;
  s.runs = expand(p);
  claim_output(out, p, s.runs);
  RunOptions o = opt;
  o.progress =
      opt.progress
          ? ProgressFn([&opt, name](double f, std::string_view m) { opt.report(f, fmt::format("{}: {}", name, m)); })
          : ProgressFn{};
  s.summary = run_local(p, s.runs, out, launch, o);
  if (s.summary.summary.status == Status::kCancelled) throw Cancelled();
  s.data = collect(p, s.runs, out);
  s.plan = std::move(p);
  return s;
}

// Coded factor values and responses of a stage's complete runs.
void stage_matrices(const Stage& s, Eigen::MatrixXd& x, Eigen::MatrixXd& y) {
  const std::size_t k = s.plan.factors.size(), q = s.plan.responses.size();
  x.resize(static_cast<Eigen::Index>(s.data.done_rows.size()), static_cast<Eigen::Index>(k));
  y.resize(x.rows(), static_cast<Eigen::Index>(q));
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    const auto& row = s.data.table.rows()[static_cast<std::size_t>(s.data.done_rows[static_cast<std::size_t>(r)])];
    for (std::size_t i = 0; i < k; ++i) x(r, static_cast<Eigen::Index>(i)) = std::get<double>(row[6 + i]);
    for (std::size_t j = 0; j < q; ++j) y(r, static_cast<Eigen::Index>(j)) = std::get<double>(row[6 + 2 * k + j]);
  }
}

std::vector<double> centres(const std::vector<Factor>& f) {
  std::vector<double> c;
  for (const auto& x : f) c.push_back(0.5 * (x.low + x.high));
  return c;
}

}  // namespace

CalibrationResult calibrate(const CalibrationPlan& c, const std::filesystem::path& out, const LaunchOptions& launch,
                            const RunOptions& opt) {
  CalibrationResult res;
  const std::size_t np = c.parameters.size(), nt = c.targets.size();

  // 1. Screening: Plackett-Burman over every parameter, plus two runs at the centre (the first-order
  //    model's mean is not the centre's response where the response curves; the descent starts from
  //    the measured centre, and the curvature is reported).
  constexpr int kCentreRuns = 2;
  doe::DesignChoice pbc;
  pbc.kind = "plackett_burman";
  pbc.factors = static_cast<int>(np);
  const doe::Design pb = doe::make_design(pbc);
  {
    Plan p = stage_plan(c, "screening", c.parameters);
    p.design_kind = "points";
    for (int r = 0; r < pb.rows(); ++r) {
      std::vector<double> a(np);
      for (std::size_t i = 0; i < np; ++i) {
        const Factor& f = c.parameters[i];
        a[i] = 0.5 * (f.low + f.high) + 0.5 * (f.high - f.low) * pb.coded(r, static_cast<Eigen::Index>(i));
      }
      p.points.push_back(std::move(a));
    }
    for (int r = 0; r < kCentreRuns; ++r) p.points.push_back(centres(c.parameters));
    res.stages.push_back(run_stage(std::move(p), "screening", out / "1-screening", launch, opt));
  }
  const Stage& scr = res.stages.back();
  if (scr.data.done_rows.size() != static_cast<std::size_t>(pb.rows() + kCentreRuns))
    throw RuntimeError(fmt::format("calibration: {} of {} screening runs failed; see {}",
                                   pb.rows() + kCentreRuns - static_cast<int>(scr.data.done_rows.size()),
                                   pb.rows() + kCentreRuns, scr.dir.string()));
  Eigen::MatrixXd xs_all, ys_all;
  stage_matrices(scr, xs_all, ys_all);
  // Rows 0..N−1 are the design (std order = row), then the centre runs.
  const Eigen::MatrixXd ys = ys_all.topRows(pb.rows());
  res.centre_response.resize(nt);
  for (std::size_t k = 0; k < nt; ++k)
    res.centre_response[k] = ys_all.bottomRows(kCentreRuns).col(static_cast<Eigen::Index>(k)).mean();
  const Eigen::MatrixXd& full = pb.coded;
  std::vector<std::string> pnames;
  for (const auto& f : c.parameters) pnames.push_back(f.name);
  std::vector<double> best_p(np, 1.0), score(np, 0.0);
  for (std::size_t k = 0; k < nt; ++k) {
    res.screening.push_back(doe::screening_effects(full, ys.col(static_cast<Eigen::Index>(k)), pnames));
    for (std::size_t i = 0; i < np; ++i) {
      const auto& e = res.screening.back().effects[i];
      if (std::isfinite(e.p)) best_p[i] = std::min(best_p[i], e.p);
      score[i] = std::max(score[i], std::abs(e.effect) / c.targets[k].uncertainty);
    }
  }
  // The parameters that matter: significant for some target, ranked by their largest effect in
  // units of that target's uncertainty; at least the strongest one.
  std::vector<int> order(np);
  for (std::size_t i = 0; i < np; ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return score[static_cast<std::size_t>(a)] > score[static_cast<std::size_t>(b)];
  });
  for (int i : order)
    if (best_p[static_cast<std::size_t>(i)] < c.screen_alpha &&
        static_cast<int>(res.selected.size()) < c.max_parameters)
      res.selected.push_back(i);
  if (res.selected.empty()) res.selected.push_back(order.front());
  std::sort(res.selected.begin(), res.selected.end());
  const std::size_t ns = res.selected.size();

  // 2. Steepest descent of the misfit from the first-order fit of the screening runs.
  std::vector<double> centre = centres(c.parameters);
  {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ns)), cen(ns), half(ns);
    double j0 = 0;
    for (std::size_t k = 0; k < nt; ++k) {
      const auto& a = res.screening[k];
      const double u2 = c.targets[k].uncertainty * c.targets[k].uncertainty;
      const double yc = res.centre_response[k];
      j0 += (yc - c.targets[k].value) * (yc - c.targets[k].value) / u2;
      for (std::size_t s = 0; s < ns; ++s)
        g(static_cast<Eigen::Index>(s)) +=
            2 * (yc - c.targets[k].value) / u2 * a.effects[static_cast<std::size_t>(res.selected[s])].coefficient;
    }
    for (std::size_t s = 0; s < ns; ++s) {
      const Factor& f = c.parameters[static_cast<std::size_t>(res.selected[s])];
      cen(static_cast<Eigen::Index>(s)) = 0.5 * (f.low + f.high);
      half(static_cast<Eigen::Index>(s)) = 0.5 * (f.high - f.low);
    }
    std::vector<std::vector<double>> pts;
    // The key factor steps half its range; points leave the box no further than its faces.
    if (g.cwiseAbs().maxCoeff() > 0) {
      Eigen::Index key = 0;
      g.cwiseAbs().maxCoeff(&key);
      const doe::SteepestPath path = doe::steepest_path(j0, g, cen, half, 0.5 * half(key), c.ascent_steps, false);
      for (std::size_t st = 1; st < path.steps.size(); ++st) {
        std::vector<double> a = centre;
        for (std::size_t s = 0; s < ns; ++s) {
          const Factor& f = c.parameters[static_cast<std::size_t>(res.selected[s])];
          a[static_cast<std::size_t>(res.selected[s])] =
              std::clamp(path.steps[st].actual(static_cast<Eigen::Index>(s)), f.low, f.high);
        }
        if (!pts.empty() && pts.back() == a) break;  // pinned at the box's faces: no further step
        pts.push_back(std::move(a));
      }
    }
    res.misfit_path.assign(pts.size() + 1, kNaN);
    res.misfit_path[0] = misfit(c.targets, res.centre_response);  // step 0: the centre, measured in screening
    if (!pts.empty()) {
      Plan p = stage_plan(c, "ascent", c.parameters);
      p.design_kind = "points";
      p.points = pts;
      res.stages.push_back(run_stage(std::move(p), "ascent", out / "2-ascent", launch, opt));
      const Stage& asc = res.stages.back();
      for (int row : asc.data.done_rows) {
        const auto& cells = asc.data.table.rows()[static_cast<std::size_t>(row)];
        std::vector<double> y;
        for (std::size_t k = 0; k < nt; ++k) y.push_back(std::get<double>(cells[6 + 2 * np + k]));
        res.misfit_path[static_cast<std::size_t>(std::get<long long>(cells[1]))] = misfit(c.targets, y);
      }
    }
    pts.insert(pts.begin(), centre);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < res.misfit_path.size(); ++i)
      if (std::isfinite(res.misfit_path[i]) && res.misfit_path[i] < best) {
        best = res.misfit_path[i];
        res.best_step = static_cast<int>(i);
      }
    if (!std::isfinite(best))
      throw RuntimeError(
          fmt::format("calibration: every run of the descent failed; see {}", (out / "2-ascent").string()));
    centre = pts[static_cast<std::size_t>(res.best_step)];
  }
  res.centre = centre;

  // 3. Response surface around the new centre: half the original ranges, kept inside them.
  std::vector<Factor> sf;
  for (int i : res.selected) {
    Factor f = c.parameters[static_cast<std::size_t>(i)];
    const double h = 0.25 * (f.high - f.low), lo0 = f.low, hi0 = f.high;
    const double ci = centre[static_cast<std::size_t>(i)];
    f.low = std::max(lo0, ci - h);
    f.high = std::min(hi0, ci + h);
    if (f.high - f.low < 2 * h) {  // against a face: keep the width, shift inwards
      if (f.low <= lo0)
        f.high = lo0 + 2 * h;
      else
        f.low = hi0 - 2 * h;
    }
    sf.push_back(f);
  }
  {
    Plan p = stage_plan(c, "surface", sf);
    // The fixed parameters sit at the descent's centre (unselected ones at their range centres).
    for (std::size_t i = 0; i < np; ++i)
      if (std::find(res.selected.begin(), res.selected.end(), static_cast<int>(i)) == res.selected.end())
        p.fixed.emplace_back(c.parameters[i].key, value_text(centre[i], false));
    p.design.factors = static_cast<int>(ns);
    if (ns == 1) {
      p.design_kind = p.design.kind = "ofat";
      p.design.points = {5};
    } else if (ns == 2) {
      p.design_kind = p.design.kind = "ccd";
      p.design.ccd_type = "face_centred";
      p.design.centre_points = 3;
    } else {
      p.design_kind = p.design.kind = "box_behnken";
      p.design.centre_points = 3;
    }
    res.stages.push_back(run_stage(std::move(p), "surface", out / "3-surface", launch, opt));
  }
  const Stage& surf = res.stages.back();
  Eigen::MatrixXd xq, yq;
  stage_matrices(surf, xq, yq);
  doe::RegressionSpec spec;
  for (const auto& f : sf) {
    spec.factors.push_back(f.name);
    spec.centre.push_back(0.5 * (f.low + f.high));
    spec.half.push_back(0.5 * (f.high - f.low));
  }
  spec.order = doe::ModelOrder::kQuadratic;
  for (std::size_t k = 0; k < nt; ++k)
    res.models.push_back(doe::analyze_regression(xq, yq.col(static_cast<Eigen::Index>(k)), spec, c.targets[k].name));

  // 4. The optimum: every modelled target at its value (a target goal of t ± 3u each).
  std::vector<doe::ResponseGoal> goals;
  std::vector<const doe::RegressionResult*> models;
  for (std::size_t k = 0; k < nt; ++k) {
    doe::ResponseGoal g;
    g.response = c.targets[k].name;
    g.goal = doe::Goal::kTarget;
    g.target = c.targets[k].value;
    g.lower = c.targets[k].value - 3 * c.targets[k].uncertainty;
    g.upper = c.targets[k].value + 3 * c.targets[k].uncertainty;
    goals.push_back(g);
    models.push_back(&res.models[k]);
  }
  const doe::Optimum o = doe::optimize_desirability(models, goals);
  res.optimum = centre;
  for (std::size_t s = 0; s < ns; ++s)
    res.optimum[static_cast<std::size_t>(res.selected[s])] = spec.centre[s] + spec.half[s] * o.x_coded[s];
  res.predicted = o.y;
  res.desirability = o.desirability;

  // 5. Verification at the optimum, with `verify_runs` seeds.
  {
    Plan p = stage_plan(c, "verification", c.parameters);
    p.design_kind = "points";
    p.points = {res.optimum};
    p.replicates = c.verify_runs;
    res.stages.push_back(run_stage(std::move(p), "verification", out / "4-verification", launch, opt));
  }
  const Stage& ver = res.stages.back();
  Eigen::MatrixXd xv, yv;
  stage_matrices(ver, xv, yv);
  bool all = yv.rows() > 0;
  for (std::size_t k = 0; k < nt; ++k) {
    const auto col = yv.col(static_cast<Eigen::Index>(k));
    const double mean = col.size() ? col.mean() : kNaN;
    const double sd =
        col.size() > 1 ? std::sqrt((col.array() - mean).square().sum() / static_cast<double>(col.size() - 1)) : 0.0;
    res.verified_mean.push_back(mean);
    res.verified_sd.push_back(sd);
    res.within.push_back(std::abs(mean - c.targets[k].value) <= c.targets[k].uncertainty);
    all = all && res.within.back();
  }
  res.summary.iterations = 0;
  for (const auto& s : res.stages) res.summary.iterations += s.summary.total;
  if (all) {
    res.summary.status = Status::kConverged;
    res.summary.message =
        fmt::format("every target reproduced within its uncertainty ({} runs)", res.summary.iterations);
  } else {
    res.summary.status = Status::kNotConverged;
    std::string which;
    for (std::size_t k = 0; k < nt; ++k)
      if (!res.within[k])
        which += fmt::format("{}{} {:.4g} against {:.4g} ± {:.3g}", which.empty() ? "" : "; ", c.targets[k].name,
                             res.verified_mean[k], c.targets[k].value, c.targets[k].uncertainty);
    res.summary.message = "not reproduced within the uncertainty: " + which;
  }
  if (ver.data.done_rows.size() < static_cast<std::size_t>(c.verify_runs))
    res.summary.warn(fmt::format("{} of {} verification runs failed",
                                 c.verify_runs - static_cast<int>(ver.data.done_rows.size()), c.verify_runs));
  return res;
}

}  // namespace tdk::sweep
