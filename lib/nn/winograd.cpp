// Winograd F(m x m, 2 x 2) on the space-to-depth split of a stride-2 4x4 convolution; see winograd.hpp.
// Plain loops over contiguous channel vectors and calls of gemm(); no Eigen here, so this file may
// be compiled for the build machine's CPU like gemm.cpp (CSLENS_NN_NATIVE).
#include "nn/winograd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "nn/gemm.hpp"

namespace cslens::nn {

ConvAlgorithm parse_conv_algorithm(const std::string& s) {
  if (s == "auto" || s == "winograd") return ConvAlgorithm::Auto;  // Winograd where it fits
  if (s == "im2col") return ConvAlgorithm::Im2col;
  throw std::invalid_argument("convolution algorithm '" + s + "': expected auto, winograd or im2col");
}

ConvAlgorithm conv_algorithm_from_env() {
  const char* v = std::getenv("CSLENS_NN_CONV");
  if (!v || !*v) return ConvAlgorithm::Auto;
  try {
    return parse_conv_algorithm(v);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("environment variable CSLENS_NN_CONV: ") + e.what());
  }
}

std::string conv_algorithm_name(ConvAlgorithm a) {
  switch (a) {
    case ConvAlgorithm::Auto: return "auto";
    case ConvAlgorithm::Im2col: return "im2col";
    case ConvAlgorithm::Winograd: return "winograd";
  }
  return "?";
}

bool winograd_fits(const PatchGeometry& g) {
  return g.kernel == 4 && g.stride == 2 && g.padding == 1 && g.channels >= 8 && g.height >= 2 && g.width >= 2;
}

