#pragma once
// Study files (TOML) read into typed values, every key checked. Reading never stops at the first
// problem: each accessor records what is wrong (missing, wrong type, out of range, unknown key,
// missing unit) with file, line, column and key, and `Study::finish()` throws one InputError with
// all of them. Units are converted here, once: a key names its unit as a suffix (`lift_mm`) and
// `quantity()` returns SI.
//
//   io::Study st = io::Study::load("cam.toml", overrides);
//   auto cam = st.root().section("cam", /*required=*/true);
//   double D = cam.quantity("outer_diameter_mm", units::mm, std::nullopt, io::Bounds::positive());
//   st.finish();  // throws if anything was wrong, including keys nobody asked for
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tdk/core/error.hpp"
#include "tdk/core/units.hpp"

namespace toml {
inline namespace v3 {
class table;
class node;
}  // namespace v3
}  // namespace toml

namespace tdk::io {

/// Admissible range of a number; open or closed at each end.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Bounds positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Bounds non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Bounds closed(double a, double b) { return {a, b, false, false}; }
  static Bounds open(double a, double b) { return {a, b, true, true}; }
  bool contains(double v) const;
  std::string text() const;  ///< "> 0", "in [0, 90]"
};

/// `--key value` overrides from the command line: dotted key and the value as typed (parsed as a
/// TOML value; text that is not one is taken as a string).
using Overrides = std::vector<std::pair<std::string, std::string>>;

class Study;

/// Thrown by Study::finish() of a study marked check_only() that has no problem.
struct StudyChecked {};

/// A view of one TOML table in a study. Cheap to copy; valid while its Study lives.
class Section {
 public:
  /// A number in the unit the key names; returns the value in SI. The key must end in
  /// "_<u.suffix>" (checked by TDK_ASSERT). Without a default the key is required.
  ///
  /// Every number reader checks that the value is finite, in `b`, and (on a side where `b` has no
  /// bound) at most Study::kMaxMagnitude in SI. A value that fails is recorded as a problem and never
  /// returned: the reader returns the default, else 1 or 0 or a bound, whichever is admissible (integers: in
  /// [lo, hi]; lists: padded or cut to an admissible count), so code that runs before finish()
  /// cannot index or divide by it.
  double quantity(std::string_view key, Unit u, std::optional<double> def = std::nullopt, Bounds b = {});
  /// A dimensionless number.
  double number(std::string_view key, std::optional<double> def = std::nullopt, Bounds b = {});
  long long integer(std::string_view key, std::optional<long long> def = std::nullopt,
                    long long lo = std::numeric_limits<long long>::min(),
                    long long hi = std::numeric_limits<long long>::max());
  bool boolean(std::string_view key, std::optional<bool> def = std::nullopt);
  std::string string(std::string_view key, std::optional<std::string> def = std::nullopt);
  /// One of `allowed` (the message lists them).
  std::string choice(std::string_view key, const std::vector<std::string>& allowed,
                     std::optional<std::string> def = std::nullopt);
  /// An array of numbers in unit `u`, returned in SI; `min_count`..`max_count` entries.
  std::vector<double> quantities(std::string_view key, Unit u, std::optional<std::vector<double>> def = std::nullopt,
                                 Bounds b = {}, std::size_t min_count = 0,
                                 std::size_t max_count = std::numeric_limits<std::size_t>::max());
  std::vector<double> numbers(std::string_view key, std::optional<std::vector<double>> def = std::nullopt,
                              Bounds b = {}, std::size_t min_count = 0,
                              std::size_t max_count = std::numeric_limits<std::size_t>::max());
  std::vector<std::string> strings(std::string_view key, std::optional<std::vector<std::string>> def = std::nullopt);

  /// A sub-table. When absent: a problem if `required`, else an empty section (all defaults apply).
  Section section(std::string_view key, bool required = false);
  /// An array of tables (`[[tray]]`); empty when absent.
  std::vector<Section> sections(std::string_view key);

