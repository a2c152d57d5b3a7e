// Adam's update of the CAE's float parameters, compiled for the build machine's CPU.
//
// The same operations as Adam<float>::update (core/optim.hpp), element by element with exact IEEE
// operations and no fused multiply-adds (-ffp-contract=off), so the same bits; only wider vectors
// (AVX-512 where the CPU has it; SSE2 in Debian's default target). The CAE's step runs it on each
// block of the summed gradient while the block is in cache (CaeRunner::loss_grad's `then`).
// No Eigen here: this file's one source is compiled with other flags than the rest (see gemm.hpp).
#pragma once

namespace cslens::nn {

struct AdamConstants {  // Adam<float>::Step's fields, in its order
  float b1, b2, step, inv_sqrt_c2, e;
};

// Elements [i0, i1) of x (parameters), m and v (Adam's moments), one step from the gradient g.
// Returns whether every g of the range is finite (false for NaN and infinities); updates either way.
bool adam_update(const AdamConstants& s, float* x, const float* g, float* m, float* v, long i0, long i1);

}  // namespace cslens::nn
