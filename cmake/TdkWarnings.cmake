# Warning and sanitizer flags, applied per target through tdk_target_options().
add_library(tdk_options INTERFACE)
add_library(tdk::options ALIAS tdk_options)
target_compile_options(tdk_options INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 at -O2/-O3 reports false -Wrestrict / -Wstringop-overflow on std::string assignments inlined
# from libstdc++ (GCC bugs 105329, 105651) and false -Wmaybe-uninitialized inside Eigen fixed-size
# types. They are noise, not findings, so they are switched off for GCC (clang keeps its own checks).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(tdk_options INTERFACE -Wno-restrict -Wno-stringop-overflow -Wno-maybe-uninitialized)
endif()
if(TDK_WERROR)
  target_compile_options(tdk_options INTERFACE -Werror)
endif()
if(TDK_SANITIZE)
  target_compile_options(tdk_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(tdk_options INTERFACE -fsanitize=address,undefined)
endif()
if(TDK_FUZZ)
  # libFuzzer's coverage instrumentation on every tdk source, with the sanitizers that turn a silent
  # memory error into a finding; the fuzz program itself links -fsanitize=fuzzer (tests/fuzz).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TDK_FUZZ needs clang (libFuzzer): configure with the `fuzz` preset")
  endif()
  target_compile_options(tdk_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined)
  target_link_options(tdk_options INTERFACE -fsanitize=address,undefined)
endif()
if(TDK_NATIVE)
  target_compile_options(tdk_options INTERFACE -march=native)
endif()
