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

namespace cslens::nn {

enum class Op { N, T };

template <class Scalar>
void gemm(Op opa, Op opb, long M, long N, long K, const Scalar* A, long lda, const Scalar* B, long ldb, Scalar* C,
          long ldc, bool accumulate);

// Reference: the triple loop C[i, j] (+)= sum_k op(A)[i, k] op(B)[k, j].
template <class Scalar>
void gemm_naive(Op opa, Op opb, long M, long N, long K, const Scalar* A, long lda, const Scalar* B, long ldb,
                Scalar* C, long ldc, bool accumulate);

bool gemm_is_native();  // whether gemm.cpp was compiled with CSLENS_NN_NATIVE

}  // namespace cslens::nn
