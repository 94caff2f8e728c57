#pragma once
// A planetary study (seed 002): the typed spec behind `tdk planetary synth|simulate`, its parser and
// its validation. SI units inside; every default is written once, in the member initialisers here and
// in the option structs the spec holds (BuildableOptions, PlantingSpec, Requirements, ToleranceSpec).
//
//   io::Study st = io::Study::load("seed002_buildable.toml");
//   planetary::StudySpec spec = planetary::parse_study(st, {});  // throws InputError with every problem
//   planetary::SynthesisRun r = planetary::synthesize(spec, run);  // study_run.hpp
#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include "tdk/core/error.hpp"
#include "tdk/planetary/buildable.hpp"
#include "tdk/planetary/metrics.hpp"
#include "tdk/planetary/paper_synthesis.hpp"
#include "tdk/planetary/teeth.hpp"

namespace tdk::io {
class Study;
}

namespace tdk::planetary {

enum class Method { kPaper, kBuildable };
/// The ratio split of eq. (10): k_s = mean(I^(−1/2)) closes gear 2; the paper's k_s = 1 does not.
enum class Split { kClosing, kLegacyKs1 };

/// The largest key-pose set a study may give. The seed gives 10 poses; multi-pose synthesis papers use
/// 3 to about 20. Each pose is a constraint of the timing assignment on the carrier grid (at most one
/// pose per grid sample of `buildable.samples` ≥ 36), and beyond this count a pose set is a sampled
/// path, not key poses: a path-following study, which this is not.
inline constexpr std::size_t kMaxPoses = 100;

/// The gears' cutting data ([gears]).
struct GearCutting {
  double module = 0.0015;                          ///< m (1.5 mm)
  double pressure_angle = kStandardPressureAngle;  ///< rad (20°)
  Split split = Split::kClosing;
};

/// A design given in the study ([design]) for `simulate`.
struct GivenDesign {
  TrainDesign design;
  std::vector<double> fourier;  ///< a1, b1, …, aK, bK of g(α)
};

struct StudySpec {
  Method method = Method::kBuildable;
  std::vector<Pose> poses;  ///< the key poses, in the order the clamp visits them
  PaperSynthesisOptions paper;
  std::optional<Vec2> paper_A, paper_B1;  ///< the paper's printed optimum, evaluated beside the true one, m
  /// Search, gear-train bounds, the planting definitions (build.planting) and the requirements
  /// (build.requirements); seed and threads come from the RunOptions of the run.
  BuildableOptions build;
  GearCutting gears;
  int arms = 2;  ///< arms on the carrier: plants per carrier turn (build.planting.omega is per carrier)
  ToleranceSpec tolerance;
  bool price = false;  ///< also search without the enforced requirements and report the difference
  std::optional<GivenDesign> given;
  TeethSpec teeth;  ///< [teeth]: the tooth system and cutter (module and pressure angle from [gears])
};

/// What the parser needs besides the study file.
struct StudyInputs {
  std::optional<std::filesystem::path> poses_csv;  ///< key poses as CSV (x_mm, y_mm, angle_deg) instead of [poses]
  bool design_allowed = true;                      ///< false (synth): a [design] section is an input error
};

/// Reads every key of a planetary study, checks them, validates the whole spec and fills the values
/// that default to other keys (soil surface, tray edge, carrier speed). Throws InputError with every
/// problem at once (file, line, column, key), including keys nobody read; on success the study is
/// finished. No value that failed a check is ever used: derived values are computed only after every
/// problem has been reported.
StudySpec parse_study(io::Study& st, const StudyInputs& in = {});

/// Problems with a spec built in code (or read), each naming its dotted study key, the value (in the
/// key's unit) and the bound it breaks; empty when valid. Includes validate(s.build).
std::vector<Problem> validate(const StudySpec& s);

/// Fills what defaults to other values: the soil surface (mean target height of the hole poses), the
/// tray edge (the target picking pose), the allowance and pressure angle the metrics and tolerances
/// share with the search and the gears, and a given design's carrier sense and centre distances.
/// Precondition: validate(s) is empty.
void resolve_defaults(StudySpec& s);

}  // namespace tdk::planetary
