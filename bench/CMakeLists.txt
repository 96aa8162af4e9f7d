find_package(benchmark REQUIRED)
# dwell_add_benchmark(<name> SOURCES ... DEPENDS ...)
function(dwell_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} benchmark::benchmark benchmark::benchmark_main dwell_options)
endfunction()
# Benchmarks: bench/<layer>_bench.cpp, one executable each.
dwell_add_benchmark(theory_bench SOURCES theory_bench.cpp DEPENDS dwell::theory)
# Closed-loop throughput per built-in scenario, and per-tick Supervisor::Step latency / allocations.
dwell_add_benchmark(sim_bench SOURCES sim_bench.cpp DEPENDS dwell::scenario)
dwell_add_benchmark(supervisor_bench SOURCES supervisor_bench.cpp DEPENDS dwell::scenario dwell::supervisor)
target_include_directories(supervisor_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # the tests' allocation counter
# A plain executable that steps a ch3-sim supervisor N times, for bench/callgrind_tick.sh.
add_executable(supervisor_tick_driver supervisor_tick_driver.cpp)
target_link_libraries(supervisor_tick_driver PRIVATE dwell::scenario dwell::supervisor dwell_options)
dwell_add_benchmark(sweep_bench SOURCES sweep_bench.cpp DEPENDS dwell::scenario)
# Not dwell: the ch3-sim loop hand-fused in plain C++, the practical floor bench/compare_numpy.py reports against.
dwell_add_benchmark(ch3_sim_plain_bench SOURCES ch3_sim_plain_bench.cpp DEPENDS Eigen3::Eigen Boost::headers)
# Chapter 2 geometry on the per-tick path: field-of-view witness, Bézier unicycle reference (2-6).
dwell_add_benchmark(geometry_bench SOURCES geometry_bench.cpp DEPENDS dwell::regions dwell::planning)
# Chapter 5 learning per tick: (5-29) with and without a history-stack event (L = 16, N = 20).
dwell_add_benchmark(learning_bench SOURCES learning_bench.cpp DEPENDS dwell::learning)
