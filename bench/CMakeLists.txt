# bench/: benchmark programs; see RESULTS.md.
add_executable(bench_mtrnn bench_mtrnn.cpp)
target_link_libraries(bench_mtrnn PRIVATE cslens_mtrnn cslens_warnings)
add_executable(bench_cae bench_cae.cpp)
target_link_libraries(bench_cae PRIVATE cslens_nn cslens_warnings)
add_executable(bench_world bench_world.cpp)
target_link_libraries(bench_world PRIVATE cslens_world cslens_render cslens_warnings)
add_executable(bench_analysis bench_analysis.cpp)
target_link_libraries(bench_analysis PRIVATE cslens_analysis cslens_warnings)
target_compile_definitions(bench_analysis PRIVATE CSLENS_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_executable(bench_figures bench_figures.cpp)
target_link_libraries(bench_figures PRIVATE cslens_figures cslens_warnings)
# The measured FMA peak that RESULTS.md's fractions of the peak are given against: built for this
# machine's vector units.
add_executable(bench_peak bench_peak.cpp)
target_link_libraries(bench_peak PRIVATE Threads::Threads cslens_warnings)
target_compile_options(bench_peak PRIVATE -march=native -Wno-uninitialized)  # GCC 12: false warning in its AVX-512 header
# The CAE's products at FP32 and BF16, shape by shape (one thread).
add_executable(bench_gemm bench_gemm.cpp)
target_link_libraries(bench_gemm PRIVATE cslens_nn cslens_warnings)
