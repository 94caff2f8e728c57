# libtdk: one library, sources by subject (engines: core kinematics gears optim dem doe plot io report;
# mechanisms: cam tray planetary feeding; app: the capability registry). Each module folder is globbed,
# so adding a file never touches a shared list.
file(GLOB_RECURSE TDK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(tdk ${TDK_SOURCES})
add_library(tdk::tdk ALIAS tdk)
target_include_directories(tdk
  PUBLIC ${PROJECT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tdk
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt tomlplusplus::tomlplusplus Boost::boost
         NLopt::nlopt OpenMP::OpenMP_CXX Threads::Threads TBB::tbb
  PRIVATE tdk::options)
target_compile_definitions(tdk PUBLIC TDK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The DEM force kernel: no errno from sqrt and no FP traps assumed (so its batched loop, whose
# branches are selects, vectorises; every operation stays IEEE-exact, results unchanged)
# and no FMA contraction (portable and -march=native builds give the same bits).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dem/forces.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
