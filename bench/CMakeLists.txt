# bench/: benchmark programs; see RESULTS.md.
add_executable(bench_mtrnn bench_mtrnn.cpp)
target_link_libraries(bench_mtrnn PRIVATE cslens_mtrnn cslens_warnings)
add_executable(bench_cae bench_cae.cpp)
target_link_libraries(bench_cae PRIVATE cslens_nn cslens_warnings)
add_executable(bench_world bench_world.cpp)
target_link_libraries(bench_world PRIVATE cslens_world cslens_render cslens_warnings)
add_executable(bench_figures bench_figures.cpp)
target_link_libraries(bench_figures PRIVATE cslens_figures cslens_warnings)
