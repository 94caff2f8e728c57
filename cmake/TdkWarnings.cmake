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
# The sanitizers, and with TDK_FUZZ libFuzzer's coverage instrumentation on every tdk source beside
# them (clang only): one build then serves the sanitizer suite and the fuzz program, which alone
# links -fsanitize=fuzzer (tests/fuzz).
if(TDK_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TDK_FUZZ needs clang (libFuzzer): configure with the `asan` preset")
endif()
if(TDK_SANITIZE OR TDK_FUZZ)
  set(_tdk_sanitizers address,undefined)
  if(TDK_FUZZ)
    set(_tdk_sanitizers fuzzer-no-link,address,undefined)
  endif()
  target_compile_options(tdk_options INTERFACE -fsanitize=${_tdk_sanitizers} -fno-omit-frame-pointer
                                               -fno-sanitize-recover=undefined)
  target_link_options(tdk_options INTERFACE -fsanitize=address,undefined)
endif()
if(TDK_NATIVE)
  target_compile_options(tdk_options INTERFACE -march=native)
endif()
