#pragma once
// CSV in and out. Headers carry units (`x_mm`); numbers are written in shortest round-trip form so
// the same result gives the same bytes. Reading reports the file, row and column of a bad cell.
//
// Reading follows RFC 4180 strictly, because a lenient reader turns a typo into silently wrong data
// (a stray quote once merged two runs of an experiment into one): comma separated; a cell is either
// unquoted (no quote inside it) or wholly quoted, with "" for a quote; a BOM is skipped, blank lines
// are skipped and spaces around a cell are trimmed. A quote inside an unquoted cell, text after a
// closing quote, a quote never closed, a row with the wrong number of cells and a column name given
// twice are each an InputError naming the file and line.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tdk/core/table.hpp"

namespace tdk::io {

struct CsvOptions {
  bool bom = false;  ///< always write a UTF-8 byte-order mark
  /// Write the mark when a column name holds non-ASCII text (μ, ≤, Chinese): Excel on a Chinese
  /// Windows then reads the file as UTF-8. Off with --no-bom.
  bool bom_when_non_ascii = true;
  int digits = 0;  ///< 0: shortest round-trip; >0: that many significant digits
};

/// Renders a table as CSV text (RFC 4180 quoting).
std::string to_csv(const Table& t, const CsvOptions& o = {});
/// Writes a table atomically.
void write_csv(const std::filesystem::path& path, const Table& t, const CsvOptions& o = {});

/// Reads a CSV one record at a time, holding only the current record (a file of a million rows
/// costs the memory of one row). The header is read on construction.
class CsvReader {
 public:
  /// Opens a file (InputError when it cannot be read or is a folder or device).
  explicit CsvReader(const std::filesystem::path& file);
  /// Reads `text`; `name` stands for the file in messages.
  CsvReader(std::string text, std::string name);
  CsvReader(CsvReader&&) noexcept;
  CsvReader& operator=(CsvReader&&) noexcept;
  ~CsvReader();

  const std::string& file() const { return file_; }
  const std::vector<std::string>& header() const { return header_; }
  bool has_column(std::string_view name) const;
  /// Index of a column; throws InputError naming the file, the missing column and the ones there are.
  std::size_t column(std::string_view name) const;

  /// Advances to the next data row; false at the end. Throws InputError on malformed input.
  bool next();
  /// The current row's cells (header().size() of them).
  const std::vector<std::string>& cells() const { return cells_; }
  /// 1-based file line where the current row starts, and its 1-based number among the data rows.
  int line() const { return line_; }
  std::size_t row() const { return row_; }
  /// The current row's cell `col` as a finite number; InputError naming file, line and column
  /// otherwise. An empty cell is NaN when `allow_empty`.
  double number(std::size_t col, bool allow_empty = false) const;

 private:
  struct Source;
  void read_header();
  bool record(std::vector<std::string>& out, int& line);
  std::unique_ptr<Source> src_;
  std::string file_;
  std::vector<std::string> header_, cells_;
  int line_ = 0;       // line of the current row
  int line_next_ = 1;  // line the input is at
  std::size_t row_ = 0;
};

/// A whole CSV read as text cells, with positions for messages. The cells are stored end to end in
/// one buffer (a million rows cost their text and one offset per cell).
class CsvData {
 public:
  std::string file;  ///< for messages
  std::vector<std::string> header;
  std::vector<int> line_of_row;  ///< 1-based file line of each row

  std::size_t row_count() const { return line_of_row.size(); }
  std::string_view cell(std::size_t row, std::size_t col) const;
  /// Index of a column; throws InputError naming the file and the missing column (and the ones there are).
  std::size_t column(const std::string& name) const;
  bool has_column(const std::string& name) const;
  /// A numeric column; throws InputError naming file, row and column of the first non-numeric cell.
  /// Empty cells are NaN when `allow_empty`, an error otherwise.
  std::vector<double> numbers(const std::string& name, bool allow_empty = false) const;

  /// Appends one row (header.size() cells).
  void add_row(const std::vector<std::string>& cells, int line);

 private:
  std::string text_;              // every cell, end to end
  std::vector<std::size_t> end_;  // end of each cell in text_, row-major
};

/// Parses CSV text (see the head of this file for the rules).
CsvData parse_csv(const std::string& text, const std::string& file_name);
CsvData read_csv(const std::filesystem::path& path);

/// Parses one CSV cell as a finite number (a leading '+' allowed); false when it is not one.
bool parse_number(std::string_view s, double& out);

}  // namespace tdk::io
