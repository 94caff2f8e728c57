// `tdk doe analyze`: regression (response surface) or range analysis of a filled-in run sheet,
// with optional desirability optimisation; JSON, CSV, SVG and the report section.
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "tdk/core/error.hpp"
#include "tdk/doe/analyze.hpp"
#include "tdk/doe/plots.hpp"

namespace tdk::doe {

namespace {

using nlohmann::json;

Table coef_table(const doe::RegressionResult& r) {
  Table t({"term", "estimate", "std_error", "t", "p", "ci95_low", "ci95_high", "vif"});
  for (const auto& c : r.coefficients)
    t.add_row({c.term, c.estimate, c.std_error, c.t, c.p, c.ci_low, c.ci_high, c.vif});
  return t;
}

Table anova_table(const std::vector<doe::AnovaRow>& rows) {
  Table t({"source", "ss", "df", "ms", "f", "p"});
  for (const auto& a : rows) t.add_row({a.source, a.ss, static_cast<long long>(a.df), a.ms, a.f, a.p});
  return t;
}

json anova_json(const std::vector<doe::AnovaRow>& rows) {
  json a = json::array();
  for (const auto& r : rows)
    a.push_back(
        {{"source", r.source}, {"ss", num(r.ss)}, {"df", r.df}, {"ms", num(r.ms)}, {"f", num(r.f)}, {"p", num(r.p)}});
  return a;
}

// Goals with bounds defaulting to the observed min/max of each response.
std::vector<doe::ResponseGoal> resolve_goals(const AnalyzeSpec& s, const Data& d, bool defaults_only) {
  std::vector<doe::ResponseGoal> out;
  for (std::size_t i = 0; i < s.goals.size(); ++i) {
    doe::ResponseGoal g = s.goals[i].goal;
    if (!s.goals[i].has_lower || defaults_only) g.lower = d.y[i].minCoeff();
    if (!s.goals[i].has_upper || defaults_only) g.upper = d.y[i].maxCoeff();
    if (!(g.upper > g.lower) && g.goal != doe::Goal::kNone)
      throw InputError(tdk::Problem{s.data_name, 0, 0, fmt::format("optimize.{}", g.response),
                                    fmt::format("upper {:g} must exceed lower {:g}", g.upper, g.lower), ""});
    out.push_back(g);
  }
  return out;
}

json optimum_json(const AnalyzeSpec& s, const Data& d, const std::vector<doe::RegressionResult>& fits,
                  const std::vector<doe::ResponseGoal>& goals, const doe::Optimum& o) {
  json j;
  json coded = json::object(), actual = json::object(), pred = json::object(), des = json::object();
  for (std::size_t i = 0; i < s.factors.size(); ++i) {
    coded[s.names[i]] = o.x_coded[i];
    if (!d.centre.empty()) actual[s.names[i]] = d.centre[i] + d.half[i] * o.x_coded[i];
  }
  json conf = json::array(), gl = json::array();
  for (std::size_t r = 0; r < goals.size(); ++r) {
    pred[goals[r].response] = o.y[r];
    des[goals[r].response] = o.d[r];
    const auto iv = doe::prediction_interval(fits[r], o.x_coded.data(), s.confirmation_runs, s.alpha);
    conf.push_back({{"response", goals[r].response},
                    {"runs", s.confirmation_runs},
                    {"predicted", iv.fit},
                    {"se", iv.se},
                    {"low", iv.low},
                    {"high", iv.high},
                    {"level", 1 - s.alpha}});
    gl.push_back({{"response", goals[r].response},
                  {"goal", doe::to_string(goals[r].goal)},
                  {"lower", goals[r].lower},
                  {"upper", goals[r].upper},
                  {"target", goals[r].target},
                  {"weight", goals[r].weight},
                  {"importance", goals[r].importance}});
  }
  j["coded"] = coded;
  j["actual"] = actual;
  j["predicted"] = pred;
  j["desirability"] = des;
  j["overall_desirability"] = o.desirability;
  j["goals"] = gl;
  j["confirmation"] = conf;
  j["starts"] = o.starts;
  j["evaluations"] = o.evaluations;
  return j;
}

Table optimum_table(const AnalyzeSpec& s, const json& o) {
  Table t({"quantity", "coded", "actual", "unit"});
  for (std::size_t i = 0; i < s.names.size(); ++i)
    t.add_row({s.names[i], o["coded"][s.names[i]].get<double>(),
               o["actual"].contains(s.names[i]) ? o["actual"][s.names[i]].get<double>() : std::nan(""), s.units[i]});
  for (const auto& c : o["confirmation"]) {
    const std::string r = c["response"];
    t.add_row({r + " predicted", std::nan(""), c["predicted"].get<double>(), ""});
    t.add_row({r + fmt::format(" {:g} % PI, mean of {} runs", 100 * c["level"].get<double>(), c["runs"].get<int>()),
               std::nan(""), fmt::format("{:.4g} .. {:.4g}", c["low"].get<double>(), c["high"].get<double>()), ""});
    t.add_row({"d(" + r + ")", std::nan(""), o["desirability"][r].get<double>(), ""});
  }
  t.add_row({"overall desirability D", std::nan(""), o["overall_desirability"].get<double>(), ""});
  return t;
}

}  // namespace

namespace {

void poll(const RunOptions& run) {
  if (run.cancelled()) throw Cancelled();
}

// What an analysis builds up: the result JSON, the report section, the summary text and the files.
struct Analysis {
  const AnalyzeSpec& s;
  const Data& d;
  const RunOptions& run;  // Ctrl-C / SIGTERM: polled between the steps and inside each least-squares fit
  json j = json::object();
  json responses = json::array();
  report::Section sec = {};
  std::string text = {};
  std::vector<std::pair<std::string, Table>> csvs = {};
  std::vector<std::pair<std::string, std::string>> svgs = {};
};

json factors_json(const AnalyzeSpec& s) {
  json facs = json::array();
  for (std::size_t i = 0; i < s.factors.size(); ++i) {
    json f = {{"name", s.names[i]}, {"column", s.factors[i]}, {"unit", s.units[i]}};
    if (!s.low.empty()) f["low"] = s.low[i], f["high"] = s.high[i];
    facs.push_back(f);
  }
  return facs;
}

// The level means k_i, range R and rank of a range analysis, as a table.
Table range_table(const doe::RangeResult& ra) {
  std::vector<std::string> cols = {"level"};
  for (const auto& f : ra.factors) cols.push_back(f.factor);
  Table kt(cols);
  const std::size_t nl = ra.factors.front().k.size();
  for (std::size_t i = 0; i < nl; ++i) {
    std::vector<Cell> row = {fmt::format("k{}", i + 1)};
    for (const auto& f : ra.factors) row.emplace_back(i < f.k.size() ? f.k[i] : std::nan(""));
    kt.add_row(row);
  }
  std::vector<Cell> rrow = {std::string("R")}, orow = {std::string("rank")};
  for (const auto& f : ra.factors) {
    rrow.emplace_back(f.R);
    orow.emplace_back(static_cast<long long>(f.rank));
  }
  kt.add_row(rrow);
  kt.add_row(orow);
  return kt;
}

json range_factors_json(const doe::RangeResult& ra) {
  json fj = json::array();
  for (const auto& f : ra.factors)
    fj.push_back({{"factor", f.factor},
                  {"levels", f.level_values},
                  {"K", f.sum},
                  {"k", f.k},
                  {"R", f.R},
                  {"rank", f.rank},
                  {"best_level_larger", f.best_larger + 1},
                  {"best_level_smaller", f.best_smaller + 1},
                  {"best_value_larger", f.level_values[static_cast<std::size_t>(f.best_larger)]},
                  {"best_value_smaller", f.level_values[static_cast<std::size_t>(f.best_smaller)]}});
  return fj;
}

// The S/N ratio of response r per run (from its replicates), and its range analysis.
void sn_analysis(Analysis& an, std::size_t r, const std::string& kind, json& rj) {
  const AnalyzeSpec& s = an.s;
  const Data& d = an.d;
  const doe::SnType type = kind == "smaller"  ? doe::SnType::kSmallerBetter
                           : kind == "larger" ? doe::SnType::kLargerBetter
                                              : doe::SnType::kNominalBetter;
  Eigen::VectorXd eta(d.x.rows());
  for (Eigen::Index i = 0; i < eta.size(); ++i) {
    const auto& reps = d.reps[r][static_cast<std::size_t>(i)];
    if (type == doe::SnType::kNominalBetter && reps.size() < 2)
      throw InputError(tdk::Problem{s.data_name, 0, 0, "sn." + s.responses[r],
                                    "a nominal-the-better S/N ratio needs replicates of each run",
                                    "list the replicate columns in [replicates]"});
    eta(i) = doe::sn_ratio(type, reps);
    if (!std::isfinite(eta(i)))
      throw InputError(tdk::Problem{s.data_name, 0, 0, fmt::format("row {}, column {}", i + 1, s.responses[r]),
                                    "the S/N ratio is not finite here (zero value or zero spread)", ""});
  }
  const auto sa = doe::range_analysis(d.x, eta, s.names, s.responses[r] + " S/N", s.pool);
  json sj = {{"type", kind},
             {"per_run_dB", std::vector<double>(eta.data(), eta.data() + eta.size())},
             {"best", sa.best_larger},
             {"order", sa.order}};
  json sf = json::array();
  for (const auto& f : sa.factors) sf.push_back({{"factor", f.factor}, {"k", f.k}, {"R", f.R}, {"rank", f.rank}});
  sj["factors"] = sf;
  rj["sn"] = sj;
  an.sec.paragraph(
      fmt::format("{}: S/N ratio ({}-the-better), best combination by S/N {}.", s.responses[r], kind, sa.best_larger));
  an.svgs.emplace_back(s.responses[r] + "_sn_main_effects.svg",
                       main_effects_svg(sa, s, doe::response_display(s, s.responses[r]) + " S/N", "S/N (dB)"));
}

// Range analysis of every response (and of its S/N ratio when asked).
void range_method(Analysis& an) {
  const AnalyzeSpec& s = an.s;
  const Data& d = an.d;
  an.sec.paragraph(fmt::format("Range analysis of {} runs, {} factors (levels as in {}).", d.x.rows(), s.factors.size(),
                               s.data_name));
  for (std::size_t r = 0; r < s.responses.size(); ++r) {
    poll(an.run);
    const auto ra = doe::range_analysis(d.x, d.y[r], s.names, s.responses[r], s.pool);
    json rj = {{"name", s.responses[r]},
               {"mean", ra.mean},
               {"order", ra.order},
               {"best_larger", ra.best_larger},
               {"best_smaller", ra.best_smaller},
               {"anova", anova_json(ra.anova)},
               {"anova_statement", ra.anova_statement},
               {"factors", range_factors_json(ra)}};
    const Table kt = range_table(ra);
    std::string order;
    for (const auto& o : ra.order) order += (order.empty() ? "" : " > ") + o;
    an.sec.table(kt,
                 fmt::format("{}: level means k_i, range R and rank. Order {}; best (larger) {}, best (smaller) {}.",
                             s.responses[r], order, ra.best_larger, ra.best_smaller),
                 5);
    if (!ra.anova.empty())
      an.sec.table(anova_table(ra.anova), s.responses[r] + ": orthogonal-array ANOVA (" + ra.anova_statement + ")");
    else
      an.sec.note(s.responses[r] + ": " + ra.anova_statement);
    an.csvs.emplace_back(s.responses[r] + "_range.csv", kt);
    if (!ra.anova.empty()) an.csvs.emplace_back(s.responses[r] + "_anova.csv", anova_table(ra.anova));
    an.svgs.emplace_back(s.responses[r] + "_main_effects.svg",
                         main_effects_svg(ra, s, doe::response_display(s, s.responses[r]),
                                          "mean of " + doe::response_display(s, s.responses[r])));
    an.text += fmt::format("{}: order {}; best larger {}, smaller {}\n", s.responses[r], order, ra.best_larger,
                           ra.best_smaller);
    if (auto sn = s.sn.find(s.responses[r]); sn != s.sn.end()) sn_analysis(an, r, sn->second, rj);
    an.responses.push_back(rj);
  }
}

// The JSON of one fitted response: coefficients (coded and actual), ANOVA, fit statistics,
// equations and the stationary point.
json fit_json(const AnalyzeSpec& s, const Data& d, const doe::RegressionResult& f) {
  json cj = json::array();
  for (const auto& c : f.coefficients)
    cj.push_back({{"term", c.term},
                  {"estimate", c.estimate},
                  {"std_error", num(c.std_error)},
                  {"t", num(c.t)},
                  {"p", num(c.p)},
                  {"ci_low", num(c.ci_low)},
                  {"ci_high", num(c.ci_high)},
                  {"vif", num(c.vif)}});
  json fj = {{"std_dev", num(f.fit.std_dev)},
             {"mean", f.fit.mean},
             {"cv_percent", num(f.fit.cv_percent)},
             {"r2", num(f.fit.r2)},
             {"adj_r2", num(f.fit.adj_r2)},
             {"pred_r2", num(f.fit.pred_r2)},
             {"press", num(f.fit.press)},
             {"adeq_precision", num(f.fit.adeq_precision)},
             {"pred_r2_warning", f.fit.pred_r2_warning}};
  json rj = {{"name", f.response},
             {"coefficients", cj},
             {"anova", anova_json(f.anova)},
             {"fit", fj},
             {"equation_coded", f.equation_coded},
             {"equation_actual", f.equation_actual},
             {"notes", f.notes}};
  json act = json::array();
  for (const auto& t : f.terms) {
    auto it = f.actual.find(t.powers);
    if (it != f.actual.end()) act.push_back({{"term", t.name(s.names)}, {"estimate", it->second}});
  }
  rj["coefficients_actual"] = act;
  if (f.canonical.exists) {
    json xs = json::object(), xa = json::object();
    for (std::size_t i = 0; i < s.names.size(); ++i) {
      xs[s.names[i]] = f.canonical.x_coded(static_cast<Eigen::Index>(i));
      if (!d.centre.empty())
        xa[s.names[i]] = d.centre[i] + d.half[i] * f.canonical.x_coded(static_cast<Eigen::Index>(i));
    }
    rj["stationary_point"] = {
        {"coded", xs},
        {"actual", xa},
        {"predicted", f.canonical.y},
        {"kind", f.canonical.kind},
        {"inside_region", f.canonical.inside_region},
        {"eigenvalues", std::vector<double>(f.canonical.eigenvalues.data(),
                                            f.canonical.eigenvalues.data() + f.canonical.eigenvalues.size())}};
  }
  return rj;
}

// The fit summary of response r (linear, 2FI, quadratic, ...): JSON and table.
std::pair<json, Table> fit_summary_of(const AnalyzeSpec& s, const Data& d, std::size_t r, const RunOptions& run) {
  json sj = json::array();
  Table st_tab({"model", "seq_p", "lof_p", "std_dev", "r2", "adj_r2", "pred_r2", "press", "remark"});
  for (const auto& row : doe::fit_summary(d.x, d.y[r], s.names, run)) {
    sj.push_back({{"model", doe::to_string(row.order)},
                  {"seq_ss", num(row.seq_ss)},
                  {"seq_df", row.seq_df},
                  {"seq_f", num(row.seq_f)},
                  {"seq_p", num(row.seq_p)},
                  {"lof_f", num(row.lof_f)},
                  {"lof_p", num(row.lof_p)},
                  {"std_dev", num(row.std_dev)},
                  {"r2", num(row.r2)},
                  {"adj_r2", num(row.adj_r2)},
                  {"pred_r2", num(row.pred_r2)},
                  {"press", num(row.press)},
                  {"aliased", row.aliased},
                  {"suggested", row.suggested}});
    st_tab.add_row({std::string(doe::to_string(row.order)), row.seq_p, row.lof_p, row.std_dev, row.r2, row.adj_r2,
                    row.pred_r2, row.press,
                    std::string(row.aliased     ? "aliased"
                                : row.suggested ? "suggested"
                                                : "")});
  }
  return {sj, st_tab};
}

// The report part of one fitted response.
void fit_section(Analysis& an, const doe::RegressionResult& f, const Table& st_tab) {
  const AnalyzeSpec& s = an.s;
  report::Section& sec = an.sec;
  sec.heading(f.response, 4);
  sec.paragraph("Coded: " + f.equation_coded);
  if (!f.equation_actual.empty()) sec.paragraph("Actual: " + f.equation_actual);
  sec.table(coef_table(f), f.response + ": coefficients in coded units (95 % CI)");
  sec.table(anova_table(f.anova), fmt::format("{}: ANOVA, {} (Type {}) sums of squares", f.response,
                                              doe::to_string(s.ss), s.ss == doe::SsType::kPartial ? "III" : "I"));
  sec.headline({{"Std. dev.", fmt::format("{:.4g}", f.fit.std_dev)},
                {"Mean", fmt::format("{:.4g}", f.fit.mean)},
                {"C.V. %", fmt::format("{:.3g}", f.fit.cv_percent)},
                {"R²", fmt::format("{:.4f}", f.fit.r2)},
                {"Adjusted R²", fmt::format("{:.4f}", f.fit.adj_r2)},
                {"Predicted R²", fmt::format("{:.4f}", f.fit.pred_r2)},
                {"PRESS", fmt::format("{:.4g}", f.fit.press)},
                {"Adeq. precision", fmt::format("{:.3f}", f.fit.adeq_precision)}});
  for (const auto& n : f.notes) sec.note(f.response + ": " + n);
  sec.table(st_tab, f.response + ": fit summary (sequential p, lack-of-fit p, R² statistics)");
  if (f.canonical.exists) {
    std::string xs;
    for (std::size_t i = 0; i < s.names.size(); ++i)
      xs += fmt::format("{}{} = {:.4f}", i ? ", " : "", s.names[i], f.canonical.x_coded(static_cast<Eigen::Index>(i)));
    sec.paragraph(
        fmt::format("{}: stationary point ({}) at coded {}; predicted {:.4g}; eigenvalues {}{}.", f.response,
                    f.canonical.kind, xs, f.canonical.y,
                    fmt::join(std::vector<double>(f.canonical.eigenvalues.data(),
                                                  f.canonical.eigenvalues.data() + f.canonical.eigenvalues.size()),
                              ", "),
                    f.canonical.inside_region ? "" : " (outside the experimental region)"));
  }
}

std::vector<doe::RegressionResult> fit_all(const AnalyzeSpec& s, const Data& d, const RunOptions& run) {
  doe::RegressionSpec rs;
  rs.factors = s.names;
  rs.order = s.order;
  rs.ss = s.ss;
  rs.alpha = s.alpha;
  rs.centre = d.centre;
  rs.half = d.half;
  std::vector<doe::RegressionResult> fits;
  for (std::size_t r = 0; r < s.responses.size(); ++r) {
    try {
      fits.push_back(doe::analyze_regression(d.x, d.y[r], rs, s.responses[r], run));
    } catch (const doe::ModelError& e) {
      throw InputError(
          tdk::Problem{s.data_name, 0, 0, "responses." + s.responses[r], e.what(),
                       "add runs, choose a smaller model (--model linear|2fi) or check the factor columns"});
    }
  }
  return fits;
}

// The desirability optimum (and, when asked, the optimum with the default bounds); returns the
// coded point the contour plots slice through.
std::vector<double> optimisation(Analysis& an, const std::vector<doe::RegressionResult>& fits) {
  const AnalyzeSpec& s = an.s;
  const Data& d = an.d;
  std::vector<const doe::RegressionResult*> ms;
  for (const auto& f : fits) ms.push_back(&f);
  auto goals = resolve_goals(s, d, false);
  const auto o = doe::optimize_desirability(ms, goals);
  an.j["optimum"] = optimum_json(s, d, fits, goals, o);
  an.sec.heading("Optimisation (desirability)", 4);
  Table gt({"response", "goal", "lower", "upper", "target", "weight", "importance"});
  for (const auto& g : goals)
    gt.add_row({g.response, std::string(doe::to_string(g.goal)), g.lower, g.upper,
                g.goal == doe::Goal::kTarget ? g.target : std::nan(""), g.weight,
                static_cast<long long>(g.importance)});
  an.sec.table(gt, "desirability goals and bounds (bounds not given are the observed minimum and maximum)");
  an.sec.table(optimum_table(s, an.j["optimum"]), "optimum (deterministic multistart + bounded subplex polish)");
  an.csvs.emplace_back("optimum.csv", optimum_table(s, an.j["optimum"]));
  std::string at;
  for (std::size_t i = 0; i < s.names.size(); ++i)
    at += fmt::format("{}{} = {:.4g}{}", i ? ", " : "", s.names[i],
                      d.centre.empty() ? o.x_coded[i] : d.centre[i] + d.half[i] * o.x_coded[i],
                      s.units[i].empty() ? "" : " " + s.units[i]);
  an.text += fmt::format("optimum D = {:.4f} at {}\n", o.desirability, at);
  if (s.compare_default_bounds) {
    auto g0 = resolve_goals(s, d, true);
    const auto o0 = doe::optimize_desirability(ms, g0);
    an.j["optimum_default_bounds"] = optimum_json(s, d, fits, g0, o0);
    an.sec.table(optimum_table(s, an.j["optimum_default_bounds"]),
                 "optimum with every bound at the observed minimum and maximum of its response (the default)");
    an.csvs.emplace_back("optimum_default_bounds.csv", optimum_table(s, an.j["optimum_default_bounds"]));
  }
  return o.x_coded;
}

// Regression of every response in coded units, then the optional optimisation and the figures.
void regression_method(Analysis& an) {
  const AnalyzeSpec& s = an.s;
  const Data& d = an.d;
  const auto fits = fit_all(s, d, an.run);
  an.sec.paragraph(fmt::format("{} model in coded units over {} runs, {} sums of squares; {} data from {}.",
                               doe::to_string(s.order), d.x.rows(), doe::to_string(s.ss), s.responses.size(),
                               s.data_name));
  for (std::size_t r = 0; r < fits.size(); ++r) {
    const auto& f = fits[r];
    json rj = fit_json(s, d, f);
    auto [sj, st_tab] = fit_summary_of(s, d, r, an.run);
    rj["fit_summary"] = sj;
    an.responses.push_back(rj);
    fit_section(an, f, st_tab);
    an.csvs.emplace_back(f.response + "_coefficients.csv", coef_table(f));
    an.csvs.emplace_back(f.response + "_anova.csv", anova_table(f.anova));
    an.csvs.emplace_back(f.response + "_fit_summary.csv", st_tab);
    an.text +=
        fmt::format("{}: R² {:.4f}, adj {:.4f}, pred {:.4f}, model p {:.3g}{}\n", f.response, f.fit.r2, f.fit.adj_r2,
                    f.fit.pred_r2, f.anova.front().p, f.fit.pred_r2_warning ? " (pred R² warning)" : "");
  }
  std::vector<double> slice(s.factors.size(), 0.0);
  poll(an.run);
  if (s.optimize) slice = optimisation(an, fits);
  for (std::size_t r = 0; r < fits.size(); ++r) {
    poll(an.run);
    for (auto& p : regression_svgs(fits[r], d, static_cast<int>(r), s, slice, s.optimize)) an.svgs.push_back(p);
  }
}

}  // namespace

report::StudyResult analyze(const AnalyzeSpec& s, const Data& d, const std::string& id, const RunOptions& run,
                            io::Sink& files) {
  poll(run);
  const std::string title = s.title.empty() ? fmt::format("doe analyze ({})", s.method) : s.title;
  Analysis an{
      s, d, run, {{"method", s.method}, {"data", s.data_name}, {"runs", d.x.rows()}, {"factors", factors_json(s)}}};
  an.sec = report::Section(id, title);
  if (s.method == "range")
    range_method(an);
  else
    regression_method(an);
  an.j["responses"] = an.responses;

  // The audit of the paper's printed figures.
  if (!s.paper.empty()) {
    const Audit a = make_audit(s.paper, an.j, s.paper_source);
    an.j["audit"] = a.to_json();
    an.sec.heading("Audit against the paper", 4);
    an.sec.audit(a);
    an.csvs.emplace_back("audit.csv", a.to_table());
    an.text += "audit: " + a.brief() + "\n";
  }
  for (const auto& [name, svg] : an.svgs) an.sec.figure(svg, name);
  poll(run);  // an interrupted analysis writes nothing
  for (const auto& [name, table] : an.csvs) files.csv(name, table);
  for (const auto& [name, svg] : an.svgs) files.svg(name, svg);
  report::StudyResult res;
  res.json = an.j;
  res.text = an.text;
  res.section = an.sec;
  return res;
}

}  // namespace tdk::doe
