#pragma once
// Private to the feed capability: what its verbs share (study parsing with the simulation's
// input checks, JSON and tables of a simulation, the verbs' flags).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tdk/app/capability.hpp"
#include "tdk/core/table.hpp"
#include "tdk/feeding/simulate.hpp"
#include "tdk/feeding/spec.hpp"

namespace tdk::app::feed {

/// Reads the feeding sections; with `for_simulation`, also records as input problems what makes
/// a simulation impossible (a tilt at which the belt cannot carry a block, a row longer than the
/// tray, a block wider than the partition spacing, an unknown push law). Does not call finish().
feeding::FeedSpec parse(io::Section root, bool for_simulation);

/// Flags shared by the verbs (each overrides the study key of the same name).
std::vector<Flag> common_flags();

/// Simulation result as JSON (rates as percent, counts by failure mode).
nlohmann::json sim_json(const feeding::SimResult& r);
/// Failure breakdown: mode, blocks, percent of blocks (mean and sd over replicates).
Table failure_table(const feeding::SimResult& r);
/// One row per replicate: Y1, Y2 (percent) and the counts.
Table replicate_table(const feeding::SimResult& r);
/// Per conveyor line: Y1 of the line, Y2 of the line, failures (mean over replicates).
Table line_table(const feeding::SimResult& r);
/// One line of text: "Y1 = 99.1 ± 0.5 %, Y2 = 97.2 ± 1.1 % over 100 loads".
std::string sim_brief(const feeding::SimResult& r);

/// The sweep verb (src/app/feed_sweep.cpp).
Verb sweep_verb();

}  // namespace tdk::app::feed
