#include "tdk/sweep/plan.hpp"

#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include "tdk/io/atomic_file.hpp"
#include "tdk/io/csv.hpp"

namespace tdk::sweep {

std::string value_text(double v, bool integer) {
  if (integer) return fmt::format("{}", static_cast<long long>(std::llround(v)));
  // fmt's "{}" is the shortest text that reads back to the same double; a whole number gets ".0"
  // so that a float key stays a TOML float.
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

namespace {

// splitmix64 finaliser: the run seed from its identity, so it does not depend on order or rank.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

Factor parse_factor(io::Section f, const toml::table& base, const std::string& base_name) {
  Factor x;
  x.name = f.string("name");
  x.key = f.string("key");
  x.unit = f.string("unit", "");
  x.integer = f.boolean("integer", false);
  x.levels = f.numbers("levels", std::vector<double>{});
  const bool has_range = f.has("low") || f.has("high");
  if (has_range || x.levels.empty()) {
    x.low = f.number("low");
    x.high = f.number("high");
    if (std::isfinite(x.low) && std::isfinite(x.high) && !(x.high > x.low))
      f.problem("high", fmt::format("high = {:g} must exceed low = {:g}", x.high, x.low));
  } else {
    x.low = *std::min_element(x.levels.begin(), x.levels.end());
    x.high = *std::max_element(x.levels.begin(), x.levels.end());
  }
  for (double v : x.levels)
    if (!std::isfinite(v)) f.problem("levels", "every level must be a finite number");
  if (f.has("base")) x.base = f.number("base");
  if (!x.key.empty() && !base.at_path(x.key))
    f.problem("key", fmt::format("'{}' is not a key of the base study {}", x.key, base_name),
              "write the key into the base study (with its default value) so the plan can vary it");
  return x;
}

// Flattens [set] (nested tables or dotted keys) into overrides; each leaf marked as read.
void flatten_fixed(const toml::table& t, const std::string& prefix, io::Section sec, io::Overrides& out) {
  for (auto&& [k, v] : t) {
    const std::string key(k.str());
    const std::string full = prefix.empty() ? key : prefix + "." + key;
    if (const toml::table* sub = v.as_table()) {
      flatten_fixed(*sub, full, sec.section(key), out);
      continue;
    }
    sec.accept(key);
    std::string text;
    if (const auto* str = v.as_string())
      text = nlohmann::json(str->get()).dump();  // a TOML basic string
    else if (const auto* i = v.as_integer())
      text = std::to_string(i->get());
    else if (const auto* d = v.as_floating_point())
      text = value_text(d->get(), false);
    else if (const auto* b = v.as_boolean())
      text = b->get() ? "true" : "false";
    else {
      sec.problem(key, "a fixed key takes one number, string or boolean");
      continue;
    }
    out.emplace_back(full, text);
  }
}

}  // namespace

Plan load_plan(const std::filesystem::path& file, const io::Overrides& overrides) {
  io::Study st = io::Study::load(file, overrides);
  io::Section root = st.root();
  Plan p;
  p.file = st.file();
  io::Section sw = root.section("sweep", true);
  const std::string study = sw.string("study");
  const std::string command = sw.string("command");
  p.seed = static_cast<std::uint64_t>(sw.integer("seed", 1, 0));
  p.replicates = static_cast<int>(sw.integer("replicates", 1, 1, 10000));
  p.timeout_s = sw.number("timeout_s", 0.0, io::Bounds::non_negative());
  p.max_attempts = static_cast<int>(sw.integer("max_attempts", 2, 1, 100));
  p.cost_factor = sw.string("cost_factor", "");
  p.accept_exit_3 = sw.boolean("accept_exit_3", false);
  const auto sp = command.find(' ');
  if (!command.empty() && (sp == std::string::npos || sp == 0 || sp + 1 >= command.size()))
    sw.problem("command", fmt::format("'{}' is not 'NOUN VERB'", command), "e.g. command = \"feed simulate\"");
  else if (!command.empty()) {
    p.noun = command.substr(0, sp);
    p.verb = command.substr(sp + 1);
  }

  // The base study: it must exist and parse; its keys are what factors may name.
  toml::table base;
  if (!study.empty()) {
    std::filesystem::path b(study);
    if (b.is_relative()) b = st.base_dir() / b;
    p.base_study = std::filesystem::absolute(b).lexically_normal();
    if (!std::filesystem::is_regular_file(p.base_study)) {
      sw.problem("study", fmt::format("base study '{}' not found", p.base_study.string()));
    } else {
      try {
        base = toml::parse_file(p.base_study.string());
      } catch (const toml::parse_error& e) {
        sw.problem("study", fmt::format("base study '{}' does not parse: {} (line {})", p.base_study.string(),
                                        e.description(), e.source().begin.line));
      }
    }
  }

  // The design.
  io::Section d = root.section("design", true);
  std::vector<std::string> kinds = doe::design_kinds();
  kinds.emplace_back("csv");
  p.design_kind = d.choice("kind", kinds);
  p.design.kind = p.design_kind;
  p.design.centre_points = static_cast<int>(d.integer("centre_points", -1, -1, 1000));
  p.design.ccd_type = d.choice("ccd_type", {"circumscribed", "inscribed", "face_centred"}, "circumscribed");
  p.design.alpha = d.number("alpha", 0.0, io::Bounds::closed(0, 10));
  p.design.generators = d.strings("generators", std::vector<std::string>{});
  p.design.runs = static_cast<int>(d.integer("runs", 0, 0, 24));
  const auto points = d.numbers("points", std::vector<double>{});
  const std::string csv = d.string("file", "");
  if (p.design_kind == "csv") {
    if (csv.empty())
      d.problem("file", "a CSV design needs file = \"runs.csv\" (a column per factor name, actual values)");
    std::filesystem::path c(csv);
    if (c.is_relative()) c = st.base_dir() / c;
    p.runs_csv = c;
  }

  // Factors, responses and fixed keys.
  auto fs = root.sections("factor");
  if (fs.empty()) root.problem("factor", "a plan needs at least one [[factor]]");
  std::set<std::string> names, keys;
  for (auto f : fs) {
    Factor x = parse_factor(f, base, study);
    if (!x.name.empty() && !names.insert(x.name).second)
      f.problem("name", fmt::format("factor '{}' is named twice", x.name));
    if (!x.key.empty() && !keys.insert(x.key).second) f.problem("key", fmt::format("key '{}' is varied twice", x.key));
    p.factors.push_back(std::move(x));
  }
  for (double v : points) p.design.points.push_back(static_cast<int>(v));
  if (p.design_kind == "ofat" && p.design.points.empty()) p.design.points.assign(p.factors.size(), 5);
  if (p.design_kind == "ofat" && p.design.points.size() == 1)
    p.design.points.assign(p.factors.size(), p.design.points[0]);
  p.design.factors = static_cast<int>(p.factors.size());
  for (auto r : root.sections("response")) {
    Response x{r.string("name"), r.string("path"), r.string("unit", "")};
    if (!x.path.empty() && x.path.front() != '/')
      r.problem("path", fmt::format("'{}' is not a JSON pointer", x.path),
                "start it with '/', e.g. \"/fates/picked/percent/mean\"");
    if (!x.name.empty() && !names.insert(x.name).second) r.problem("name", fmt::format("'{}' is named twice", x.name));
    p.responses.push_back(std::move(x));
  }
  // [set]: keys every run overrides alike, written as `--set key=value` with the value's TOML text.
  if (root.has("set")) {
    const toml::table plan_toml = toml::parse_file(file.string());
    if (const toml::table* t = plan_toml["set"].as_table()) flatten_fixed(*t, "", root.section("set"), p.fixed);
  }
  if (!p.cost_factor.empty() && !names.count(p.cost_factor))
    sw.problem("cost_factor", fmt::format("'{}' is not a factor", p.cost_factor));

  // A design that cannot hold the factors is an input error at the design key.
  if (p.design_kind != "csv" && !p.factors.empty()) {
    try {
      const doe::Design des = doe::make_design(p.design);
      if (des.cols() < static_cast<int>(p.factors.size()))
        d.problem("kind", fmt::format("{} has {} columns, {} factors given", des.name, des.cols(), p.factors.size()));
      for (std::size_t i = 0; i < p.factors.size(); ++i)
        if (!p.factors[i].levels.empty() && des.kind == doe::DesignKind::kOrthogonalArray &&
            static_cast<int>(p.factors[i].levels.size()) != des.levels[i])
          fs[i].problem("levels", fmt::format("{} column {} has {} levels; {} values given", des.name, i + 1,
                                              des.levels[i], p.factors[i].levels.size()));
    } catch (const std::invalid_argument& e) {
      d.problem("kind", e.what());
    }
  }
  st.finish();
  return p;
}

namespace {

// The design's rows as (coded, actual) pairs.
void design_rows(const Plan& p, std::vector<std::vector<double>>& coded, std::vector<std::vector<double>>& actual) {
  const std::size_t k = p.factors.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Explicit points (a CSV of actual values, or rows a program built): coded from the factor ranges.
  auto add_point = [&](std::vector<double> a) {
    std::vector<double> c(k, nan);
    for (std::size_t i = 0; i < k; ++i) {
      const double half = 0.5 * (p.factors[i].high - p.factors[i].low);
      if (half > 0) c[i] = (a[i] - 0.5 * (p.factors[i].high + p.factors[i].low)) / half;
    }
    coded.push_back(std::move(c));
    actual.push_back(std::move(a));
  };
  if (p.design_kind == "csv") {
    const io::CsvData c = io::read_csv(p.runs_csv);
    std::vector<std::vector<double>> cols;
    for (const auto& f : p.factors) cols.push_back(c.numbers(f.name));
    const std::size_t n = cols.empty() ? 0 : cols.front().size();
    for (std::size_t r = 0; r < n; ++r) {
      std::vector<double> a(k);
      for (std::size_t i = 0; i < k; ++i) a[i] = cols[i][r];
      add_point(std::move(a));
    }
    return;
  }
  if (p.design_kind == "points") {
    for (const auto& row : p.points) add_point(row);
    return;
  }
  const doe::Design d = doe::make_design(p.design);
  for (int r = 0; r < d.rows(); ++r) {
    std::vector<double> c(k), a(k);
    for (std::size_t i = 0; i < k; ++i) {
      const Factor& f = p.factors[i];
      const double x = d.coded(r, static_cast<Eigen::Index>(i));
      if (d.kind == doe::DesignKind::kOrthogonalArray) {
        // Levels 1..s: the listed values, else equally spaced over [low, high].
        const int s = d.levels[i];
        const int lv = static_cast<int>(std::lround(x));
        a[i] = !f.levels.empty() ? f.levels[static_cast<std::size_t>(lv - 1)]
                                 : (s > 1 ? f.low + (f.high - f.low) * (lv - 1) / (s - 1) : f.low);
        c[i] = s > 1 ? -1.0 + 2.0 * (lv - 1) / (s - 1) : 0.0;
      } else {
        const double centre = 0.5 * (f.low + f.high), half = 0.5 * (f.high - f.low);
        c[i] = x;
        a[i] = (x == 0.0 && f.base) ? *f.base : centre + half * x;
      }
      if (f.integer) a[i] = std::round(a[i]);
    }
    coded.push_back(std::move(c));
    actual.push_back(std::move(a));
  }
}

}  // namespace

std::vector<RunSpec> expand(const Plan& p) {
  std::vector<std::vector<double>> coded, actual;
  design_rows(p, coded, actual);
  const std::string base_text = io::read_file(p.base_study);
  std::size_t cost_col = p.factors.size();
  for (std::size_t i = 0; i < p.factors.size(); ++i)
    if (p.factors[i].name == p.cost_factor) cost_col = i;
  std::vector<RunSpec> runs;
  for (std::size_t r = 0; r < actual.size(); ++r) {
    for (int rep = 0; rep < p.replicates; ++rep) {
      RunSpec s;
      s.index = static_cast<int>(runs.size());
      s.std_order = static_cast<int>(r) + 1;
      s.replicate = rep;
      s.coded = coded[r];
      s.actual = actual[r];
      s.overrides = p.fixed;
      for (std::size_t i = 0; i < p.factors.size(); ++i)
        s.overrides.emplace_back(p.factors[i].key, value_text(actual[r][i], p.factors[i].integer));
      // Identity: everything that decides the run's result (the base study's text, the command,
      // every override, the replicate and the plan seed), and nothing else (not the order or rank).
      std::string in =
          fmt::format("{}\n{} {}\nseed {}\nrow {}\nreplicate {}\n", base_text, p.noun, p.verb, p.seed, r, rep);
      for (const auto& [k, v] : s.overrides) in += k + "=" + v + "\n";
      const std::uint64_t h = io::fnv1a64(in);
      s.id = fmt::format("{:016x}", h);
      s.seed = mix(h) >> 1;  // below 2^63, so it prints as a positive TOML integer and CLI flag
      s.cost = cost_col < p.factors.size() ? actual[r][cost_col] : 0.0;
      runs.push_back(std::move(s));
    }
  }
  return runs;
}

}  // namespace tdk::sweep
