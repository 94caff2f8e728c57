#pragma once
// The audit of a paper: each figure the paper prints next to what tdk computes from the paper's own
// equations, the difference and a one-line reason. Every capability's audit uses this one type, and
// the report and the CLI render it one way.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "tdk/core/table.hpp"

namespace tdk {

enum class Verdict {
  kAgrees,   ///< the paper's figure follows from its equations (within the printed precision)
  kDiffers,  ///< it does not; `reason` says why
  kDerived,  ///< the paper gives no figure; tdk's value is shown for reference
  kModel,    ///< a different (better) model than the paper's; both shown
};
const char* to_string(Verdict v);

struct AuditRow {
  std::string id;               ///< stable identifier, e.g. "cam.pressure_angle_max"
  std::string quantity;         ///< what, in words
  std::string unit;             ///< unit of paper and computed values ("mm", "deg", "" for none)
  std::optional<double> paper;  ///< the paper's printed figure (none if the paper prints none)
  double computed = 0.0;        ///< tdk's value from the equations
  Verdict verdict = Verdict::kAgrees;
  std::string reason;      ///< one line: why they differ, or where it comes from
  std::string paper_text;  ///< the paper's figure as printed, when it is not a single number

  /// computed − paper, or NaN without a paper figure.
  double difference() const;
  /// (computed − paper)/|paper| in percent, or NaN.
  double difference_percent() const;
};

/// Builds a row; the verdict is kAgrees when |computed − paper| <= tolerance, kDiffers otherwise.
AuditRow audit_compare(std::string id, std::string quantity, std::string unit, double paper, double computed,
                       double tolerance, std::string reason);

struct Audit {
  std::string source;  ///< e.g. "Cui et al. 2022, Table 2"
  std::vector<AuditRow> rows;

  Audit& add(AuditRow row) {
    rows.push_back(std::move(row));
    return *this;
  }
  const AuditRow* find(const std::string& id) const;
  std::size_t count(Verdict v) const;
  nlohmann::json to_json() const;
  /// Columns: id, quantity, unit, paper, computed, difference, difference_percent, verdict, reason.
  Table to_table() const;
  /// Fixed-width text for the terminal.
  std::string to_text() const;
  /// One line: "46 agree, 2 differ: <id> (paper 14.76, tdk 17.91 N·mm, +3.15), ..." naming every
  /// difference with its sign.
  std::string brief() const;
};

}  // namespace tdk
