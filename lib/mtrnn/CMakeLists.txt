# lib/mtrnn: the multiple-timescale RNN (forward, BPTT, training, recognition, generation, checkpoint).
add_library(cslens_mtrnn
  architecture.cpp
  bptt.cpp
  kernels.cpp
  trainer.cpp
  recognition.cpp
  training_data.cpp
  checkpoint.cpp
  session.cpp
  results_io.cpp
)
target_include_directories(cslens_mtrnn PUBLIC ${PROJECT_SOURCE_DIR}/lib)
target_link_libraries(cslens_mtrnn PUBLIC cslens_core cslens_nn PRIVATE cslens_warnings)  # nn: the features format

# The per-step GEMMs are small (36 x 82 x 82): vectorised for the build machine's CPU they run about
# four times faster than the SSE2 baseline. Only kernels.cpp gets the flags; it includes no Eigen, so
# the program never mixes two Eigen configurations. -ffp-contract=fast lets products fuse into FMAs
# in that file alone (a rounding difference, not -ffast-math).
option(CSLENS_MTRNN_NATIVE "Compile the MTRNN GEMM kernels for the build machine's CPU (-march=native)" ON)
if(CSLENS_MTRNN_NATIVE)
  set_source_files_properties(kernels.cpp PROPERTIES COMPILE_OPTIONS "-march=native;-ffp-contract=fast")
endif()
