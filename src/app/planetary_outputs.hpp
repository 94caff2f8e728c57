#pragma once
// Private to the app layer: what `tdk planetary` prints, puts in the report and writes, from the
// library's typed results (tdk/planetary/study_run.hpp).
#include "tdk/app/capability.hpp"
#include "tdk/planetary/study_run.hpp"

namespace tdk::app::planetary_detail {

/// The paper method: summary JSON, text, report section and files (exit 3: never buildable).
VerbResult paper_result(const planetary::StudySpec& s, const planetary::PaperRun& r, const Invocation& inv);

/// A synthesis or a given design: the same, exit 0 when buildable and every requirement holds, else 3.
VerbResult synthesis_result(const planetary::StudySpec& s, const planetary::SynthesisRun& r, const Invocation& inv);

}  // namespace tdk::app::planetary_detail
