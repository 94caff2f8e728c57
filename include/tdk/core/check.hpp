#pragma once
// Requirement checks: a design limit, the design's value, pass or fail and the margin. Every
// mechanism's verdict table (cam limits, needle fit, feeding windows, planting metrics) uses this.
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "tdk/core/table.hpp"

namespace tdk {

struct Check {
  std::string id;                                           ///< stable identifier, e.g. "needle.root_opening"
  std::string name;                                         ///< in words
  std::string unit;                                         ///< unit of value, bounds and margin as shown ("mm", "deg")
  double value = 0.0;                                       ///< the design's value
  double lower = -std::numeric_limits<double>::infinity();  ///< admissible lower bound
  double upper = std::numeric_limits<double>::infinity();   ///< admissible upper bound
  bool pass = true;
  double margin = 0.0;  ///< distance to the nearest bound, positive inside, negative outside
  std::string note;     ///< the rule, the equation, or why it fails

  std::string bound_text() const;  ///< "≤ 30", "≥ 12.7", "40 … 56.57"
};

/// A check that `value` lies in [lower, upper] (either may be infinite).
Check make_check(std::string id, std::string name, std::string unit, double value, double lower, double upper,
                 std::string note = {});

struct CheckList {
  std::vector<Check> checks;

  CheckList& add(Check c) {
    checks.push_back(std::move(c));
    return *this;
  }
  bool all_pass() const;
  std::size_t failures() const;
  const Check* find(const std::string& id) const;
  nlohmann::json to_json() const;
  /// Columns: id, requirement, unit, value, lower, upper, pass, margin, note.
  Table to_table() const;
  std::string to_text() const;
  /// One line: "6 of 6 requirements met", or "4 of 6 requirements met; not met: <name> = <value>
  /// <unit> (needs <bound>), ..." naming every failure. `what`: the plural noun ("constraints").
  std::string brief(const std::string& what = "requirements") const;
};

}  // namespace tdk
