find_package(benchmark REQUIRED)

# dpb_add_benchmark(<name> SOURCES <cpp...> [LIBRARIES <targets...>])
function(dpb_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE dpb::dpb dpb_warnings benchmark::benchmark ${ARG_LIBRARIES})
endfunction()

dpb_add_benchmark(bench_selection SOURCES selection.cpp)
dpb_add_benchmark(bench_update SOURCES update.cpp)

# The Avoiding environment's distance backends on the pool's own queries.
if(TARGET dpb::avoiding)
  dpb_add_benchmark(bench_avoiding_distance SOURCES avoiding_distance.cpp LIBRARIES dpb::avoiding)
endif()

# The paper's six baselines: one batch selection each at K = 20,000, M = 100; one posterior update.
dpb_add_benchmark(bench_baselines SOURCES baselines.cpp)

# dpb-study: the time from an answer to the next query, database write included (K = 20,000).
if(TARGET dpb_study_tool)
  add_executable(bench_study_latency study_latency.cpp)
  target_link_libraries(bench_study_latency PRIVATE dpb_study_tool dpb_warnings)
endif()

# The Python module's cost per call: the C++ side of bench/python_overhead.py.
add_executable(bench_python_calls python_calls.cpp)
target_link_libraries(bench_python_calls PRIVATE dpb::dpb dpb::driver dpb_warnings)
