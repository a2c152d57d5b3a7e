// See kernels.hpp. The fast kernels keep a tile of C (up to 9 rows x 48 columns, or 11 x 32) in
// vector registers while running over k: each step loads three (or two) 16-float slices of a row of
// B and broadcasts one entry of A per tile row. Column blocks are 16 wide; when n is not a multiple
// of 16 the last block starts at n - 16 and overlaps the previous one (only its new columns are
// written), so no load ever leaves a row of B or C. No Eigen and no standard-library templates here: this file
// alone may carry -march=native (and so AVX-512 intrinsics, each with a plain fallback).
#include "mtrnn/kernels.hpp"

#ifdef __AVX512F__
#include <immintrin.h>
#endif

namespace cslens::mtrnn::kernel {
namespace {

typedef float v16 __attribute__((vector_size(64)));  // 16 floats: one AVX-512 register

inline v16 load16(const float* p) {
  v16 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
// C(j .. j+15) = base(j .. j+15) + v, columns < keep untouched; base null reads as zeros (0 + v, so
// that a stored -0 becomes +0 exactly as it would when added to a zeroed C). The overlapping last
// block's new columns with one masked store where AVX-512 has it: its scalar loop had cost the
// BPTT step 4 % (the same sums, so the same bits).
inline void put16(float* c, const float* base, int j, int keep, v16 v) {
  if (keep <= j) {
    v16 x = (base ? load16(base + j) : v16{}) + v;
    __builtin_memcpy(c + j, &x, sizeof x);
  } else {
#ifdef __AVX512F__
    const __mmask16 m = __mmask16(0xffffu << (keep - j));  // lanes keep - j .. 15
    const __m512 b = base ? _mm512_maskz_loadu_ps(m, base + j) : _mm512_setzero_ps();
    _mm512_mask_storeu_ps(c + j, m, _mm512_add_ps(b, __m512(v)));
#else
    for (int l = keep - j; l < 16; ++l) c[j + l] = (base ? base[j + l] : 0.0f) + v[l];
#endif
  }
}

// C(r, j[c]..j[c]+15) = Base(r, j[c]..) + sum_p A(r, p) B(p, j[c]..) for r < R and the NC column
// blocks c, the columns below keep[c] untouched; A(r, p) = A[r*ar + p*ap], Base(r, j) =
// base[r*ldbase + j] (base == C for C +=, ldbase 0 for a bias row, null for zeros).
template <int R, int NC>
void tile(int k, const float* A, long ar, long ap, const float* B, long ldb, const int* j, const int* keep, float* C,
          long ldc, const float* base, long ldbase) {
  v16 acc[NC][R];
  for (int c = 0; c < NC; ++c)
    for (int r = 0; r < R; ++r) acc[c][r] = v16{};
  for (int p = 0; p < k; ++p) {
    const float* bp = B + long(p) * ldb;
    v16 b[NC];
    for (int c = 0; c < NC; ++c) b[c] = load16(bp + j[c]);
    const float* a = A + long(p) * ap;
    for (int r = 0; r < R; ++r) {
      const float x = a[r * ar];
      for (int c = 0; c < NC; ++c) acc[c][r] += x * b[c];  // C(r, j[c]..) += A(r, p) B(p, j[c]..)
    }
  }
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < NC; ++c) put16(C + r * ldc, base ? base + r * ldbase : nullptr, j[c], keep[c], acc[c][r]);
}

// Column blocks 16 wide at 0, 16, 32, ..., the last one at n - 16 when n % 16 != 0 (its columns
// below 16 * (n / 16) kept as the block before wrote them), up to NC blocks per tile: three when
// R <= 9 (27 accumulators), else two, within AVX-512's 32 registers; the last tile takes only the
// blocks that are left.
template <int R>
void row_block(int n, int k, const float* A, long ar, long ap, const float* B, long ldb, float* C, long ldc,
               const float* base, long ldbase) {
  constexpr int NC = R <= 9 ? 3 : 2;
  const int nb = (n + 15) / 16;
  auto start = [&](int q) { return q < n / 16 ? 16 * q : n - 16; };
  for (int q0 = 0; q0 < nb; q0 += NC) {
    int j[NC], keep[NC];
    const int cols = nb - q0 < NC ? nb - q0 : NC;
    for (int c = 0; c < cols; ++c) {
      j[c] = start(q0 + c);
      keep[c] = 16 * (q0 + c);
    }
    if (cols == NC) tile<R, NC>(k, A, ar, ap, B, ldb, j, keep, C, ldc, base, ldbase);
    else if (cols == 1) tile<R, 1>(k, A, ar, ap, B, ldb, j, keep, C, ldc, base, ldbase);
    else tile<R, 2>(k, A, ar, ap, B, ldb, j, keep, C, ldc, base, ldbase);
  }
}

// Rows of C in as few blocks as hold at most 11 rows each (22 accumulators, within AVX-512's 32
// registers), the rows shared out evenly (82 rows: six blocks of 10 and two of 11). A taller block
// reads each row of B once for more rows of C: the weight gradient (82 x 82 over k = 1,287) is
// bound by reading B from L2, and a batch of 9 is one pass over B, not two. Every element is summed
// over p in the same order in any block, so the block sizes do not change a bit of C.
// A(i, p) = A[i*ar + p*ap].
void gemm(int m, int n, int k, const float* A, long ar, long ap, const float* B, long ldb, float* C, long ldc,
          const float* base, long ldbase) {
  // An odd number of 16-wide column blocks leaves a lone block per row block when the tiles are two
  // blocks wide; with at most 9 rows the tiles are three wide and none is alone (80 columns: 3 + 2).
  const int kMaxRows = (n + 15) / 16 % 2 == 1 && n > 16 ? 9 : 11;
  const int blocks = (m + kMaxRows - 1) / kMaxRows;
  for (int q = 0, i = 0; q < blocks; ++q) {
    const int rows = m / blocks + (q < m % blocks ? 1 : 0);
    const float* Ai = A + i * ar;
    float* Ci = C + long(i) * ldc;
    const float* base_i = base ? base + long(i) * ldbase : nullptr;
    switch (rows) {
#define CSLENS_ROWS(R) \
  case R: row_block<R>(n, k, Ai, ar, ap, B, ldb, Ci, ldc, base_i, ldbase); break;
      CSLENS_ROWS(1) CSLENS_ROWS(2) CSLENS_ROWS(3) CSLENS_ROWS(4) CSLENS_ROWS(5) CSLENS_ROWS(6)
      CSLENS_ROWS(7) CSLENS_ROWS(8) CSLENS_ROWS(9) CSLENS_ROWS(10) CSLENS_ROWS(11)
#undef CSLENS_ROWS
      default: break;
    }
    i += rows;
  }
}

}  // namespace

void gemm_nn_acc(int m, int n, int k, const float* A, long lda, const float* B, long ldb, float* C, long ldc) {
  if (n < 16) return gemm_nn_acc_reference(m, n, k, A, lda, B, ldb, C, ldc);
  gemm(m, n, k, A, lda, 1, B, ldb, C, ldc, C, ldc);  // A(i, p) = A[i*lda + p]
}

namespace {
// The 16 lanes of v added as a tree (8 + 8, 4 + 4, 2 + 2, 1 + 1).
inline float lane_sum(v16 v) {
  v += __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15, 0, 1, 2, 3, 4, 5, 6, 7);
  v += __builtin_shufflevector(v, v, 4, 5, 6, 7, 0, 1, 2, 3, 12, 13, 14, 15, 8, 9, 10, 11);
  v += __builtin_shufflevector(v, v, 2, 3, 0, 1, 6, 7, 4, 5, 10, 11, 8, 9, 14, 15, 12, 13);
  return v[0] + v[1];
}

// C(i, c) = base_c + sum_p A(i, p) Bt(c, p) for RR rows i and RC columns c: RR x RC dot products
// side by side, each summed in 16 lanes over p in steps of 16, the lanes added as a tree, then the
// last k % 16 products in order.
template <int RR, int RC>
void dots(int k, const float* A, long lda, const float* Bt, long ldbt, const float* bias, float* C, long ldc) {
  v16 acc[RR][RC];
  for (int i = 0; i < RR; ++i)
    for (int c = 0; c < RC; ++c) acc[i][c] = v16{};
  int p = 0;
  for (; p + 16 <= k; p += 16) {
    v16 b[RC];
    for (int c = 0; c < RC; ++c) b[c] = load16(Bt + c * ldbt + p);
    for (int i = 0; i < RR; ++i) {
      const v16 a = load16(A + i * lda + p);
      for (int c = 0; c < RC; ++c) acc[i][c] += a * b[c];
    }
  }
  for (int i = 0; i < RR; ++i)
    for (int c = 0; c < RC; ++c) {
      float sum = lane_sum(acc[i][c]);
      for (int q = p; q < k; ++q) sum += A[i * lda + q] * Bt[c * ldbt + q];
      C[i * ldc + c] = (bias ? bias[c] : 0.0f) + sum;
    }
}

template <int RC>
void dot_columns(int m, int k, const float* A, long lda, const float* Bt, long ldbt, const float* bias, float* C,
                 long ldc) {
  int i = 0;
  for (; i + 3 <= m; i += 3) dots<3, RC>(k, A + i * lda, lda, Bt, ldbt, bias, C + i * ldc, ldc);
  if (m - i == 2) dots<2, RC>(k, A + i * lda, lda, Bt, ldbt, bias, C + i * ldc, ldc);
  if (m - i == 1) dots<1, RC>(k, A + i * lda, lda, Bt, ldbt, bias, C + i * ldc, ldc);
}
}  // namespace

