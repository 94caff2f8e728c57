#pragma once
// Calibration of a simulation's parameters against measured targets, the way the field's DEM
// calibration papers do it, each stage a sweep:
//   1. screening: a Plackett-Burman design over every parameter's range and two centre runs; each
//      effect tested against the dummy columns; the significant parameters go on, the others stay
//      at their centre;
//   2. steepest descent: along the gradient of the misfit J = Σ ((y_k − t_k) / u_k)² at the measured
//      centre, from the first-order fit of the screening runs, in steps of a quarter of the key
//      parameter's range; the best point found becomes the next centre;
//   3. response surface: a Box-Behnken design (three parameters), a face-centred central composite
//      (two) or five levels (one) around that centre, a quadratic model of every target fitted and
//      tested (ANOVA, lack of fit);
//   4. optimum: the parameters that bring every modelled target to its value (Derringer-Suich
//      desirability with a target goal per response, t ± 3u);
//   5. verification: the simulation at the optimum, repeated with different seeds (packings); each
//      target's mean against its value and uncertainty.
// The engine knows nothing of DEM: a target is any number in a run's summary.json.
#include <filesystem>
#include <string>
#include <vector>

#include "tdk/doe/regression.hpp"
#include "tdk/doe/screening.hpp"
#include "tdk/sweep/runner.hpp"

namespace tdk::sweep {

/// A measured figure the simulation must reproduce.
struct Target {
  std::string name;        ///< "repose"
  std::string path;        ///< JSON pointer into the run's summary.json
  std::string unit;        ///< "deg"
  double value = 0;        ///< the measurement
  double uncertainty = 0;  ///< its standard uncertainty (> 0), same unit
};

struct CalibrationPlan {
  std::string file;                  ///< for messages
  std::filesystem::path base_study;  ///< the virtual test (absolute)
  std::string noun, verb;            ///< e.g. "dem run"
  std::vector<Target> targets;
  std::vector<Factor> parameters;  ///< name, study key, unit, low, high
  io::Overrides fixed;             ///< keys every run sets alike
  std::uint64_t seed = 1;
  double screen_alpha = 0.10;  ///< significance level of the screening tests
  int max_parameters = 3;      ///< at most this many go past screening
  int ascent_steps = 4;        ///< steps along the path of steepest descent
  int verify_runs = 3;         ///< verification runs (different seeds)
  double timeout_s = 0;        ///< per run
};

/// Reads a calibration file ([calibrate], [[target]], [[parameter]], [set]); every key checked.
CalibrationPlan load_calibration(const std::filesystem::path& file, const io::Overrides& overrides = {});

/// One stage: its plan, runs and results table.
struct Stage {
  std::string name;  ///< "screening", "ascent", "surface", "verification"
  Plan plan;
  std::vector<RunSpec> runs;
  SweepSummary summary;
  Collected data;
  std::filesystem::path dir;
};

struct CalibrationResult {
  Summary summary;  ///< converged: verified within uncertainty; not converged: not
  std::vector<Stage> stages;
  std::vector<doe::ScreeningAnalysis> screening;  ///< one per target
  std::vector<double> centre_response;            ///< each target at the centre of the ranges (mean of the centre runs)
  std::vector<int> selected;                      ///< indices of the parameters past screening
  std::vector<double> misfit_path;                ///< J at each step of the descent (NaN where a run failed)
  int best_step = 0;
  std::vector<double> centre;                 ///< actual values, every parameter, after the descent
  std::vector<doe::RegressionResult> models;  ///< one per target, over the selected parameters
  std::vector<double> optimum;                ///< actual values, every parameter
  std::vector<double> predicted;              ///< the models' targets at the optimum
  double desirability = 0;
  std::vector<double> verified_mean, verified_sd;  ///< per target, over the verification runs
  std::vector<bool> within;                        ///< |mean − value| <= uncertainty
};

/// Runs the whole calibration; stage folders under `out` (each a sweep folder, so an interrupted
/// calibration continues where it stopped). Throws Cancelled when interrupted.
CalibrationResult calibrate(const CalibrationPlan& plan, const std::filesystem::path& out, const LaunchOptions& launch,
                            const RunOptions& opt);

/// J = Σ ((y_k − t_k) / u_k)² of one run's responses (NaN if one is missing).
double misfit(const std::vector<Target>& targets, const std::vector<double>& y);

}  // namespace tdk::sweep
