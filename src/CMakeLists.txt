# libtdk: one library, sources by subject (engines: core kinematics gears optim dem doe plot io report;
# mechanisms: cam tray planetary feeding; app: the capability registry). Each module folder is globbed,
# so adding a file never touches a shared list.
file(GLOB_RECURSE TDK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# `tdk sweep --mpi`: OpenMPI when it is there (optional; ./dev deps installs it). Only the MPI
# scheduler sees mpi.h and MPI's compile flags (an object library of its own); libtdk links MPI's
# libraries. Without MPI, the same file builds its stubs.
if(TDK_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(TDK_WITH_MPI AND MPI_CXX_FOUND)
  list(REMOVE_ITEM TDK_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sweep/mpi.cpp)
  set(TDK_MPI ON)
  add_library(tdk_sweep_mpi OBJECT sweep/mpi.cpp)
  target_include_directories(tdk_sweep_mpi PRIVATE ${PROJECT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated
                                                   ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(tdk_sweep_mpi PRIVATE MPI::MPI_CXX nlohmann_json::nlohmann_json fmt::fmt
                                              tomlplusplus::tomlplusplus Eigen3::Eigen tdk::options)
  target_compile_definitions(tdk_sweep_mpi PRIVATE TDK_WITH_MPI=1)
  set_target_properties(tdk_sweep_mpi PROPERTIES POSITION_INDEPENDENT_CODE ON)
  message(STATUS "tdk sweep: MPI ${MPI_CXX_VERSION}")
endif()
add_library(tdk ${TDK_SOURCES})
if(TDK_MPI)
  target_sources(tdk PRIVATE $<TARGET_OBJECTS:tdk_sweep_mpi>)
  target_link_libraries(tdk PRIVATE ${MPI_CXX_LIBRARIES})
endif()
add_library(tdk::tdk ALIAS tdk)
target_include_directories(tdk
  PUBLIC ${PROJECT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tdk
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt tomlplusplus::tomlplusplus Boost::boost
         NLopt::nlopt OpenMP::OpenMP_CXX Threads::Threads
  PRIVATE tdk::options)
target_compile_definitions(tdk PUBLIC TDK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The DEM force kernel: no errno from sqrt and no FP traps assumed (so its batched loop, whose
# branches are selects, vectorises; every operation stays IEEE-exact, results unchanged)
# and no FMA contraction (portable and -march=native builds give the same bits).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dem/forces.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")