void gemm_nn_set(int m, int n, int k, const float* A, long lda, const float* B, long ldb, const float* bias, float* C,
                 long ldc, const float* Bt, long ldbt) {
  if (n < 16) {
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) C[long(i) * ldc + j] = bias ? bias[j] : 0.0f;
    return gemm_nn_acc_reference(m, n, k, A, lda, B, ldb, C, ldc);
  }
  // The last r = n % 16 columns as dot products of A's rows with Bt's rows when that is cheaper
  // than a whole 16-wide block per row: about r (k / 16 + 8) vector operations against k FMAs.
  const int r = n % 16, n0 = n - r;
  if (!Bt || r == 0 || r > 4 || r * ((k + 15) / 16 + 8) >= k)
    return gemm(m, n, k, A, lda, 1, B, ldb, C, ldc, bias, 0);
  gemm(m, n0, k, A, lda, 1, B, ldb, C, ldc, bias, 0);  // Base(i, j) = bias[j], or zeros
  const float* bias0 = bias ? bias + n0 : nullptr;
  const float* Bt0 = Bt + long(n0) * ldbt;
  switch (r) {
    case 1: return dot_columns<1>(m, k, A, lda, Bt0, ldbt, bias0, C + n0, ldc);
    case 2: return dot_columns<2>(m, k, A, lda, Bt0, ldbt, bias0, C + n0, ldc);
    case 3: return dot_columns<3>(m, k, A, lda, Bt0, ldbt, bias0, C + n0, ldc);
    default: return dot_columns<4>(m, k, A, lda, Bt0, ldbt, bias0, C + n0, ldc);
  }
}

