# The libFuzzer program (TDK_FUZZ=ON, clang only): one binary, the harness chosen by
# TDK_FUZZ_HARNESS. `./dev fuzz [harness|all] [seconds]` builds and runs it on tests/fuzz/corpus.
add_executable(tdk_fuzz fuzz_main.cpp)
target_link_libraries(tdk_fuzz PRIVATE tdk::tdk tdk::options)
target_link_options(tdk_fuzz PRIVATE -fsanitize=fuzzer)
