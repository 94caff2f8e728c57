// `tdk doe plan`: the study's design as a run sheet.
#include "tdk/doe/plan_study.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/doe/run_sheet.hpp"
#include "tdk/doe/study.hpp"

namespace tdk::doe {

PlanSpec parse_plan(io::Section root) {
  PlanSpec p;
  DesignChoice& c = p.choice;
  c.kind = root.choice("design", design_kinds());
  p.factors = name_list(root, "factors", std::nullopt);
  const std::size_t k = p.factors.size();
  c.factors = static_cast<int>(k);
  p.units = name_list(root, "units", std::vector<std::string>(k, ""));
  p.responses = name_list(root, "responses", std::vector<std::string>{"response"});
  p.low = root.numbers("low", std::vector<double>(k, -1.0), {}, k, k);
  p.high = root.numbers("high", std::vector<double>(k, 1.0), {}, k, k);
  c.generators = name_list(root, "generators", std::vector<std::string>{});
  c.centre_points = static_cast<int>(root.integer("centre_points", -1, -1, 1000));
  c.ccd_type = root.choice("ccd_type", {"circumscribed", "inscribed", "face_centred"}, "circumscribed");
  c.alpha = root.number("alpha", 0.0, io::Bounds::non_negative());
  c.runs = static_cast<int>(root.integer("runs", 0, 0, 24));
  for (double v : root.numbers("points", std::vector<double>{})) c.points.push_back(static_cast<int>(v));
  if (c.kind == "ofat" && c.points.size() <= 1) c.points.assign(k, c.points.empty() ? 5 : c.points[0]);
  p.randomize = root.boolean("randomize", true);
  io::Section lv = root.section("levels");
  p.levels.resize(k);
  for (std::size_t i = 0; i < k; ++i)
    if (lv.has(p.factors[i])) p.levels[i] = lv.numbers(p.factors[i]);
  if (p.units.size() != k)
    root.problem("units", fmt::format("needs one unit per factor ({}), has {}", k, p.units.size()));
  if (k == 0) root.problem("factors", "needs at least one factor");
  require_unique(root, "factors", p.factors);
  require_unique(root, "responses", p.responses);
  for (std::size_t i = 0; i < std::min(p.low.size(), p.high.size()); ++i)
    if (!(p.high[i] > p.low[i]))
      root.problem("high", fmt::format("high[{}] = {:g} must exceed low[{}] = {:g}", i, p.high[i], i, p.low[i]));
  return p;
}

PlanResult make_plan(const PlanSpec& p, const std::string& file, std::uint64_t seed) {
  const std::size_t k = p.factors.size();
  const std::string& kind = p.choice.kind;
  PlanResult r;
  Design& d = r.design;
  try {
    d = make_design(p.choice);
  } catch (const std::invalid_argument& e) {
    throw InputError(tdk::Problem{file, 0, 0, "design", e.what(), ""});
  }
  if (static_cast<int>(k) > d.cols())
    throw InputError(tdk::Problem{file, 0, 0, "factors",
                                  fmt::format("{} has {} columns; {} factors given", d.name, d.cols(), k), ""});
  if ((kind == "factorial" || kind == "fractional") && d.cols() != static_cast<int>(k))
    throw InputError(tdk::Problem{file, 0, 0, "generators", "the generators do not match the factor count", ""});
  std::vector<FactorSpec> fs;
  for (std::size_t i = 0; i < k; ++i) {
    const auto& lv = p.levels[i];
    if (!lv.empty() && d.kind == DesignKind::kOrthogonalArray && static_cast<int>(lv.size()) != d.levels[i])
      throw InputError(tdk::Problem{
          file, 0, 0, "levels." + p.factors[i],
          fmt::format("{} column {} has {} levels; {} values given", d.name, i + 1, d.levels[i], lv.size()), ""});
    fs.push_back(FactorSpec{p.factors[i], p.units[i], p.low[i], p.high[i], lv});
  }
  r.sheet = run_sheet(d, fs, p.responses, seed, p.randomize);
  return r;
}

report::StudyResult present_plan(const PlanSpec& p, const PlanResult& pr, std::uint64_t seed, io::Sink& files) {
  const Design& d = pr.design;
  report::StudyResult r;
  r.json = {{"design", p.choice.kind},
            {"name", d.name},
            {"runs", d.rows()},
            {"columns", d.cols()},
            {"levels", d.levels},
            {"notes", d.notes},
            {"alpha", d.alpha},
            {"centre_points", d.centre_points},
            {"seed", seed},
            {"randomized", p.randomize},
            {"run_sheet", pr.sheet.to_json()}};
  r.text = fmt::format("{}: {} runs{}\n", d.name, d.rows(),
                       p.randomize ? fmt::format(", run order randomised (seed {})", seed) : "");
  r.section = report::Section("doe-plan", "doe plan: " + d.name);
  r.section.paragraph(r.text);
  for (const auto& n : d.notes) r.section.note(n);
  r.section.table(pr.sheet, "run sheet (run order)");
  files.csv("run_sheet.csv", pr.sheet);
  return r;
}

}  // namespace tdk::doe
