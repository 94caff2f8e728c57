# Google Benchmark programs: bench/<module>_benchmark.cpp, one executable each.
find_package(benchmark REQUIRED)
file(GLOB TDK_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
foreach(src ${TDK_BENCHES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tdk::tdk benchmark::benchmark tdk::options)
  target_compile_definitions(${name} PRIVATE TDK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
