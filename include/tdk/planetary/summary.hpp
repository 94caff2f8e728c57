#pragma once
// The summaries of a planetary study as JSON (the body of summary.json and of `--json`), in the
// field's units (mm, deg), and the short lists a summary names.
#include <string>

#include <nlohmann/json.hpp>

#include "tdk/planetary/study_run.hpp"

namespace tdk::planetary {

/// The paper method's result: the optimum, its defects, the relative angles, the printed point.
nlohmann::json to_json(const StudySpec& s, const PaperRun& r);

/// A synthesis or a given design: the design, its pose errors, the search, the requirements enforced
/// and their price, the metrics, every check with its pass, the gears, the tolerances and the verdict.
nlohmann::json to_json(const StudySpec& s, const SynthesisRun& r);

/// The design's geometry and ratio law (what `simulate` reads back from [design]).
nlohmann::json design_json(const TrainDesign& d, const std::vector<double>& fourier);

/// The four poses with the largest error (max of position and weighted angle error), "q6 (17.2 mm, 3.1°), …".
std::string hardest_poses(const BuildableResult& b, double angle_weight);

/// The study names of the requirements the search enforced, comma-separated ("" when none).
std::string enforced_names(const Requirements& r);

}  // namespace tdk::planetary
