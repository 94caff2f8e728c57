#pragma once
// A sweep plan: one base study of any capability, a design of experiments over some of its keys,
// and the responses to read back from each run's summary.json. The plan expands into runs, each
// named by the hash of its complete resolved input, so a rerun skips what is finished and a changed
// base study reruns what it changed.
//
//   [sweep]                       # plan file (TOML)
//   study = "seed003_feed.toml"   # base study, relative to the plan
//   command = "feed simulate"     # noun and verb of the capability that runs it
//   seed = 7                      # plan seed; each run's seed derives from it and the run's identity
//   replicates = 1
//   timeout_s = 600               # per run; 0: none
//   [design]
//   kind = "box_behnken"          # any `tdk doe plan` design, "plackett_burman", "ofat" or "csv"
//   [[factor]]
//   name = "X1"  key = "device.frame_bottom_height_mm"  unit = "mm"  low = 5.0  high = 25.0
//   [[response]]
//   name = "Y2"  path = "/success_rate_percent/mean"  unit = "%"
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tdk/doe/catalogue.hpp"
#include "tdk/io/study.hpp"

namespace tdk::sweep {

/// A factor: a study key varied over [low, high] in the key's own unit (the unit the key names).
struct Factor {
  std::string name;            ///< short name in tables ("X1", "friction")
  std::string key;             ///< dotted study key, the path `--set` takes ("device.frame_bottom_height_mm")
  std::string unit;            ///< unit of the values, as the key names it ("mm"); "" for dimensionless
  double low = 0;              ///< actual value at coded −1
  double high = 0;             ///< actual value at coded +1
  std::optional<double> base;  ///< value when the design holds this factor still (ofat); default: centre
  std::vector<double> levels;  ///< orthogonal arrays: actual value of each level 1..s (optional)
  bool integer = false;        ///< the key takes an integer: values are rounded and written as integers
};

/// A response read from each run's summary.json.
struct Response {
  std::string name;  ///< column name ("Y2")
  std::string path;  ///< JSON pointer into summary.json ("/fates/picked/percent/mean")
  std::string unit;  ///< unit for the results table ("%")
};

struct Plan {
  std::string file;                  ///< the plan file, for messages
  std::filesystem::path base_study;  ///< the base study (absolute)
  std::string noun, verb;            ///< the capability that runs each study
  std::string design_kind;           ///< a doe design kind, or "csv"
  doe::DesignChoice design;          ///< when design_kind != "csv"
  std::filesystem::path runs_csv;  ///< when design_kind == "csv": one row per run, a column per factor (actual values)
  /// when design_kind == "points" (runs built by a program): actual values, a row per run.
  std::vector<std::vector<double>> points;
  std::vector<Factor> factors;
  std::vector<Response> responses;
  io::Overrides fixed;      ///< [set]: keys every run overrides alike
  std::uint64_t seed = 1;   ///< plan seed
  int replicates = 1;       ///< runs of each design point (distinct seeds)
  double timeout_s = 0;     ///< per run, s; 0: none
  int max_attempts = 2;     ///< a run whose process is killed (not by the sweep) is retried up to this many times
  std::string cost_factor;  ///< factor whose larger values mean longer runs (scheduling hint); "" none
  /// Exit 3 ("finished, but the design fails its requirements or did not converge") counts as a
  /// done run whose responses are analysed. Off by default: such a run is a failure.
  bool accept_exit_3 = false;
};

/// One run of a plan, fully resolved.
struct RunSpec {
  int index = 0;               ///< 0-based, in design order (std order × replicates)
  int std_order = 0;           ///< 1-based design row
  int replicate = 0;           ///< 0-based
  std::vector<double> coded;   ///< coded factor values (NaN for a CSV plan)
  std::vector<double> actual;  ///< actual factor values, the factors' units
  io::Overrides overrides;     ///< fixed keys, then the factors' keys, as `--set` takes them
  std::string id;              ///< 16 hex digits: FNV-1a 64 of the complete resolved input (design row included,
                               ///< so replicated centre points are separate runs)
  std::uint64_t seed = 0;      ///< the run's seed, from the identity (not the order or the rank)
  double cost = 0;             ///< scheduling hint: larger runs first
};

/// Reads a plan file; every key checked (InputError naming the plan file, line and key). Checks
/// before any run starts: the base study exists and parses, every factor key exists in it, low <
/// high, finite values, the design fits the factor count.
Plan load_plan(const std::filesystem::path& file, const io::Overrides& overrides = {});

/// The runs of a plan, in design order. Reads the base study's bytes for the identities.
std::vector<RunSpec> expand(const Plan& plan);

/// A number as a study value: shortest round-trip text ("0.1", "140", "1e-06").
std::string value_text(double v, bool integer);

}  // namespace tdk::sweep
