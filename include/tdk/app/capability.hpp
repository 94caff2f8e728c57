#pragma once
// The one registry of capabilities (DESIGN.md): a capability is registered once, with its name,
// its verbs, the flags each verb takes (flag name == study-file key), what each verb runs and the
// demo studies that make its report section. The CLI, `tdk demo` and the tests all go through it.
//
// A verb is: parse the study (io::Study, every key checked) -> run (a pure library function) ->
// write files (io::OutputDir, atomic) -> return a VerbResult (exit code, JSON, human summary,
// report section). Verbs never print.
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "tdk/core/audit.hpp"
#include "tdk/core/check.hpp"
#include "tdk/core/run.hpp"
#include "tdk/core/table.hpp"
#include "tdk/io/output.hpp"
#include "tdk/io/sink.hpp"
#include "tdk/io/study.hpp"
#include "tdk/report/result.hpp"
#include "tdk/report/section.hpp"

namespace tdk::app {

/// A flag of a verb. Declare it with one of the four constructors below (key_flag, list_flag,
/// switch_flag, option_flag); each capability keeps one table of them per verb.
struct Flag {
  enum class Kind {
    kValue,   ///< `--name VALUE`
    kList,    ///< `--name a,b,c` or `--name '[a,b,c]'` (a TOML array either way)
    kSwitch,  ///< `--name` alone means true; `--name=false` means false
  };
  std::string name;  ///< long flag name without dashes, e.g. "lift_mm"
  std::string help;
  std::string key;  ///< dotted study key it overrides; empty: a plain option in Invocation::options
  Kind kind = Kind::kValue;
  std::string value_name = "VALUE";

  /// The same flag under another name (only where the study key's last part would be ambiguous).
  Flag named(std::string flag_name) const;
};

/// `--<last part of key> VALUE` overrides the study key: key_flag("cam.lift_mm", ..) is --lift_mm.
Flag key_flag(std::string key, std::string help);
/// A list-valued study key: `--low 20,10,30` and `--low '[20,10,30]'` both give a TOML array.
Flag list_flag(std::string key, std::string help);
/// A yes/no study key: `--coded` alone sets it true, `--coded=false` false.
Flag switch_flag(std::string key, std::string help);
/// A plain option that is no study key (a file, a count, an action): `--name VALUE` lands in
/// Invocation::options[name].
Flag option_flag(std::string name, std::string help, std::string value_name = "VALUE");

/// Turns a list flag's value into TOML: "20,10,30" -> "[20,10,30]", "A,B" -> "[\"A\",\"B\"]";
/// a value that already starts with '[' is kept.
std::string list_value_to_toml(const std::string& value);

/// What a verb's Output hands to an in-process caller (the Python package) as it writes: every
/// table and SVG figure, in order, whether or not files are written.
struct Capture {
  std::vector<std::pair<std::string, Table>> tables;      ///< (CSV file name, table)
  std::vector<std::pair<std::string, std::string>> svgs;  ///< (SVG file name, SVG text)
};

/// Everything a verb gets from the command line.
struct Invocation {
  std::optional<std::filesystem::path> study;  ///< the study file, when given
  /// The study's text, when it comes from memory rather than a file; `study` then names it in
  /// messages and relative paths inside resolve against its folder.
  std::optional<std::string> study_text;
  Capture* capture = nullptr;                  ///< where Output also records tables and figures
  io::Overrides overrides;                     ///< `--flag value` and `--set key=value`, in order
  std::map<std::string, std::string> options;  ///< non-key flags
  std::filesystem::path out_dir;               ///< where result files go
  bool json = false;                           ///< --json: the caller wants JSON on stdout
  bool png = false;                            ///< --png: write PNG beside every SVG
  bool bom = false;                            ///< --bom: CSV always with a UTF-8 byte-order mark
  bool no_bom = false;                         ///< --no-bom: never (default: when a header is non-ASCII)
  bool report = false;                         ///< --report: also write report.html into out_dir
  bool write_files = true;                     ///< false: compute and summarise only
  int verbosity = 0;
  bool quick = false;  ///< demo only: apply each DemoStudy's `quick` overrides
  /// Only check the study: load_study() marks it check_only, so the verb stops (io::StudyChecked)
  /// right after its parse and validation, before it runs or writes anything.
  bool check_only = false;
  RunOptions run;

  std::optional<std::string> option(const std::string& name) const;
};

/// How a verb ended; the registry maps it to the exit code (0, or 3 for the other two).
enum class Outcome {
  kOk,
  kFailsRequirements,  ///< finished; the design fails one of its requirements
  kNotConverged,       ///< finished; a search or simulation did not converge
};

/// What a verb returns; the CLI prints `text` (or `json` with --json) and exits with `exit_code`.
struct VerbResult {
  int exit_code = 0;  ///< 0 ok, 3 finished but not converged / design fails its requirements
  nlohmann::json json = nlohmann::json::object();
  std::string text;                ///< short human summary
  report::Section section;         ///< this run's part of the report
  std::vector<std::string> files;  ///< files written, relative to out_dir
  Outcome outcome = Outcome::kOk;  ///< verbs with a body set this; the registry sets exit_code from it
};

/// The CSV options of an invocation (--bom, --no-bom).
io::CsvOptions csv_options(const Invocation& inv);
/// A module's presentation as a verb's result: `ok` false becomes `fail`.
VerbResult verb_result(report::StudyResult r, Outcome fail = Outcome::kFailsRequirements);

/// A verb's output folder: io::OutputDir with the invocation's CSV (--bom) and PNG (--png) options,
/// or nothing at all when the invocation writes no files (every call is then a no-op).
class Output final : public io::Sink {
 public:
  explicit Output(const Invocation& inv);
  void csv(const std::string& name, const Table& t) override;
  void svg(const std::string& name, const std::string& svg) override;
  void text(const std::string& name, std::string_view content) override;
  void json(const std::string& name, const nlohmann::json& j) override;
  /// Files written so far, relative to the folder, in order.
  const std::vector<std::string>& files() const;

