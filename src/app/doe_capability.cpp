// The `doe` capability: `tdk doe plan` (a design as a run sheet) and `tdk doe analyze` (range
// analysis, response-surface regression, desirability optimisation).
#include <cmath>

#include <fmt/format.h>

#include "capabilities.hpp"
#include "tdk/doe/analyze.hpp"
#include "tdk/doe/catalogue.hpp"
#include "tdk/doe/plan_study.hpp"
#include "tdk/doe/study.hpp"
#include "tdk/io/output.hpp"

namespace tdk::app {

namespace {

VerbResult run_analyze(VerbContext& ctx) {
  const doe::AnalyzeSpec s = doe::parse_analyze(ctx.study.root(), ctx.study, ctx.inv.options);
  ctx.study.finish();  // every key checked before anything runs or is written
  const doe::Data d = doe::read_data(s);
  const std::string id = "doe-" + (ctx.inv.study ? ctx.inv.study->stem().string() : std::string("analyze"));
  return verb_result(doe::analyze(s, d, id, ctx.inv.run, ctx.out));
}

VerbResult run_plan(VerbContext& ctx) {
  const doe::PlanSpec p = doe::parse_plan(ctx.study.root());
  ctx.study.finish();
  const doe::PlanResult r = doe::make_plan(p, ctx.study.file(), ctx.inv.run.seed);
  return verb_result(doe::present_plan(p, r, ctx.inv.run.seed, ctx.out));
}

}  // namespace

Capability make_doe_capability() {
  Capability c;
  c.name = "doe";
  c.help =
      "Design and analysis of experiments: orthogonal arrays, factorials, Box-Behnken, central composite; "
      "range analysis, response-surface regression, desirability optimisation";
  c.report_title =
      "Experiments: the L9 range analysis of the cam end-effector paper (Cui et al. 2022) and the Box-Behnken response "
      "surface of the feeding-device paper (Hu et al. 2022)";
  c.verbs.push_back(
      Verb{.name = "plan",
           .help = "Write a design as a run sheet (standard order, randomised run order, coded and actual levels)",
           .flags = {key_flag("design",
                              "L4 L8 L9 L12 L16 L16_4 L18 L25 L27 | factorial | fractional | box_behnken | ccd | "
                              "plackett_burman | ofat"),
                     list_flag("factors", "factor names (A,B,C)"),
                     list_flag("units", "unit of each factor's actual values (mm,mm,deg)"),
                     list_flag("low", "actual value of each factor at coded -1 (5,45,80)"),
                     list_flag("high", "actual value of each factor at coded +1"),
                     list_flag("generators", "fractional factorial generators, e.g. D=ABC,E=-ABD"),
                     key_flag("centre_points",
                              "centre points (Box-Behnken default 3/3/6/6/6 for 3..7 factors; CCD default 6)"),
                     key_flag("ccd_type", "circumscribed | inscribed | face_centred"),
                     key_flag("alpha", "CCD axial distance in coded units (0: rotatable, (2^k)^(1/4))"),
                     list_flag("responses", "response column names (left empty on the sheet)"),
                     switch_flag("randomize",
                                 "randomise the run order with --seed (default; --randomize=false keeps "
                                 "the standard order)")},
           .body = run_plan});
  c.verbs.push_back(
      Verb{.name = "analyze",
           .help = "Analyse a filled-in run sheet or any CSV: range analysis (orthogonal arrays) or response-surface "
                   "regression, ANOVA, fit statistics, desirability optimisation",
           .flags = {key_flag("method", "regression | range"), key_flag("data", "CSV with factor and response columns"),
                     list_flag("factors", "factor column names"),
                     list_flag("names", "names used in term names (default: the column names)"),
                     list_flag("units", "units of the factors' actual values"),
                     list_flag("responses", "response column names"),
                     switch_flag("coded", "the factor columns hold coded values (-1..1); else give low/high"),
                     list_flag("low", "actual value of each factor at coded -1"),
                     list_flag("high", "actual value of each factor at coded +1"),
                     key_flag("design",
                              "check the data's levels against a design: L9.., box_behnken, factorial, face_centred"),
                     key_flag("model", "linear | 2fi | quadratic"),
                     key_flag("ss", "partial (Type III, default) | sequential (Type I)"),
                     key_flag("alpha", "significance level of intervals (default 0.05)"),
                     list_flag("pool", "range method: factors pooled into the error of the OA ANOVA"),
                     option_flag("goal",
                                 "optimise: RESPONSE=max|min|target|in_range|none, comma separated; bounds with "
                                 "--set optimize.RESPONSE.lower=.. / upper=.. / target=.. / weight=.. / importance=..",
                                 "GOALS")},
           .body = run_analyze});
  c.demo = {{"analyze", "seed001_l9_range.toml", "seed001_l9_range"}, {"analyze", "seed003_bbd.toml", "seed003_bbd"}};
  return c;
}

}  // namespace tdk::app
