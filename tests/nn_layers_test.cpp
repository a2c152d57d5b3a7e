// Tests of lib/nn's kernels and layers: im2col / col2im and GEMM against their naive references,
// convolution and transposed convolution against the formula loops, and finite-difference
// gradient checks (core check_gradient, in double) of every layer, activation and the loss, with
// odd shapes and strides / paddings that do not divide the image evenly.
#include <array>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/gradcheck.hpp"
#include "core/optim.hpp"
#include "nn/activation.hpp"
#include "nn/adam_kernel.hpp"
#include "nn/conv2d.hpp"
#include "nn/deconv2d.hpp"
#include "nn/gemm.hpp"
#include "nn/linear.hpp"
#include "nn/loss.hpp"
#include "nn/patches.hpp"

using namespace cslens;
using namespace cslens::nn;

namespace {

template <class S>
std::vector<S> random_vec(size_t n, unsigned seed, double lo = -1, double hi = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<S> v(n);
  for (auto& x : v) x = S(u(rng));
  return v;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

// (H, W, C, k, s, p): odd sizes, strides that do not divide, padding 0..k-1
const PatchGeometry kGeometries[] = {
    {7, 5, 3, 3, 2, 1}, {6, 9, 2, 4, 3, 2}, {5, 5, 1, 2, 1, 0}, {8, 6, 4, 4, 2, 1}, {9, 7, 3, 5, 2, 4},
};

}  // namespace

TEST(Patches, Im2colMatchesNaiveLoop) {
  for (const auto& g : kGeometries) {
    const int B = 3;
    auto x = random_vec<double>(size_t(B * g.image_size()), 1);
    std::vector<double> fast(size_t(g.patch_size() * B * g.patches()), -7), ref(fast.size(), 5);
    im2col(g, B, x.data(), fast.data());
    im2col_naive(g, B, x.data(), ref.data());
    EXPECT_EQ(fast, ref) << "geometry " << g.height << "x" << g.width << " k" << g.kernel << " s" << g.stride;
  }
}

TEST(Patches, Col2imMatchesNaiveAndIsTheAdjoint) {
  for (const auto& g : kGeometries) {
    const int B = 2;
    auto cols = random_vec<double>(size_t(g.patch_size() * B * g.patches()), 2);
    auto x = random_vec<double>(size_t(B * g.image_size()), 3);
    std::vector<double> fast(x.size(), 0.5), ref(x.size(), 0.5);  // col2im accumulates
    col2im(g, B, cols.data(), fast.data());
    col2im_naive(g, B, cols.data(), ref.data());
    EXPECT_LT(max_abs_diff(fast, ref), 1e-12);
    // <im2col(x), cols> == <x, col2im(cols)>
    std::vector<double> px(cols.size()), back(x.size(), 0.0);
    im2col(g, B, x.data(), px.data());
    col2im(g, B, cols.data(), back.data());
    double lhs = 0, rhs = 0;
    for (size_t i = 0; i < cols.size(); ++i) lhs += px[i] * cols[i];
    for (size_t i = 0; i < x.size(); ++i) rhs += x[i] * back[i];
    EXPECT_NEAR(lhs, rhs, 1e-9 * std::max(1.0, std::abs(lhs)));
  }
}

TEST(Patches, RefusesKernelsThatDoNotFit) {
  EXPECT_THROW((PatchGeometry{2, 2, 1, 5, 1, 1}.validate("t")), std::invalid_argument);
  EXPECT_THROW((PatchGeometry{4, 4, 1, 3, 0, 1}.validate("t")), std::invalid_argument);
  EXPECT_THROW((PatchGeometry{4, 4, 1, 3, 1, 3}.validate("t")), std::invalid_argument);
}

template <class S>
void check_gemm(double tol) {
  const long M = 37, N = 29, K = 53;
  for (Op oa : {Op::N, Op::T})
    for (Op ob : {Op::N, Op::T})
      for (bool acc : {false, true}) {
        const long lda = (oa == Op::N ? M : K) + 3, ldb = (ob == Op::N ? K : N) + 2, ldc = M + 1;
        auto A = random_vec<S>(size_t(lda * (oa == Op::N ? K : M)), 4);
        auto B = random_vec<S>(size_t(ldb * (ob == Op::N ? N : K)), 5);
        auto C = random_vec<S>(size_t(ldc * N), 6), R = C;
        gemm(oa, ob, M, N, K, A.data(), lda, B.data(), ldb, C.data(), ldc, acc);
        gemm_naive(oa, ob, M, N, K, A.data(), lda, B.data(), ldb, R.data(), ldc, acc);
        double err = 0;
        for (long j = 0; j < N; ++j)
          for (long i = 0; i < M; ++i) err = std::max(err, double(std::abs(C[i + j * ldc] - R[i + j * ldc])));
        EXPECT_LT(err, tol) << "op " << int(oa) << int(ob) << " accumulate " << acc;
      }
}

TEST(Gemm, FloatMatchesNaiveLoop) { check_gemm<float>(2e-4); }
TEST(Gemm, DoubleMatchesNaiveLoop) { check_gemm<double>(1e-12); }

// One product case of the packed kernels' tests: column-major operands with padded leading
// dimensions, and C's starting values (accumulate adds to them).
struct GemmCase {
  long M, N, K, lda, ldb, ldc;
  Op oa, ob;
  bool acc;
  std::vector<float> A, B, C;
  float a(long i, long k) const { return oa == Op::N ? A[i + k * lda] : A[k + i * lda]; }  // op(A)[i, k]
  float b(long k, long j) const { return ob == Op::N ? B[k + j * ldb] : B[j + k * ldb]; }  // op(B)[k, j]
  // sum_k |op(A)[i, k] op(B)[k, j]| (+ |C0| when accumulating): the scale of a sum's rounding
  double scale(long i, long j) const {
    double s = acc ? std::abs(double(C[i + j * ldc])) : 0;
    for (long k = 0; k < K; ++k) s += std::abs(double(a(i, k)) * double(b(k, j)));
    return s + 1e-30;
  }
  std::string str() const {
    return "M " + std::to_string(M) + " N " + std::to_string(N) + " K " + std::to_string(K) + " op " +
           std::to_string(int(oa)) + std::to_string(int(ob)) + " acc " + std::to_string(acc);
  }
};

// fn(case) for every op and accumulate combination of each shape {M, N, K}.
template <class Fn>
void for_each_gemm_case(std::initializer_list<std::array<long, 3>> shapes, const Fn& fn) {
  for (const auto& [M, N, K] : shapes)
    for (Op oa : {Op::N, Op::T})
      for (Op ob : {Op::N, Op::T})
        for (bool acc : {false, true}) {
          GemmCase c{M, N, K, (oa == Op::N ? M : K) + 3, (ob == Op::N ? K : N) + 2, M + 1, oa, ob, acc, {}, {}, {}};
          c.A = random_vec<float>(size_t(c.lda * (oa == Op::N ? K : M)), 4);
          c.B = random_vec<float>(size_t(c.ldb * (ob == Op::N ? N : K)), 5);
          c.C = random_vec<float>(size_t(c.ldc * N), 6);
          fn(c);
        }
}

// gemm_fp32 (the packed AVX-512 kernel where the CPU has it) against the products summed in double:
// only the FP32 sums differ, at most a few ulps of sum_k |a b| (bound 1e-5 of it; K up to 601 in
// 128-k blocks). The shapes cover partial row groups (M % 32), partial column tiles (N % 12), odd K,
// K past several blocks, M past one block (256), N past one block (1152), and every op and
// accumulate combination; a second call gives the same bits, and nothing past row M is written.
TEST(Gemm, Fp32MatchesADoubleReferenceWithinItsSums) {
  for_each_gemm_case({{37, 29, 53}, {64, 24, 128}, {300, 13, 601}, {5, 1, 1}, {32, 1200, 3}}, [](const GemmCase& c) {
    std::vector<float> C = c.C, again = c.C;
    gemm_fp32(c.oa, c.ob, c.M, c.N, c.K, c.A.data(), c.lda, c.B.data(), c.ldb, C.data(), c.ldc, c.acc);
    gemm_fp32(c.oa, c.ob, c.M, c.N, c.K, c.A.data(), c.lda, c.B.data(), c.ldb, again.data(), c.ldc, c.acc);
    double worst = 0;
    for (long j = 0; j < c.N; ++j)
      for (long i = 0; i < c.M; ++i) {
        double ref = c.acc ? double(c.C[i + j * c.ldc]) : 0;
        for (long k = 0; k < c.K; ++k) ref += double(c.a(i, k)) * double(c.b(k, j));
        worst = std::max(worst, std::abs(double(C[i + j * c.ldc]) - ref) / c.scale(i, j));
      }
    const std::string what = c.str() + (gemm_fp32_is_packed() ? " (packed)" : " (Eigen)");
    EXPECT_LT(worst, 1e-5) << what;
    EXPECT_EQ(C, again) << what;
    for (long j = 0; j < c.N; ++j)
      for (long i = c.M; i < c.ldc; ++i) EXPECT_EQ(C[i + j * c.ldc], c.C[i + j * c.ldc]) << what;
  });
}

// gemm_fp32 reads an op(B) = B in place (each column's k already contiguous, as in its pack) and
// an op(A) = A's whole groups of 32 rows (each k's rows contiguous), and packs the transposed
// operands: the same matrix either way gives the same bits, for every accumulate, partial tile and
// k block of the shapes above, and for an A whose columns lie 4 KB apart (packed when many column
// tiles reuse it, read in place when few do).
TEST(Gemm, Fp32ReadsOperandsInPlaceWithTheBitsOfTheirPacks) {
  if (!gemm_fp32_is_packed()) GTEST_SKIP() << "no AVX-512: gemm_fp32 is Eigen's product";
  // X' stored (cols, rows) for X = op(X) of (rows, cols): op T of it is op(X)
  const auto transposed = [](long rows, long cols, const auto& at) {
    std::vector<float> t(size_t(rows * cols));
    for (long r = 0; r < rows; ++r)
      for (long c = 0; c < cols; ++c) t[size_t(c + r * cols)] = at(r, c);
    return t;
  };
  for_each_gemm_case({{37, 29, 53}, {64, 24, 128}, {300, 13, 601}, {32, 1200, 3}}, [&](const GemmCase& c) {
    const std::vector<float> At = transposed(c.M, c.K, [&](long i, long k) { return c.a(i, k); });
    const std::vector<float> Bt = transposed(c.K, c.N, [&](long k, long j) { return c.b(k, j); });
    std::vector<float> given = c.C, packed = c.C;
    gemm_fp32(c.oa, c.ob, c.M, c.N, c.K, c.A.data(), c.lda, c.B.data(), c.ldb, given.data(), c.ldc, c.acc);
    gemm_fp32(Op::T, Op::T, c.M, c.N, c.K, At.data(), c.K, Bt.data(), c.N, packed.data(), c.ldc, c.acc);
    EXPECT_EQ(given, packed) << c.str();
  });
  for (long N : {24L, 60L}) {  // A (70, 40) with its columns 1,024 floats apart
    const long M = 70, K = 40, lda = 1024;
    const std::vector<float> A = random_vec<float>(size_t(lda * K), 7), B = random_vec<float>(size_t(K * N), 8);
    const std::vector<float> At = transposed(M, K, [&](long i, long k) { return A[size_t(i + k * lda)]; });
    std::vector<float> given(size_t(M * N)), packed(given.size());
    gemm_fp32(Op::N, Op::N, M, N, K, A.data(), lda, B.data(), K, given.data(), M, false);
    gemm_fp32(Op::T, Op::N, M, N, K, At.data(), K, B.data(), K, packed.data(), M, false);
    EXPECT_EQ(given, packed) << "lda 1024, N " << N;
  }
}

// gemm_bf16 against its reference (the BF16-rounded operands, products summed in double): only the
// FP32 sums differ, so the error is at most a few FP32 ulps of sum_k |a b| (bound: 1e-5 of it).
// Against the FP32 product the error is BF16's rounding of both operands (unit roundoff 2^-8 each):
// at most 2^-7 of sum_k |a b|.
// The shapes cover partial row groups (M % 32), partial column tiles (N % 12), an odd K, K past one
// block (256), M past one block (256), and every op and accumulate combination.
TEST(Gemm, Bf16MatchesItsReferenceAndFp32WithinRounding) {
  for_each_gemm_case({{37, 29, 53}, {64, 24, 128}, {300, 13, 601}, {5, 1, 1}, {32, 40, 2}}, [](const GemmCase& c) {
    std::vector<float> C = c.C, R = c.C, F = c.C;
    gemm_bf16(c.oa, c.ob, c.M, c.N, c.K, c.A.data(), c.lda, c.B.data(), c.ldb, C.data(), c.ldc, c.acc);
    gemm_bf16_naive(c.oa, c.ob, c.M, c.N, c.K, c.A.data(), c.lda, c.B.data(), c.ldb, R.data(), c.ldc, c.acc);
    gemm_naive(c.oa, c.ob, c.M, c.N, c.K, c.A.data(), c.lda, c.B.data(), c.ldb, F.data(), c.ldc, c.acc);
    double worst_ref = 0, worst_fp32 = 0;
    for (long j = 0; j < c.N; ++j)
      for (long i = 0; i < c.M; ++i) {
        const double scale = c.scale(i, j), x = C[i + j * c.ldc];
        worst_ref = std::max(worst_ref, std::abs(x - double(R[i + j * c.ldc])) / scale);
        worst_fp32 = std::max(worst_fp32, std::abs(x - double(F[i + j * c.ldc])) / scale);
      }
    EXPECT_LT(worst_ref, 1e-5) << c.str();
    EXPECT_LT(worst_fp32, 1.0 / 128) << c.str();
    EXPECT_GT(worst_fp32, 0.0) << c.str() << ": the operands were not rounded";
  });
}

TEST(Gemm, Bf16RoundsToNearestEven) {
  EXPECT_EQ(to_bf16(1.0f), 0x3f80);
  EXPECT_EQ(from_bf16(to_bf16(1.0f + 1.0f / 256)), 1.0f);              // halfway: to the even 1.0
  EXPECT_EQ(from_bf16(to_bf16(1.0f + 3.0f / 256)), 1.0f + 4.0f / 256);  // halfway: to the even 1 + 2^-6
  EXPECT_EQ(from_bf16(to_bf16(1.0f + 1.0f / 256 + 1e-6f)), 1.0f + 2.0f / 256);
  EXPECT_EQ(from_bf16(to_bf16(-2.5f)), -2.5f);
  EXPECT_TRUE(std::isnan(from_bf16(to_bf16(std::nanf("")))));
  EXPECT_EQ(parse_precision("bf16"), Precision::Bf16);
  EXPECT_EQ(parse_precision("fp32"), Precision::Fp32);
  EXPECT_THROW(parse_precision("fp16"), std::invalid_argument);
  EXPECT_THROW(parse_precision("auto"), std::invalid_argument);  // a checkpoint records what it ran
  EXPECT_EQ(precision_from_option("auto"), gemm_bf16_is_native() ? Precision::Bf16 : Precision::Fp32);
  EXPECT_EQ(precision_from_option("fp32"), Precision::Fp32);
  EXPECT_THROW(precision_from_option("fp16"), std::invalid_argument);
}

TEST(Conv2d, ForwardMatchesFormulaLoops) {
  for (const auto& g : kGeometries) {
    const int B = 2, cout = 5;
    Conv2d<double> conv(g, cout);
    auto p = random_vec<double>(size_t(conv.num_params()), 7);
    auto x = random_vec<double>(size_t(B * g.image_size()), 8);
    std::vector<double> y(size_t(B * conv.out_shape().size())), ref(y.size());
    LayerCache<double> cache;
    std::vector<double> scratch;
    conv.forward(p.data(), x.data(), B, y.data(), cache, scratch);
    const long wsize = cout * g.patch_size();
    conv2d_naive(g, cout, B, x.data(), p.data(), p.data() + wsize, ref.data());
    EXPECT_LT(max_abs_diff(y, ref), 1e-12);
  }
}

TEST(Deconv2d, ForwardMatchesScatterLoops) {
  for (Shape3 in : {Shape3{3, 4, 2}, Shape3{5, 3, 3}, Shape3{6, 8, 4}})
    for (auto [k, s, p] : {std::tuple{4, 2, 1}, {3, 2, 0}, {3, 3, 2}, {2, 1, 1}}) {
      const int B = 2, cout = 3;
      Deconv2d<double> dc(in, cout, k, s, p);
      auto w = random_vec<double>(size_t(dc.num_params()), 9);
      auto x = random_vec<double>(size_t(B * in.size()), 10);
      std::vector<double> y(size_t(B * dc.out_shape().size())), ref(y.size());
      LayerCache<double> cache;
      std::vector<double> scratch;
      dc.forward(w.data(), x.data(), B, y.data(), cache, scratch);
      deconv2d_naive(in, cout, k, s, p, B, x.data(), w.data(), w.data() + long(in.c) * k * k * cout, ref.data());
      EXPECT_LT(max_abs_diff(y, ref), 1e-12) << "in " << in.str() << " k" << k << " s" << s << " p" << p;
    }
}

// Loss L = sum_e r_e y_e with fixed random r, so dL/dy = r; checks dL/dp and dL/dx of a layer.
void gradcheck_layer(const Layer<double>& l, int B, unsigned seed) {
  const long P = l.num_params(), nin = B * l.in_shape().size(), nout = B * l.out_shape().size();
  auto p0 = random_vec<double>(size_t(P), seed);
  auto x0 = random_vec<double>(size_t(nin), seed + 1);
  auto r = random_vec<double>(size_t(nout), seed + 2);
  auto loss = [&](const double* p, const double* x) {
    std::vector<double> y(static_cast<size_t>(nout));
    LayerCache<double> c;
    std::vector<double> scratch;
    l.forward(p, x, B, y.data(), c, scratch);
    double s = 0;
    for (long i = 0; i < nout; ++i) s += r[i] * y[i];
    return s;
  };
  std::vector<double> y(static_cast<size_t>(nout)), dp(static_cast<size_t>(P), 0.25), dx(static_cast<size_t>(nin));
  LayerCache<double> cache;
  std::vector<double> scratch;
  l.forward(p0.data(), x0.data(), B, y.data(), cache, scratch);
  l.backward(p0.data(), x0.data(), r.data(), B, cache, dx.data(), dp.data(), scratch);
  if (!l.writes_gradient())
    for (auto& v : dp) v -= 0.25;  // backward accumulates onto what was there (or overwrote it)
  Eigen::VectorXd pv = Eigen::Map<Eigen::VectorXd>(p0.data(), P), xv = Eigen::Map<Eigen::VectorXd>(x0.data(), nin);
  auto rp = check_gradient([&](const Eigen::VectorXd& q) { return loss(q.data(), x0.data()); }, pv,
                           Eigen::Map<Eigen::VectorXd>(dp.data(), P), 1e-6, 300);
  EXPECT_LT(rp.max_rel_error, 1e-7) << l.kind() << " dL/dp at " << rp.worst << ": " << rp.analytic << " vs "
                                    << rp.numeric;
  auto rx = check_gradient([&](const Eigen::VectorXd& q) { return loss(p0.data(), q.data()); }, xv,
                           Eigen::Map<Eigen::VectorXd>(dx.data(), nin), 1e-6, 300);
  EXPECT_LT(rx.max_rel_error, 1e-7) << l.kind() << " dL/dx at " << rx.worst;
}

TEST(GradCheck, Conv2dOddShapes) {
  unsigned seed = 20;
  for (const auto& g : kGeometries) gradcheck_layer(Conv2d<double>(g, 3), 2, seed += 3);
}

TEST(GradCheck, Deconv2dOddShapes) {
  gradcheck_layer(Deconv2d<double>({3, 4, 2}, 3, 4, 2, 1), 2, 40);
  gradcheck_layer(Deconv2d<double>({5, 3, 3}, 2, 3, 3, 2), 2, 43);
  gradcheck_layer(Deconv2d<double>({4, 5, 1}, 4, 3, 2, 0), 3, 46);
}

// Every layer computes Y' = X' Wt: the same sums in the same order as Y = Wt' X, so on the packed
// kernel the same bits at either precision (Eigen's kernel elsewhere: the same to rounding); and
// dx = Wt dy. A reducing and an expanding layer, odd sizes (partial tiles and k blocks, an odd k at
// BF16).
TEST(Linear, ForwardAndInputGradientEqualTheDirectProducts) {
  for (Precision prec : {Precision::Fp32, Precision::Bf16})
    for (auto [n, m] : {std::pair{613, 37}, std::pair{29, 301}}) {
      const int B = 19;
      Linear<float> layer({1, 1, n}, m, prec);
      std::mt19937 rng(3);
      std::uniform_real_distribution<float> u(-1, 1);
      std::vector<float> p(size_t(layer.num_params())), x(size_t(n) * B), dy(size_t(m) * B), scratch;
      for (float& v : p) v = u(rng);
      for (float& v : x) v = u(rng);
      for (float& v : dy) v = u(rng);
      std::vector<float> y(dy.size()), ref(dy.size()), dx(x.size()), dx_ref(x.size()), dp(p.size());
      LayerCache<float> cache;
      layer.forward(p.data(), x.data(), B, y.data(), cache, scratch);
      layer.backward(p.data(), x.data(), dy.data(), B, cache, dx.data(), dp.data(), scratch);
      gemm(prec, Op::T, Op::N, m, B, n, p.data(), n, x.data(), n, ref.data(), m, false);       // Wt' X
      gemm(prec, Op::N, Op::N, n, B, m, p.data(), n, dy.data(), m, dx_ref.data(), n, false);   // Wt dy
      const std::string what = std::string(precision_name(prec)) + " n " + std::to_string(n) + " m " + std::to_string(m);
      for (size_t i = 0; i < y.size(); ++i) {
        const float r = ref[i] + p[size_t(n * m) + i % size_t(m)];
        if (gemm_fp32_is_packed()) ASSERT_EQ(y[i], r) << what << " y at " << i;
        else ASSERT_NEAR(y[i], r, 1e-4f * n) << what;
      }
      for (size_t i = 0; i < dx.size(); ++i) {
        if (gemm_fp32_is_packed()) ASSERT_EQ(dx[i], dx_ref[i]) << what << " dx at " << i;
        else ASSERT_NEAR(dx[i], dx_ref[i], 1e-4f * m) << what;
      }
    }
}

TEST(GradCheck, Linear) {
  gradcheck_layer(Linear<double>({3, 2, 5}, 7), 3, 50);
  gradcheck_layer(Linear<double>({1, 1, 11}, 4), 1, 53);
}

TEST(GradCheck, Activations) {
  for (Activation a : {Activation::Identity, Activation::Relu, Activation::Tanh, Activation::Sigmoid}) {
    const long n = 37;
    auto z0 = random_vec<double>(size_t(n), 60, -2, 2);
    for (auto& z : z0)
      if (std::abs(z) < 1e-3) z = 0.5;  // keep ReLU away from its kink
    auto r = random_vec<double>(size_t(n), 61);
    auto loss = [&](const Eigen::VectorXd& z) {
      std::vector<double> y(z.data(), z.data() + n);
      activation_forward(a, y.data(), n);
      double s = 0;
      for (long i = 0; i < n; ++i) s += r[i] * y[i];
      return s;
    };
    std::vector<double> y = z0, dz(static_cast<size_t>(n));
    activation_forward(a, y.data(), n);
    activation_backward(a, y.data(), r.data(), dz.data(), n);
    auto res = check_gradient(loss, Eigen::Map<Eigen::VectorXd>(z0.data(), n), Eigen::Map<Eigen::VectorXd>(dz.data(), n));
    EXPECT_LT(res.max_rel_error, 1e-8) << activation_name(a);
  }
  EXPECT_EQ(activation_from_name("tanh"), Activation::Tanh);
  EXPECT_THROW(activation_from_name("gelu"), std::invalid_argument);
}

TEST(GradCheck, MeanSquaredError) {
  const long n = 23, N = 46;  // N: the whole batch the mean is over
  auto y0 = random_vec<double>(size_t(n), 70), t = random_vec<double>(size_t(n), 71);
  std::vector<double> dy(static_cast<size_t>(n));
  const double sse = mse_backward(y0.data(), t.data(), n, N, dy.data());
  EXPECT_NEAR(sse, squared_error_of(y0.data(), t.data(), n), 1e-12);
  auto loss = [&](const Eigen::VectorXd& y) { return squared_error_of(y.data(), t.data(), n) / double(N); };
  auto res = check_gradient(loss, Eigen::Map<Eigen::VectorXd>(y0.data(), n), Eigen::Map<Eigen::VectorXd>(dy.data(), n));
  EXPECT_LT(res.max_rel_error, 1e-8);
}

TEST(GradCheck, WeightedMeanSquaredError) {
  // L = (1/N) sum w (y - t)^2 with weights from 1 to 5, as the object-weighted loss gives them
  const long n = 23, N = 46;
  auto y0 = random_vec<double>(size_t(n), 72), t = random_vec<double>(size_t(n), 73), u = random_vec<double>(size_t(n), 74);
  std::vector<double> w(static_cast<size_t>(n)), dy(static_cast<size_t>(n));
  for (long i = 0; i < n; ++i) w[i] = 3.0 + 2.0 * u[i];  // random_vec is in [-1, 1]
  auto weighted = [&](const double* y) {
    double s = 0;
    for (long i = 0; i < n; ++i) s += w[i] * (y[i] - t[i]) * (y[i] - t[i]);
    return s;
  };
  const double sse = mse_backward(y0.data(), t.data(), n, N, dy.data(), w.data());
  EXPECT_NEAR(sse, weighted(y0.data()), 1e-12);
  auto loss = [&](const Eigen::VectorXd& y) { return weighted(y.data()) / double(N); };
  auto res = check_gradient(loss, Eigen::Map<Eigen::VectorXd>(y0.data(), n), Eigen::Map<Eigen::VectorXd>(dy.data(), n));
  EXPECT_LT(res.max_rel_error, 1e-8);
}

TEST(Layers, FloatMatchesDouble) {
  // The float instantiation (used for training) agrees with the double one to float precision.
  const PatchGeometry g{9, 7, 3, 4, 2, 1};
  Conv2d<float> cf(g, 6);
  Conv2d<double> cd(g, 6);
  auto pd = random_vec<double>(size_t(cd.num_params()), 80), xd = random_vec<double>(size_t(2 * g.image_size()), 81);
  std::vector<float> pf(pd.begin(), pd.end()), xf(xd.begin(), xd.end());
  std::vector<float> yf(size_t(2 * cf.out_shape().size()));
  std::vector<double> yd(yf.size());
  LayerCache<float> c1;
  LayerCache<double> c2;
  std::vector<float> s1;
  std::vector<double> s2;
  cf.forward(pf.data(), xf.data(), 2, yf.data(), c1, s1);
  cd.forward(pd.data(), xd.data(), 2, yd.data(), c2, s2);
  for (size_t i = 0; i < yf.size(); ++i) EXPECT_NEAR(yf[i], yd[i], 1e-5);
}

// The CAE's Adam kernel, compiled for this CPU without fused multiply-adds, against core/optim.hpp's
// loop: the same bits over ranges that start and end off the vector lanes, and the finite flag.
TEST(AdamKernel, EqualsTheReferenceLoopBitForBitAndFlagsNonFiniteGradients) {
  const long n = 1000;
  std::mt19937 rng(3);
  std::normal_distribution<float> nd(0.0f, 1.0f);
  std::vector<float> p(n), g(n);
  for (long i = 0; i < n; ++i) p[size_t(i)] = nd(rng), g[size_t(i)] = 1e-3f * nd(rng);
  Adam<float> ref, fast;
  std::vector<float> pr = p, pf = p;
  for (int t = 0; t < 3; ++t) {
    const Adam<float>::Step sr = ref.begin_step(n), sf = fast.begin_step(n);
    const AdamConstants k{sf.b1, sf.b2, sf.step, sf.inv_sqrt_c2, sf.e};
    for (long i0 : {0L, 5L, 37L, 517L}) {
      const long i1 = std::min(n, i0 + 1 + 97 * (i0 % 7));
      ref.update(sr, pr.data(), g.data(), i0, i1);
      EXPECT_TRUE(adam_update(k, pf.data(), g.data(), fast.state.m.data(), fast.state.v.data(), i0, i1));
    }
    ref.update(sr, pr.data(), g.data(), 0, n);
    EXPECT_TRUE(adam_update(k, pf.data(), g.data(), fast.state.m.data(), fast.state.v.data(), 0, n));
    for (long i = 0; i < n; ++i) {
      ASSERT_EQ(pr[size_t(i)], pf[size_t(i)]) << "step " << t << ", element " << i;
      ASSERT_EQ(ref.state.m[i], fast.state.m[i]) << i;
      ASSERT_EQ(ref.state.v[i], fast.state.v[i]) << i;
    }
  }
  const Adam<float>::Step s = fast.begin_step(n);
  const AdamConstants k{s.b1, s.b2, s.step, s.inv_sqrt_c2, s.e};
  for (float bad : {std::nanf(""), std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()}) {
    std::vector<float> gb = g;
    gb[613] = bad;
    EXPECT_TRUE(adam_update(k, pf.data(), gb.data(), fast.state.m.data(), fast.state.v.data(), 0, 613));
    EXPECT_FALSE(adam_update(k, pf.data(), gb.data(), fast.state.m.data(), fast.state.v.data(), 600, 620)) << bad;
  }
}

// elementwise.hpp's kernels (compiled for this CPU) against activation.hpp's references (Eigen at
// this file's SSE2, and plain loops): the same bits for 2^24 bit patterns spread over all 2^32
// (every 256th, each with other low bits), at each of the 4 float offsets from a 16-byte boundary
// and with lengths that end off the packets, so that Eigen's scalar head and tail are covered too.
// NaNs need only stay NaNs. CSLENS_EXHAUSTIVE=1 runs every one of the 2^32 patterns instead.
TEST(ElementwiseKernel, ReluAndSigmoidEqualEigenBitForBit) {
  const bool all = std::getenv("CSLENS_EXHAUSTIVE") && std::string(std::getenv("CSLENS_EXHAUSTIVE")) == "1";
  const uint64_t chunk = 1u << 24, chunks = all ? 256 : 1;
  std::vector<float> in(size_t(chunk) + 16), ref(in.size()), fast(in.size());
  for (uint64_t c = 0; c < chunks; ++c) {
    for (uint64_t i = 0; i < chunk; ++i) {
      const uint32_t u = all ? uint32_t(c * chunk + i) : uint32_t(i * 256 + (i * 37) % 256);
      std::memcpy(&in[size_t(i)], &u, sizeof u);
    }
    for (Activation a : {Activation::Relu, Activation::Sigmoid})
      for (int off = 0; off < 4; ++off) {
        const long n = long(chunk) - off - (all ? 0 : 3);
        ASSERT_EQ(reinterpret_cast<uintptr_t>(ref.data()) % 16, 0u);
        std::copy(in.begin(), in.begin() + n, ref.begin() + off);
        std::copy(in.begin(), in.begin() + n, fast.begin() + off);
        activation_forward_reference(a, ref.data() + off, n);
        activation_forward(a, fast.data() + off, n);
        for (long i = 0; i < n; ++i) {
          const float r = ref[size_t(off + i)], f = fast[size_t(off + i)];
          if (std::isnan(r) && std::isnan(f)) continue;
          uint32_t ur, uf, ux;
          std::memcpy(&ur, &r, 4);
          std::memcpy(&uf, &f, 4);
          std::memcpy(&ux, &in[size_t(i)], 4);
          ASSERT_EQ(ur, uf) << activation_name(a) << " of bits 0x" << std::hex << ux << " (" << in[size_t(i)]
                            << ") at offset " << std::dec << off << ", element " << i << ": " << r << " against " << f;
        }
      }
  }
}

TEST(ElementwiseKernel, BackwardPassesAndTheGradientSumEqualTheReferenceLoops) {
  const long n = 1003;
  std::mt19937 rng(5);
  std::normal_distribution<float> nd(0.0f, 1.0f);
  std::vector<float> y(n), dy(n);
  for (long i = 0; i < n; ++i) y[size_t(i)] = nd(rng), dy[size_t(i)] = nd(rng);
  y[7] = 0.0f, y[8] = -0.0f;
  for (Activation a : {Activation::Identity, Activation::Relu, Activation::Tanh, Activation::Sigmoid})
    for (int off = 0; off < 3; ++off) {
      std::vector<float> ref(n), fast(n), in_place = dy;
      activation_backward_reference(a, y.data() + off, dy.data() + off, ref.data(), n - off);
      activation_backward(a, y.data() + off, dy.data() + off, fast.data(), n - off);
      activation_backward(a, y.data() + off, in_place.data() + off, in_place.data() + off, n - off);
      for (long i = 0; i < n - off; ++i) {
        ASSERT_EQ(ref[size_t(i)], fast[size_t(i)]) << activation_name(a) << " at " << i;
        ASSERT_EQ(ref[size_t(i)], in_place[size_t(off + i)]) << activation_name(a) << " in place at " << i;
      }
    }
  std::vector<float> sum = y;
  elementwise::add_into(sum.data() + 1, dy.data() + 2, n - 2);
  for (long i = 0; i < n; ++i)
    ASSERT_EQ(sum[size_t(i)], i >= 1 && i < n - 1 ? y[size_t(i)] + dy[size_t(i + 1)] : y[size_t(i)]) << i;
}