namespace {

// A run of n channels copied or zeroed (n = 3 to 128 here) in the loop itself: a library call per
// run cost more than the run (CMake keeps GCC from turning these loops back into such calls).
template <class Scalar>
inline void copy_run(const Scalar* src, long n, Scalar* dst) {
  for (long i = 0; i < n; ++i) dst[i] = src[i];
}
template <class Scalar>
inline void zero_run(long n, Scalar* dst) {
  for (long i = 0; i < n; ++i) dst[i] = Scalar(0);
}

// Toom-Cook for the correlation y_i = sum_k g_k d_{i+k} (i < m, k < 2) from a = m + 1 points
// p_0 .. p_{a-2} and infinity. With E_n the evaluation of a polynomial of degree < n at the points
// (row of infinity: its leading coefficient) and C = E_a^{-1} the interpolation, the product
// polynomial of h (degree m-1) and g is p = C [(E_2 g) (.) (E_m h)], and since
//   sum_i h_i y_i = sum_j d_j p_j = sum_xi (C' d)_xi (E_2 g)_xi (E_m h)_xi,
// y = E_m' [(E_2 g) (.) (C' d)]: AT = E_m', G = E_2, BT = C'. Points 0, +-1, 1/2 keep the entries
// small (powers of two up to 2^(m-1) and their inverses, and 1/3 at m = 4).
struct Transforms {
  std::vector<double> AT, BT, G;  // [m, a], [a, a], [a, 2] row-major
};

Transforms toom_cook(int m) {
  const int a = m + 1;
  static const double points[] = {0, 1, -1, 0.5};
  auto eval = [&](int k, int n, int j) {  // E_n[k, j]
    if (k == a - 1) return j == n - 1 ? 1.0 : 0.0;
    return std::pow(points[k], j);
  };
  // C = E_a^{-1} by Gauss-Jordan elimination with partial pivoting on [E_a | I]
  std::vector<double> E(size_t(a * a)), C(size_t(a * a), 0.0);
  for (int k = 0; k < a; ++k) {
    C[k * a + k] = 1;
    for (int j = 0; j < a; ++j) E[k * a + j] = eval(k, a, j);
  }
  for (int col = 0; col < a; ++col) {
    int piv = col;
    for (int k = col + 1; k < a; ++k)
      if (std::abs(E[k * a + col]) > std::abs(E[piv * a + col])) piv = k;
    for (int j = 0; j < a; ++j) {
      std::swap(E[col * a + j], E[piv * a + j]);
      std::swap(C[col * a + j], C[piv * a + j]);
    }
    const double d = E[col * a + col];
    for (int j = 0; j < a; ++j) {
      E[col * a + j] /= d;
      C[col * a + j] /= d;
    }
    for (int k = 0; k < a; ++k) {
      if (k == col || E[k * a + col] == 0) continue;
      const double f = E[k * a + col];
      for (int j = 0; j < a; ++j) {
        E[k * a + j] -= f * E[col * a + j];
        C[k * a + j] -= f * C[col * a + j];
      }
    }
  }
  Transforms t;
  t.AT.resize(size_t(m * a));
  t.BT.resize(size_t(a * a));
  t.G.resize(size_t(a * 2));
  for (int k = 0; k < a; ++k) {
    for (int i = 0; i < m; ++i) t.AT[i * a + k] = eval(k, m, i);  // AT = E_m'
    for (int j = 0; j < 2; ++j) t.G[k * 2 + j] = eval(k, 2, j);   // G = E_2
    for (int u = 0; u < a; ++u) t.BT[k * a + u] = C[u * a + k];   // BT = C'
  }
  return t;
}

// out_i (len) = sum_j M[i, j] in_j for i < R, j < K (M row-major [R, K]); in_j = in + j*is,
// out_i = out + i*os; out and in must not overlap. R and K are template constants so that the
// compiler unrolls i and j and keeps the K inputs of one element in registers.
template <int R, int K, class S>
void mix_fixed(const S* M, const S* __restrict in, long is, S* __restrict out, long os, long len) {
  S m[R * K];
  for (int e = 0; e < R * K; ++e) m[e] = M[e];
#pragma GCC ivdep  // rows of out never overlap each other nor in
  for (long q = 0; q < len; ++q) {
    S v[K];
    for (int j = 0; j < K; ++j) v[j] = in[j * is + q];
    for (int i = 0; i < R; ++i) {
      S acc = m[i * K] * v[0];
      for (int j = 1; j < K; ++j) acc += m[i * K + j] * v[j];
      out[i * os + q] = acc;
    }
  }
}

// mix_fixed for the shapes of the transforms of m = 2, 3, 4 (a = m + 1):
// AT [m, a], A [a, m], BT [a, a], G [a, 2], GT [2, a].
template <class S>
void mix(const S* M, int rows, int cols, const S* in, long is, S* out, long os, long len) {
  switch (rows * 8 + cols) {
#define CSLENS_MIX(R, K) \
  case R * 8 + K: return mix_fixed<R, K>(M, in, is, out, os, len);
    CSLENS_MIX(2, 3) CSLENS_MIX(3, 4) CSLENS_MIX(4, 5)  // AT
    CSLENS_MIX(3, 2) CSLENS_MIX(4, 3) CSLENS_MIX(5, 4)  // A; G and GT of m = 2
    CSLENS_MIX(3, 3) CSLENS_MIX(4, 4) CSLENS_MIX(5, 5)  // BT
    CSLENS_MIX(4, 2) CSLENS_MIX(5, 2)                   // G
    CSLENS_MIX(2, 4) CSLENS_MIX(2, 5)                   // GT
#undef CSLENS_MIX
  }
  throw std::logic_error("winograd mix: no kernel for " + std::to_string(rows) + "x" + std::to_string(cols));
}

template <class S>
std::vector<S> cast(const std::vector<double>& v) {
  return std::vector<S>(v.begin(), v.end());
}

template <class S>
std::vector<S> transpose(const std::vector<S>& M, int rows, int cols) {
  std::vector<S> t(M.size());
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) t[j * rows + i] = M[i * cols + j];
  return t;
}

}  // namespace

