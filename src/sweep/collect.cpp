#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/io/atomic_file.hpp"
#include "tdk/sweep/runner.hpp"

namespace tdk::sweep {

namespace {

std::string with_unit(const std::string& name, const std::string& unit) {
  if (unit.empty()) return name;
  // Units in headers the way the rest of tdk writes them: "mm/s" -> "mm_per_s", "%" -> "percent".
  std::string u;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    if (unit[i] == '/')
      u += "_per_";
    else if (unit[i] == '%')
      u += "percent";
    else if (unit[i] == ' ')
      u += '_';
    else
      u += unit[i];
  }
  return name + "_" + u;
}

}  // namespace

Collected collect(const Plan& plan, const std::vector<RunSpec>& runs, const std::filesystem::path& out) {
  const SweepSummary st = status(out, runs);
  std::vector<std::string> cols = {"run", "std_order", "replicate", "id", "state", "exit_code"};
  for (const auto& f : plan.factors) cols.push_back(f.name + "_coded");
  for (const auto& f : plan.factors) cols.push_back(with_unit(f.name, f.unit));
  for (const auto& r : plan.responses) cols.push_back(with_unit(r.name, r.unit));
  cols.emplace_back("message");
  Collected c;
  c.table = Table(cols);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<int> found(plan.responses.size(), 0);
  int done = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunSpec& run = runs[i];
    const RunRecord& rec = st.runs[i];
    std::vector<Cell> row = {static_cast<long long>(run.index + 1),     static_cast<long long>(run.std_order),
                             static_cast<long long>(run.replicate + 1), run.id,
                             std::string(to_string(rec.state)),         static_cast<long long>(rec.exit_code)};
    for (double x : run.coded) row.emplace_back(x);
    for (double x : run.actual) row.emplace_back(x);
    std::string message = rec.message;
    bool complete = rec.state == RunState::kDone;
    nlohmann::json summary;
    if (rec.state == RunState::kDone) {
      ++done;
      try {
        summary = nlohmann::json::parse(io::read_file(rec.dir / "summary.json"));
      } catch (const std::exception& e) {
        summary = nlohmann::json::object();
        message = fmt::format("summary.json unreadable: {}", e.what());
      }
    }
    for (std::size_t q = 0; q < plan.responses.size(); ++q) {
      double v = nan;
      if (rec.state == RunState::kDone) {
        const nlohmann::json::json_pointer ptr(plan.responses[q].path);
        if (summary.contains(ptr) && summary.at(ptr).is_number()) {
          v = summary.at(ptr).get<double>();
          ++found[q];
        } else {
          complete = false;
          message +=
              fmt::format("{}{} not a number in summary.json", message.empty() ? "" : "; ", plan.responses[q].path);
        }
      }
      row.emplace_back(v);
    }
    row.emplace_back(message);
    if (complete)
      c.done_rows.push_back(static_cast<int>(c.table.size()));
    else if (rec.state == RunState::kDone)
      ++c.missing;
    c.table.add_row(std::move(row));
  }
  // A path that no finished run has is a mistake in the plan, not in the runs.
  std::vector<Problem> problems;
  for (std::size_t q = 0; q < plan.responses.size(); ++q)
    if (done > 0 && found[q] == 0)
      problems.push_back(Problem{plan.file, 0, 0, fmt::format("response[{}].path", q),
                                 fmt::format("'{}' is not a number in any run's summary.json", plan.responses[q].path),
                                 "open one run's summary.json and give the JSON pointer of a number"});
  if (!problems.empty()) throw InputError(std::move(problems));
  return c;
}

}  // namespace tdk::sweep
