#include "tdk/io/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "tdk/core/error.hpp"
#include "tdk/io/atomic_file.hpp"

namespace tdk::io {

namespace {
std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

void trim(std::string& c) {
  const auto b = c.find_first_not_of(" \t");
  if (b == std::string::npos) {
    c.clear();
    return;
  }
  const auto e = c.find_last_not_of(" \t");
  c = c.substr(b, e - b + 1);
}

std::string column_list(const std::vector<std::string>& header) {
  std::string have;
  for (const auto& h : header) have += (have.empty() ? "" : ", ") + excerpt(h, 60);
  return excerpt(have, 400);
}

std::size_t find_column(const std::vector<std::string>& header, std::string_view name, const std::string& file) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw InputError(Problem{file, 1, 0, std::string(name), "no such column", "columns are: " + column_list(header)});
}

[[noreturn]] void bad_number(const std::string& file, int line, std::size_t row, std::size_t col,
                             const std::string& name, std::string_view s) {
  throw InputError(
      Problem{file, line, static_cast<int>(col) + 1, fmt::format("row {}, column {}", row, excerpt(name, 60)),
              s.empty() ? std::string("empty cell") : fmt::format("'{}' is not a finite number", excerpt(s, 40)),
              s.empty() ? "a number is needed" : "use a plain decimal number"});
}
}  // namespace

bool parse_number(std::string_view s, double& out) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (*b == '+') ++b;
  const auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e && std::isfinite(out);
}

std::string to_csv(const Table& t, const CsvOptions& o) {
  const auto& cols = t.columns();
  // A column that holds an infinity gets a status column after it: the number cell stays empty
  // (no "inf" text, which spreadsheets read as a word) and the status says which way it is unbounded.
  std::vector<bool> status(cols.size(), false);
  for (const auto& r : t.rows())
    for (std::size_t i = 0; i < r.size() && i < cols.size(); ++i)
      if (const double* d = std::get_if<double>(&r[i]); d && std::isinf(*d)) status[i] = true;
  bool non_ascii = false;
  for (const auto& c : cols)
    for (unsigned char ch : c) non_ascii = non_ascii || ch >= 0x80;
  std::string s;
  if (o.bom || (o.bom_when_non_ascii && non_ascii)) s += "\xEF\xBB\xBF";
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i) s += ',';
    s += quote(cols[i]);
    if (status[i]) s += ',' + quote(cols[i] + " status");
  }
  s += '\n';
  for (const auto& r : t.rows()) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (i) s += ',';
      s += quote(o.digits > 0 ? cell_text(r[i], o.digits) : cell_text(r[i]));
      if (i < status.size() && status[i]) {
        const double* d = std::get_if<double>(&r[i]);
        s += ',';
        if (d && std::isinf(*d)) s += *d > 0 ? "unbounded above" : "unbounded below";
      }
    }
    s += '\n';
  }
  return s;
}

void write_csv(const std::filesystem::path& path, const Table& t, const CsvOptions& o) {
  write_file_atomic(path, to_csv(t, o));
}

// ---- CsvReader -------------------------------------------------------------------------------

// Characters from a file (read in blocks) or from a string held whole.
struct CsvReader::Source {
  std::ifstream in;
  bool from_file = false;
  std::string buf;
  std::size_t pos = 0;

  // The next character, or -1 at the end.
  int peek() {
    if (pos == buf.size() && !refill()) return -1;
    return static_cast<unsigned char>(buf[pos]);
  }
  int get() {
    const int c = peek();
    if (c >= 0) ++pos;
    return c;
  }
  bool refill() {
    if (!from_file || !in) return false;
    buf.resize(1 << 16);
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    buf.resize(static_cast<std::size_t>(in.gcount()));
    pos = 0;
    return !buf.empty();
  }
};

CsvReader::CsvReader(const std::filesystem::path& file) : src_(std::make_unique<Source>()), file_(file.string()) {
  check_readable_file(file);
  src_->in.open(file, std::ios::binary);
  if (!src_->in) throw InputError(Problem{file_, 0, 0, "", "cannot open file", "check the path"});
  src_->from_file = true;
  read_header();
}

CsvReader::CsvReader(std::string text, std::string name) : src_(std::make_unique<Source>()), file_(std::move(name)) {
  src_->buf = std::move(text);
  read_header();
}

void CsvReader::read_header() {
  src_->peek();                                                              // the first block
  if (src_->buf.compare(src_->pos, 3, "\xEF\xBB\xBF") == 0) src_->pos += 3;  // a UTF-8 byte-order mark
  int line = 0;
  if (!record(header_, line)) throw InputError(Problem{file_, 0, 0, "", "empty CSV file", "a header row is needed"});
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i].empty()) continue;
    if (auto [it, fresh] = seen.emplace(header_[i], i); !fresh)
      throw InputError(Problem{file_, line, static_cast<int>(i) + 1, excerpt(header_[i], 60),
                               fmt::format("column name given twice (columns {} and {})", it->second + 1, i + 1),
                               "each column needs its own name"});
  }
}

