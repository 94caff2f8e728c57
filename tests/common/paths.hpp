#pragma once
// The paths the tests need, found at run time rather than compiled in: the source tree (from
// tdk_source_dir.txt, which CMake writes beside the test programs), a module's testdata folder and
// the built `tdk` (apps/tdk/tdk of the same build tree). No test object holds a path of the
// machine, so two clones of one commit compile to the same objects and a compiler cache serves both.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace tdk::test {

// The folder of the running test program (build/<preset>/tests).
inline const std::filesystem::path& program_dir() {
  static const std::filesystem::path dir = std::filesystem::read_symlink("/proc/self/exe").parent_path();
  return dir;
}

inline const std::string& source_dir() {
  static const std::string dir = [] {
    std::ifstream in(program_dir() / "tdk_source_dir.txt");
    std::string line;
    if (!std::getline(in, line) || line.empty())
      throw std::runtime_error("tests: " + (program_dir() / "tdk_source_dir.txt").string() +
                               " is missing (CMake writes it when it configures the tests)");
    return line;
  }();
  return dir;
}

// tests/<module>/testdata, the module read from the program's name (tdk_<module>_tests).
inline const std::string& testdata_dir() {
  static const std::string dir = [] {
    std::string name = std::filesystem::read_symlink("/proc/self/exe").filename().string();
    const std::string prefix = "tdk_", suffix = "_tests";
    if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size() + suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      name = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    return source_dir() + "/tests/" + name + "/testdata";
  }();
  return dir;
}

inline const std::string& cli_path() {
  static const std::string path = (program_dir().parent_path() / "apps" / "tdk" / "tdk").string();
  return path;
}

}  // namespace tdk::test

#define TDK_SOURCE_DIR (::tdk::test::source_dir())
#define TDK_TESTDATA_DIR (::tdk::test::testdata_dir())
#define TDK_CLI_PATH (::tdk::test::cli_path())
