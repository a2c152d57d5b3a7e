#include "nn/elementwise.hpp"

#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>

#ifdef __AVX512F__
#include <immintrin.h>
#endif

namespace cslens::nn::elementwise {

namespace {

// Eigen 3.4's pexp_float constants
constexpr float kExpHi = 88.723f, kExpLo = -88.723f, kLog2e = 1.44269504088896341f;
constexpr float kC1 = -0.693359375f, kC2 = 2.12194440e-4f;
constexpr float kP0 = 1.9875691500E-4f, kP1 = 1.3981999507E-3f, kP2 = 8.3334519073E-3f;
constexpr float kP3 = 4.1665795894E-2f, kP4 = 1.6666665459E-1f, kP5 = 5.0000001201E-1f;
constexpr float kMaxExponent = 278.0f;  // pldexp_generic's clamp for float
constexpr int kBias = 127, kMantissa = 23;

// SSE2's minps(a, b) = a < b ? a : b and maxps(a, b) = a > b ? a : b; Eigen's pmin(a, b) is
// minps(b, a), its pmax(a, b) maxps(b, a).
inline float minps(float a, float b) { return a < b ? a : b; }
inline float maxps(float a, float b) { return a > b ? a : b; }

inline float from_bits(uint32_t u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// One lane of Eigen's packet sigmoid at SSE2 (no FMA: every pmadd a multiply, then an add).
inline float sigmoid_lane(float z) {
  const float xin = -z;                                            // pnegate
  const float x = maxps(kExpLo, minps(kExpHi, xin));               // pmax(pmin(x, hi), lo)
  const float m = std::floor(x * kLog2e + 0.5f);                   // pfloor(pmadd(x, log2e, 1/2))
  float r = m * kC1 + x;
  r = m * kC2 + r;
  const float r2 = r * r, r3 = r2 * r;
  float y = kP0 * r + kP1, y1 = kP3 * r + kP4;
  const float y2 = r + 1.0f;
  y = y * r + kP2;
  y1 = y1 * r + kP5;
  y = y * r3 + y1;
  y = y * r2 + y2;
  // pldexp_generic(y, m): y 2^b 2^b 2^b 2^(e - 3b), b = e >> 2, e = clamp(m) cut to an integer
  const float mc = minps(kMaxExponent, maxps(-kMaxExponent, m));
  const int32_t e = std::isnan(mc) ? INT_MIN : int32_t(mc);        // cvttps2dq
  const int32_t b = e >> 2;
  float c = from_bits((uint32_t(b) + uint32_t(kBias)) << kMantissa);
  float out = ((y * c) * c) * c;
  const int32_t b2 = int32_t(uint32_t(e) - uint32_t(b) - uint32_t(b) - uint32_t(b));
  c = from_bits((uint32_t(b2) + uint32_t(kBias)) << kMantissa);
  out = out * c;
  const float ex = maxps(xin, out);                                // pmax(ldexp, x)
  return 1.0f / (1.0f + ex);
}

#ifdef __AVX512F__
// The same lane by lane, 16 at a time, each intrinsic in the order of Eigen's SSE2 one.
inline __m512 sigmoid16(__m512 z) {
  const __m512 one = _mm512_set1_ps(1.0f);
  const __m512 xin = _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(z), _mm512_set1_epi32(INT_MIN)));
  const __m512 x = _mm512_max_ps(_mm512_set1_ps(kExpLo), _mm512_min_ps(_mm512_set1_ps(kExpHi), xin));
  __m512 m = _mm512_add_ps(_mm512_mul_ps(x, _mm512_set1_ps(kLog2e)), _mm512_set1_ps(0.5f));
  m = _mm512_roundscale_ps(m, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  __m512 r = _mm512_add_ps(_mm512_mul_ps(m, _mm512_set1_ps(kC1)), x);
  r = _mm512_add_ps(_mm512_mul_ps(m, _mm512_set1_ps(kC2)), r);
  const __m512 r2 = _mm512_mul_ps(r, r), r3 = _mm512_mul_ps(r2, r);
  __m512 y = _mm512_add_ps(_mm512_mul_ps(_mm512_set1_ps(kP0), r), _mm512_set1_ps(kP1));
  __m512 y1 = _mm512_add_ps(_mm512_mul_ps(_mm512_set1_ps(kP3), r), _mm512_set1_ps(kP4));
  const __m512 y2 = _mm512_add_ps(r, one);
  y = _mm512_add_ps(_mm512_mul_ps(y, r), _mm512_set1_ps(kP2));
  y1 = _mm512_add_ps(_mm512_mul_ps(y1, r), _mm512_set1_ps(kP5));
  y = _mm512_add_ps(_mm512_mul_ps(y, r3), y1);
  y = _mm512_add_ps(_mm512_mul_ps(y, r2), y2);
  const __m512 mc = _mm512_min_ps(_mm512_set1_ps(kMaxExponent), _mm512_max_ps(_mm512_set1_ps(-kMaxExponent), m));
  const __m512i e = _mm512_cvttps_epi32(mc);
  const __m512i bias = _mm512_set1_epi32(kBias);
  __m512i b = _mm512_srai_epi32(e, 2);
  __m512 c = _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_add_epi32(b, bias), kMantissa));
  __m512 out = _mm512_mul_ps(_mm512_mul_ps(_mm512_mul_ps(y, c), c), c);
  b = _mm512_sub_epi32(_mm512_sub_epi32(_mm512_sub_epi32(e, b), b), b);
  c = _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_add_epi32(b, bias), kMantissa));
  out = _mm512_mul_ps(out, c);
  const __m512 ex = _mm512_max_ps(xin, out);
  return _mm512_div_ps(one, _mm512_add_ps(one, ex));
}
#endif

