// The libFuzzer program (built with -DTDK_FUZZ=ON): the harness is chosen by the environment,
// TDK_FUZZ_HARNESS=study|set|csv|particles|doe_data|stl|checkpoint (`./dev fuzz` sets it).
#include <cstdio>
#include <cstdlib>

#include "harnesses.hpp"

namespace {
const tdk::fuzz::Harness* g_harness = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* name = std::getenv("TDK_FUZZ_HARNESS");
  g_harness = name ? tdk::fuzz::find(name) : nullptr;
  if (!g_harness) {
    std::fprintf(stderr, "tdk_fuzz: set TDK_FUZZ_HARNESS to one of:");
    for (const auto& h : tdk::fuzz::kHarnesses) std::fprintf(stderr, " %s", h.name);
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { return g_harness->run(data, size); }
