// See gemm.hpp: the packed AVX-512 products, gemm_fp32 (FP32 operands and sums) and gemm_bf16 (BF16
// operands, FP32 sums). Compiled alone with -march=native when CSLENS_NN_NATIVE is on (no Eigen here).
//
// One driver for both, in BLIS order: K in blocks of KC, M in blocks of MC, N in blocks of NC; the
// blocks of op(A) and op(B) are packed into 32-bit words, KW consecutive k per word:
//   FP32 (KW = 1): the word is the float itself, and the kernel multiplies with FMAs;
//   BF16 (KW = 2): the operands are rounded to BF16 (round to nearest even) as they are packed, two
//     consecutive k to one "pair word", and multiplied by VDPBF16PS: per FP32 lane,
//       c += a(i, 2p) b(2p, j) + a(i, 2p+1) b(2p+1, j).
//   Ap  [MC/32][KC/KW][32]  words, 32 rows per word of k (two 16-lane vectors), rows past M zero
//   Bp  [NC][KC/KW]         words, one column after the other (the kernel broadcasts them)
// A matrix stored with k contiguous along its rows is packed through 16 x 16 transposes of words.
// At FP32 an op(B) = B, and the whole 32-row groups of an op(A) = A, already lie as their packs
// would and are read where they are (the same words in the same order, so the same bits).
// Micro-kernel: a 32 x 12 tile of C in 24 vector accumulators, k in order, one FMA (or dot product)
// per word: a product depends only on its shape and operands, never on the thread or the call.
// Without AVX-512 BF16 the BF16 packs are multiplied by FP32 FMAs on the two halves of each word
// (AVX-512F); without AVX-512 gemm_fp32 is gemm<float> (Eigen) and gemm_bf16 sends the rounded
// operands through it: the same products to the order of the FP32 sums.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "nn/gemm.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace cslens::nn {

// Round to nearest even; a NaN stays a (quiet) NaN.
uint16_t to_bf16(float x) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  if ((u & 0x7fffffffu) > 0x7f800000u) return uint16_t((u >> 16) | 0x40u);
  return uint16_t((u + 0x7fffu + ((u >> 16) & 1u)) >> 16);
}

float from_bf16(uint16_t h) {
  const uint32_t u = uint32_t(h) << 16;
  float x;
  std::memcpy(&x, &u, 4);
  return x;
}

void gemm_bf16_naive(Op opa, Op opb, long M, long N, long K, const float* A, long lda, const float* B, long ldb,
                     float* C, long ldc, bool accumulate) {
  for (long j = 0; j < N; ++j)
    for (long i = 0; i < M; ++i) {
      double s = 0;
      for (long k = 0; k < K; ++k) {
        const float a = opa == Op::N ? A[i + k * lda] : A[k + i * lda];
        const float b = opb == Op::N ? B[k + j * ldb] : B[j + k * ldb];
        s += double(from_bf16(to_bf16(a))) * double(from_bf16(to_bf16(b)));
      }
      C[i + j * ldc] = accumulate ? C[i + j * ldc] + float(s) : float(s);
    }
}

#if defined(__AVX512F__)