// Eigen's scalar path for the elements outside the packets: std::exp (libm's expf)
inline float sigmoid_scalar(float z) { return 1.0f / (1.0f + std::exp(-z)); }

}  // namespace

void relu(float* y, long n) {
  for (long i = 0; i < n; ++i) y[i] = y[i] < 0.0f ? 0.0f : y[i];  // max(a, 0) = a < 0 ? 0 : a, maxps(0, a) alike
}

void sigmoid(float* y, long n) {
  // Eigen's linear vectorised traversal of an unaligned map: scalars up to the first 16-byte
  // boundary, then whole 4-float packets, then scalars again
  long head = long((16 - (reinterpret_cast<uintptr_t>(y) & 15)) & 15) / long(sizeof(float));
  if (reinterpret_cast<uintptr_t>(y) % sizeof(float) != 0 || head > n) head = n;
  const long end = head + (n - head) / 4 * 4;
  for (long i = 0; i < head; ++i) y[i] = sigmoid_scalar(y[i]);
  long i = head;
#ifdef __AVX512F__
  for (; i + 16 <= end; i += 16) _mm512_storeu_ps(y + i, sigmoid16(_mm512_loadu_ps(y + i)));
  if (i < end) {
    const __mmask16 k = __mmask16((1u << (end - i)) - 1);
    _mm512_mask_storeu_ps(y + i, k, sigmoid16(_mm512_maskz_loadu_ps(k, y + i)));
    i = end;
  }
#endif
  for (; i < end; ++i) y[i] = sigmoid_lane(y[i]);
  for (; i < n; ++i) y[i] = sigmoid_scalar(y[i]);
}

namespace {

// dz[i] = f(y[i], dy[i]) with dz either dy itself or apart from it: two loops without aliases, so
// that the compiler vectorises both without checks at run time
template <class F>
inline void backward(const float* __restrict y, const float* dy, float* dz, long n, F f) {
  if (dz == dy) {
    float* __restrict g = dz;
    for (long i = 0; i < n; ++i) g[i] = f(y[i], g[i]);
  } else {
    const float* __restrict d = dy;
    float* __restrict out = dz;
    for (long i = 0; i < n; ++i) out[i] = f(y[i], d[i]);
  }
}

}  // namespace

void relu_backward(const float* y, const float* dy, float* dz, long n) {
  backward(y, dy, dz, n, [](float v, float d) { return v > 0.0f ? d : 0.0f; });
}

void tanh_backward(const float* y, const float* dy, float* dz, long n) {
  backward(y, dy, dz, n, [](float v, float d) { return d * (1.0f - v * v); });
}

void sigmoid_backward(const float* y, const float* dy, float* dz, long n) {
  backward(y, dy, dz, n, [](float v, float d) { return d * v * (1.0f - v); });
}

void add_into(float* __restrict a, const float* __restrict b, long n) {
  for (long i = 0; i < n; ++i) a[i] += b[i];
}

}  // namespace cslens::nn::elementwise
