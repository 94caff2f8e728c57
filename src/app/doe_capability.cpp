// The `doe` capability: `tdk doe plan` (a design as a run sheet) and `tdk doe analyze` (range
// analysis, response-surface regression, desirability optimisation).
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "doe_study.hpp"
#include "tdk/io/output.hpp"

namespace tdk::app {

namespace doe_detail {
VerbResult run_analyze(const Invocation& inv);
}

namespace {

using nlohmann::json;

VerbResult run_plan(const Invocation& inv) {
  const auto t0 = std::chrono::steady_clock::now();
  io::Study st = load_study(inv);
  io::Section root = st.root();
  std::vector<std::string> allowed = doe::orthogonal_array_names();
  for (const char* d : {"factorial", "fractional", "box_behnken", "ccd"}) allowed.emplace_back(d);
  const std::string kind = root.choice("design", allowed);
  const auto factors = doe_detail::name_list(root, "factors", std::nullopt);
  const std::size_t k = factors.size();
  const auto units = doe_detail::name_list(root, "units", std::vector<std::string>(k, ""));
  const auto responses = doe_detail::name_list(root, "responses", std::vector<std::string>{"response"});
  const auto low = root.numbers("low", std::vector<double>(k, -1.0), {}, k, k);
  const auto high = root.numbers("high", std::vector<double>(k, 1.0), {}, k, k);
  const auto generators = doe_detail::name_list(root, "generators", std::vector<std::string>{});
  const int centre = static_cast<int>(root.integer("centre_points", -1, -1, 1000));
  const std::string ccd_type = root.choice("ccd_type", {"circumscribed", "inscribed", "face_centred"}, "circumscribed");
  const double alpha = root.number("alpha", 0.0, io::Bounds::non_negative());
  const bool randomize = root.boolean("randomize", true);
  io::Section lv = root.section("levels");
  std::vector<std::vector<double>> levels(k);
  for (std::size_t i = 0; i < k; ++i)
    if (lv.has(factors[i])) levels[i] = lv.numbers(factors[i]);
  if (units.size() != k) root.problem("units", fmt::format("needs one unit per factor ({}), has {}", k, units.size()));
  if (k == 0) root.problem("factors", "needs at least one factor");
  doe_detail::require_unique(root, "factors", factors);
  doe_detail::require_unique(root, "responses", responses);
  for (std::size_t i = 0; i < std::min(low.size(), high.size()); ++i)
    if (!(high[i] > low[i]))
      root.problem("high", fmt::format("high[{}] = {:g} must exceed low[{}] = {:g}", i, high[i], i, low[i]));
  st.finish();

  // The design.
  doe::Design d;
  try {
    if (kind == "factorial") d = doe::full_factorial(static_cast<int>(k));
    else if (kind == "fractional") d = doe::fractional_factorial(static_cast<int>(k - generators.size()), generators);
    else if (kind == "box_behnken") d = doe::box_behnken(static_cast<int>(k), centre < 0 ? doe::box_behnken_default_centre(static_cast<int>(k)) : centre);
    else if (kind == "ccd")
      d = doe::central_composite(static_cast<int>(k),
                                 ccd_type == "inscribed" ? doe::CcdType::kInscribed
                                 : ccd_type == "face_centred" ? doe::CcdType::kFaceCentred : doe::CcdType::kCircumscribed,
                                 alpha, centre < 0 ? 6 : centre);
    else d = doe::orthogonal_array(kind);
  } catch (const std::invalid_argument& e) {
    throw InputError(Problem{st.file(), 0, 0, "design", e.what(), ""});
  }
  if (static_cast<int>(k) > d.cols())
    throw InputError(Problem{st.file(), 0, 0, "factors", fmt::format("{} has {} columns; {} factors given", d.name, d.cols(), k), ""});
  if (kind == "factorial" || kind == "fractional") {
    if (d.cols() != static_cast<int>(k))
      throw InputError(Problem{st.file(), 0, 0, "generators", "the generators do not match the factor count", ""});
  }
  std::vector<doe::FactorSpec> fs;
  for (std::size_t i = 0; i < k; ++i) {
    doe::FactorSpec f{factors[i], units[i], low[i], high[i], levels[i]};
    if (!levels[i].empty() && d.kind == doe::DesignKind::kOrthogonalArray &&
        static_cast<int>(levels[i].size()) != d.levels[i])
      throw InputError(Problem{st.file(), 0, 0, "levels." + factors[i],
                               fmt::format("{} column {} has {} levels; {} values given", d.name, i + 1, d.levels[i],
                                           levels[i].size()),
                               ""});
    fs.push_back(f);
  }
  const Table sheet = doe::run_sheet(d, fs, responses, inv.run.seed, randomize);

  VerbResult r;
  r.json = {{"design", kind},     {"name", d.name},         {"runs", d.rows()}, {"columns", d.cols()},
            {"levels", d.levels}, {"notes", d.notes},       {"alpha", d.alpha}, {"centre_points", d.centre_points},
            {"seed", inv.run.seed}, {"randomized", randomize}, {"run_sheet", sheet.to_json()}};
  r.text = fmt::format("{}: {} runs{}\n", d.name, d.rows(), randomize ? fmt::format(", run order randomised (seed {})", inv.run.seed) : "");
  r.section = report::Section("doe-plan", "doe plan: " + d.name);
  r.section.paragraph(r.text);
  for (const auto& n : d.notes) r.section.note(n);
  r.section.table(sheet, "run sheet (run order)");
  if (inv.write_files) {
    io::OutputDir out(inv.out_dir, {.bom = inv.bom});
    out.write_csv("run_sheet.csv", sheet);
    r.files = out.files();
  }
  write_standard_files(inv, "doe plan", st, r, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return r;
}

FlagSpec flag(std::string name, std::string help, std::string value_name = "VALUE", bool study_key = true) {
  FlagSpec f;
  f.name = std::move(name);
  f.help = std::move(help);
  f.study_key = study_key;
  f.value_name = std::move(value_name);
  return f;
}

}  // namespace

Capability make_doe_capability() {
  Capability c;
  // Verb{name, help, flags, run}
  c.name = "doe";
  c.help = "Design and analysis of experiments: orthogonal arrays, factorials, Box-Behnken, central composite; "
           "range analysis, response-surface regression, desirability optimisation";
  c.report_title = "Experiments: seed 001 L9 range analysis and seed 003 Box-Behnken response surface";
  c.verbs.push_back(Verb{
      "plan",
      "Write a design as a run sheet (standard order, randomised run order, coded and actual levels)",
      {flag("design", "L4 L8 L9 L12 L16 L16_4 L18 L25 L27 | factorial | fractional | box_behnken | ccd"),
       flag("factors", "factor names, comma separated (A,B,C)"),
       flag("units", "unit of each factor's actual values, comma separated"),
       flag("low", "actual value of each factor at coded -1 (TOML array: [5,45,80])"),
       flag("high", "actual value of each factor at coded +1"),
       flag("generators", "fractional factorial generators, e.g. D=ABC,E=-ABD"),
       flag("centre_points", "centre points (Box-Behnken default 3/3/6/6/6 for 3..7 factors; CCD default 6)"),
       flag("ccd_type", "circumscribed | inscribed | face_centred"),
       flag("alpha", "CCD axial distance in coded units (0: rotatable, (2^k)^(1/4))"),
       flag("responses", "response column names (left empty on the sheet)"),
       flag("randomize", "randomise the run order with --seed (true|false)")},
      run_plan});
  c.verbs.push_back(Verb{
      "analyze",
      "Analyse a filled-in run sheet or any CSV: range analysis (orthogonal arrays) or response-surface regression, "
      "ANOVA, fit statistics, desirability optimisation",
      {flag("method", "regression | range"),
       flag("data", "CSV with factor and response columns", "CSV"),
       flag("factors", "factor column names, comma separated"),
       flag("names", "names used in term names (default: the column names)"),
       flag("units", "units of the factors' actual values"),
       flag("responses", "response column names, comma separated"),
       flag("coded", "the factor columns hold coded values (-1..1); else give low/high (true|false)"),
       flag("low", "actual value of each factor at coded -1 (TOML array)"),
       flag("high", "actual value of each factor at coded +1 (TOML array)"),
       flag("design", "check the data's levels against a design: L9.., box_behnken, factorial, face_centred"),
       flag("model", "linear | 2fi | quadratic"),
       flag("ss", "partial (Type III, default) | sequential (Type I)"),
       flag("alpha", "significance level of intervals (default 0.05)"),
       flag("pool", "range method: factors pooled into the error of the OA ANOVA"),
       flag("goal", "optimise: RESPONSE=max|min|target|in_range|none, comma separated; bounds with "
                "--set optimize.RESPONSE.lower=.. / upper=.. / target=.. / weight=.. / importance=..",
            "GOALS", false)},
      doe_detail::run_analyze});
  c.demo = {{"analyze", "seed001_l9_range.toml", "seed001_l9_range"}, {"analyze", "seed003_bbd.toml", "seed003_bbd"}};
  return c;
}

}  // namespace tdk::app
