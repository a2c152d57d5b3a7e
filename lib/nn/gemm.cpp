// See gemm.hpp. Compiled alone with -march=native when CSLENS_NN_NATIVE is on.
#include "nn/gemm.hpp"

// Eigen::Index becomes `long long` in this file alone (same size as the default `long`), so that
// every Eigen template instantiated here has its own mangled name; see gemm.hpp.
#define EIGEN_DEFAULT_DENSE_INDEX_TYPE long long
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

namespace cslens::nn {

namespace {

using I = Eigen::Index;  // long long here: see above

// Eigen's blocking with packing buffers we own (so Eigen allocates nothing itself). The buffers
// are per thread and only grow: allocating, zeroing and faulting in megabytes on every product
// cost more than the packing itself.
template <class Scalar>
class Blocking : public Eigen::internal::level3_blocking<Scalar, Scalar> {
 public:
  Blocking(I kc, I mc, I nc) {
    this->m_kc = kc;
    this->m_mc = mc;
    this->m_nc = nc;
    const size_t a = size_t(kc * mc), b = size_t(kc * nc), pad = 64 / sizeof(Scalar);
    thread_local std::unique_ptr<Scalar[]> buffer;  // uninitialised: packing overwrites it
    thread_local size_t capacity = 0;
    if (capacity < a + b + 2 * pad) {
      capacity = a + b + 2 * pad;
      buffer.reset(new Scalar[capacity]);
    }
    Scalar* base = align(buffer.get());
    this->m_blockA = base;
    this->m_blockB = align(base + a);
  }

 private:
  static Scalar* align(Scalar* p) {  // round up to 64 bytes, as Eigen's packed loads expect
    return reinterpret_cast<Scalar*>((reinterpret_cast<std::uintptr_t>(p) + 63) & ~std::uintptr_t(63));
  }
};

template <class Scalar, int LhsOrder, int RhsOrder>
void run(I M, I N, I K, const Scalar* A, I lda, const Scalar* B, I ldb, Scalar* C, I ldc) {
  I kc = K, mc = M, nc = N;
  Eigen::internal::computeProductBlockingSizes<Scalar, Scalar, 1, I>(kc, mc, nc, 1);
  Blocking<Scalar> blocking(kc, mc, nc);
  // C += 1 * op(A) op(B)
  Eigen::internal::general_matrix_matrix_product<I, Scalar, LhsOrder, false, Scalar, RhsOrder, false, Eigen::ColMajor,
                                                 1>::run(M, N, K, A, lda, B, ldb, C, 1, ldc, Scalar(1), blocking,
                                                         nullptr);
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