namespace {

// KW: k per 32-bit word of the packs: 1 for FP32 (the word is the float), 2 for BF16 (a pair word).
// KC counts k; MC is a multiple of MR. FP32's KC is half BF16's, so that both micro-panels of A take
// 16 KB of L1.
constexpr long MR = 32, NR = 12, MC = 256, NC = 1152;
template <int KW>
constexpr long KC = KW == 2 ? 256 : 128;

// 16 floats to 16 BF16 (round to nearest even), in the low half of the result's 32-bit lanes' order.
inline __m256i cvt16(__m512 x) {
#if defined(__AVX512BF16__)
  return (__m256i)_mm512_cvtneps_pbh(x);
#else
  // the bit formula of to_bf16, on 16 lanes (no NaN special case: the CAE's values are finite)
  const __m512i u = _mm512_castps_si512(x);
  const __m512i lsb = _mm512_and_si512(_mm512_srli_epi32(u, 16), _mm512_set1_epi32(1));
  const __m512i r = _mm512_srli_epi32(_mm512_add_epi32(u, _mm512_add_epi32(lsb, _mm512_set1_epi32(0x7fff))), 16);
  return _mm512_cvtepi32_epi16(r);
#endif
}

// Pair words of two 16-float vectors: word l = (lo[l], hi[l]).
inline __m512i pair16(__m512 lo, __m512 hi) {
  const __m512i a = _mm512_cvtepu16_epi32(cvt16(lo)), b = _mm512_cvtepu16_epi32(cvt16(hi));
  return _mm512_or_si512(a, _mm512_slli_epi32(b, 16));
}

inline __mmask16 first(long n) { return n >= 16 ? __mmask16(0xffff) : n <= 0 ? __mmask16(0) : __mmask16((1u << n) - 1); }

// The words of 16 KW consecutive floats: the first n are read, the rest zero.
template <int KW>
inline __m512i words_of_run(const float* x, long n) {
  if constexpr (KW == 1) {
    return _mm512_castps_si512(_mm512_maskz_loadu_ps(first(n), x));
  } else {
    const __m512 a = _mm512_maskz_loadu_ps(first(n), x), b = _mm512_maskz_loadu_ps(first(n - 16), x + 16);
    // floats 0..31 -> words (x0, x1), (x2, x3), ...: pick even and odd elements
    const __m512i even = _mm512_set_epi32(30, 28, 26, 24, 22, 20, 18, 16, 14, 12, 10, 8, 6, 4, 2, 0);
    const __m512i odd = _mm512_add_epi32(even, _mm512_set1_epi32(1));
    return pair16(_mm512_permutex2var_ps(a, even, b), _mm512_permutex2var_ps(a, odd, b));
  }
}

// The words of 16 lanes of k (lo) and, for BF16, of k + 1 (hi).
template <int KW>
inline __m512i words_of(__m512 lo, __m512 hi) {
  if constexpr (KW == 1) return _mm512_castps_si512(lo);
  else return pair16(lo, hi);
}

template <int KW>
inline uint32_t word_of(float lo, float hi) {
  if constexpr (KW == 1) {
    uint32_t u;
    std::memcpy(&u, &lo, 4);
    return u;
  } else {
    return uint32_t(to_bf16(lo)) | (uint32_t(to_bf16(hi)) << 16);
  }
}

// r[i][j] -> r[j][i] for a 16 x 16 block of 32-bit words: pairs of rows, then quads within each
// 128-bit lane, then the 4 x 4 lanes.
inline void transpose16(__m512i* r) {
  __m512i a[16], b[16];
  for (int i = 0; i < 16; i += 2) {
    a[i] = _mm512_unpacklo_epi32(r[i], r[i + 1]);
    a[i + 1] = _mm512_unpackhi_epi32(r[i], r[i + 1]);
  }
  for (int i = 0; i < 16; i += 4) {  // b[i + q], lane L: column 4L + q of rows i..i+3
    b[i] = _mm512_unpacklo_epi64(a[i], a[i + 2]);
    b[i + 1] = _mm512_unpackhi_epi64(a[i], a[i + 2]);
    b[i + 2] = _mm512_unpacklo_epi64(a[i + 1], a[i + 3]);
    b[i + 3] = _mm512_unpackhi_epi64(a[i + 1], a[i + 3]);
  }
  for (int q = 0; q < 4; ++q) {  // column 4L + q: lane L of b[q], b[4 + q], b[8 + q], b[12 + q]
    const __m512i y0 = _mm512_shuffle_i32x4(b[q], b[4 + q], _MM_SHUFFLE(2, 0, 2, 0));
    const __m512i y1 = _mm512_shuffle_i32x4(b[q], b[4 + q], _MM_SHUFFLE(3, 1, 3, 1));
    const __m512i y2 = _mm512_shuffle_i32x4(b[8 + q], b[12 + q], _MM_SHUFFLE(2, 0, 2, 0));
    const __m512i y3 = _mm512_shuffle_i32x4(b[8 + q], b[12 + q], _MM_SHUFFLE(3, 1, 3, 1));
    r[q] = _mm512_shuffle_i32x4(y0, y2, _MM_SHUFFLE(2, 0, 2, 0));
    r[4 + q] = _mm512_shuffle_i32x4(y1, y3, _MM_SHUFFLE(2, 0, 2, 0));
    r[8 + q] = _mm512_shuffle_i32x4(y0, y2, _MM_SHUFFLE(3, 1, 3, 1));
    r[12 + q] = _mm512_shuffle_i32x4(y1, y3, _MM_SHUFFLE(3, 1, 3, 1));
  }
}

inline float at(Op op, const float* X, long ld, long r, long c) { return op == Op::N ? X[r + c * ld] : X[c + r * ld]; }

// Ap for rows [i0, i0+mc), k [k0, k0+kc) of op(A).
template <int KW>
void pack_a(Op opa, const float* A, long lda, long i0, long mc, long k0, long kc, uint32_t* Ap) {
  const long kp = (kc + KW - 1) / KW;
  for (long g = 0; g < mc; g += MR) {
    uint32_t* dst = Ap + (g / MR) * kp * MR;
    const long rows = std::min(MR, mc - g);
    if (opa == Op::N && rows == MR) {  // column k holds the rows contiguously
      for (long p = 0; p < kp; ++p) {
        const long k = k0 + KW * p;
        const float* c0 = A + (i0 + g) + k * lda;
        for (int h = 0; h < 2; ++h) {
          const __m512 lo = _mm512_loadu_ps(c0 + 16 * h);
          const __m512 hi = KW == 2 && 2 * p + 1 < kc ? _mm512_loadu_ps(c0 + lda + 16 * h) : _mm512_setzero_ps();
          _mm512_storeu_si512(dst + p * MR + 16 * h, words_of<KW>(lo, hi));
        }
      }
    } else if (opa == Op::T && rows == MR) {  // row i holds k contiguously: words of 16 rows, transposed
      for (long p0 = 0; p0 < kp; p0 += 16) {
        const long np = std::min(16L, kp - p0);
        for (int h = 0; h < 2; ++h) {
          __m512i w[16];
          for (int r = 0; r < 16; ++r)
            w[r] = words_of_run<KW>(A + (k0 + KW * p0) + (i0 + g + 16 * h + r) * lda, std::min(16L * KW, kc - KW * p0));
          transpose16(w);
          for (long p = 0; p < np; ++p) _mm512_storeu_si512(dst + (p0 + p) * MR + 16 * h, w[p]);
        }
      }
    } else {  // the last, partial group of rows
      for (long p = 0; p < kp; ++p)
        for (long r = 0; r < MR; ++r) {
          const long k = k0 + KW * p, i = i0 + g + r;
          dst[p * MR + r] =
              r < rows ? word_of<KW>(at(opa, A, lda, i, k), KW == 2 && 2 * p + 1 < kc ? at(opa, A, lda, i, k + 1) : 0.f)
                       : 0u;
        }
    }
  }
}

// Bp for columns [j0, j0+nc), k [k0, k0+kc) of op(B).
template <int KW>
void pack_b(Op opb, const float* B, long ldb, long j0, long nc, long k0, long kc, uint32_t* Bp) {
  const long kp = (kc + KW - 1) / KW;
  if (opb == Op::N) {  // column j holds k contiguously
    for (long j = 0; j < nc; ++j)
      for (long p = 0; p < kp; p += 16)
        _mm512_storeu_si512(Bp + j * kp + p,
                            words_of_run<KW>(B + (k0 + KW * p) + (j0 + j) * ldb, std::min(16L * KW, kc - KW * p)));
    return;
  }
  // row k holds the columns contiguously: row k (and k+1) give one word per column; 16 such rows of
  // words, transposed, are 16 words of each of 16 columns
  for (long p0 = 0; p0 < kp; p0 += 16) {
    const long np = std::min(16L, kp - p0);
    for (long j = 0; j < nc; j += 16) {
      const long n = std::min(16L, nc - j);
      __m512i w[16];
      for (long q = 0; q < 16; ++q) {
        const long k = KW * (p0 + q);
        if (q >= np) {
          w[q] = _mm512_setzero_si512();
          continue;
        }
        const float* r0 = B + (k0 + k) * ldb + j0 + j;
        const __m512 lo = _mm512_maskz_loadu_ps(first(n), r0);
        const __m512 hi = KW == 2 && k + 1 < kc ? _mm512_maskz_loadu_ps(first(n), r0 + ldb) : _mm512_setzero_ps();
        w[q] = words_of<KW>(lo, hi);
      }
      transpose16(w);
      for (long c = 0; c < n; ++c) _mm512_mask_storeu_epi32(Bp + (j + c) * kp + p0, first(np), w[c]);
    }
  }
}

// acc[2 * j + h] += rows 16h..16h+15 of the A group times column j, over kp words.
template <int KW>
inline void tile(const uint32_t* Ap, long as, const uint32_t* const* bj, long kp, __m512* acc) {
  for (long p = 0; p < kp; ++p) {
    const __m512i a0 = _mm512_loadu_si512(Ap + p * as), a1 = _mm512_loadu_si512(Ap + p * as + 16);
    if constexpr (KW == 1) {
      const __m512 f0 = _mm512_castsi512_ps(a0), f1 = _mm512_castsi512_ps(a1);
#pragma GCC unroll 12
      for (int j = 0; j < NR; ++j) {
        const __m512 b = _mm512_castsi512_ps(_mm512_set1_epi32(int(bj[j][p])));
        acc[2 * j] = _mm512_fmadd_ps(f0, b, acc[2 * j]);
        acc[2 * j + 1] = _mm512_fmadd_ps(f1, b, acc[2 * j + 1]);
      }
    } else {
#if defined(__AVX512BF16__)
#pragma GCC unroll 12
      for (int j = 0; j < NR; ++j) {
        const __m512i b = _mm512_set1_epi32(int(bj[j][p]));
        acc[2 * j] = _mm512_dpbf16_ps(acc[2 * j], (__m512bh)a0, (__m512bh)b);
        acc[2 * j + 1] = _mm512_dpbf16_ps(acc[2 * j + 1], (__m512bh)a1, (__m512bh)b);
      }
#else
      const __m512i hi = _mm512_set1_epi32(int(0xffff0000u));
      const __m512 a0l = _mm512_castsi512_ps(_mm512_slli_epi32(a0, 16)), a0h = _mm512_castsi512_ps(_mm512_and_si512(a0, hi));
      const __m512 a1l = _mm512_castsi512_ps(_mm512_slli_epi32(a1, 16)), a1h = _mm512_castsi512_ps(_mm512_and_si512(a1, hi));
#pragma GCC unroll 12
      for (int j = 0; j < NR; ++j) {
        const uint32_t w = bj[j][p];
        const __m512 bl = _mm512_set1_ps(from_bf16(uint16_t(w))), bh = _mm512_set1_ps(from_bf16(uint16_t(w >> 16)));
        acc[2 * j] = _mm512_fmadd_ps(a0h, bh, _mm512_fmadd_ps(a0l, bl, acc[2 * j]));
        acc[2 * j + 1] = _mm512_fmadd_ps(a1h, bh, _mm512_fmadd_ps(a1l, bl, acc[2 * j + 1]));
      }
#endif
    }
  }
}

template <int KW>
void packed(Op opa, Op opb, long M, long N, long K, const float* A, long lda, const float* B, long ldb, float* C,
            long ldc, bool accumulate) {
  if (M <= 0 || N <= 0) return;
  if (K <= 0) {
    if (!accumulate)
      for (long j = 0; j < N; ++j) std::fill(C + j * ldc, C + j * ldc + M, 0.f);
    return;
  }
  constexpr long kc_max = KC<KW>, kp_max = KC<KW> / KW;
  thread_local std::vector<uint32_t> ap, bp;  // the packs, kept between calls
  const long mcap = std::min(MC, (M + MR - 1) / MR * MR), ncap = std::min(NC, N);
  if (ap.size() < size_t(mcap * kp_max)) ap.resize(size_t(mcap * kp_max));
  if (bp.size() < size_t((ncap + 16) * kp_max + 16)) bp.resize(size_t((ncap + 16) * kp_max + 16));
  for (long j0 = 0; j0 < N; j0 += NC) {
    const long nc = std::min(NC, N - j0);
    for (long k0 = 0; k0 < K; k0 += kc_max) {
      const long kc = std::min(kc_max, K - k0), kp = (kc + KW - 1) / KW;
      const bool store = k0 == 0 && !accumulate;
      // FP32 op(B) = B holds each column's k contiguously, as its pack would: read it in place
      const bool in_place = KW == 1 && opb == Op::N;
      if (!in_place) pack_b<KW>(opb, B, ldb, j0, nc, k0, kc, bp.data());
      for (long i0 = 0; i0 < M; i0 += MC) {
        const long mc = std::min(MC, M - i0), full = mc / MR * MR;
        // FP32 op(A) = A holds each k's rows contiguously, as a micro-panel of its pack would: its
        // whole groups of 32 rows are read in place (a partial last group is packed). Except when
        // the k run at a multiple of 4 KB apart, so that a panel falls in a few cache sets, and
        // many column tiles would read it again (bench_gemm: the encoder's weight gradient).
        const bool a_in_place = KW == 1 && opa == Op::N && !(lda % 1024 == 0 && nc > 4 * NR);
        if (!a_in_place) pack_a<KW>(opa, A, lda, i0, mc, k0, kc, ap.data());
        else if (full < mc) pack_a<KW>(opa, A, lda, i0 + full, mc - full, k0, kc, ap.data());
        for (long jr = 0; jr < nc; jr += NR) {
          const long nr = std::min(NR, nc - jr);
          const uint32_t* bj[NR];
          for (long j = 0; j < NR; ++j) {  // past nr: repeat the last column
            const long c = jr + std::min(j, nr - 1);
            bj[j] = in_place ? reinterpret_cast<const uint32_t*>(B + (j0 + c) * ldb + k0) : bp.data() + c * kp;
          }
          for (long ir = 0; ir < mc; ir += MR) {
            __m512 acc[2 * NR];
#pragma GCC unroll 24
            for (int v = 0; v < 2 * NR; ++v) acc[v] = _mm512_setzero_ps();
            if (a_in_place && ir < full)
              tile<KW>(reinterpret_cast<const uint32_t*>(A + (i0 + ir) + k0 * lda), lda, bj, kp, acc);
            else  // in place, only the partial last group was packed, at the start of ap
              tile<KW>(ap.data() + (a_in_place ? 0 : (ir / MR) * kp * MR), MR, bj, kp, acc);
            const long rows = std::min(MR, mc - ir);
            const __mmask16 m0 = first(rows), m1 = first(rows - 16);
#pragma GCC unroll 12
            for (int j = 0; j < NR; ++j) {  // a constant bound keeps acc in registers
              if (j >= nr) break;
              float* c = C + (i0 + ir) + (j0 + jr + j) * ldc;
              if (store) {
                _mm512_mask_storeu_ps(c, m0, acc[2 * j]);
                _mm512_mask_storeu_ps(c + 16, m1, acc[2 * j + 1]);
              } else {
                _mm512_mask_storeu_ps(c, m0, _mm512_add_ps(_mm512_maskz_loadu_ps(m0, c), acc[2 * j]));
                _mm512_mask_storeu_ps(c + 16, m1, _mm512_add_ps(_mm512_maskz_loadu_ps(m1, c + 16), acc[2 * j + 1]));
              }
            }
          }
        }
      }
    }
  }
}

}  // namespace

