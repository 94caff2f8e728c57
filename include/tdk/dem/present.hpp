#pragma once
// What `tdk dem run` reports of a run: summary.json (the run's outcome, then the final state's
// figures and the bonds), the human summary, the report section and the figures written after the
// frames and checkpoints the observer (tdk/dem/files.hpp) wrote.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tdk/dem/files.hpp"
#include "tdk/dem/measures.hpp"
#include "tdk/dem/run.hpp"
#include "tdk/dem/spec.hpp"
#include "tdk/io/output.hpp"
#include "tdk/report/result.hpp"

namespace tdk::dem {

/// The summary.json of a run: status, counts, energies, contacts, wall loads, speed, state hash.
nlohmann::json run_json(const DemSpec& spec, const State& s, const Summary& sum, int threads,
                        const std::vector<std::string>& warnings);
/// The bonds' part of the summary (bonds or held particles in the study), added to `j`.
void add_bond_json(nlohmann::json& j, const Model& model, const State& s, const DemSeries& ser);
/// The human summary and the report section of a finished (or interrupted) run; `r.json` is the
/// run's summary (run_json, add_bond_json).
void describe_run(report::StudyResult& r, const DemSpec& spec, const State& s, const Summary& sum, const DemSeries& ser,
                  const BulkMeasures& bulk, bool bonded);
/// energy.svg, contacts.svg, mesh_loads.svg, heap_profile.csv, heap.svg, held.svg, bonds.svg (PNG
/// beside each SVG with `png`).
void write_run_files(io::OutputDir& out, bool png, const Model& model, const State& s, const DemSeries& ser,
                     const BulkMeasures& bulk, bool bonded);

}  // namespace tdk::dem
