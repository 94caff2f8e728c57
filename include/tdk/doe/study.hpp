#pragma once
// The typed spec of an analysis (`tdk doe analyze`), read from a study file (keys = long flag
// names), the data read from CSV, and the audit of a paper's printed figures (the study's
// [[paper]] tables, as data) against the result JSON.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "tdk/core/audit.hpp"
#include "tdk/doe/design.hpp"
#include "tdk/doe/desirability.hpp"
#include "tdk/doe/range.hpp"
#include "tdk/doe/regression.hpp"
#include "tdk/doe/run_sheet.hpp"
#include "tdk/io/study.hpp"

namespace tdk::doe {

/// A figure printed in a paper, compared with the value at `result` (a '/'-separated path into
/// the result JSON; array entries are found by their name/source/term/factor, or by index).
struct PaperFigure {
  std::string id, quantity, result, text, reason, unit;
  std::optional<double> value;      ///< as printed
  std::optional<double> below;      ///< printed as "< below"
  std::optional<double> tolerance;  ///< default: half a unit of the last printed digit
};

struct GoalSpec {
  doe::ResponseGoal goal;
  bool has_lower = false, has_upper = false;
};

struct AnalyzeSpec {
  std::string title;
  std::string method = "regression";  ///< regression | range
  std::filesystem::path data;
  std::string data_name;             ///< as given, for messages
  std::vector<std::string> factors;  ///< column names
  std::vector<std::string> names;    ///< term names (default: the column names)
  std::vector<std::string> units;    ///< unit of each factor's actual values (may be empty strings)
  std::vector<std::string> responses;
  /// Display names with units for figures and tables ([display] table: factor column, term name
  /// or response -> "frame bottom height h (mm)"); any UTF-8 text.
  std::map<std::string, std::string> display;
  bool coded = false;
  std::vector<double> low, high;  ///< actual values at coded −1/+1
  std::string design;             ///< optional: the design whose levels the data must use
  doe::ModelOrder order = doe::ModelOrder::kQuadratic;
  doe::SsType ss = doe::SsType::kPartial;
  double alpha = 0.05;
  // Range analysis.
  std::vector<std::string> pool;
  std::map<std::string, std::string> sn;                       ///< response -> smaller|larger|nominal
  std::map<std::string, std::vector<std::string>> replicates;  ///< response -> replicate columns
  // Optimisation.
  bool optimize = false;
  std::vector<GoalSpec> goals;
  int confirmation_runs = 3;
  bool compare_default_bounds = false;
  std::vector<PaperFigure> paper;
  std::string paper_source;
};

/// A list of names: a TOML array, or one string of comma-separated names (as typed on the command
/// line: --factors A,B,C).
std::vector<std::string> name_list(io::Section& s, const std::string& key, std::optional<std::vector<std::string>> def);
/// Records a problem at `key` for every name of `names` given more than once.
void require_unique(io::Section& s, const std::string& key, const std::vector<std::string>& names);

/// The display name of factor i: its [display] entry, else "name (unit)".
std::string factor_display(const AnalyzeSpec& s, std::size_t i);
/// The display name of a response: its [display] entry, else the column name with its unit suffix
/// as a unit ("Y1_percent" -> "Y1 (%)").
std::string response_display(const AnalyzeSpec& s, const std::string& response);

/// Reads the analyze spec from the study (records problems; call finish() after).
AnalyzeSpec parse_analyze(io::Section root, const io::Study& st, const std::map<std::string, std::string>& options);

/// The data of an analysis: factor settings (coded for regression, level labels for range) and
/// the responses. Every problem names the file, row and column; throws InputError.
struct Data {
  Eigen::MatrixXd x;                                   ///< runs × factors
  std::vector<Eigen::VectorXd> y;                      ///< one per response
  std::vector<std::vector<std::vector<double>>> reps;  ///< per response, per run: replicates (range S/N)
  std::vector<double> centre, half;                    ///< actual = centre + half·coded (regression)
};
Data read_data(const AnalyzeSpec& s);

/// Compares the paper's figures with the result JSON.
Audit make_audit(const std::vector<PaperFigure>& figs, const nlohmann::json& result, const std::string& source);

/// JSON number, or null when not finite.
nlohmann::json num(double v);

}  // namespace tdk::doe