void gemm_bf16(Op opa, Op opb, long M, long N, long K, const float* A, long lda, const float* B, long ldb, float* C,
               long ldc, bool accumulate) {
  packed<2>(opa, opb, M, N, K, A, lda, B, ldb, C, ldc, accumulate);
}

void gemm_fp32(Op opa, Op opb, long M, long N, long K, const float* A, long lda, const float* B, long ldb, float* C,
               long ldc, bool accumulate) {
  packed<1>(opa, opb, M, N, K, A, lda, B, ldb, C, ldc, accumulate);
}

bool gemm_fp32_is_packed() { return true; }

#else  // no AVX-512: the rounded operands through the FP32 GEMM

void gemm_bf16(Op opa, Op opb, long M, long N, long K, const float* A, long lda, const float* B, long ldb, float* C,
               long ldc, bool accumulate) {
  const long ra = opa == Op::N ? M : K, ca = opa == Op::N ? K : M, rb = opb == Op::N ? K : N, cb = opb == Op::N ? N : K;
  std::vector<float> a(size_t(ra * ca)), b(size_t(rb * cb));
  for (long c = 0; c < ca; ++c)
    for (long r = 0; r < ra; ++r) a[size_t(r + c * ra)] = from_bf16(to_bf16(A[r + c * lda]));
  for (long c = 0; c < cb; ++c)
    for (long r = 0; r < rb; ++r) b[size_t(r + c * rb)] = from_bf16(to_bf16(B[r + c * ldb]));
  gemm<float>(opa, opb, M, N, K, a.data(), ra, b.data(), rb, C, ldc, accumulate);
}

void gemm_fp32(Op opa, Op opb, long M, long N, long K, const float* A, long lda, const float* B, long ldb, float* C,
               long ldc, bool accumulate) {
  gemm<float>(opa, opb, M, N, K, A, lda, B, ldb, C, ldc, accumulate);
}

bool gemm_fp32_is_packed() { return false; }

#endif

bool gemm_bf16_is_native() {
#if defined(__AVX512BF16__)
  return true;
#else
  return false;
#endif
}

}  // namespace cslens::nn