  bool has(std::string_view key) const;
  /// Keys present in this table, in file order.
  std::vector<std::string> keys() const;
  /// Marks a key as known without reading it (e.g. read by another layer).
  void accept(std::string_view key);
  /// Records a problem at `key` (its file position when present), for checks across keys.
  void problem(std::string_view key, std::string message, std::string hint = {});
  /// Dotted path of this table ("" for the root).
  const std::string& path() const { return path_; }
  std::string key_path(std::string_view key) const;
  /// Position of `key` in the file (line, column), or of this table.
  std::pair<int, int> position(std::string_view key) const;

 private:
  friend class Study;
  Section(Study* st, toml::table* t, std::string path) : st_(st), t_(t), path_(std::move(path)) {}
  const toml::node* get(std::string_view key);
  // The readers behind number()/quantity() and numbers()/quantities(); `to_si` for the magnitude check.
  double checked_number(std::string_view key, std::optional<double> def, const Bounds& b, double to_si);
  std::vector<double> checked_numbers(std::string_view key, std::optional<std::vector<double>> def, const Bounds& b,
                                      std::size_t min_count, std::size_t max_count, double to_si);
  Study* st_ = nullptr;
  toml::table* t_ = nullptr;  // null: absent optional section
  std::string path_;
};

class Study {
 public:
  /// The deepest nesting of tables, dotted keys, arrays and inline tables a study may have (a real
  /// study has a handful; the TOML parser recurses per level).
  static constexpr int kMaxDepth = 64;
  /// The largest study file read (a study is a page of keys; this is far above any real one).
  static constexpr std::size_t kMaxFileBytes = std::size_t{16} << 20;
  /// The largest magnitude a number may have in SI units where its reader gives no bound on that
  /// side (above any length, time, force or modulus of the field; catches 1e308 and typos).
  static constexpr double kMaxMagnitude = 1e15;

  /// Reads and parses a file; a TOML syntax error is an InputError with line and column.
  static Study load(const std::filesystem::path& file, const Overrides& overrides = {});
  /// Parses text; `name` stands for the file in messages.
  static Study parse(std::string_view text, std::string name, const Overrides& overrides = {});
  /// A study with no file: all defaults, plus the overrides.
  static Study empty(const Overrides& overrides = {});

  Study(Study&&) noexcept;
  Study& operator=(Study&&) noexcept;
  ~Study();

  Section root();
  /// Throws InputError with every problem recorded so far, plus every key that nothing read
  /// (with the nearest known key as a hint, which catches a forgotten unit suffix).
  void finish();
  /// A study only to be checked: finish() then throws StudyChecked when there is no problem, so that
  /// whatever reads it stops right after its parse (a sweep checks each run's resolved study through
  /// the verb's own parser before any run starts).
  void check_only(bool on = true) { check_only_ = on; }
  /// Problems recorded so far (without the unknown-key pass).
  const std::vector<Problem>& problems() const { return problems_; }
  const std::string& file() const { return file_; }
  /// FNV-1a 64 of the file text and the overrides (provenance in run.json).
  std::uint64_t hash() const { return hash_; }
  /// The folder of the study file (relative paths inside a study resolve against it).
  std::filesystem::path base_dir() const { return base_dir_; }

 private:
  friend class Section;
  Study();
  void add_problem(const toml::node* at, std::string key, std::string message, std::string hint);
  void apply_overrides(const Overrides& o);
  void collect_unknown(const toml::table& t, const std::string& path, std::vector<Problem>& out) const;

  std::unique_ptr<toml::table> root_;
  std::string file_;
  std::filesystem::path base_dir_;
  std::uint64_t hash_ = 0;
  std::vector<Problem> problems_;
  bool check_only_ = false;
  std::set<std::string> read_;                          // full dotted paths that were read
  std::map<std::string, std::set<std::string>> asked_;  // table path -> keys asked for (for hints)
  std::set<std::string> overridden_;                    // keys set from the command line
};

/// FNV-1a 64-bit hash (stable across platforms; for provenance, not security).
std::uint64_t fnv1a64(std::string_view data, std::uint64_t h = 0xcbf29ce484222325ULL);

/// Edit distance, for "did you mean" hints.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace tdk::io