template <class Scalar>
StridedWinograd<Scalar>::StridedWinograd(const PatchGeometry& g, int out_channels, int m, Precision prec)
    : g_(g), prec_(prec), co_(out_channels), c4_(4L * g.channels) {
  g_.validate("StridedWinograd");
  if (g.kernel != 4 || g.stride != 2 || g.padding != 1)
    throw std::invalid_argument("StridedWinograd: needs kernel 4, stride 2, padding 1");
  if (out_channels <= 0) throw std::invalid_argument("StridedWinograd: out_channels must be positive");
  if (m != 0 && (m < 2 || m > 4)) throw std::invalid_argument("StridedWinograd: tile m must be 2, 3, 4 or 0 (auto)");
  ho_ = g.out_height();
  wo_ = g.out_width();
  auto cost = [&](int t) { return long(t + 1) * (t + 1) * ((ho_ + t - 1) / t) * ((wo_ + t - 1) / t); };
  if (m == 0) {  // fewest multiplications a^2 * tiles; ties go to the smaller, more accurate tile
    m = 2;
    for (int t = 3; t <= 4; ++t)
      if (cost(t) < cost(m)) m = t;
  }
  m_ = m;
  a_ = m + 1;
  ty_ = (ho_ + m - 1) / m;
  tx_ = (wo_ + m - 1) / m;
  const Transforms t = toom_cook(m);
  AT_ = cast<Scalar>(t.AT);
  BT_ = cast<Scalar>(t.BT);
  G_ = cast<Scalar>(t.G);
  A_ = transpose(AT_, m_, a_);
  Bm_ = transpose(BT_, a_, a_);
  GT_ = transpose(G_, a_, 2);
}

template <class Scalar>
void StridedWinograd<Scalar>::filter(const Scalar* w, Scalar* U) const {
  const int C = g_.channels, a = a_;
  const long C4 = c4_, Co = co_;
  std::vector<Scalar> w2(size_t(4 * C4)), t1(size_t(a * 2 * C4));  // (2, 2, C4), (a, 2, C4)
  for (long o = 0; o < Co; ++o) {
    // w2[ka, kb, (r, s, c)] = w[o, 2 ka + r, 2 kb + s, c]
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const Scalar* src = w + ((o * 4 + i) * 4 + j) * C;
        copy_run(src, C, w2.data() + ((i / 2) * 2 + j / 2) * C4 + ((i % 2) * 2 + j % 2) * C);
      }
    mix(G_.data(), a, 2, w2.data(), 2 * C4, t1.data(), 2 * C4, 2 * C4);  // t1[xi1, kb] = sum_ka G[xi1, ka] w2[ka, kb]
    for (int k = 0; k < a; ++k)  // U[k a + xi2, o] = sum_kb G[xi2, kb] t1[k, kb]
      mix(G_.data(), a, 2, t1.data() + k * 2 * C4, C4, U + (k * a * Co + o) * C4, Co * C4, C4);
  }
}

template <class Scalar>
void StridedWinograd<Scalar>::filter_adjoint(const Scalar* dU, Scalar* dw) const {
  const int C = g_.channels, a = a_;
  const long C4 = c4_, Co = co_;
  std::vector<Scalar> w2(size_t(4 * C4)), t1(size_t(2 * a * C4));  // (2, 2, C4), (2, a, C4)
  for (long o = 0; o < Co; ++o) {
    for (int k = 0; k < a; ++k)  // t1[ka, k] = sum_xi1 G[xi1, ka] dU[xi1 a + k, o]
      mix(GT_.data(), 2, a, dU + (k * Co + o) * C4, a * Co * C4, t1.data() + k * C4, a * C4, C4);
    for (int ka = 0; ka < 2; ++ka)  // w2[ka, kb] = sum_xi2 G[xi2, kb] t1[ka, xi2]
      mix(GT_.data(), 2, a, t1.data() + ka * a * C4, C4, w2.data() + ka * 2 * C4, C4, C4);
    for (int i = 0; i < 4; ++i)  // dw[o, 2 ka + r, 2 kb + s, c] += w2[ka, kb, (r, s, c)]
      for (int j = 0; j < 4; ++j) {
        const Scalar* src = w2.data() + ((i / 2) * 2 + j / 2) * C4 + ((i % 2) * 2 + j % 2) * C;
        Scalar* dst = dw + ((o * 4 + i) * 4 + j) * C;
        for (int c = 0; c < C; ++c) dst[c] += src[c];
      }
  }
}

