#pragma once
// Private to the app layer: the study file of `tdk thin` (docs/thin.md) read into a thin::JobSpec,
// with the spacing drive composed from the cylindrical cam (the cam module computes the drive
// angle of every spacing; the thin module only turns it at the motor's limits).
#include <optional>
#include <string>
#include <vector>

#include "tdk/cam/cylindrical_cam.hpp"
#include "tdk/io/study.hpp"
#include "tdk/thin/job.hpp"

namespace tdk::app::thin_app {

/// One input of the study as used, and whether the paper gives it or the study had to assume it.
struct Input {
  std::string key;    ///< study key (or section) it comes from
  std::string what;   ///< in words
  std::string value;  ///< with its unit
  bool from_paper = false;
};

/// The paper's figures a study compares with ([paper]).
struct PaperFigures {
  std::optional<double> plants_per_min;   ///< the paper's machine throughput (22)
  int plants_tested = 0;                  ///< plants of the verification test (60)
  int plants_transplanted = 0;            ///< of which transplanted successfully (56)
  std::optional<double> success_percent;  ///< as printed (93.33)
  std::vector<std::string> given;         ///< study keys (or key prefixes) whose values the paper gives
};

struct ThinStudy {
  std::string title;
  thin::JobSpec spec;
  cam::CamGeometry cam;
  std::string drive_origin;  ///< how the cam speed was obtained
  PaperFigures paper;
  std::vector<Input> inputs;
};

/// The spacing drive of the cylindrical cam turned by a motor with `motor` limits (rad/s, rad/s²,
/// rad/s³): spacing range and followers from the cam, drive angle = the cam angle on the rise.
thin::SpacingDrive cam_spacing_drive(const cam::CamGeometry& g, const kinematics::MoveLimits& motor);

/// Reads every section except [sweep] (the caller reads or accepts it); records problems, including
/// those of thin::validate at their keys. The caller calls Study::finish().
ThinStudy parse_thin(io::Study& st);

}  // namespace tdk::app::thin_app
