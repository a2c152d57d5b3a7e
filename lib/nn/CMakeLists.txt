# lib/nn: the CAE. Layers (conv, deconv, linear, activations), loss, the model over one flat
# parameter vector, the threaded runner, training, checkpoint, the codec API and the features file.
#
# The GEMMs dominate; Debian's default x86-64 target has only SSE2, which halves Eigen's speed. With
# CSLENS_NN_NATIVE (default ON) gemm.cpp and gemm_packed.cpp alone are compiled for the building machine's CPU. Its header
# includes no Eigen and it instantiates Eigen's GEMM with its own index type (see gemm.hpp), so the
# program never merges two Eigen configurations of one template. winograd.cpp (plain loops, no
# Eigen) is compiled the same way.
option(CSLENS_NN_NATIVE "Compile the CAE's GEMM and Winograd kernels (lib/nn/gemm.cpp, gemm_packed.cpp, winograd.cpp) for the build machine's CPU" ON)

add_library(cslens_nn
  activation.cpp
  adam_kernel.cpp
  augment.cpp
  cae.cpp
  checkpoint.cpp
  codec.cpp
  conv2d.cpp
  deconv2d.cpp
  elementwise.cpp
  features.cpp
  frames_file.cpp
  gemm.cpp
  gemm_packed.cpp
  layer.cpp
  linear.cpp
  patches.cpp
  quality.cpp
  runner.cpp
  trainer.cpp
  winograd.cpp
)
target_link_libraries(cslens_nn PUBLIC cslens_core Threads::Threads PRIVATE cslens_warnings)
if(CSLENS_NN_NATIVE)
  # GCC 12 reports false "may be used uninitialized" inside its own AVX-512 intrinsic headers.
  set_source_files_properties(gemm.cpp gemm_packed.cpp winograd.cpp PROPERTIES
    COMPILE_OPTIONS "-march=native;-Wno-maybe-uninitialized"
    COMPILE_DEFINITIONS CSLENS_NN_NATIVE_GEMM)
endif()
# adam_kernel.cpp: Adam's update at the CPU's vector width and without fused multiply-adds, so that
# it rounds as core/optim.hpp's loop does (the same bits; test AdamKernel.*).
# elementwise.cpp likewise: the activations and the parts' gradient sum, the same bits as their
# references at SSE2 (see elementwise.hpp).
if(CSLENS_NN_NATIVE)
  set_source_files_properties(adam_kernel.cpp PROPERTIES COMPILE_OPTIONS "-march=native;-ffp-contract=off")
  set_source_files_properties(elementwise.cpp PROPERTIES COMPILE_OPTIONS "-march=native;-ffp-contract=off;-Wno-maybe-uninitialized")
else()
  set_source_files_properties(elementwise.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
# winograd.cpp copies runs of a few channels in its own loops; GCC would make each a memcpy call.
set_property(SOURCE winograd.cpp APPEND PROPERTY COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-fno-tree-loop-distribute-patterns>)
