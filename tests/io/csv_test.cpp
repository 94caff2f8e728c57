#include "tdk/io/csv.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "tdk/core/error.hpp"
#include "tdk/io/atomic_file.hpp"

using tdk::InputError;
using tdk::Table;

TEST(Csv, RoundTripsNumbersAndQuotedText) {
  Table t({"name", "x_mm"});
  t.add_row({std::string("a, \"b\""), 0.1});
  t.add_row({std::string("中文"), 1e-20});
  const std::string s = tdk::io::to_csv(t);
  auto d = tdk::io::parse_csv(s, "mem.csv");
  ASSERT_EQ(d.row_count(), 2u);
  EXPECT_EQ(d.cell(0, 0), "a, \"b\"");
  EXPECT_EQ(d.cell(1, 0), "中文");
  auto x = d.numbers("x_mm");
  EXPECT_EQ(x[0], 0.1);  // shortest round-trip form is exact
  EXPECT_EQ(x[1], 1e-20);
}

TEST(Csv, BomIsWrittenAndSkipped) {
  Table t({"列"});
  t.add_row({1.0});
  const std::string s = tdk::io::to_csv(t, {.bom = true});
  EXPECT_EQ(s.substr(0, 3), "\xEF\xBB\xBF");
  EXPECT_EQ(tdk::io::parse_csv(s, "b.csv").header[0], "列");
}

TEST(Csv, NonNumericCellNamesRowAndColumn) {
  auto d = tdk::io::parse_csv("a,b\n1,2\n3,x\n", "data.csv");
  try {
    d.numbers("b");
    FAIL();
  } catch (const InputError& e) {
    const auto& p = e.problems()[0];
    EXPECT_EQ(p.file, "data.csv");
    EXPECT_EQ(p.line, 3);
    EXPECT_EQ(p.column, 2);
    EXPECT_NE(p.key.find("row 2"), std::string::npos);
  }
  EXPECT_THROW(d.column("c"), InputError);
  EXPECT_THROW(tdk::io::parse_csv("a,b\n1\n", "short.csv"), InputError);
}

TEST(AtomicFile, LeavesNoTemporaryBehind) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "tdk_atomic_test";
  fs::remove_all(dir);
  tdk::io::write_file_atomic(dir / "sub" / "a.txt", "hello");
  EXPECT_EQ(tdk::io::read_file(dir / "sub" / "a.txt"), "hello");
  int n = 0;
  for (auto& e : fs::directory_iterator(dir / "sub")) (void)e, ++n;
  EXPECT_EQ(n, 1);
  fs::remove_all(dir);
}

// ---- hostile input ---------------------------------------------------------------------------

namespace {
tdk::Problem csv_problem(const std::string& text) {
  try {
    tdk::io::parse_csv(text, "bad.csv");
  } catch (const InputError& e) {
    return e.problems().front();
  }
  ADD_FAILURE() << "expected InputError for: " << text;
  return {};
}
}  // namespace

// A stray quote once merged two rows silently; every malformed quote is now an error at its line.
TEST(CsvHostile, StrayQuotesAreErrorsNamingTheLine) {
  auto p = csv_problem("a,b\n1,2\n3,\"4\n5,6\n");
  EXPECT_EQ(p.line, 3);
  EXPECT_NE(p.message.find("never closed"), std::string::npos);
  p = csv_problem("a,b\n1,2\n3,4\"\n5,6\n");
  EXPECT_EQ(p.line, 3);
  EXPECT_NE(p.message.find("inside an unquoted cell"), std::string::npos);
  p = csv_problem("a,b\n1,\"2\"3\n");
  EXPECT_EQ(p.line, 2);
  EXPECT_NE(p.message.find("after the closing quote"), std::string::npos);
  // What RFC 4180 allows still reads: quoted commas, doubled quotes, line breaks, spaces around.
  const auto d = tdk::io::parse_csv("name,x\n \"a,b\" ,1\n\"say \"\"hi\"\"\",2\n\"two\nlines\",3\n", "ok.csv");
  ASSERT_EQ(d.row_count(), 3u);
  EXPECT_EQ(d.cell(0, 0), "a,b");
  EXPECT_EQ(d.cell(1, 0), "say \"hi\"");
  EXPECT_EQ(d.cell(2, 0), "two\nlines");
  EXPECT_EQ(d.line_of_row[2], 4);
}

TEST(CsvHostile, RepeatedColumnNamesAreAnError) {
  const auto p = csv_problem("x_m,y_m,x_m\n1,2,3\n");
  EXPECT_EQ(p.line, 1);
  EXPECT_EQ(p.column, 3);
  EXPECT_NE(p.message.find("given twice"), std::string::npos);
}

TEST(CsvHostile, NonFiniteCellsAreNotNumbers) {
  const auto d = tdk::io::parse_csv("a\ninf\nnan\n1e999\n", "n.csv");
  EXPECT_THROW(d.numbers("a"), InputError);
}

// The streaming reader holds one row: a file read row by row gives the same cells and lines.
TEST(CsvHostile, StreamingReaderMatchesWholeFileReader) {
  namespace fs = std::filesystem;
  const fs::path f = fs::temp_directory_path() / "tdk_csv_stream_test.csv";
  std::string text = "\xEF\xBB\xBFx_m,r_m\r\n";
  for (int i = 0; i < 70000; ++i) text += std::to_string(i) + ".5," + (i % 3 == 0 ? "\"1\"" : "2") + "\r\n";
  tdk::io::write_file_atomic(f, text);
  tdk::io::CsvReader r(f);
  const auto all = tdk::io::read_csv(f);
  const auto x = all.numbers("x_m");
  std::size_t n = 0;
  while (r.next()) {
    ASSERT_EQ(r.number(0), x[n]);
    ASSERT_EQ(r.line(), all.line_of_row[n]);
    ++n;
  }
  EXPECT_EQ(n, 70000u);
  EXPECT_EQ(all.header[0], "x_m");
  fs::remove(f);
}

TEST(AtomicFile, ErrorsNameTheTargetAndTheReason) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "tdk_atomic_err";
  fs::remove_all(dir);
  fs::create_directories(dir);
  tdk::io::write_file_atomic(dir / "blocker", "x");
  try {
    tdk::io::write_file_atomic(dir / "blocker" / "a.csv", "x");
    FAIL();
  } catch (const tdk::RuntimeError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("blocker/a.csv"), std::string::npos) << m;
    EXPECT_EQ(m.find(".tmp"), std::string::npos) << m;
    EXPECT_NE(m.find("Not a directory"), std::string::npos) << m;
  }
  fs::create_directories(dir / "folder");
  try {  // rename onto a folder fails after the write: the message is the OS reason, not "Success"
    tdk::io::write_file_atomic(dir / "folder", "x");
    FAIL();
  } catch (const tdk::RuntimeError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find("Success"), std::string::npos) << m;
    EXPECT_NE(m.find("Is a directory"), std::string::npos) << m;
  }
  EXPECT_THROW(tdk::io::read_file(dir / "folder"), InputError);
  fs::remove_all(dir);
}
