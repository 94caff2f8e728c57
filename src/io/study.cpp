#include "tdk/io/study.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "tdk/io/atomic_file.hpp"

namespace tdk::io {

// ---- small helpers ---------------------------------------------------------------------------

std::uint64_t fnv1a64(std::string_view data, std::uint64_t h) {
  for (unsigned char c : data) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

bool Bounds::contains(double v) const {
  if (std::isnan(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Bounds::text() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) return fmt::format("in {}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  if (has_lo) return fmt::format("{} {:g}", lo_open ? ">" : "≥", lo);
  if (has_hi) return fmt::format("{} {:g}", hi_open ? "<" : "≤", hi);
  return "any number";
}

namespace {
const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}
// A number's fallback when it fails its check: the default, else 1 or 0 (in the file's unit) when
// admissible, else the bound, so that nothing computed before finish() reports the problem ever
// sees the bad value (and no count sized from it explodes).
double fallback(std::optional<double> def, const Bounds& b) {
  if (def) return *def;
  if (b.contains(1.0)) return 1.0;
  if (b.contains(0.0)) return 0.0;
  if (std::isfinite(b.lo) && b.lo >= 0.0) return b.lo_open ? std::nextafter(b.lo, b.hi) : b.lo;
  if (std::isfinite(b.hi)) return b.hi_open ? std::nextafter(b.hi, b.lo) : b.hi;
  return 0.0;
}

// Checks one number read from a study: finite, in range, and (where the caller gave no bound on that
// side) within kMaxMagnitude, beyond which no quantity of a transplanting machine lies in SI units.
// Returns the problem's text, empty when the value is good.
std::string number_problem(double v, const Bounds& b, double to_si) {
  if (std::isnan(v)) return "is not a number (nan)";
  if (!std::isfinite(v)) return fmt::format("value {:g} is not a finite number", v);
  if (!b.contains(v)) return fmt::format("value {:g} out of range: must be {}", v, b.text());
  const double si = std::fabs(v * to_si);
  if ((!std::isfinite(b.hi) && v > 0 && si > Study::kMaxMagnitude) ||
      (!std::isfinite(b.lo) && v < 0 && si > Study::kMaxMagnitude) || !std::isfinite(v * to_si))
    return fmt::format("value {:g} is beyond any physical value of this quantity (|value| in SI units ≤ {:g})", v,
                       Study::kMaxMagnitude);
  return {};
}

// The deepest nesting of keys and values in a TOML text, found by a scan that does not recurse:
// table headers, dotted keys, arrays and inline tables each add their levels. toml++ recurses once
// per level, and a study thousands of levels deep would overflow the stack inside the parser, so
// the text is refused before it is parsed. Throws InputError naming the line.
void check_nesting(std::string_view text, const std::string& file) {
  struct Open {
    char kind;  // '[' array, '{' inline table
    int base;   // depth outside it
  };
  std::vector<Open> stack;
  int line = 1, col = 1;
  int header = 0;    // levels of the current [table] header
  int segments = 1;  // segments of the key being read
  bool key = true;   // reading a key (else a value)
  bool line_start = true;
  int depth = 0;  // depth of the value being read
  auto refuse = [&](int d) {
    throw InputError(Problem{
        file, line, col, "",
        fmt::format("keys and values nest {} levels deep here; a study may nest at most {}", d, Study::kMaxDepth),
        "check this line for a runaway dotted key, table header or nested array"});
  };
  const std::size_t n = text.size();
  std::size_t i = 0;
  auto advance = [&](std::size_t k) {
    for (std::size_t e = std::min(n, i + k); i < e; ++i) {
      if (text[i] == '\n')
        ++line, col = 1;
      else
        ++col;
    }
  };
  // Skips a string starting at text[i] (a quote); multi-line strings when tripled.
  auto skip_string = [&] {
    const char q = text[i];
    const bool triple = i + 2 < n && text[i + 1] == q && text[i + 2] == q;
    advance(triple ? 3 : 1);
    while (i < n) {
      if (q == '"' && text[i] == '\\') {
        advance(2);
        continue;
      }
      if (text[i] == q) {
        if (!triple) {
          advance(1);
          return;
        }
        if (i + 2 < n && text[i + 1] == q && text[i + 2] == q) {
          advance(3);
          while (i < n && text[i] == q) advance(1);  // up to two quotes may end the content
          return;
        }
      }
      if (!triple && text[i] == '\n') return;  // unterminated: the parser reports it
      advance(1);
    }
  };
  while (i < n) {
    const char c = text[i];
    if (c == '"' || c == '\'') {
      line_start = false;
      skip_string();
      continue;
    }
    if (c == '#') {
      while (i < n && text[i] != '\n') advance(1);
      continue;
    }
    if (c == '\n') {
      advance(1);
      if (stack.empty()) line_start = true, key = true, segments = 1;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      advance(1);
      continue;
    }
    if (line_start && stack.empty() && c == '[') {
      // A table header: [a.b] or [[a.b]]; its segments are the base of the keys below it.
      line_start = false;
      advance(text.substr(i, 2) == "[[" ? 2 : 1);
      int seg = 1;
      while (i < n && text[i] != ']' && text[i] != '\n') {
        if (text[i] == '"' || text[i] == '\'') {
          skip_string();
          continue;
        }
        if (text[i] == '.' && ++seg > Study::kMaxDepth) refuse(seg);
        advance(1);
      }
      header = seg;
      while (i < n && text[i] == ']') advance(1);
      key = false;  // the rest of the line is a comment or an error for the parser
      continue;
    }
    line_start = false;
    if (key) {
      const int base = stack.empty() ? header : stack.back().base;  // depth of the table the key is in
      if (c == '.') {
        if (base + ++segments > Study::kMaxDepth) refuse(base + segments);
      } else if (c == '=') {
        depth = base + segments;
        if (depth > Study::kMaxDepth) refuse(depth);
        key = false;
      } else if (c == '}' && !stack.empty()) {  // an empty inline table
        depth = stack.back().base;
        stack.pop_back();
        key = false;
      }
      advance(1);
      continue;
    }
    // A value.
    if (c == '[' || c == '{') {
      stack.push_back({c, depth});
      if (depth + 1 > Study::kMaxDepth) refuse(depth + 1);
      if (c == '[')
        depth += 1;
      else
        key = true, segments = 1;
    } else if ((c == ']' || c == '}') && !stack.empty()) {
      depth = stack.back().base;
      stack.pop_back();
    } else if (c == ',' && !stack.empty()) {
      if (stack.back().kind == '{')
        key = true, segments = 1;
      else
        depth = stack.back().base + 1;
    }
    advance(1);
  }
}

// Parses TOML text after the nesting check; a syntax error is an InputError with line and column.
toml::table parse_toml(std::string_view text, const std::string& file) {
  check_nesting(text, file);
  try {
    return building(fmt::format("the TOML tree of {}", file),
                    [&] { return toml::parse(text, std::string_view(file)); });
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw InputError(Problem{file, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column), "",
                             excerpt(e.description(), 300), "the file is not valid TOML"});
  }
}

// One segment of an override's dotted key: a bare key and an optional [index].
struct KeyPart {
  std::string name;
  std::optional<std::size_t> index;
};

// "section.array[2].key" as parts; an empty optional when the key is not of that form.
std::optional<std::vector<KeyPart>> split_key(std::string_view key) {
  std::vector<KeyPart> parts;
  std::size_t i = 0;
  while (true) {
    KeyPart p;
    while (i < key.size() && (std::isalnum(static_cast<unsigned char>(key[i])) || key[i] == '_' || key[i] == '-'))
      p.name += key[i++];
    if (p.name.empty()) return std::nullopt;
    if (i < key.size() && key[i] == '[') {
      std::size_t idx = 0;
      const auto [end, ec] = std::from_chars(key.data() + i + 1, key.data() + key.size(), idx);
      if (ec != std::errc() || end == key.data() + key.size() || *end != ']') return std::nullopt;
      p.index = idx;
      i = static_cast<std::size_t>(end - key.data()) + 1;
    }
    parts.push_back(std::move(p));
    if (i == key.size()) return parts;
    if (key[i] != '.') return std::nullopt;
    ++i;
  }
}
}  // namespace

// ---- Study -----------------------------------------------------------------------------------

Study::Study() : root_(std::make_unique<toml::table>()) {}
Study::Study(Study&&) noexcept = default;
Study& Study::operator=(Study&&) noexcept = default;
Study::~Study() = default;

Study Study::parse(std::string_view text, std::string name, const Overrides& overrides) {
  Study st;
  st.file_ = std::move(name);
  st.base_dir_ = std::filesystem::path(st.file_).parent_path();
  st.hash_ = fnv1a64(text);
  *st.root_ = parse_toml(text, st.file_);
  st.apply_overrides(overrides);
  return st;
}

Study Study::load(const std::filesystem::path& file, const Overrides& overrides) {
  const std::string text = read_file(file, kMaxFileBytes);
  return parse(text, file.string(), overrides);
}

Study Study::empty(const Overrides& overrides) {
  Study st;
  st.file_ = "(no study file)";
  st.apply_overrides(overrides);
  return st;
}

void Study::apply_overrides(const Overrides& o) {
  for (const auto& entry : o) {
    // Named references, not a structured binding: Clang 14 cannot capture a binding in the lambda.
    const std::string& key = entry.first;
    const std::string& value = entry.second;
    hash_ = fnv1a64(key + "=" + value, hash_);
    overridden_.insert(key);
    auto refuse = [&](std::string message, std::string hint) {
      add_problem(nullptr, key, std::move(message), std::move(hint));
    };
    const auto parts = split_key(key);
    if (!parts) {
      refuse("is not a key path", "write section.key, or section.array[2].key for one entry of an array of tables");
      continue;
    }
    if (parts->size() > static_cast<std::size_t>(kMaxDepth)) {
      refuse(fmt::format("has {} levels; a study may nest at most {}", parts->size(), kMaxDepth), "");
      continue;
    }
    // The value as TOML (same nesting check as a file); text that is not TOML is a string.
    const std::string text = "v = " + value;
    try {
      check_nesting(text, "command line --" + key);
    } catch (const InputError& e) {
      add_problem(nullptr, key, e.problems().front().message, e.problems().front().hint);
      continue;
    }
    toml::table parsed;
    bool is_toml = true;
    try {
      parsed = toml::parse(text);
    } catch (const toml::parse_error&) {
      is_toml = false;
    }
    toml::node* node = nullptr;  // the node the key names, created as tables where absent
    toml::table* t = root_.get();
    std::string where;  // the key path walked so far, for messages
    bool ok = true;
    for (std::size_t k = 0; k < parts->size() && ok; ++k) {
      const KeyPart& p = (*parts)[k];
      const bool last = k + 1 == parts->size();
      where += (where.empty() ? "" : ".") + p.name;
      node = t->get(p.name);
      if (!node && !p.index && !last) {
        t->insert_or_assign(p.name, toml::table{});
        node = t->get(p.name);
      }
      if (p.index) {
        toml::array* arr = node ? node->as_array() : nullptr;
        if (!arr) {
          refuse(fmt::format("`{}` is not an array in the study, so it has no entry [{}]", where, *p.index),
                 "add the entries to the study file first");
          ok = false;
          break;
        }
        if (*p.index >= arr->size()) {
          refuse(fmt::format("`{}` has {} entries (numbered from 0), so it has no entry [{}]", where, arr->size(),
                             *p.index),
                 "");
          ok = false;
          break;
        }
        node = arr->get(*p.index);
        where += fmt::format("[{}]", *p.index);
      }
      if (last) break;
      if (auto* sub = node->as_table()) {
        t = sub;
        continue;
      }
      if (const auto* arr = node->as_array(); arr && !arr->empty() && arr->get(0)->is_table())
        refuse(fmt::format("`{}` is an array of tables", where),
               fmt::format("address one entry: --set {}[0].{}", where, (*parts)[k + 1].name));
      else
        refuse(fmt::format("`{}` is {}, not a table", where, type_name(*node)), "");
      ok = false;
    }
    if (!ok) continue;
    // A whole table or array of tables is never replaced by a plain value.
    const bool new_is_table =
        is_toml && parsed.get("v") && (parsed.get("v")->is_table() || parsed.get("v")->is_array());
    if (node && !new_is_table) {
      if (node->is_table()) {
        refuse(fmt::format("`{}` is a table; set one of its keys", where), fmt::format("--set {}.KEY=VALUE", where));
        continue;
      }
      if (const auto* arr = node->as_array(); arr && !arr->empty() && arr->get(0)->is_table()) {
        refuse(fmt::format("`{}` is an array of tables; set a key of one entry", where),
               fmt::format("--set {}[0].KEY=VALUE", where));
        continue;
      }
    }
    const KeyPart& leaf = parts->back();
    auto assign = [&](const auto& v) {
      if (leaf.index) {
        toml::array* arr = t->get(leaf.name)->as_array();
        arr->replace(arr->cbegin() + static_cast<std::ptrdiff_t>(*leaf.index), v);
      } else {
        t->insert_or_assign(leaf.name, v);
      }
    };
    if (is_toml && parsed.contains("v"))
      assign(*parsed.get("v"));
    else
      assign(value);
  }
}

Section Study::root() { return Section(this, root_.get(), ""); }

void Study::add_problem(const toml::node* at, std::string key, std::string message, std::string hint) {
  Problem p;
  p.file = overridden_.count(key) ? std::string("command line --") + key : file_;
  if (at && !overridden_.count(key)) {
    p.line = static_cast<int>(at->source().begin.line);
    p.column = static_cast<int>(at->source().begin.column);
  }
  p.key = std::move(key);
  p.message = std::move(message);
  p.hint = std::move(hint);
  problems_.push_back(std::move(p));
}

void Study::collect_unknown(const toml::table& t, const std::string& path, std::vector<Problem>& out) const {
  for (auto&& [k, v] : t) {
    const std::string full = path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
    if (!read_.count(full)) {
      Problem p;
      p.file = overridden_.count(full) ? "command line --" + full : file_;
      p.line = static_cast<int>(k.source().begin.line);
      p.column = static_cast<int>(k.source().begin.column);
      p.key = full;
      p.message = "unknown key";
      // Nearest key that was asked for in this table.
      auto it = asked_.find(path);
      std::string best;
      std::size_t best_d = 1000;
      if (it != asked_.end()) {
        for (const auto& cand : it->second) {
          std::size_t d = edit_distance(k.str(), cand);
          if (cand.rfind(std::string(k.str()) + "_", 0) == 0) d = 0;  // unit suffix forgotten
          if (d < best_d) best_d = d, best = cand;
        }
      }
      if (!best.empty() && best_d <= std::max<std::size_t>(3, k.str().size() / 3)) {
        p.hint = best.rfind(std::string(k.str()) + "_", 0) == 0
                     ? fmt::format("did you mean `{}`? the unit is part of the key name", best)
                     : fmt::format("did you mean `{}`?", best);
      } else if (it != asked_.end() && !it->second.empty()) {
        std::string all;
        for (const auto& c : it->second) all += (all.empty() ? "" : ", ") + c;
        p.hint = "known keys here: " + all;
      }
      out.push_back(std::move(p));
      continue;
    }
    if (const auto* sub = v.as_table()) collect_unknown(*sub, full, out);
    if (const auto* arr = v.as_array()) {
      for (std::size_t i = 0; i < arr->size(); ++i)
        if (const auto* st = arr->get(i)->as_table()) collect_unknown(*st, fmt::format("{}[{}]", full, i), out);
    }
  }
}

void Study::finish() {
  std::vector<Problem> all = problems_;
  collect_unknown(*root_, "", all);
  if (!all.empty()) throw InputError(std::move(all));
  if (check_only_) throw StudyChecked{};
}

// ---- Section ---------------------------------------------------------------------------------

std::string Section::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

const toml::node* Section::get(std::string_view key) {
  const std::string full = key_path(key);
  st_->asked_[path_].insert(std::string(key));
  if (!t_) return nullptr;
  const toml::node* n = t_->get(key);
  if (n) st_->read_.insert(full);
  return n;
}

bool Section::has(std::string_view key) const { return t_ && t_->contains(key); }

std::vector<std::string> Section::keys() const {
  std::vector<std::string> k;
  if (t_)
    for (auto&& [key, v] : *t_) k.emplace_back(key.str());
  return k;
}

void Section::accept(std::string_view key) {
  st_->asked_[path_].insert(std::string(key));
  st_->read_.insert(key_path(key));
}

void Section::problem(std::string_view key, std::string message, std::string hint) {
  const toml::node* n = t_ ? t_->get(key) : nullptr;
  if (!n) n = t_;
  st_->add_problem(n, key_path(key), std::move(message), std::move(hint));
}

std::pair<int, int> Section::position(std::string_view key) const {
  const toml::node* n = t_ ? t_->get(key) : nullptr;
  if (!n) n = t_;
  if (!n) return {0, 0};
  return {static_cast<int>(n->source().begin.line), static_cast<int>(n->source().begin.column)};
}

double Section::number(std::string_view key, std::optional<double> def, Bounds b) {
  return checked_number(key, def, b, 1.0);
}

double Section::checked_number(std::string_view key, std::optional<double> def, const Bounds& b, double to_si) {
  const toml::node* n = get(key);
  if (!n) {
    if (!def)
      st_->add_problem(t_, key_path(key), "missing required key", fmt::format("add `{} = <number>`", excerpt(key)));
    return fallback(def, b);
  }
  if (!n->is_number()) {
    st_->add_problem(n, key_path(key), fmt::format("expected a number, found {}", type_name(*n)), "");
    return fallback(def, b);
  }
  const double v = n->value<double>().value_or(std::numeric_limits<double>::quiet_NaN());
  if (std::string why = number_problem(v, b, to_si); !why.empty()) {
    st_->add_problem(n, key_path(key), std::move(why), "");
    return fallback(def, b);
  }
  return v;
}

double Section::quantity(std::string_view key, Unit u, std::optional<double> def, Bounds b) {
  TDK_ASSERT(u.suffix.empty() ||
             (key.size() > u.suffix.size() && key.substr(key.size() - u.suffix.size()) == u.suffix));
  // Bounds are given in SI by the caller; check in the file's unit so the message reads naturally.
  Bounds bu = b;
  bu.lo = b.lo / u.to_si;
  bu.hi = b.hi / u.to_si;
  const std::optional<double> def_u = def ? std::optional<double>(*def / u.to_si) : std::nullopt;
  return checked_number(key, def_u, bu, u.to_si) * u.to_si;
}

long long Section::integer(std::string_view key, std::optional<long long> def, long long lo, long long hi) {
  const toml::node* n = get(key);
  // A value that fails its check is replaced by one in range (the default, else the bound nearest 0).
  const long long safe = def ? *def : std::clamp(0LL, lo, hi);
  if (!n) {
    if (def) return *def;
    st_->add_problem(t_, key_path(key), "missing required key", fmt::format("add `{} = <integer>`", excerpt(key)));
    return safe;
  }
  long long v = 0;
  if (const auto* i = n->as_integer()) {
    v = i->get();
  } else if (const auto* f = n->as_floating_point();
             f && std::floor(f->get()) == f->get() && std::fabs(f->get()) < 9e15) {
    v = static_cast<long long>(f->get());
  } else {
    st_->add_problem(n, key_path(key),
                     n->is_floating_point() ? fmt::format("expected an integer, found {:g}", n->value_or(0.0))
                                            : fmt::format("expected an integer, found {}", type_name(*n)),
                     "");
    return safe;
  }
  if (v < lo || v > hi) {
    st_->add_problem(n, key_path(key), fmt::format("value {} out of range: must be in [{}, {}]", v, lo, hi), "");
    return safe;
  }
  return v;
}

bool Section::boolean(std::string_view key, std::optional<bool> def) {
  const toml::node* n = get(key);
  if (!n) {
    if (def) return *def;
    st_->add_problem(t_, key_path(key), "missing required key", fmt::format("add `{} = true|false`", key));
    return false;
  }
  if (const auto* b = n->as_boolean()) return b->get();
  st_->add_problem(n, key_path(key), fmt::format("expected true or false, found {}", type_name(*n)), "");
  return false;
}

std::string Section::string(std::string_view key, std::optional<std::string> def) {
  const toml::node* n = get(key);
  if (!n) {
    if (def) return *def;
    st_->add_problem(t_, key_path(key), "missing required key", fmt::format("add `{} = \"...\"`", excerpt(key)));
    return {};
  }
  if (const auto* s = n->as_string()) return s->get();
  st_->add_problem(n, key_path(key), fmt::format("expected a string, found {}", type_name(*n)), "");
  return {};
}

std::string Section::choice(std::string_view key, const std::vector<std::string>& allowed,
                            std::optional<std::string> def) {
  const bool present = has(key);
  std::string v = string(key, def);
  if (!present && def) return v;
  if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
    std::string all;
    for (const auto& a : allowed) all += (all.empty() ? "" : ", ") + a;
    if (present) problem(key, fmt::format("'{}' is not one of: {}", excerpt(v), all));
    return allowed.empty() ? v : (def ? *def : allowed.front());
  }
  return v;
}

std::vector<double> Section::numbers(std::string_view key, std::optional<std::vector<double>> def, Bounds b,
                                     std::size_t min_count, std::size_t max_count) {
  return checked_numbers(key, std::move(def), b, min_count, max_count, 1.0);
}

std::vector<double> Section::checked_numbers(std::string_view key, std::optional<std::vector<double>> def,
                                             const Bounds& b, std::size_t min_count, std::size_t max_count,
                                             double to_si) {
  const toml::node* n = get(key);
  // A list that fails its count is padded or cut to a count it may have, so code that indexes it
  // before finish() reports the problem stays in bounds.
  auto fit = [&](std::vector<double> v) {
    if (v.size() < min_count) v.resize(min_count, fallback(std::nullopt, b));
    if (v.size() > max_count) v.resize(max_count);
    return v;
  };
  if (!n) {
    if (def) return *def;
    st_->add_problem(t_, key_path(key), "missing required key", fmt::format("add `{} = [ ... ]`", excerpt(key)));
    return fit({});
  }
  const auto* arr = n->as_array();
  if (!arr) {
    st_->add_problem(n, key_path(key), fmt::format("expected an array of numbers, found {}", type_name(*n)), "");
    return fit({});
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node* e = arr->get(i);
    if (!e->is_number()) {
      st_->add_problem(e, fmt::format("{}[{}]", key_path(key), i),
                       fmt::format("expected a number, found {}", type_name(*e)), "");
      continue;
    }
    const double v = e->value<double>().value_or(std::numeric_limits<double>::quiet_NaN());
    if (std::string why = number_problem(v, b, to_si); !why.empty()) {
      st_->add_problem(e, fmt::format("{}[{}]", key_path(key), i), std::move(why), "");
      out.push_back(fallback(std::nullopt, b));
      continue;
    }
    out.push_back(v);
  }
  if (out.size() < min_count || out.size() > max_count) {
    st_->add_problem(n, key_path(key),
                     max_count == min_count
                         ? fmt::format("needs exactly {} values, has {}", min_count, out.size())
                         : fmt::format("needs {} to {} values, has {}", min_count, max_count, out.size()),
                     "");
    return fit(std::move(out));
  }
  return out;
}

std::vector<double> Section::quantities(std::string_view key, Unit u, std::optional<std::vector<double>> def, Bounds b,
                                        std::size_t min_count, std::size_t max_count) {
  Bounds bu = b;
  bu.lo = b.lo / u.to_si;
  bu.hi = b.hi / u.to_si;
  std::optional<std::vector<double>> du;
  if (def) {
    du = *def;
    for (auto& x : *du) x /= u.to_si;
  }
  auto v = checked_numbers(key, du, bu, min_count, max_count, u.to_si);
  for (auto& x : v) x *= u.to_si;
  return v;
}

std::vector<std::string> Section::strings(std::string_view key, std::optional<std::vector<std::string>> def) {
  const toml::node* n = get(key);
  if (!n) {
    if (def) return *def;
    st_->add_problem(t_, key_path(key), "missing required key", fmt::format("add `{} = [\"...\"]`", key));
    return {};
  }
  std::vector<std::string> out;
  if (const auto* s = n->as_string()) {  // a single string is accepted as a one-element list
    out.push_back(s->get());
    return out;
  }
  const auto* arr = n->as_array();
  if (!arr) {
    st_->add_problem(n, key_path(key), fmt::format("expected an array of strings, found {}", type_name(*n)), "");
    return out;
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node* e = arr->get(i);
    if (const auto* s = e->as_string())
      out.push_back(s->get());
    else
      st_->add_problem(e, fmt::format("{}[{}]", key_path(key), i), "expected a string", "");
  }
  return out;
}

Section Section::section(std::string_view key, bool required) {
  const toml::node* n = get(key);
  if (!n) {
    if (required)
      st_->add_problem(t_, key_path(key), "missing required section", fmt::format("add a [{}] table", key_path(key)));
    return Section(st_, nullptr, key_path(key));
  }
  auto* t = const_cast<toml::node*>(n)->as_table();
  if (!t) {
    st_->add_problem(n, key_path(key), fmt::format("expected a table, found {}", type_name(*n)), "");
    return Section(st_, nullptr, key_path(key));
  }
  return Section(st_, t, key_path(key));
}

std::vector<Section> Section::sections(std::string_view key) {
  std::vector<Section> out;
  const toml::node* n = get(key);
  if (!n) return out;
  if (auto* t = const_cast<toml::node*>(n)->as_table()) {  // a single table is accepted too
    out.push_back(Section(st_, t, key_path(key)));
    return out;
  }
  auto* arr = const_cast<toml::node*>(n)->as_array();
  if (!arr) {
    st_->add_problem(n, key_path(key), fmt::format("expected an array of tables, found {}", type_name(*n)), "");
    return out;
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto* t = arr->get(i)->as_table();
    if (!t) {
      st_->add_problem(arr->get(i), fmt::format("{}[{}]", key_path(key), i), "expected a table", "");
      continue;
    }
    out.push_back(Section(st_, t, fmt::format("{}[{}]", key_path(key), i)));
  }
  return out;
}

}  // namespace tdk::io