// When n is not a multiple of 16, the last r = n % 16 columns of C would cost a whole 16-wide block
// for every row. Transposed, they are r rows of C^T = B^T A, whose m columns are contiguous in A:
// (r x 16) FMAs per 16 rows of C instead of 16 x 16. Each element is still summed over p in order
// and then added to C, so the split does not change a bit of the result (beyond the sign of a zero).
void gemm_tn_acc(int m, int n, int k, const float* A, long lda, const float* B, long ldb, float* C, long ldc) {
  if (n < 16) return gemm_tn_acc_reference(m, n, k, A, lda, B, ldb, C, ldc);
  const int r = n % 16, n0 = n - r;
  if (r == 0 || m < 16 || r * ((m + 15) / 16) >= m) return gemm(m, n, k, A, 1, lda, B, ldb, C, ldc, C, ldc);
  gemm(m, n0, k, A, 1, lda, B, ldb, C, ldc, C, ldc);  // columns below n0: (A^T)(i, p) = A[p*lda + i]
  constexpr int kCols = 256;                          // columns of C^T per pass, in a buffer on the stack
  float t[15 * kCols];
  for (int i0 = 0; i0 < m; i0 += kCols) {
    const int w = m - i0 < kCols ? m - i0 : kCols;
    if (w < 16) {  // a last sliver: the plain loops
      gemm_tn_acc_reference(w, r, k, A + i0, lda, B + n0, ldb, C + long(i0) * ldc + n0, ldc);
      continue;
    }
    // t(c, i) = sum_p B(p, n0 + c) A(p, i0 + i): (B^T)(c, p) = B[p*ldb + n0 + c], A's rows as B's
    gemm(r, w, k, B + n0, 1, ldb, A + i0, lda, t, w, nullptr, 0);
    for (int i = 0; i < w; ++i)
      for (int c = 0; c < r; ++c) C[long(i0 + i) * ldc + n0 + c] += t[c * w + i];
  }
}

