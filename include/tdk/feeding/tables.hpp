#pragma once
// Results of the feeding verbs as tables, JSON and text (units in the column names), so that the
// command line, the report and any other caller write the same files.
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tdk/core/table.hpp"
#include "tdk/feeding/simulate.hpp"
#include "tdk/feeding/sweep.hpp"

namespace tdk::feeding {

/// Simulation result as JSON (rates as percent, counts by failure mode).
nlohmann::json sim_json(const SimResult& r);
/// Failure breakdown: mode, blocks, percent of blocks (mean and sd over replicates).
Table failure_table(const SimResult& r);
/// One row per replicate: Y1, Y2 (percent) and the counts.
Table replicate_table(const SimResult& r);
/// Per conveyor line: Y1 of the line, Y2 of the line, failures (mean over replicates).
Table line_table(const SimResult& r);
/// "simulated: Y1 (synchronisation) = 99.10 ± 0.50 %, Y2 (...) = 97.20 ± 1.10 % over 100 loads",
/// then one line per failure mode that occurred and the empty pick-up cycles.
std::string sim_text(const SimResult& r);

/// The push cycle against the pick-up cycle of one nominal load (quantity, unit, value).
Table cycle_table(const FeedSpec& spec, const CycleTiming& ct, const LoadOutcome& o);
/// Every block's events (line, row, block, fate, times, distances).
Table events_table(const std::vector<BlockEvent>& ev);

/// Each block of `line`: its distance to the pick point (mm) against time (s), replayed from its
/// events with step `dt`: free run from release, held behind the block ahead while it waits,
/// restarting from rest when it leaves. One (t, y) pair per block, in event order.
using Path = std::pair<std::vector<double>, std::vector<double>>;
std::vector<Path> block_paths(const FeedSpec& spec, const std::vector<BlockEvent>& ev, int line, double period,
                              double dt);

/// The runs of a sweep: coded and actual factors, simulated Y1 and Y2 (mean, sd), the paper's
/// measurement where given, the failure modes.
Table sweep_runs_table(const SweepSpec& w, const SweepResult& r);
/// One line per run: its factor values, simulated Y1 and Y2, after a heading with runs × loads.
std::string sweep_runs_text(const SweepSpec& w, const SweepResult& r);
/// The simulated means as the data of a `tdk doe analyze` study (run, X1..Xk coded, Y1, Y2).
Table sweep_doe_table(const SweepSpec& w, const SweepResult& r);
/// The `tdk doe analyze` study that reads sweep_doe_table() from `data_file`.
std::string sweep_doe_study(const SweepSpec& w, const std::string& data_file);
/// Term by term: the simulated estimate, p and significance class beside the paper's (Table 4
/// marks), and whether the sign and the significance at α = 0.05 agree.
Table comparison_table(const ResponseModel& m);
/// The comparison as text for the terminal: a heading naming the runs and replicates, then one
/// line per term.
std::string comparison_text(const ResponseModel& m, std::size_t runs, std::size_t replicates);

}  // namespace tdk::feeding
