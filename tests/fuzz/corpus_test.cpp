// Every input kept under tests/fuzz/corpus/<harness>/ (the seeds from examples/, the hostile-input
// campaign's cases and what fuzzing found) replayed through its harness in every build: an input
// error is the expected answer, a crash or any other exception fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/paths.hpp"
#include "harnesses.hpp"

namespace fs = std::filesystem;

namespace {
const fs::path kCorpus = fs::path(TDK_TESTDATA_DIR).parent_path() / "corpus";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
}  // namespace

class Corpus : public ::testing::TestWithParam<tdk::fuzz::Harness> {};

TEST_P(Corpus, EveryKeptInputIsAnsweredWithoutACrash) {
  const fs::path dir = kCorpus / GetParam().name;
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string in = slurp(e.path());
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(GetParam().run(reinterpret_cast<const std::uint8_t*>(in.data()), in.size()));
    ++n;
  }
  EXPECT_GT(n, 0) << "no seeds for harness " << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Harnesses, Corpus, ::testing::ValuesIn(tdk::fuzz::kHarnesses),
                         [](const auto& info) { return std::string(info.param.name); });