 private:
  std::optional<io::OutputDir> dir_;
  Capture* capture_ = nullptr;
  bool png_ = false;
  std::vector<std::string> none_;
};

/// What a verb's body gets: the invocation, its study (loaded with the overrides applied; the body
/// reads it and calls finish() before it writes anything) and its output folder.
struct VerbContext {
  const Invocation& inv;
  io::Study study;
  Output out;

  const RunOptions& run() const { return inv.run; }
};

/// The body of a verb: parse the spec, run the library, fill the result, write files through
/// ctx.out. The registry around it times the run, writes summary.json (= the result's json) and
/// run.json, lists the files and maps the outcome to the exit code.
using VerbBody = std::function<VerbResult(VerbContext&)>;
/// A verb that does its own timing and standard files (the older form; being converted to VerbBody).
using VerbFn = std::function<VerbResult(const Invocation&)>;

// Every member has a default, so a verb is written with designated initializers:
//   {.name = "run", .help = "...", .flags = cam_flags(), .body = cam_run}
struct Verb {
  std::string name = {};
  std::string help = {};
  std::vector<Flag> flags = {};
  VerbFn run = {};          ///< the older form; empty when `body` is set
  bool takes_study = true;  ///< a positional STUDY.toml is accepted
  VerbBody body = {};       ///< the verb skeleton's form (preferred)
  /// The noun's verbs work on one folder (a sweep's runs, its status, its collection): the default
  /// output folder is out/<study>/<noun>/ instead of out/<study>/<noun>-<verb>/.
  bool shared_output = false;
};

/// A built-in study that `tdk demo` runs: verb and study file (relative to examples/).
struct DemoStudy {
  std::string verb;
  std::string study;     ///< e.g. "seed001_l9_range.toml"
  std::string out_name;  ///< output sub-folder, e.g. "seed001_l9"
  /// `tdk demo --quick`: study-key overrides that cut the run's budget (search starts, generations,
  /// simulated time) while taking the same code paths. A smoke run for the sanitizer build, not the
  /// published result; the report says so.
  io::Overrides quick = {};
};

struct Capability {
  std::string name;  ///< the noun: doe, cam, tray, needle, planetary, feed, dem
  std::string help;
  std::vector<Verb> verbs;
  std::vector<DemoStudy> demo;
  std::string report_title;  ///< the demo report's section title
};

/// Every capability, in report order.
const std::vector<Capability>& registry();
const Capability* find_capability(const std::string& name);
const Verb* find_verb(const Capability& c, const std::string& name);

/// Loads the invocation's study file (or an empty study) with its overrides applied.
io::Study load_study(const Invocation& inv);
/// The folder of built-in study files: $TDK_EXAMPLES_DIR, else <source>/examples.
std::filesystem::path examples_dir();
/// Runs one verb of one capability (the path every caller takes).
VerbResult run_verb(const std::string& capability, const std::string& verb, const Invocation& inv);

/// `tdk demo`: runs every registered demo study into out_dir/<out_name>/ and writes
/// out_dir/report.html. Returns the summary; exit code 0 when every study ran.
VerbResult run_demo(const Invocation& inv);

/// `tdk report DIR`: report.html in DIR from what the folder holds (run.json, summary.json, every
/// SVG figure and CSV table, audit and requirement verdicts), for any verb's output folder.
VerbResult run_report(const std::filesystem::path& dir, const Invocation& inv);
/// The report page of one verb's result (what --report writes).
std::string verb_report_html(const std::string& capability_verb, const VerbResult& r);

/// Writes summary.json and run.json for a verb, adds them to `r.files` (older-form verbs only; the
/// skeleton does this for verbs with a body).
void write_standard_files(const Invocation& inv, const std::string& capability_verb, const io::Study& st, VerbResult& r,
                          double wall_s);

/// The result of an `audit` verb body: JSON {"capability", "audit"}, the audit as text, a report
/// section `section_id` titled `section_title`, and audit.csv.
VerbResult audit_result(VerbContext& ctx, const std::string& capability_verb, const std::string& section_id,
                        const std::string& section_title, const Audit& a);

/// Candidates within a small edit distance of `word` (or that start with it), nearest first: the
/// "did you mean" of unknown nouns, verbs and flags.
std::vector<std::string> did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

/// A flag every verb takes (-o/--out, --json, --seed, ...): the CLI binds them, the help, the man
/// page and the shell completions list them.
struct GlobalFlag {
  std::string name;        ///< long name without dashes
  std::string short_name;  ///< one letter or empty
  std::string help;
  std::string value_name;  ///< empty: a switch
};
const std::vector<GlobalFlag>& global_flags();

/// Checks a command line (the arguments after `tdk`) against the registry before it is parsed:
/// an unknown noun, verb or long flag gives a message with a did-you-mean and the list to choose
/// from. Nothing when the line names a known noun, verb and flags (or asks for help or the version).
std::optional<std::string> check_command_line(const std::vector<std::string>& args);

/// The man page tdk(1) in roff, from the registry and the global flags.
std::string man_page();
/// Shell completions (bash; zsh through bashcompinit), from the same definitions.
std::string bash_completion();
std::string zsh_completion();

}  // namespace tdk::app