void column_sums_acc(int m, int n, const float* A, long lda, float* out) {
  constexpr int kChunk = 256;  // columns summed in one pass over the rows, in registers and L1
  for (int j0 = 0; j0 < n; j0 += kChunk) {
    const int w = n - j0 < kChunk ? n - j0 : kChunk;
    float s[kChunk] = {};
    int i = 0;
    for (; i + 4 <= m; i += 4) {  // four rows at a time: a quarter of the running sums' round trips
      const float* __restrict a = A + long(i) * lda + j0;
      for (int j = 0; j < w; ++j) s[j] += (a[j] + a[lda + j]) + (a[2 * lda + j] + a[3 * lda + j]);
    }
    for (; i < m; ++i) {
      const float* __restrict a = A + long(i) * lda + j0;
      for (int j = 0; j < w; ++j) s[j] += a[j];
    }
    for (int j = 0; j < w; ++j) out[j0 + j] += s[j];
  }
}

void copy_rows(int m, int n, const float* src, long lds, float* dst, long ldd) {
  for (int i = 0; i < m; ++i) {
    const float* s = src + long(i) * lds;
    float* d = dst + long(i) * ldd;
    if (n < 16) {
      for (int j = 0; j < n; ++j) d[j] = s[j];
      continue;
    }
    for (int j = 0; j + 16 <= n; j += 16) __builtin_memcpy(d + j, s + j, 64);
    if (n % 16) __builtin_memcpy(d + n - 16, s + n - 16, 64);  // the last 16, overlapping: the same values
  }
}

float tanh_approx(float a) {
  const float x = a > 7.99881172180175781f ? 7.99881172180175781f : (a < -7.99881172180175781f ? -7.99881172180175781f : a);
  const float x2 = x * x;
  // odd numerator p(x) and even denominator q(x) of the rational approximation
  float p = x2 * -2.76076847742355e-16f + 2.00018790482477e-13f;
  p = x2 * p + -8.60467152213735e-11f;
  p = x2 * p + 5.12229709037114e-08f;
  p = x2 * p + 1.48572235717979e-05f;
  p = x2 * p + 6.37261928875436e-04f;
  p = x2 * p + 4.89352455891786e-03f;
  p = x * p;
  float q = x2 * 1.19825839466702e-06f + 1.18534705686654e-04f;
  q = x2 * q + 2.26843463243900e-03f;
  q = x2 * q + 4.89352518554385e-03f;
  const float t = p / q;
  return (a < 0.0004f && a > -0.0004f) ? a : t;  // tanh(x) = x to float precision near 0
}

namespace {
template <bool Copy>
void leaky_tanh_pass(long count, const float* __restrict dec, const float* __restrict inv, const float* __restrict z,
                     float* __restrict u, float* __restrict y, float* __restrict y2) {
  for (long q = 0; q < count; ++q) {
    const float v = dec[q] * u[q] + inv[q] * z[q];  // u = (1 - 1/tau) u + (1/tau) z
    u[q] = v;
    const float t = tanh_approx(v);                 // y = tanh(u)
    y[q] = t;
    if constexpr (Copy) y2[q] = t;
  }
}
}  // namespace

void leaky_tanh_forward(long count, const float* decay, const float* inv_tau, const float* Z, float* U, float* Y,
                        float* Y2) {
  if (Y2) leaky_tanh_pass<true>(count, decay, inv_tau, Z, U, Y, Y2);
  else leaky_tanh_pass<false>(count, decay, inv_tau, Z, U, Y, nullptr);
}

