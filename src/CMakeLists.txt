# libtdk: one library, built from one object target per module (src/<module>/, globbed, so adding
# a file never touches a list and a new module is one tdk_module() line).
#
# Each module names the modules it may use. The names are enforced at configure time: a source or
# public header of a module that includes "tdk/<other>/..." of a module it does not name stops the
# configure with the file, the include and the allowed list (an engine can never include a
# mechanism, nor a mechanism another mechanism, even by accident). The dependencies are transitive:
# a module may use whatever the modules it names may use.
#
# Engines: core kinematics gears optim dem doe plot io report. Shared data: tray. Mechanisms: cam
# planetary feeding thin pot. app: the capability registry, on top of everything.
set(TDK_THIRD_PARTY Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt tomlplusplus::tomlplusplus Boost::boost
    NLopt::nlopt OpenMP::OpenMP_CXX Threads::Threads TBB::tbb)
set(TDK_MODULES "")

function(tdk_module name)
  # The allowed set: the named modules and everything they may use.
  set(allowed ${name})
  foreach(dep ${ARGN})
    get_property(dep_allowed GLOBAL PROPERTY TDK_ALLOWED_${dep})
    if(NOT dep_allowed)
      message(FATAL_ERROR "tdk_module(${name}): '${dep}' is not declared above it")
    endif()
    list(APPEND allowed ${dep_allowed})
  endforeach()
  list(REMOVE_DUPLICATES allowed)
  set_property(GLOBAL PROPERTY TDK_ALLOWED_${name} ${allowed})

  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  file(GLOB_RECURSE hdrs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.hpp
       ${PROJECT_SOURCE_DIR}/include/tdk/${name}/*.hpp)
  foreach(f ${srcs} ${hdrs})
    file(STRINGS ${f} includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"tdk/[a-z_]+/")
    foreach(inc ${includes})
      string(REGEX REPLACE ".*\"tdk/([a-z_]+)/.*" "\\1" used "${inc}")
      if(NOT used IN_LIST allowed)
        file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
        message(FATAL_ERROR "${rel}: module '${name}' includes tdk/${used}/, but may use only: ${allowed}")
      endif()
    endforeach()
  endforeach()

  if(srcs)
    add_library(tdk_${name} OBJECT ${srcs})
    target_include_directories(tdk_${name} PRIVATE ${PROJECT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated
                                                   ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(tdk_${name} PRIVATE ${TDK_THIRD_PARTY} tdk::options)
    set_property(GLOBAL APPEND PROPERTY TDK_OBJECT_TARGETS tdk_${name})
  endif()
endfunction()

# Engines.
tdk_module(core)
tdk_module(kinematics core)
tdk_module(optim core)
tdk_module(gears core)
tdk_module(io core)
if(TDK_WITH_OCCT)  # io/step.cpp builds its solids with Open CASCADE
  target_include_directories(tdk_io SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
  target_compile_definitions(tdk_io PRIVATE TDK_HAVE_OCCT=1)
endif()
tdk_module(plot core)
tdk_module(report core)
tdk_module(doe core io optim plot report)
tdk_module(dem core io plot report)
# Sweeps of any study over a design, calibration (no mechanism: a run is a study file and a command).
tdk_module(sweep core io doe plot report)
# Shared data.
tdk_module(tray core io)
# Mechanisms.
tdk_module(cam core io kinematics tray plot report)
tdk_module(planetary core io gears kinematics optim plot report)
tdk_module(feeding core io kinematics doe plot)
tdk_module(thin core io kinematics tray plot doe report)
# The root–soil pot extraction (RSML through expat).
tdk_module(pot core io kinematics plot doe sweep dem tray)
find_package(EXPAT REQUIRED)  # RSML root files (expat: MIT, Debian libexpat1-dev)
target_link_libraries(tdk_pot PRIVATE EXPAT::EXPAT)
# The registry and the command line's glue.
tdk_module(app core kinematics optim gears io plot report doe dem sweep tray cam planetary feeding thin pot)

# Every folder under src/ is a module declared above.
file(GLOB dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${dirs})
  get_property(known GLOBAL PROPERTY TDK_ALLOWED_${d})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${d} AND NOT known)
    message(FATAL_ERROR "src/${d}/ is not declared with tdk_module() in src/CMakeLists.txt")
  endif()
endforeach()

get_property(TDK_OBJECT_TARGETS GLOBAL PROPERTY TDK_OBJECT_TARGETS)
set(TDK_OBJECTS "")
foreach(t ${TDK_OBJECT_TARGETS})
  list(APPEND TDK_OBJECTS $<TARGET_OBJECTS:${t}>)
endforeach()
add_library(tdk ${TDK_OBJECTS})
# `tdk sweep --mpi`: OpenMPI when it is there (optional; ./dev deps installs it). Only the sweep
# module sees MPI's headers and flags; without MPI, src/sweep/mpi.cpp builds its stubs.
if(TDK_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    target_link_libraries(tdk_sweep PRIVATE MPI::MPI_CXX)
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/sweep/mpi.cpp
                                PROPERTIES COMPILE_DEFINITIONS TDK_WITH_MPI=1)
    target_link_libraries(tdk PRIVATE MPI::MPI_CXX)
    message(STATUS "tdk sweep: MPI ${MPI_CXX_VERSION}")
  else()
    message(STATUS "tdk sweep: no MPI found; --mpi disabled")
  endif()
endif()
add_library(tdk::tdk ALIAS tdk)
target_include_directories(tdk PUBLIC ${PROJECT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(tdk PUBLIC ${TDK_THIRD_PARTY} PRIVATE tdk::options EXPAT::EXPAT)
if(TDK_WITH_OCCT)  # io/step.cpp: solids, STEP AP214 and STL through Open CASCADE
  target_link_libraries(tdk PRIVATE TKSTEP TKSTEPBase TKXSBase TKSTL TKMesh TKPrim TKGeomAlgo TKTopAlgo TKShHealing TKBRep TKGeomBase TKG3d TKG2d TKMath TKernel)
endif()
# The DEM force kernel: no errno from sqrt and no FP traps assumed (so its batched loop, whose
# branches are selects, vectorises; every operation stays IEEE-exact, results unchanged)
# and no FMA contraction (portable and -march=native builds give the same bits).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dem/forces.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
