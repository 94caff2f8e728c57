#include "tdk/doe/study.hpp"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/io/csv.hpp"

namespace tdk::doe {

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::vector<std::string> name_list(io::Section& s, const std::string& key,
                                   std::optional<std::vector<std::string>> def) {
  std::vector<std::string> out;
  for (const auto& e : s.strings(key, std::move(def))) {
    if (e.empty()) {  // an empty entry (a dimensionless factor's unit) stays
      out.emplace_back();
      continue;
    }
    std::size_t start = 0;
    while (start <= e.size()) {
      const auto comma = e.find(',', start);
      std::string part = e.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto a = part.find_first_not_of(' '), b = part.find_last_not_of(' ');
      if (a != std::string::npos) out.push_back(part.substr(a, b - a + 1));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return out;
}

void require_unique(io::Section& s, const std::string& key, const std::vector<std::string>& names) {
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (names[i] == names[j]) {
        s.problem(key, fmt::format("'{}' is given twice (entries {} and {})", excerpt(names[i]), j + 1, i + 1),
                  "each name once");
        break;
      }
}

namespace {

Goal parse_goal_word(const std::string& w, bool& ok) {
  ok = true;
  if (w == "maximize" || w == "max") return doe::Goal::kMaximize;
  if (w == "minimize" || w == "min") return doe::Goal::kMinimize;
  if (w == "target") return doe::Goal::kTarget;
  if (w == "in_range" || w == "range") return doe::Goal::kInRange;
  if (w == "none") return doe::Goal::kNone;
  ok = false;
  return doe::Goal::kNone;
}

}  // namespace

std::string factor_display(const AnalyzeSpec& s, std::size_t i) {
  for (const std::vector<std::string>* keys : {&s.factors, &s.names})
    if (i < keys->size())
      if (auto it = s.display.find((*keys)[i]); it != s.display.end()) return it->second;
  const std::string& n = i < s.names.size() ? s.names[i] : s.factors[i];
  return i < s.units.size() && !s.units[i].empty() ? fmt::format("{} ({})", n, s.units[i]) : n;
}

std::string response_display(const AnalyzeSpec& s, const std::string& name) {
  if (auto it = s.display.find(name); it != s.display.end()) return it->second;
  static const std::vector<std::pair<std::string, std::string>> units = {
      {"_percent", "%"}, {"_mm_per_s", "mm/s"}, {"_mm", "mm"}, {"_deg", "deg"}, {"_N", "N"},
      {"_s", "s"},       {"_g", "g"},           {"_kg", "kg"}, {"_MPa", "MPa"}, {"_kPa", "kPa"}};
  for (const auto& [suf, u] : units)
    if (name.size() > suf.size() && name.compare(name.size() - suf.size(), suf.size(), suf) == 0)
      return fmt::format("{} ({})", name.substr(0, name.size() - suf.size()), u);
  return name;
}

AnalyzeSpec parse_analyze(io::Section root, const io::Study& st, const std::map<std::string, std::string>& options) {
  AnalyzeSpec s;
  s.title = root.string("title", "");
  s.method = root.choice("method", {"regression", "range"}, s.method);
  s.data_name = root.string("data");
  if (!s.data_name.empty()) {
    std::filesystem::path p(s.data_name);
    // Relative paths resolve against the study file's folder, else the working folder.
    if (p.is_relative() && !st.file().empty() && std::filesystem::exists(st.base_dir() / p)) p = st.base_dir() / p;
    s.data = p;
    if (!std::filesystem::exists(p)) root.problem("data", fmt::format("data file '{}' not found", s.data_name));
  }
  s.factors = name_list(root, "factors", std::nullopt);
  s.responses = name_list(root, "responses", std::nullopt);
  require_unique(root, "factors", s.factors);
  require_unique(root, "responses", s.responses);
  s.names = name_list(root, "names", s.factors);
  s.units = name_list(root, "units", std::vector<std::string>(s.factors.size(), ""));
  if (s.names.size() != s.factors.size())
    root.problem("names", fmt::format("needs one name per factor ({}), has {}", s.factors.size(), s.names.size()));
  if (s.units.size() != s.factors.size())
    root.problem("units", fmt::format("needs one unit per factor ({}), has {}", s.factors.size(), s.units.size()));
  {
    io::Section disp = root.section("display");
    for (const auto& key : disp.keys()) {
      const bool known = std::find(s.factors.begin(), s.factors.end(), key) != s.factors.end() ||
                         std::find(s.names.begin(), s.names.end(), key) != s.names.end() ||
                         std::find(s.responses.begin(), s.responses.end(), key) != s.responses.end();
      s.display[key] = disp.string(key);
      if (!known) disp.problem(key, "not a factor, factor name or response of this study");
    }
  }
  s.coded = root.boolean("coded", s.method == "range");
  const bool need_range = s.method == "regression" && !s.coded;
  const std::size_t nf = s.factors.size();
  if (need_range || root.has("low") || root.has("high")) {
    s.low = root.numbers("low", std::nullopt, {}, nf, nf);
    s.high = root.numbers("high", std::nullopt, {}, nf, nf);
    for (std::size_t i = 0; i < std::min(s.low.size(), s.high.size()); ++i)
      if (!(s.high[i] > s.low[i]))
        root.problem("high", fmt::format("high[{}] = {:g} must exceed low[{}] = {:g}", i, s.high[i], i, s.low[i]));
  }
  s.design = root.string("design", "");
  const std::string model = root.choice("model", {"linear", "2fi", "quadratic"}, "quadratic");
  s.order = model == "linear" ? doe::ModelOrder::kLinear
            : model == "2fi"  ? doe::ModelOrder::kTwoFi
                              : doe::ModelOrder::kQuadratic;
  s.ss = root.choice("ss", {"partial", "sequential"}, "partial") == "partial" ? doe::SsType::kPartial
                                                                              : doe::SsType::kSequential;
  s.alpha = root.number("alpha", s.alpha, io::Bounds::open(0.0, 1.0));
  s.pool = name_list(root, "pool", std::vector<std::string>{});
  for (const auto& p : s.pool)
    if (std::find(s.factors.begin(), s.factors.end(), p) == s.factors.end())
      root.problem("pool", fmt::format("'{}' is not one of the factors", p));

  // S/N ratio and replicate columns per response.
  io::Section sn = root.section("sn");
  for (const auto& k : sn.keys()) {
    s.sn[k] = sn.choice(k, {"smaller", "larger", "nominal"});
    if (std::find(s.responses.begin(), s.responses.end(), k) == s.responses.end())
      sn.problem(k, fmt::format("'{}' is not one of the responses", k));
  }
  io::Section rep = root.section("replicates");
  for (const auto& k : rep.keys()) s.replicates[k] = name_list(rep, k, std::nullopt);

  // Optimisation goals: [optimize.<response>] tables, or --goal "Y1=max,Y2=min".
  io::Section opt = root.section("optimize");
  s.optimize = root.has("optimize") || options.count("goal");
  s.confirmation_runs = static_cast<int>(opt.integer("confirmation_runs", s.confirmation_runs, 1, 1000000));
  s.compare_default_bounds = opt.boolean("compare_default_bounds", s.compare_default_bounds);
  std::map<std::string, std::string> goal_words;
  if (auto g = options.find("goal"); g != options.end()) {
    std::size_t start = 0;
    const std::string& t = g->second;
    while (start < t.size()) {
      const auto comma = t.find(',', start);
      const std::string item = t.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto eq = item.find('=');
      if (eq == std::string::npos)
        throw InputError(Problem{"command line --goal", 0, 0, "goal", fmt::format("'{}' is not RESPONSE=GOAL", item),
                                 "e.g. --goal Y1=max,Y2=min"});
      goal_words[item.substr(0, eq)] = item.substr(eq + 1);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  if (s.optimize) {
    for (const auto& r : s.responses) {
      io::Section gs = opt.section(r);
      GoalSpec g;
      g.goal.response = r;
      std::string word = goal_words.count(r) ? goal_words[r] : gs.string("goal", "maximize");
      bool ok = true;
      g.goal.goal = parse_goal_word(word, ok);
      if (!ok)
        gs.problem("goal", fmt::format("unknown goal '{}'", word), "maximize, minimize, target, in_range or none");
      g.has_lower = gs.has("lower");
      g.has_upper = gs.has("upper");
      g.goal.lower = gs.number("lower", 0.0);
      g.goal.upper = gs.number("upper", 0.0);
      g.goal.target = gs.number("target", 0.0);
      if (g.goal.goal == doe::Goal::kTarget && !gs.has("target")) gs.problem("target", "a target goal needs `target`");
      g.goal.weight = gs.number("weight", g.goal.weight, io::Bounds::closed(0.1, 10.0));
      g.goal.weight_high = gs.number("weight_high", g.goal.weight, io::Bounds::closed(0.1, 10.0));
      g.goal.importance = static_cast<int>(gs.integer("importance", g.goal.importance, 1, 5));
      s.goals.push_back(g);
    }
    for (const auto& [r, w] : goal_words)
      if (std::find(s.responses.begin(), s.responses.end(), r) == s.responses.end())
        throw InputError(
            Problem{"command line --goal", 0, 0, "goal", fmt::format("'{}' is not one of the responses", r), ""});
  }

  // The paper's printed figures, for the audit.
  s.paper_source = root.string("paper_source", "");
  for (auto& p : root.sections("paper")) {
    PaperFigure f;
    f.result = p.string("result");
    f.quantity = p.string("quantity", f.result);
    f.id = p.string("id", f.result);
    f.unit = p.string("unit", "");
    f.reason = p.string("reason", "");
    f.text = p.string("text", "");
    if (p.has("value")) f.value = p.number("value");
    if (p.has("below")) f.below = p.number("below");
    if (p.has("tolerance")) f.tolerance = p.number("tolerance", std::nullopt, io::Bounds::non_negative());
    if (!f.value && !f.below) p.problem("value", "a paper figure needs `value` (or `below` for '< x')");
    s.paper.push_back(f);
  }
  return s;
}

Data read_data(const AnalyzeSpec& s) {
  const io::CsvData csv = io::read_csv(s.data);
  const std::string file = s.data_name.empty() ? s.data.string() : s.data_name;
  Data d;
  const auto n = static_cast<Eigen::Index>(csv.row_count());
  const auto k = static_cast<Eigen::Index>(s.factors.size());
  if (n == 0) throw InputError(Problem{file, 0, 0, "", "the data file has no rows", ""});
  // Every column first (each throws naming file and column, or row and column of a bad cell).
  std::vector<Problem> problems;
  for (const auto& c : s.factors)
    if (!csv.has_column(c)) problems.push_back(Problem{file, 1, 0, "column " + c, "missing factor column", ""});
  for (const auto& r : s.responses)
    if (!csv.has_column(r) && !s.replicates.count(r))
      problems.push_back(Problem{file, 1, 0, "column " + r, "missing response column", ""});
  if (!problems.empty()) {
    std::string have;
    for (const auto& h : csv.header) have += (have.empty() ? "" : ", ") + h;
    for (auto& p : problems) p.hint = "the file has: " + have;
    throw InputError(problems);
  }
  d.x.resize(n, k);
  for (Eigen::Index c = 0; c < k; ++c) {
    const auto v = csv.numbers(s.factors[static_cast<std::size_t>(c)]);
    for (Eigen::Index r = 0; r < n; ++r) d.x(r, c) = v[static_cast<std::size_t>(r)];
  }
  for (const auto& r : s.responses) {
    Eigen::VectorXd y(n);
    std::vector<std::vector<double>> reps(static_cast<std::size_t>(n));
    if (auto it = s.replicates.find(r); it != s.replicates.end()) {
      // The response is the mean of its replicate columns; S/N uses the replicates.
      std::vector<std::vector<double>> cols;
      for (const auto& c : it->second) cols.push_back(csv.numbers(c));
      for (Eigen::Index i = 0; i < n; ++i) {
        double m = 0;
        for (const auto& c : cols) {
          reps[static_cast<std::size_t>(i)].push_back(c[static_cast<std::size_t>(i)]);
          m += c[static_cast<std::size_t>(i)];
        }
        y(i) = m / static_cast<double>(cols.size());
      }
    } else {
      const auto v = csv.numbers(r);
      for (Eigen::Index i = 0; i < n; ++i) {
        y(i) = v[static_cast<std::size_t>(i)];
        reps[static_cast<std::size_t>(i)] = {y(i)};
      }
    }
    d.y.push_back(y);
    d.reps.push_back(reps);
  }

  // Coded units: from the actual low/high, or as given.
  if (!s.low.empty()) {
    for (Eigen::Index c = 0; c < k; ++c) {
      d.centre.push_back(0.5 * (s.low[static_cast<std::size_t>(c)] + s.high[static_cast<std::size_t>(c)]));
      d.half.push_back(0.5 * (s.high[static_cast<std::size_t>(c)] - s.low[static_cast<std::size_t>(c)]));
    }
    if (s.method == "regression" && !s.coded)
      for (Eigen::Index c = 0; c < k; ++c)
        d.x.col(c) = (d.x.col(c).array() - d.centre[static_cast<std::size_t>(c)]) / d.half[static_cast<std::size_t>(c)];
  }

  // The levels the design has: a factor at any other level is an input error naming row and column.
  std::vector<std::set<long long>> allowed(static_cast<std::size_t>(k));
  if (!s.design.empty()) {
    std::optional<doe::Design> des;
    try {
      if (s.design == "box_behnken")
        des = doe::box_behnken(static_cast<int>(std::max<Eigen::Index>(k, 3)), 1);
      else if (s.design == "factorial")
        des = doe::full_factorial(static_cast<int>(k));
      else if (s.design == "face_centred")
        des = doe::central_composite(static_cast<int>(k), doe::CcdType::kFaceCentred, 1, 1);
      else
        des = doe::orthogonal_array(s.design);
    } catch (const std::invalid_argument& e) {
      throw InputError(Problem{s.data_name, 0, 0, "design", e.what(),
                               "an array name (L4 .. L27), box_behnken, factorial or face_centred"});
    }
    if (des->cols() < k)
      throw InputError(Problem{file, 0, 0, "design",
                               fmt::format("{} has {} columns, but {} factors are given", des->name, des->cols(), k),
                               ""});
    for (Eigen::Index c = 0; c < k; ++c)
      for (Eigen::Index r = 0; r < des->coded.rows(); ++r)
        allowed[static_cast<std::size_t>(c)].insert(std::llround(des->coded(r, c) * 1e6));
    for (Eigen::Index r = 0; r < n; ++r)
      for (Eigen::Index c = 0; c < k; ++c)
        if (!allowed[static_cast<std::size_t>(c)].count(std::llround(d.x(r, c) * 1e6))) {
          std::string lv;
          for (long long a : allowed[static_cast<std::size_t>(c)])
            lv += fmt::format("{}{:g}", lv.empty() ? "" : ", ", a / 1e6);
          throw InputError(Problem{file, csv.line_of_row[static_cast<std::size_t>(r)],
                                   static_cast<int>(csv.column(s.factors[static_cast<std::size_t>(c)])) + 1,
                                   fmt::format("row {}, column {}", r + 1, s.factors[static_cast<std::size_t>(c)]),
                                   fmt::format("value {:g}{} is not a level of {} (levels: {})", d.x(r, c),
                                               s.coded || s.method == "range" ? "" : " (coded)", des->name, lv),
                                   ""});
        }
  }
  return d;
}

namespace {
const nlohmann::json* lookup(const nlohmann::json& j, const std::string& path) {
  const nlohmann::json* cur = &j;
  std::size_t start = 0;
  while (cur && start <= path.size()) {
    const auto slash = path.find('/', start);
    const std::string seg = path.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    const nlohmann::json* next = nullptr;
    if (cur->is_object()) {
      if (cur->contains(seg)) next = &(*cur)[seg];
    } else if (cur->is_array()) {
      for (const auto& e : *cur)
        for (const char* key : {"name", "source", "term", "factor", "response"})
          if (!next && e.is_object() && e.contains(key) && e[key].is_string() && e[key] == seg) next = &e;
      if (!next && !seg.empty() && std::all_of(seg.begin(), seg.end(), ::isdigit)) {
        const auto i = std::stoul(seg);
        if (i < cur->size()) next = &(*cur)[i];
      }
    }
    cur = next;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return cur;
}

// Half a unit of the last printed digit ("2.95" -> 0.005, "29" -> 0.5).
double printed_tolerance(double v, const std::string& text) {
  std::string t = text.empty() ? fmt::format("{:g}", v) : text;
  const auto dot = t.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(t.size() - dot - 1);
  return 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9);
}
}  // namespace

Audit make_audit(const std::vector<PaperFigure>& figs, const nlohmann::json& result, const std::string& source) {
  Audit a;
  a.source = source;
  for (const auto& f : figs) {
    const nlohmann::json* v = lookup(result, f.result);
    if (!v || !v->is_number()) throw RuntimeError(fmt::format("audit: no number at '{}' in the result", f.result));
    const double c = v->get<double>();
    AuditRow row;
    if (f.below) {
      row.id = f.id;
      row.quantity = f.quantity;
      row.unit = f.unit;
      row.computed = c;
      row.paper_text = f.text.empty() ? fmt::format("< {:g}", *f.below) : f.text;
      row.verdict = c < *f.below ? Verdict::kAgrees : Verdict::kDiffers;
      row.reason = f.reason;
    } else {
      const double tol = f.tolerance ? *f.tolerance : printed_tolerance(*f.value, f.text);
      row = audit_compare(f.id, f.quantity, f.unit, *f.value, c, tol, f.reason);
      row.paper_text = f.text;
    }
    if (row.reason.empty())
      row.reason =
          row.verdict == Verdict::kAgrees ? "agrees at the printed precision" : "differs beyond the printed precision";
    a.add(row);
  }
  return a;
}

}  // namespace tdk::doe