namespace {

// One element of the BPTT step, on scalars (the tail) or on 16 lanes at once (v16).
template <bool HasDx, bool HasR, class V>
inline void bptt_element(V fb, V dx, V y, V r, V w, V decay, V inv_tau, V& du, V& dz, V& e2) {
  V dy = y - y;                                           // zero of the type
  if constexpr (HasR) {
    const V we = w * (y - r);
    dy = 2.0f * we;                                       // dE/dy_io = 2 w (y - R); w = 0 off the IO columns
    e2 = we * (y - r);                                    // w (y - R)^2
  }
  if constexpr (HasDx) dy = fb * dx + dy;                 // fed back through x(s+1)
  const V g = dy * (1.0f - y * y) + decay * du;          // dE/du(s)
  du = g;
  dz = inv_tau * g;                                       // dE/dZ(s)
}

template <bool HasDx, bool HasR>
void bptt_block(long count, const float* fb, const float* decay, const float* inv_tau, const float* Y, const float* R,
                const float* w, const float* dX_next, float* dU, float* dZ, double* loss) {
  v16 acc{};
  long q = 0;
  for (; q + 16 <= count; q += 16) {
    const v16 none{};
    v16 du = load16(dU + q), dz, e2{};
    bptt_element<HasDx, HasR, v16>(load16(fb + q), HasDx ? load16(dX_next + q) : none, load16(Y + q),
                                   HasR ? load16(R + q) : none, HasR ? load16(w + q) : none, load16(decay + q),
                                   load16(inv_tau + q), du, dz, e2);
    __builtin_memcpy(dU + q, &du, sizeof du);
    __builtin_memcpy(dZ + q, &dz, sizeof dz);
    acc += e2;
  }
  double E = 0.0;
  for (; q < count; ++q) {
    float du = dU[q], dz, e2 = 0.0f;
    bptt_element<HasDx, HasR, float>(fb[q], HasDx ? dX_next[q] : 0.0f, Y[q], HasR ? R[q] : 0.0f, HasR ? w[q] : 0.0f,
                                     decay[q], inv_tau[q], du, dz, e2);
    dU[q] = du;
    dZ[q] = dz;
    E += double(e2);
  }
  if (HasR && loss) {
    for (int l = 0; l < 16; ++l) E += double(acc[l]);
    *loss += E;
  }
}

}  // namespace

void bptt_step(long count, const float* fb, const float* decay, const float* inv_tau, const float* Y, const float* R,
               const float* w, const float* dX_next, float* dU, float* dZ, double* loss) {
  if (dX_next && R) return bptt_block<true, true>(count, fb, decay, inv_tau, Y, R, w, dX_next, dU, dZ, loss);
  if (dX_next) return bptt_block<true, false>(count, fb, decay, inv_tau, Y, R, w, dX_next, dU, dZ, loss);
  if (R) return bptt_block<false, true>(count, fb, decay, inv_tau, Y, R, w, dX_next, dU, dZ, loss);
  bptt_block<false, false>(count, fb, decay, inv_tau, Y, R, w, dX_next, dU, dZ, loss);
}

double squared_error(int m, int n, const float* Y, long ldy, const float* R, long ldr, const float* w) {
  double E = 0;
  for (int i = 0; i < m; ++i) {
    const float* __restrict y = Y + long(i) * ldy;
    const float* __restrict r = R + long(i) * ldr;
    float e = 0.0f;
    if (w) {
      for (int j = 0; j < n; ++j) e += w[j] * (y[j] - r[j]) * (y[j] - r[j]);
    } else {
      for (int j = 0; j < n; ++j) e += (y[j] - r[j]) * (y[j] - r[j]);
    }
    E += double(e);  // sum_j w_j (y_j - r_j)^2, rows accumulated in double
  }
  return E;
}

void gemm_nn_acc_reference(int m, int n, int k, const float* A, long lda, const float* B, long ldb, float* C,
                           long ldc) {
  for (int i = 0; i < m; ++i)
    for (int p = 0; p < k; ++p)
      for (int j = 0; j < n; ++j) C[long(i) * ldc + j] += A[long(i) * lda + p] * B[long(p) * ldb + j];
}

void gemm_tn_acc_reference(int m, int n, int k, const float* A, long lda, const float* B, long ldb, float* C,
                           long ldc) {
  for (int p = 0; p < k; ++p)
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) C[long(i) * ldc + j] += A[long(p) * lda + i] * B[long(p) * ldb + j];
}

}  // namespace cslens::mtrnn::kernel