template <class Scalar>
void StridedWinograd<Scalar>::input(const Scalar* x, int B, Scalar* V) const {
  const int H = g_.height, W = g_.width, C = g_.channels, a = a_;
  const long C4 = c4_, T = tiles(B), row = a * C4;
  std::vector<Scalar> d(size_t(a * row)), t1(d.size());  // (a, a, C4)
  for (int b = 0; b < B; ++b) {
    const Scalar* xb = x + long(b) * H * W * C;  // (H, W, C)
    for (int ty = 0; ty < ty_; ++ty)
      for (int tx = 0; tx < tx_; ++tx) {
        const long t = (long(b) * ty_ + ty) * tx_ + tx;
        // z tile: d[u, v, (r, s, c)] = x[2 (ty m + u) + r - 1, 2 (tx m + v) + s - 1, c], 0 outside
        for (int u = 0; u < a; ++u)
          for (int r = 0; r < 2; ++r) {
            const int h = 2 * (ty * m_ + u) + r - 1;
            for (int v = 0; v < a; ++v)
              for (int s = 0; s < 2; ++s) {
                const int w = 2 * (tx * m_ + v) + s - 1;
                Scalar* dst = d.data() + (u * a + v) * C4 + (2 * r + s) * C;
                if (h < 0 || h >= H || w < 0 || w >= W) zero_run(C, dst);
                else copy_run(xb + (long(h) * W + w) * C, C, dst);
              }
          }
        mix(BT_.data(), a, a, d.data(), row, t1.data(), row, row);  // t1[xi1, v] = sum_u BT[xi1, u] d[u, v]
        for (int k = 0; k < a; ++k)  // V[k a + xi2, t] = sum_v BT[xi2, v] t1[k, v]
          mix(BT_.data(), a, a, t1.data() + k * row, C4, V + (k * a * T + t) * C4, T * C4, C4);
      }
  }
}

template <class Scalar>
void StridedWinograd<Scalar>::input_adjoint(const Scalar* dV, int B, const Scalar* init, Scalar* dx) const {
  const int H = g_.height, W = g_.width, C = g_.channels, a = a_;
  const long C4 = c4_, T = tiles(B), row = a * C4;
  const long pixels = long(B) * H * W;
  for (long i = 0; i < pixels; ++i)  // dx = init
    for (int c = 0; c < C; ++c) dx[i * C + c] = init ? init[c] : Scalar(0);
  std::vector<Scalar> dd(size_t(a * row)), t1(dd.size());  // (a, a, C4)
  for (int b = 0; b < B; ++b) {
    Scalar* xb = dx + long(b) * H * W * C;
    for (int ty = 0; ty < ty_; ++ty)
      for (int tx = 0; tx < tx_; ++tx) {
        const long t = (long(b) * ty_ + ty) * tx_ + tx;
        for (int k = 0; k < a; ++k)  // t1[u, k] = sum_xi1 BT[xi1, u] dV[xi1 a + k, t]
          mix(Bm_.data(), a, a, dV + (k * T + t) * C4, a * T * C4, t1.data() + k * C4, row, C4);
        for (int u = 0; u < a; ++u)  // dd[u, v] = sum_xi2 BT[xi2, v] t1[u, xi2]
          mix(Bm_.data(), a, a, t1.data() + u * row, C4, dd.data() + u * row, C4, C4);
        // the adjoint of the gather: dx[2 (ty m + u) + r - 1, 2 (tx m + v) + s - 1, c] += dd[u, v, (r, s, c)]
        for (int u = 0; u < a; ++u)
          for (int r = 0; r < 2; ++r) {
            const int h = 2 * (ty * m_ + u) + r - 1;
            if (h < 0 || h >= H) continue;
            for (int v = 0; v < a; ++v)
              for (int s = 0; s < 2; ++s) {
                const int w = 2 * (tx * m_ + v) + s - 1;
                if (w < 0 || w >= W) continue;
                const Scalar* src = dd.data() + (u * a + v) * C4 + (2 * r + s) * C;
                Scalar* dst = xb + (long(h) * W + w) * C;
                for (int c = 0; c < C; ++c) dst[c] += src[c];
              }
          }
      }
  }
}

