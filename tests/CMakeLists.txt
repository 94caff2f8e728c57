# One test executable per module folder (tests/<module>/*_test.cpp), discovered by CTest.
find_package(GTest REQUIRED)
# The source tree's path, read by the tests at run time (tests/common/paths.hpp): no path is compiled
# into a test object, so the objects of two clones are the same and a compiler cache serves both.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/tdk_source_dir.txt "${PROJECT_SOURCE_DIR}\n")
include(GoogleTest)
file(GLOB TDK_TEST_MODULES LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(mod ${TDK_TEST_MODULES})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${mod})
    file(GLOB TESTS_${mod} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/*_test.cpp)
    if(TESTS_${mod})
      add_executable(tdk_${mod}_tests ${TESTS_${mod}})
      target_link_libraries(tdk_${mod}_tests PRIVATE tdk::tdk GTest::gtest_main GTest::gmock tdk::options)
      # tests/common: the shared fixtures (CLI runner, study headers), as "common/....hpp".
      target_include_directories(tdk_${mod}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
      add_dependencies(tdk_${mod}_tests tdk_cli)
      # A unity build (the ci and asan presets) batches libtdk's sources, not the tests: test files
      # keep their own file-local helpers and constants under the same names.
      set_target_properties(tdk_${mod}_tests PROPERTIES UNITY_BUILD OFF)
      # The code under test is libtdk, built as the preset says; the test drivers themselves (GoogleTest
      # macros, fixtures) are compiled at -O1 in optimised builds (half the compile time, same results)
      # and at -O0 under the sanitizers (whose instrumentation makes optimising them slower still).
      if(TDK_SANITIZE)
        target_compile_options(tdk_${mod}_tests PRIVATE -O0)
      elseif(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
        target_compile_options(tdk_${mod}_tests PRIVATE -O1)
      endif()
      gtest_discover_tests(tdk_${mod}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${mod})
    endif()
  endif()
endforeach()

# `cmake --install` into a temporary prefix, then the installed tdk, man page and completions.
add_test(NAME install_into_prefix
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DPREFIX=${CMAKE_BINARY_DIR}/install_test_prefix
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install_into_prefix PROPERTIES LABELS app)