CsvReader::CsvReader(CsvReader&&) noexcept = default;
CsvReader& CsvReader::operator=(CsvReader&&) noexcept = default;
CsvReader::~CsvReader() = default;

bool CsvReader::has_column(std::string_view name) const {
  for (const auto& h : header_)
    if (h == name) return true;
  return false;
}

std::size_t CsvReader::column(std::string_view name) const { return find_column(header_, name, file_); }

// One record: cells into `out`, its first line into `line`; false at the end of the input. Blank
// lines are skipped. `line` counts as the input is read (a quoted cell may hold line breaks).
bool CsvReader::record(std::vector<std::string>& out, int& line) {
  Source& s = *src_;
  for (;;) {
    out.clear();
    if (s.peek() < 0) return false;
    const int start = line_next_;
    std::string cell;
    bool quoted = false;  // the current cell was quoted (and is closed)
    for (;;) {
      int c = s.get();
      if (c == '"') {
        if (!quoted && cell.find_first_not_of(" \t") != std::string::npos)
          throw InputError(Problem{file_, line_next_, 0, "", "a quote inside an unquoted cell",
                                   "quote the whole cell (\"...\") and double a quote inside it (\"\")"});
        if (quoted)
          throw InputError(Problem{file_, line_next_, 0, "", "text after the closing quote of a cell",
                                   "a quoted cell ends at its closing quote; double a quote inside it (\"\")"});
        // A quoted cell, to its closing quote.
        cell.clear();
        const int opened = line_next_;
        for (;;) {
          c = s.get();
          if (c < 0)
            throw InputError(Problem{file_, opened, 0, "", "a quote opened on this line is never closed",
                                     "close the quote, or remove a stray one"});
          if (c == '"') {
            if (s.peek() == '"') {
              s.get();
              cell += '"';
              continue;
            }
            break;
          }
          if (c == '\n') ++line_next_;
          cell += static_cast<char>(c);
        }
        quoted = true;
        continue;
      }
      if (c == ',' || c == '\n' || c == '\r' || c < 0) {
        if (!quoted) trim(cell);
        out.push_back(std::move(cell));
        cell.clear();
        quoted = false;
        if (c == ',') continue;
        if (c == '\r' && s.peek() == '\n') s.get();
        if (c >= 0) ++line_next_;
        break;
      }
      if (quoted && c != ' ' && c != '\t')
        throw InputError(Problem{file_, line_next_, 0, "", "text after the closing quote of a cell",
                                 "a quoted cell ends at its closing quote; double a quote inside it (\"\")"});
      if (!quoted) cell += static_cast<char>(c);
    }
    if (out.size() == 1 && out[0].empty()) continue;  // a blank line
    line = start;
    return true;
  }
}

bool CsvReader::next() {
  if (!record(cells_, line_)) return false;
  ++row_;
  if (cells_.size() != header_.size())
    throw InputError(Problem{file_, line_, 0, "",
                             fmt::format("row has {} cells, the header has {}", cells_.size(), header_.size()),
                             "every row needs one value per column"});
  return true;
}

double CsvReader::number(std::size_t col, bool allow_empty) const {
  const std::string& s = cells_.at(col);
  if (s.empty() && allow_empty) return std::numeric_limits<double>::quiet_NaN();
  double x = 0;
  if (!parse_number(s, x)) bad_number(file_, line_, row_, col, header_[col], s);
  return x;
}

// ---- CsvData ---------------------------------------------------------------------------------

std::string_view CsvData::cell(std::size_t row, std::size_t col) const {
  const std::size_t k = row * header.size() + col;
  const std::size_t b = k == 0 ? 0 : end_[k - 1];
  return std::string_view(text_).substr(b, end_[k] - b);
}

void CsvData::add_row(const std::vector<std::string>& cells, int line) {
  for (const auto& c : cells) {
    text_ += c;
    end_.push_back(text_.size());
  }
  line_of_row.push_back(line);
}

namespace {
CsvData read_all(CsvReader& r) {
  CsvData d;
  d.file = r.file();
  d.header = r.header();
  building(fmt::format("the rows of {}", r.file()), [&] {
    while (r.next()) d.add_row(r.cells(), r.line());
  });
  return d;
}
}  // namespace

CsvData parse_csv(const std::string& text, const std::string& file_name) {
  CsvReader r(text, file_name);
  return read_all(r);
}

CsvData read_csv(const std::filesystem::path& path) {
  CsvReader r(path);
  return read_all(r);
}

bool CsvData::has_column(const std::string& name) const {
  for (const auto& h : header)
    if (h == name) return true;
  return false;
}

std::size_t CsvData::column(const std::string& name) const { return find_column(header, name, file); }

std::vector<double> CsvData::numbers(const std::string& name, bool allow_empty) const {
  const std::size_t c = column(name);
  std::vector<double> v(row_count());
  for (std::size_t r = 0; r < v.size(); ++r) {
    const std::string_view s = cell(r, c);
    if (s.empty() && allow_empty) {
      v[r] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    if (!parse_number(s, v[r])) bad_number(file, line_of_row[r], r + 1, c, name, s);
  }
  return v;
}

}  // namespace tdk::io