template <class Scalar>
void StridedWinograd<Scalar>::output(const Scalar* M, int B, const Scalar* bias, Scalar* y) const {
  const int m = m_, a = a_;
  const long Co = co_, T = tiles(B);
  std::vector<Scalar> t1(size_t(m * a * Co)), yt(size_t(m * m * Co));  // (m, a, Co), (m, m, Co)
  for (int b = 0; b < B; ++b)
    for (int ty = 0; ty < ty_; ++ty)
      for (int tx = 0; tx < tx_; ++tx) {
        const long t = (long(b) * ty_ + ty) * tx_ + tx;
        for (int k = 0; k < a; ++k)  // t1[i, k] = sum_xi1 AT[i, xi1] M[xi1 a + k, t]
          mix(AT_.data(), m, a, M + (k * T + t) * Co, a * T * Co, t1.data() + k * Co, a * Co, Co);
        for (int i = 0; i < m; ++i)  // yt[i, j] = sum_xi2 AT[j, xi2] t1[i, xi2]
          mix(AT_.data(), m, a, t1.data() + i * a * Co, Co, yt.data() + i * m * Co, Co, Co);
        for (int i = 0; i < m && ty * m + i < ho_; ++i)  // y = yt + bias, inside the map only
          for (int j = 0; j < m && tx * m + j < wo_; ++j) {
            const Scalar* src = yt.data() + (i * m + j) * Co;
            Scalar* dst = y + ((long(b) * ho_ + ty * m + i) * wo_ + tx * m + j) * Co;
            if (bias)
              for (long o = 0; o < Co; ++o) dst[o] = src[o] + bias[o];
            else
              copy_run(src, Co, dst);
          }
      }
}

template <class Scalar>
void StridedWinograd<Scalar>::output_adjoint(const Scalar* dy, int B, Scalar* dM) const {
  const int m = m_, a = a_;
  const long Co = co_, T = tiles(B);
  std::vector<Scalar> dyt(size_t(m * m * Co)), t1(size_t(a * m * Co));  // (m, m, Co), (a, m, Co)
  for (int b = 0; b < B; ++b)
    for (int ty = 0; ty < ty_; ++ty)
      for (int tx = 0; tx < tx_; ++tx) {
        const long t = (long(b) * ty_ + ty) * tx_ + tx;
        for (int i = 0; i < m; ++i)  // dyt[i, j] = dy[ty m + i, tx m + j], 0 beyond the map
          for (int j = 0; j < m; ++j) {
            Scalar* dst = dyt.data() + (i * m + j) * Co;
            const int oh = ty * m + i, ow = tx * m + j;
            if (oh >= ho_ || ow >= wo_) zero_run(Co, dst);
            else copy_run(dy + ((long(b) * ho_ + oh) * wo_ + ow) * Co, Co, dst);
          }
        mix(A_.data(), a, m, dyt.data(), m * Co, t1.data(), m * Co, m * Co);  // t1[xi1, j] = sum_i A[xi1, i] dyt[i, j]
        for (int k = 0; k < a; ++k)  // dM[k a + xi2, t] = sum_j A[xi2, j] t1[k, j]
          mix(A_.data(), a, m, t1.data() + k * m * Co, Co, dM + (k * a * T + t) * Co, T * Co, Co);
      }
}

template <class Scalar>
void StridedWinograd<Scalar>::multiply(const Scalar* U, const Scalar* V, int B, Scalar* M) const {
  const long T = tiles(B), Co = co_, C4 = c4_;
  for (long xi = 0; xi < long(a_) * a_; ++xi)  // M_xi [Co, T] = U_xi' [Co, C4] V_xi [C4, T]
    gemm(prec_, Op::T, Op::N, Co, T, C4, U + xi * Co * C4, C4, V + xi * T * C4, C4, M + xi * T * Co, Co, false);
}

template <class Scalar>
void StridedWinograd<Scalar>::multiply_input_grad(const Scalar* U, const Scalar* dM, int B, Scalar* dV) const {
  const long T = tiles(B), Co = co_, C4 = c4_;
  for (long xi = 0; xi < long(a_) * a_; ++xi)  // dV_xi [C4, T] = U_xi [C4, Co] dM_xi [Co, T]
    gemm(prec_, Op::N, Op::N, C4, T, Co, U + xi * Co * C4, C4, dM + xi * T * Co, Co, dV + xi * T * C4, C4, false);
}

template <class Scalar>
void StridedWinograd<Scalar>::multiply_filter_grad(const Scalar* V, const Scalar* dM, int B, Scalar* dU) const {
  const long T = tiles(B), Co = co_, C4 = c4_;
  for (long xi = 0; xi < long(a_) * a_; ++xi)  // dU_xi [C4, Co] = V_xi [C4, T] dM_xi' [T, Co]
    gemm(prec_, Op::N, Op::T, C4, Co, T, V + xi * T * C4, C4, dM + xi * T * Co, Co, dU + xi * Co * C4, C4, false);
}

template class StridedWinograd<float>;
template class StridedWinograd<double>;

}  // namespace cslens::nn
