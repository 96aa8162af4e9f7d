find_package(benchmark REQUIRED)
# dwell_add_benchmark(<name> SOURCES ... DEPENDS ...)
function(dwell_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} benchmark::benchmark benchmark::benchmark_main dwell_options)
endfunction()
# Benchmarks: bench/<layer>_bench.cpp, one executable each.
dwell_add_benchmark(theory_bench SOURCES theory_bench.cpp DEPENDS dwell::theory)
