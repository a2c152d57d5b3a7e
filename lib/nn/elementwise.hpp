// The CAE's element-wise float passes, compiled for the build machine's CPU (CSLENS_NN_NATIVE).
//
// Each gives the same bits as the code it stands in for, which Debian's default target (SSE2)
// compiles 4 floats wide: activation.hpp's Eigen expressions and plain loops (their reference,
// activation_*_reference) and the runner's sum of the parts' gradients. Only the vectors are wider
// (16 floats with AVX-512); every element sees the same IEEE operations in the same order, with no
// fused multiply-adds (-ffp-contract=off). The sigmoid is Eigen 3.4's own algorithm (pexp_float at
// SSE2: the Cephes polynomial, a floor, and pldexp in four factors), spelled out; like Eigen it
// takes the elements before the first 16-byte boundary and after the last whole 4-float packet
// with std::exp. Tests: ElementwiseKernel.* against the references over 2^24 spread-out bit
// patterns, at every alignment (NaNs only need to stay NaNs).
// No Eigen here: this file's one source is compiled with other flags than the rest (see gemm.hpp).
#pragma once

namespace cslens::nn::elementwise {

void relu(float* y, long n);     // y = max(0, y) in place, as Eigen's max: NaN and -0 pass through
void sigmoid(float* y, long n);  // y = 1 / (1 + e^-y) in place, as Eigen's exp at SSE2

// dz = dy * act'(y) from the output y; dz may alias dy but not y (activation.hpp's loops)
void relu_backward(const float* y, const float* dy, float* dz, long n);     // dy [y > 0]
void tanh_backward(const float* y, const float* dy, float* dz, long n);     // dy (1 - y^2)
void sigmoid_backward(const float* y, const float* dy, float* dz, long n);  // dy y (1 - y)

void add_into(float* a, const float* b, long n);  // a += b, element by element

}  // namespace cslens::nn::elementwise
