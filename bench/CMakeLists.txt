# bench/: benchmark programs; see RESULTS.md.
add_executable(bench_mtrnn bench_mtrnn.cpp)
target_link_libraries(bench_mtrnn PRIVATE cslens_mtrnn cslens_warnings)
