#pragma once
// `tdk dem run`'s bulk measures of the final state ([dem.measure], include/tdk/dem/bulk_spec.hpp):
// the JSON block, the summary lines, the heap profile table and figure.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "tdk/core/table.hpp"
#include "tdk/dem/bulk_spec.hpp"
#include "tdk/dem/state.hpp"
#include "tdk/plot/figure.hpp"

namespace tdk::dem {

struct BulkMeasures {
  nlohmann::json json;                      ///< summary.json "measures"
  std::string text;                         ///< lines for the human summary
  std::optional<Table> heap_table;          ///< heap_profile.csv
  std::optional<plot::Figure> heap_figure;  ///< heap.svg
};

BulkMeasures take_bulk_measures(const dem::BulkMeasureSpec& spec, const dem::State& s);

}  // namespace tdk::dem
