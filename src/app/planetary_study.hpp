#pragma once
// Private to the app layer: the planetary capability's typed study (seed 002), its parser, and the
// writers shared by its verbs.
#include <optional>
#include <string>
#include <vector>

#include "gear_train.hpp"
#include "tdk/app/capability.hpp"
#include "tdk/planetary/buildable.hpp"
#include "tdk/planetary/metrics.hpp"
#include "tdk/planetary/paper_synthesis.hpp"

namespace tdk::app::planetary_detail {

struct PlanetarySpec {
  std::string method = "buildable";  ///< paper | buildable
  std::vector<planetary::Pose> poses;
  planetary::PaperSynthesisOptions paper;
  std::optional<planetary::Vec2> paper_A, paper_B1;  ///< the paper's printed point, evaluated beside the optimum
  planetary::BuildableOptions build;
  planetary::PlantingSpec planting;
  planetary::Requirements req;
  planetary::ToleranceSpec tol;
  double module = 0.0015;         ///< m
  double pressure_angle = 0.3490658503988659;  ///< rad (20°)
  bool price = false;             ///< [requirements] price = true: also search without the enforced requirements
  bool legacy_ks1 = false;        ///< [gears] split = "legacy_ks1": the paper's k_s = 1 (gear 2 does not close)
  bool has_design = false;        ///< a [design] section was given (simulate)
  planetary::TrainDesign design;
  std::vector<double> fourier;
  gear_detail::TeethSpec teeth;   ///< [teeth]: tooth generation and checks (tdk gear, and the buildable verdict)
};

/// Reads every key (records problems in the study; the caller calls finish()).
PlanetarySpec parse_spec(io::Study& st, const Invocation& inv);

/// The simulation of a design and everything written from it: JSON, text, section, files.
void simulate_and_write(const PlanetarySpec& spec, const planetary::TrainDesign& d, const std::vector<double>& fourier,
                        const Invocation& inv, VerbResult& r, nlohmann::json& j, bool& pass);

}  // namespace tdk::app::planetary_detail
