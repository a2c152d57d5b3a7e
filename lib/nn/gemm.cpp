// See gemm.hpp. Compiled alone with -march=native when CSLENS_NN_NATIVE is on.
#include "nn/gemm.hpp"

// Eigen::Index becomes `long long` in this file alone (same size as the default `long`), so that
// every Eigen template instantiated here has its own mangled name; see gemm.hpp.
#define EIGEN_DEFAULT_DENSE_INDEX_TYPE long long
#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>

namespace cslens::nn {

namespace {

using I = Eigen::Index;  // long long here: see above

// C += op(A) op(B) through Eigen's public product on maps of the caller's arrays. Measured against
// Eigen's internal GEMM entry point with packing buffers of our own (bench/RESULTS.md, "GEMM through
// Eigen's public interface"): the same speed, so only public interfaces are used.
template <class Scalar, int LhsOrder, int RhsOrder>
void run(I M, I N, I K, const Scalar* A, I lda, const Scalar* B, I ldb, Scalar* C, I ldc) {
  using Stride = Eigen::OuterStride<>;
  using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;
  using Lhs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, LhsOrder>;
  using Rhs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, RhsOrder>;
  Eigen::Map<Mat, 0, Stride>(C, M, N, Stride(ldc)).noalias() +=
      Eigen::Map<const Lhs, 0, Stride>(A, M, K, Stride(lda)) * Eigen::Map<const Rhs, 0, Stride>(B, K, N, Stride(ldb));
}

}  // namespace

template <class Scalar>
void gemm(Op opa, Op opb, long M, long N, long K, const Scalar* A, long lda, const Scalar* B, long ldb, Scalar* C,
          long ldc, bool accumulate) {
  if (!accumulate)
    for (long j = 0; j < N; ++j) std::fill(C + j * ldc, C + j * ldc + M, Scalar(0));
  if (M == 0 || N == 0 || K == 0) return;
  using Eigen::ColMajor;
  using Eigen::RowMajor;
  // A stored column-major K x M and read transposed is a row-major M x K matrix.
  if (opa == Op::N && opb == Op::N) run<Scalar, ColMajor, ColMajor>(M, N, K, A, lda, B, ldb, C, ldc);
  else if (opa == Op::N) run<Scalar, ColMajor, RowMajor>(M, N, K, A, lda, B, ldb, C, ldc);
  else if (opb == Op::N) run<Scalar, RowMajor, ColMajor>(M, N, K, A, lda, B, ldb, C, ldc);
  else run<Scalar, RowMajor, RowMajor>(M, N, K, A, lda, B, ldb, C, ldc);
}

template <class Scalar>
void gemm_naive(Op opa, Op opb, long M, long N, long K, const Scalar* A, long lda, const Scalar* B, long ldb,
                Scalar* C, long ldc, bool accumulate) {
  for (long j = 0; j < N; ++j)
    for (long i = 0; i < M; ++i) {
      Scalar s = 0;
      for (long k = 0; k < K; ++k) {
        const Scalar a = opa == Op::N ? A[i + k * lda] : A[k + i * lda];  // op(A)[i, k]
        const Scalar b = opb == Op::N ? B[k + j * ldb] : B[j + k * ldb];  // op(B)[k, j]
        s += a * b;
      }
      C[i + j * ldc] = accumulate ? C[i + j * ldc] + s : s;
    }
}

Precision parse_precision(const std::string& s) {
  if (s == "fp32") return Precision::Fp32;
  if (s == "bf16") return Precision::Bf16;
  throw std::invalid_argument("precision '" + s + "': expected fp32 or bf16");
}

std::string precision_name(Precision p) { return p == Precision::Bf16 ? "bf16" : "fp32"; }

Precision auto_precision() { return gemm_bf16_is_native() ? Precision::Bf16 : Precision::Fp32; }

Precision precision_from_option(const std::string& s) {
  if (s == "auto") return auto_precision();
  if (s == "fp32" || s == "bf16") return parse_precision(s);
  throw std::invalid_argument("precision '" + s + "': expected auto, fp32 or bf16");
}

bool gemm_is_native() {
#ifdef CSLENS_NN_NATIVE_GEMM
  return true;
#else
  return false;
#endif
}

template void gemm<float>(Op, Op, long, long, long, const float*, long, const float*, long, float*, long, bool);
template void gemm<double>(Op, Op, long, long, long, const double*, long, const double*, long, double*, long, bool);
template void gemm_naive<float>(Op, Op, long, long, long, const float*, long, const float*, long, float*, long, bool);
template void gemm_naive<double>(Op, Op, long, long, long, const double*, long, const double*, long, double*, long,
                                 bool);

}  // namespace cslens::nn
