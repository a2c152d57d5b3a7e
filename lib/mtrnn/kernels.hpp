// Small single-precision GEMM kernels for the MTRNN's per-step products (36 x 82 x 82) and the
// weight gradient (82 x 5148 x 82). Plain loops over raw row-major pointers, so that this one file
// can be compiled for the build machine's vector units without mixing two Eigen configurations in
// one program. The naive reference of each kernel is kept beside it; tests compare the two.
//
// Dimension legend: C is (m, n) with leading dimension ldc, A is (m, k) or (k, m), B is (k, n).
#pragma once

namespace cslens::mtrnn::kernel {

// The GEMMs compute rows of C in blocks of up to 11; each element of C is summed over k in the
// same order in any block, so a batch split anywhere gives the same rows bit for bit (test
// MtrnnKernels.RowsDoNotDependOnTheBatch). Recognition splits its batch at multiples of kRowBlock.
inline constexpr int kRowBlock = 6;

// C += A B          A (m, k) row-major, B (k, n) row-major
void gemm_nn_acc(int m, int n, int k, const float* A, long lda, const float* B, long ldb, float* C, long ldc);
// C = bias + A B    (bias a row of n, added to every row of C; null: C = A B) A (m, k), B (k, n).
// Without Bt: bit for bit what C = bias (or 0) followed by gemm_nn_acc gives, without the pass
// that sets C. With Bt = B^T ((n, k), leading dimension ldbt), the last n % 16 columns may be
// summed as dot products instead (in another order; the same whatever the rows of the batch).
void gemm_nn_set(int m, int n, int k, const float* A, long lda, const float* B, long ldb, const float* bias, float* C,
                 long ldc, const float* Bt = nullptr, long ldbt = 0);
// C += A^T B        A (k, m) row-major, B (k, n) row-major
void gemm_tn_acc(int m, int n, int k, const float* A, long lda, const float* B, long ldb, float* C, long ldc);

// out(j) += sum over rows i < m of A(i, j), j < n, in float: groups of four rows summed as
// (a0 + a1) + (a2 + a3), the groups (and the last rows) added in order.
void column_sums_acc(int m, int n, const float* A, long lda, float* out);

// dst(i, j) = src(i, j) for i < m, j < n (row-major, leading dimensions lds, ldd; not overlapping):
// the small strided copies of the forward and backward passes (n = IO), without a library call
// per row.
void copy_rows(int m, int n, const float* src, long lds, float* dst, long ldd);

// One leaky-integrator step over `count` contiguous elements (a whole (m, n) block at once, so
// that the vector loop has one tail, not one per row), decay and inv_tau given per element:
//   U = decay * U + inv_tau * Z;  Y = tanh(U)      (decay = 1 - 1/tau of the element's column)
// tanh is a rational approximation (max error a few float ulps; Eigen's float tanh uses the same
// published coefficients), written so that the compiler vectorises it.
// Y2, when not null, receives a second copy of Y (the next step's input block).
void leaky_tanh_forward(long count, const float* decay, const float* inv_tau, const float* Z, float* U, float* Y,
                        float* Y2 = nullptr);
float tanh_approx(float x);
// One BPTT step of the leaky-tanh units over `count` contiguous elements (a whole (m, n) block),
// with the gradient that reaches y(s) through x(s+1) (dX_next, null at the last step) and the loss:
//   dY = fb * dX_next + 2 w (Y - R)
//   dU = dY * (1 - Y^2) + decay * dU;  dZ = inv_tau * dU
// Every input is given per element of the block, so that the pass runs over it at once with one
// tail: fb = io_feedback on the IO columns and 1 on the others; R the targets and w the loss
// weights on the IO columns, w = 0 on the others (R and w both null: no loss at this frame).
// With R and `loss` given, *loss += sum w (Y - R)^2, in 16 float lanes, the lanes added in double:
// the frame's share of eq. (4).
void bptt_step(long count, const float* fb, const float* decay, const float* inv_tau, const float* Y, const float* R,
               const float* w, const float* dX_next, float* dU, float* dZ, double* loss = nullptr);

// sum over rows i < m, columns j < n of w_j (Y_ij - R_ij)^2 (w null: all ones), each row summed in
// float, the rows in double. Y has leading dimension ldy, R ldr.
double squared_error(int m, int n, const float* Y, long ldy, const float* R, long ldr, const float* w);

// Naive references (triple loops) of gemm_nn_acc and gemm_tn_acc.
void gemm_nn_acc_reference(int m, int n, int k, const float* A, long lda, const float* B, long ldb, float* C,
                           long ldc);
void gemm_tn_acc_reference(int m, int n, int k, const float* A, long lda, const float* B, long ldb, float* C,
                           long ldc);

}  // namespace cslens::mtrnn::kernel
