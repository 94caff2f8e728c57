#pragma once
// Private to the app layer: what `tdk planetary` prints, puts in the report and writes, from the
// library's typed results (tdk/planetary/study_run.hpp).
#include "tdk/app/capability.hpp"
#include "tdk/planetary/study_run.hpp"

namespace tdk::app::planetary_detail {

/// The paper method: summary JSON, text, report section and files (fails its requirements when it
/// has defects, as Table 2 does).
VerbResult paper_result(const planetary::StudySpec& s, const planetary::PaperRun& r, Output& out);

/// A synthesis or a given design: the same; ok only when buildable and every requirement holds.
VerbResult synthesis_result(const planetary::StudySpec& s, const planetary::SynthesisRun& r, Output& out);

}  // namespace tdk::app::planetary_detail
