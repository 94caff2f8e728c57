#include "tdk/core/audit.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "tdk/core/text.hpp"

namespace tdk {

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kAgrees: return "agrees";
    case Verdict::kDiffers: return "differs";
    case Verdict::kDerived: return "derived";
    case Verdict::kModel: return "model difference";
  }
  return "unknown";
}

double AuditRow::difference() const { return paper ? computed - *paper : std::numeric_limits<double>::quiet_NaN(); }

double AuditRow::difference_percent() const {
  if (!paper || *paper == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return 100.0 * (computed - *paper) / std::fabs(*paper);
}

AuditRow audit_compare(std::string id, std::string quantity, std::string unit, double paper, double computed,
                       double tolerance, std::string reason) {
  AuditRow r;
  r.id = std::move(id);
  r.quantity = std::move(quantity);
  r.unit = std::move(unit);
  r.paper = paper;
  r.computed = computed;
  r.verdict = std::fabs(computed - paper) <= tolerance ? Verdict::kAgrees : Verdict::kDiffers;
  r.reason = std::move(reason);
  return r;
}

const AuditRow* Audit::find(const std::string& id) const {
  for (const auto& r : rows)
    if (r.id == id) return &r;
  return nullptr;
}

std::size_t Audit::count(Verdict v) const {
  std::size_t n = 0;
  for (const auto& r : rows) n += r.verdict == v;
  return n;
}

namespace {
nlohmann::json num_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json Audit::to_json() const {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json o;
    o["id"] = r.id;
    o["quantity"] = r.quantity;
    o["unit"] = r.unit;
    o["paper"] = r.paper ? nlohmann::json(*r.paper) : nlohmann::json(nullptr);
    if (!r.paper_text.empty()) o["paper_text"] = r.paper_text;
    o["computed"] = num_or_null(r.computed);
    o["difference"] = num_or_null(r.difference());
    o["difference_percent"] = num_or_null(r.difference_percent());
    o["verdict"] = to_string(r.verdict);
    o["reason"] = r.reason;
    arr.push_back(std::move(o));
  }
  return {{"source", source}, {"rows", arr}};
}

Table Audit::to_table() const {
  Table t({"id", "quantity", "unit", "paper", "computed", "difference", "difference_percent", "verdict", "reason"});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& r : rows) {
    Cell paper = r.paper ? Cell(*r.paper) : (r.paper_text.empty() ? Cell(nan) : Cell(r.paper_text));
    t.add_row({r.id, r.quantity, r.unit, paper, r.computed, r.difference(), r.difference_percent(),
               std::string(to_string(r.verdict)), r.reason});
  }
  return t;
}

std::string Audit::to_text() const {
  std::string s = fmt::format("Audit of {} ({} rows: {} agree, {} differ)\n", source, rows.size(),
                              count(Verdict::kAgrees), count(Verdict::kDiffers));
  for (const auto& r : rows) {
    std::string paper = r.paper ? fmt::format("{:.6g}", *r.paper) : (r.paper_text.empty() ? "-" : r.paper_text);
    std::string diff = r.paper ? signed_general(r.difference(), 4) : "";
    s += fmt::format("  {:<44} {:>10} {:>12.6g} {:>10} {:<6} {:<8} {}\n", r.quantity, paper, r.computed, diff, r.unit,
                     to_string(r.verdict), r.reason);
  }
  return s;
}

std::string Audit::brief() const {
  std::string s = fmt::format("{} agree, {} differ", count(Verdict::kAgrees), count(Verdict::kDiffers));
  std::string sep = ": ";
  for (const auto& r : rows) {
    if (r.verdict != Verdict::kDiffers) continue;
    const std::string unit = r.unit.empty() ? "" : " " + r.unit;
    if (r.paper)
      s += fmt::format("{}{} (paper {:.4g}, tdk {:.4g}{}, {})", sep, r.id, *r.paper, r.computed, unit,
                       signed_general(r.difference(), 3));
    else
      s += fmt::format("{}{} (paper {}, tdk {:.4g}{})", sep, r.id, r.paper_text.empty() ? "-" : r.paper_text,
                       r.computed, unit);
    sep = ", ";
  }
  return s;
}

}  // namespace tdk
