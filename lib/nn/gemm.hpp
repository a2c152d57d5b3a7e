// Dense matrix product, the one kernel the layers spend their time in.
//
//   C (M x N) = op(A) op(B)          (accumulate = false)
//   C (M x N) += op(A) op(B)         (accumulate = true)
// All matrices column-major with leading dimensions lda, ldb, ldc; op(A) is M x K: A itself
// (M x K, Op::N) or the transpose of a stored K x M matrix (Op::T); op(B) is K x N likewise.
//
// gemm.cpp may be compiled for the build machine's CPU (CSLENS_NN_NATIVE). It runs Eigen's GEMM
// (blocking, packing, micro-kernel) through Eigen's public product on maps of the arrays, with
// Eigen's index type set to `long long` in that file alone, so every Eigen symbol it instantiates is
// its own and never merges with the SSE2 build of the same template elsewhere; this header includes
// no Eigen, so no Eigen object crosses between the two configurations.
#pragma once
#include <cstdint>
#include <string>
#include <type_traits>

namespace cslens::nn {

enum class Op { N, T };

// How the CAE's products are computed: Fp32 (gemm_fp32 below) or Bf16, the operands rounded to BF16
// (round to nearest even) and the products summed in FP32 (gemm_bf16 below). Like the convolution
// algorithm it is how the model computes, not part of the model.
enum class Precision { Fp32, Bf16 };
Precision parse_precision(const std::string& s);  // fp32 | bf16; throws std::invalid_argument naming s
std::string precision_name(Precision p);          // "fp32", "bf16"
// What --precision auto picks: Bf16 where gemm_bf16 runs VDPBF16PS (the build's CPU has AVX-512 BF16:
// the CAE trains about 1.2 times faster), else Fp32, where BF16 products would be emulated and slower.
// Not the default: over the same seeds the verdict's detection grid was lower at BF16 (bench/RESULTS.md).
Precision auto_precision();
// parse_precision, and "auto" for auto_precision(): the command line's --precision.
Precision precision_from_option(const std::string& s);

template <class Scalar>
void gemm(Op opa, Op opb, long M, long N, long K, const Scalar* A, long lda, const Scalar* B, long ldb, Scalar* C,
          long ldc, bool accumulate);

// Reference: the triple loop C[i, j] (+)= sum_k op(A)[i, k] op(B)[k, j].
template <class Scalar>
void gemm_naive(Op opa, Op opb, long M, long N, long K, const Scalar* A, long lda, const Scalar* B, long ldb,
                Scalar* C, long ldc, bool accumulate);

bool gemm_is_native();  // whether gemm.cpp was compiled with CSLENS_NN_NATIVE

// The CAE's FP32 product (gemm_packed.cpp): a packed AVX-512 kernel of our own where the build's CPU
// has AVX-512 (on the Winograd layers' shapes 77 to 95 % of one Zen 5 core's measured FMA peak, where
// Eigen's kernel reaches 63 to 69 %; bench/RESULTS.md), gemm<float> elsewhere. It is tested against
// the products summed in double.
void gemm_fp32(Op opa, Op opb, long M, long N, long K, const float* A, long lda, const float* B, long ldb, float* C,
               long ldc, bool accumulate);
bool gemm_fp32_is_packed();  // whether gemm_fp32 runs the packed AVX-512 kernel (else gemm<float>)

// The same product with BF16 operands and FP32 sums (gemm_packed.cpp): VDPBF16PS where the build's
// CPU has AVX-512 BF16, FP32 FMAs on the rounded operands elsewhere. gemm_bf16_naive is its
// reference: the rounded operands multiplied and summed in double.
void gemm_bf16(Op opa, Op opb, long M, long N, long K, const float* A, long lda, const float* B, long ldb, float* C,
               long ldc, bool accumulate);
void gemm_bf16_naive(Op opa, Op opb, long M, long N, long K, const float* A, long lda, const float* B, long ldb,
                     float* C, long ldc, bool accumulate);
bool gemm_bf16_is_native();  // whether gemm_bf16 runs VDPBF16PS
uint16_t to_bf16(float x);   // round to nearest even
float from_bf16(uint16_t h);

// The layers' product at precision p: gemm_fp32 or gemm_bf16 for float; a double model (the
// gradient checks) always runs gemm<double>.
template <class Scalar>
inline void gemm(Precision p, Op opa, Op opb, long M, long N, long K, const Scalar* A, long lda, const Scalar* B,
                 long ldb, Scalar* C, long ldc, bool accumulate) {
  if constexpr (std::is_same_v<Scalar, float>) {
    if (p == Precision::Bf16) return gemm_bf16(opa, opb, M, N, K, A, lda, B, ldb, C, ldc, accumulate);
    return gemm_fp32(opa, opb, M, N, K, A, lda, B, ldb, C, ldc, accumulate);
  } else {
    gemm<Scalar>(opa, opb, M, N, K, A, lda, B, ldb, C, ldc, accumulate);
  }
}

}  // namespace cslens::nn
