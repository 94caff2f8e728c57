#pragma once
// Teeth on the four gears of a planetary train (seed 002): the two
// meshing pairs (sun 1 – gear 2, gear 3 – planet 4) generated and checked by the gears engine, and
// the files written from them (outline DXF, STEP/STL solids with the carrier and arm, animations).
// Read by `tdk gear` and by the planetary verdict ("buildable" needs teeth that pass their checks).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tdk/gears/mesh.hpp"
#include "tdk/io/output.hpp"
#include "tdk/io/step.hpp"
#include "tdk/io/study.hpp"
#include "tdk/planetary/buildable.hpp"
#include "tdk/planetary/train.hpp"
#include "tdk/report/section.hpp"

namespace tdk::planetary {

/// The `[teeth]` section of a planetary study (module and pressure angle from `[gears]`).
struct TeethSpec {
  gears::GenerationSpec cut;  ///< tooth system, cutter; cut.shift is the driver gears' shift (driven: −shift)
  double backlash = 0.1e-3;   ///< circumferential backlash allowance per mesh, m
  gears::Closure closure = gears::Closure::kAdjustModule;
  gears::ToothLimits limits;
  double face_width = 0.010;       ///< m
  gears::Bore bore;                ///< every gear's bore and keyway
  double plate_thickness = 0.005;  ///< carrier and arm plates, m
  double plate_width = 0.030;      ///< carrier and arm plates, m
  double pivot_diameter = 0.010;   ///< pivot holes of the carrier and arm, m
  int frames = 72;                 ///< animation frames per cycle
  /// The planetary verdict generates the teeth and counts their checks as gear-train constraints.
  bool check = true;
};

/// Reads `[teeth]` (every key checked; problems recorded in the study).
TeethSpec parse_teeth(io::Section s, double module, double pressure_angle, double backlash);

struct TrainTeeth {
  gears::MeshedPair stage1, stage2;  ///< sun 1 → gear 2, gear 3 → planet 4
  gears::ToothChecks checks;         ///< every gear's and both pairs' checks
  std::string text;                  ///< summary lines
  nlohmann::json json;
};

/// Teeth on the train's gears; never throws for a design whose teeth fail (the checks say so), throws
/// tdk::RuntimeError when the gears cannot be cut at all (the failure becomes the message).
TrainTeeth train_teeth(const TrainGears& g, const TeethSpec& t);

/// Report section parts (tables, animations) and files: teeth_<gear>.csv, gear_outlines.dxf,
/// mesh_stage1.svg, mesh_stage2.svg, and with `cad` train.stl and train.step (when Open CASCADE is
/// there) of `solid_parts`.
void teeth_report(const TrainTeeth& tt, const TeethSpec& t, report::Section& sec);
/// The assembly at α = 0 as plates: the four gears (face width, bore), the carrier and the arm.
std::vector<io::Prism> train_parts(const TrainTeeth& tt, const TrainDesign& d, const TeethSpec& t);
/// The parts of `train_parts` that are solids: a gear whose outline crosses itself (its check
/// `teeth.<gear>.outline` fails) is left out, and a note saying so is added to `notes`.
std::vector<io::Prism> solid_parts(const TrainTeeth& tt, const TrainDesign& d, const TeethSpec& t,
                                   std::vector<std::string>& notes);
/// A given design's train (a study with [design]) with teeth by the study's [teeth]: the design
/// evaluated, its gears built and cut.
/// Throws tdk::RuntimeError when the gears do not close (no teeth can be cut on them).
struct StudySpec;
struct DesignTeeth {
  BuildableResult build;
  TrainTeeth teeth;
};
DesignTeeth design_teeth(const StudySpec& s);

/// The tooth checks of a train for its verdict (teeth by `t`): every check of train_teeth, or, when
/// the gears cannot be cut at all, one failing check "teeth.cut" whose note is the reason.
CheckList verdict_tooth_checks(const TrainGears& g, const TeethSpec& t);

void write_teeth_files(const TrainTeeth& tt, const TrainDesign& d, const TeethSpec& t, io::OutputDir& out, bool cad,
                       std::vector<std::string>& notes);

}  // namespace tdk::planetary
