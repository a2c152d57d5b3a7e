// Tests of the Winograd path of the stride-2, kernel-4, padding-1 layers (lib/nn/winograd.hpp):
// every tile size m against the naive convolution loops; the adjoint functions as exact transposes
// (<T x, y> = <x, T' y>); Conv2d and Deconv2d on Winograd against their naive loops and against the
// im2col path for forward, dL/dW and dL/dx; finite-difference gradient checks; float accuracy at the
// CAE's own sizes; the whole CAE's gradient on both paths; the switch (CSLENS_NN_CONV).
//
// Tolerances: double 1e-10 absolute (the transforms' entries are exact binary fractions except
// 1/3 at m = 4); float 2e-5 relative to the largest value (measured at the CAE's sizes, batch 4:
// at most 5.4e-6 with m = 4 and 8.5e-7 with m = 3, against at most 9.6e-7 on the im2col path).
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "core/gradcheck.hpp"
#include "nn/cae.hpp"
#include "nn/conv2d.hpp"
#include "nn/deconv2d.hpp"
#include "nn/winograd.hpp"

using namespace cslens;
using namespace cslens::nn;

namespace {

template <class S>
std::vector<S> random_vec(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<S> v(n);
  for (auto& x : v) x = S(u(rng));
  return v;
}

template <class A, class B>
double max_abs_diff(const std::vector<A>& a, const std::vector<B>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(double(a[i]) - double(b[i])));
  return m;
}

template <class S>
double dot(const std::vector<S>& a, const std::vector<S>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += double(a[i]) * double(b[i]);
  return s;
}

// (H, W, C) of a convolution input, k 4 s 2 p 1: odd and even sizes, the smallest map, odd channels
const PatchGeometry kGeoms[] = {{7, 5, 8, 4, 2, 1}, {9, 12, 9, 4, 2, 1}, {6, 8, 8, 4, 2, 1},
                                {2, 3, 8, 4, 2, 1}, {13, 11, 10, 4, 2, 1}};

}  // namespace

TEST(Winograd, EveryTileMatchesTheNaiveConvolution) {
  for (const auto& g : kGeoms)
    for (int m : {2, 3, 4}) {
      const int B = 2, co = 5;
      StridedWinograd<double> w(g, co, m);
      auto weight = random_vec<double>(size_t(co * g.patch_size()), 1), bias = random_vec<double>(co, 2);
      auto x = random_vec<double>(size_t(B * g.image_size()), 3);
      std::vector<double> U(size_t(w.filter_size())), V(size_t(w.input_size(B))), M(size_t(w.output_size(B)));
      std::vector<double> y(size_t(B * g.patches() * co), 99.0), ref(y.size());
      w.filter(weight.data(), U.data());
      w.input(x.data(), B, V.data());
      w.multiply(U.data(), V.data(), B, M.data());
      w.output(M.data(), B, bias.data(), y.data());
      conv2d_naive(g, co, B, x.data(), weight.data(), bias.data(), ref.data());
      EXPECT_LT(max_abs_diff(y, ref), 1e-10) << g.height << "x" << g.width << "x" << g.channels << " m " << m;
    }
}

TEST(Winograd, AdjointsAreExactTransposes) {
  for (const auto& g : kGeoms)
    for (int m : {2, 3, 4}) {
      const int B = 2, co = 3;
      StridedWinograd<double> w(g, co, m);
      const size_t nx = size_t(B * g.image_size()), ny = size_t(B * g.patches() * co);
      const size_t nU = size_t(w.filter_size()), nV = size_t(w.input_size(B)), nM = size_t(w.output_size(B));
      const size_t nw = size_t(co * g.patch_size());
      // <filter(w), dU> = <w, filter'(dU)>
      auto wt = random_vec<double>(nw, 4), dU = random_vec<double>(nU, 5);
      std::vector<double> U(nU), dw(nw, 0.0);
      w.filter(wt.data(), U.data());
      w.filter_adjoint(dU.data(), dw.data());
      EXPECT_NEAR(dot(U, dU), dot(wt, dw), 1e-10 * std::abs(dot(U, dU)) + 1e-10);
      // <input(x), dV> = <x, input'(dV)>
      auto x = random_vec<double>(nx, 6), dV = random_vec<double>(nV, 7);
      std::vector<double> V(nV), dx(nx);
      w.input(x.data(), B, V.data());
      w.input_adjoint(dV.data(), B, nullptr, dx.data());
      EXPECT_NEAR(dot(V, dV), dot(x, dx), 1e-10 * std::abs(dot(V, dV)) + 1e-10);
      // <output(M), dy> = <M, output'(dy)>
      auto M = random_vec<double>(nM, 8), dy = random_vec<double>(ny, 9);
      std::vector<double> y(ny), dM(nM);
      w.output(M.data(), B, nullptr, y.data());
      w.output_adjoint(dy.data(), B, dM.data());
      EXPECT_NEAR(dot(y, dy), dot(M, dM), 1e-10 * std::abs(dot(y, dy)) + 1e-10);
    }
}

TEST(Winograd, AutomaticTileHasFewestMultiplications) {
  EXPECT_EQ(StridedWinograd<float>({24, 32, 32, 4, 2, 1}, 64).tile(), 4);  // 12x16 out: 25 * 12 tiles
  EXPECT_EQ(StridedWinograd<float>({12, 16, 64, 4, 2, 1}, 128).tile(), 3); // 6x8 out: 16 * 6 tiles
  EXPECT_THROW(StridedWinograd<float>({12, 16, 8, 3, 2, 1}, 4), std::invalid_argument);
  EXPECT_THROW(StridedWinograd<float>({12, 16, 8, 4, 2, 1}, 4, 5), std::invalid_argument);
}

// Runs forward and backward of a layer (loss sum r * y) and returns y, dp, dx.
template <class S>
void run_layer(const Layer<S>& l, int B, unsigned seed, std::vector<S>& y, std::vector<S>& dp, std::vector<S>& dx) {
  auto p = random_vec<S>(size_t(l.num_params()), seed), x = random_vec<S>(size_t(B * l.in_shape().size()), seed + 1);
  auto r = random_vec<S>(size_t(B * l.out_shape().size()), seed + 2);
  y.assign(r.size(), S(0));
  dp.assign(p.size(), S(0.5));  // backward accumulates onto what is there
  dx.assign(x.size(), S(0));
  LayerCache<S> cache;
  std::vector<S> scratch;
  l.forward(p.data(), x.data(), B, y.data(), cache, scratch);
  l.backward(p.data(), x.data(), r.data(), B, cache, dx.data(), dp.data(), scratch);
}

TEST(Winograd, Conv2dMatchesIm2colForwardAndGradients) {
  for (const auto& g : kGeoms) {
    Conv2d<double> fast(g, 6, ConvAlgorithm::Winograd), ref(g, 6, ConvAlgorithm::Im2col);
    ASSERT_EQ(fast.algorithm(), ConvAlgorithm::Winograd);
    ASSERT_EQ(ref.algorithm(), ConvAlgorithm::Im2col);
    std::vector<double> y1, dp1, dx1, y2, dp2, dx2;
    run_layer<double>(fast, 3, 10, y1, dp1, dx1);
    run_layer<double>(ref, 3, 10, y2, dp2, dx2);
    EXPECT_LT(max_abs_diff(y1, y2), 1e-10) << "forward " << g.height << "x" << g.width;
    EXPECT_LT(max_abs_diff(dp1, dp2), 1e-10) << "dL/dp " << g.height << "x" << g.width;
    EXPECT_LT(max_abs_diff(dx1, dx2), 1e-10) << "dL/dx " << g.height << "x" << g.width;
  }
}

TEST(Winograd, Deconv2dMatchesNaiveAndIm2col) {
  for (Shape3 in : {Shape3{3, 4, 6}, Shape3{5, 3, 9}, Shape3{1, 2, 4}, Shape3{6, 7, 5}}) {
    const int cout = 9, B = 2;
    Deconv2d<double> fast(in, cout, 4, 2, 1, ConvAlgorithm::Winograd), ref(in, cout, 4, 2, 1, ConvAlgorithm::Im2col);
    auto w = random_vec<double>(size_t(fast.num_params()), 20), x = random_vec<double>(size_t(B * in.size()), 21);
    std::vector<double> y(size_t(B * fast.out_shape().size())), yref(y.size());
    LayerCache<double> cache;
    std::vector<double> scratch;
    fast.forward(w.data(), x.data(), B, y.data(), cache, scratch);
    deconv2d_naive(in, cout, 4, 2, 1, B, x.data(), w.data(), w.data() + long(in.c) * 16 * cout, yref.data());
    EXPECT_LT(max_abs_diff(y, yref), 1e-10) << "forward " << in.str();
    std::vector<double> y1, dp1, dx1, y2, dp2, dx2;
    run_layer<double>(fast, B, 22, y1, dp1, dx1);
    run_layer<double>(ref, B, 22, y2, dp2, dx2);
    EXPECT_LT(max_abs_diff(dp1, dp2), 1e-10) << "dL/dp " << in.str();
    EXPECT_LT(max_abs_diff(dx1, dx2), 1e-10) << "dL/dx " << in.str();
  }
}

// Finite differences on the layers themselves (loss sum r * y). The loss is linear in p and in x,
// so central differences have no truncation error and a large step h only lowers rounding noise.
void gradcheck(const Layer<double>& l, int B, unsigned seed, double h = 1e-6) {
  const long P = l.num_params(), nin = B * l.in_shape().size(), nout = B * l.out_shape().size();
  auto p0 = random_vec<double>(size_t(P), seed), x0 = random_vec<double>(size_t(nin), seed + 1);
  auto r = random_vec<double>(size_t(nout), seed + 2);
  auto loss = [&](const double* p, const double* x) {
    std::vector<double> y(static_cast<size_t>(nout)), scratch;
    LayerCache<double> c;
    l.forward(p, x, B, y.data(), c, scratch);
    return dot(y, r);
  };
  std::vector<double> y(static_cast<size_t>(nout)), dp(static_cast<size_t>(P), 0.0), dx(static_cast<size_t>(nin)), s;
  LayerCache<double> cache;
  l.forward(p0.data(), x0.data(), B, y.data(), cache, s);
  l.backward(p0.data(), x0.data(), r.data(), B, cache, dx.data(), dp.data(), s);
  Eigen::VectorXd pv = Eigen::Map<Eigen::VectorXd>(p0.data(), P), xv = Eigen::Map<Eigen::VectorXd>(x0.data(), nin);
  auto rp = check_gradient([&](const Eigen::VectorXd& q) { return loss(q.data(), x0.data()); }, pv,
                           Eigen::Map<Eigen::VectorXd>(dp.data(), P), h, 300);
  EXPECT_LT(rp.max_rel_error, 1e-7) << l.kind() << " dL/dp at " << rp.worst << ": " << rp.analytic << " vs " << rp.numeric;
  auto rx = check_gradient([&](const Eigen::VectorXd& q) { return loss(p0.data(), q.data()); }, xv,
                           Eigen::Map<Eigen::VectorXd>(dx.data(), nin), h, 300);
  EXPECT_LT(rx.max_rel_error, 1e-7) << l.kind() << " dL/dx";
}

TEST(Winograd, FiniteDifferenceGradients) {
  gradcheck(Conv2d<double>({7, 9, 8, 4, 2, 1}, 3, ConvAlgorithm::Winograd), 2, 30);
  gradcheck(Conv2d<double>({10, 6, 11, 4, 2, 1}, 4, ConvAlgorithm::Winograd), 1, 33);
  gradcheck(Deconv2d<double>({3, 5, 4}, 8, 4, 2, 1, ConvAlgorithm::Winograd), 2, 36);
  gradcheck(Deconv2d<double>({4, 3, 2}, 10, 4, 2, 1, ConvAlgorithm::Winograd), 1, 39);
}

TEST(Winograd, Im2colChunksOfImagesMatch) {
  // The im2col path runs a few images at a time (images_per_chunk): batches of several chunks,
  // the last one shorter, against the naive loops, finite differences and the Winograd path.
  ASSERT_EQ(images_per_chunk(48 * 400, 7), 3);  // 40x40x3 input, k 4: chunks of 3, 3, 1 (of 4: 3, 1)
  const PatchGeometry g3{40, 40, 3, 4, 2, 1};
  Conv2d<double> conv(g3, 4, ConvAlgorithm::Im2col);
  auto p = random_vec<double>(size_t(conv.num_params()), 60), x = random_vec<double>(size_t(7 * g3.image_size()), 61);
  std::vector<double> y(size_t(7 * conv.out_shape().size())), ref(y.size()), s;
  LayerCache<double> cache;
  conv.forward(p.data(), x.data(), 7, y.data(), cache, s);
  conv2d_naive(g3, 4, 7, x.data(), p.data(), p.data() + 4 * g3.patch_size(), ref.data());
  EXPECT_LT(max_abs_diff(y, ref), 1e-12);
  gradcheck(conv, 4, 62, 1e-3);  // sums of thousands of terms: see gradcheck
  gradcheck(Deconv2d<double>({20, 20, 3}, 3, 4, 2, 1, ConvAlgorithm::Im2col), 4, 65, 1e-3);
  // chunks of one image (K*P = 51200 per image), against Winograd for both gradients
  const PatchGeometry g8{40, 40, 8, 4, 2, 1};
  std::vector<double> y1, dp1, dx1, y2, dp2, dx2;
  run_layer<double>(Conv2d<double>(g8, 5, ConvAlgorithm::Im2col), 3, 68, y1, dp1, dx1);
  run_layer<double>(Conv2d<double>(g8, 5, ConvAlgorithm::Winograd), 3, 68, y2, dp2, dx2);
  EXPECT_LT(max_abs_diff(y1, y2), 1e-10);
  EXPECT_LT(max_abs_diff(dp1, dp2), 1e-9);
  EXPECT_LT(max_abs_diff(dx1, dx2), 1e-10);
  run_layer<double>(Deconv2d<double>({20, 20, 5}, 8, 4, 2, 1, ConvAlgorithm::Im2col), 3, 70, y1, dp1, dx1);
  run_layer<double>(Deconv2d<double>({20, 20, 5}, 8, 4, 2, 1, ConvAlgorithm::Winograd), 3, 70, y2, dp2, dx2);
  EXPECT_LT(max_abs_diff(y1, y2), 1e-10);
  EXPECT_LT(max_abs_diff(dp1, dp2), 1e-9);
  EXPECT_LT(max_abs_diff(dx1, dx2), 1e-10);
}

TEST(Winograd, FloatAccuracyAtTheCaeSizes) {
  // the four layers the default CAE runs on Winograd, in float against the double im2col path
  auto check = [](const Layer<float>& f, const Layer<double>& d, const char* name) {
    std::vector<float> y1, dp1, dx1;
    std::vector<double> y2, dp2, dx2;
    run_layer<float>(f, 4, 50, y1, dp1, dx1);
    run_layer<double>(d, 4, 50, y2, dp2, dx2);
    auto rel = [](const auto& a, const auto& b) {
      double scale = 0;
      for (double v : b) scale = std::max(scale, std::abs(v));
      return max_abs_diff(a, b) / scale;
    };
    EXPECT_LT(rel(y1, y2), 2e-5) << name << " forward";
    EXPECT_LT(rel(dp1, dp2), 2e-5) << name << " dL/dp";
    EXPECT_LT(rel(dx1, dx2), 2e-5) << name << " dL/dx";
  };
  const auto W = ConvAlgorithm::Winograd, I = ConvAlgorithm::Im2col;
  check(Conv2d<float>({24, 32, 32, 4, 2, 1}, 64, W), Conv2d<double>({24, 32, 32, 4, 2, 1}, 64, I), "conv 32->64");
  check(Conv2d<float>({12, 16, 64, 4, 2, 1}, 128, W), Conv2d<double>({12, 16, 64, 4, 2, 1}, 128, I), "conv 64->128");
  check(Deconv2d<float>({6, 8, 128}, 64, 4, 2, 1, W), Deconv2d<double>({6, 8, 128}, 64, 4, 2, 1, I), "deconv 128->64");
  check(Deconv2d<float>({12, 16, 64}, 32, 4, 2, 1, W), Deconv2d<double>({12, 16, 64}, 32, 4, 2, 1, I), "deconv 64->32");
}

TEST(Winograd, CaeGradientEqualsTheIm2colPath) {
  CaeConfig c;
  c.height = 24;
  c.width = 16;
  c.conv_channels = {8, 12, 16};
  c.hidden = 10;
  c.features = 4;
  Cae<double> fast(c);
  c.conv = ConvAlgorithm::Im2col;
  Cae<double> ref(c);
  int winograd_layers = 0;
  for (int i = 0; i < fast.num_layers(); ++i) {
    const auto* conv = dynamic_cast<const Conv2d<double>*>(&fast.layer(i));
    const auto* deconv = dynamic_cast<const Deconv2d<double>*>(&fast.layer(i));
    winograd_layers += (conv && conv->algorithm() == ConvAlgorithm::Winograd) ||
                       (deconv && deconv->algorithm() == ConvAlgorithm::Winograd);
    if (const auto* r = dynamic_cast<const Conv2d<double>*>(&ref.layer(i))) {
      EXPECT_EQ(r->algorithm(), ConvAlgorithm::Im2col);
    }
    if (const auto* r = dynamic_cast<const Deconv2d<double>*>(&ref.layer(i))) {
      EXPECT_EQ(r->algorithm(), ConvAlgorithm::Im2col);
    }
  }
  EXPECT_EQ(winograd_layers, 4);  // all but the 3-channel frame layers
  const int B = 3;
  auto p = fast.init_params(7);
  std::vector<double> x(size_t(B * fast.frame_size()));
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  for (auto& v : x) v = u(rng);
  std::vector<double> g1(p.size(), 0.0), g2(p.size(), 0.0);
  Cae<double>::Workspace w1, w2;
  const long N = B * fast.frame_size();
  const double s1 = fast.loss_grad(p.data(), x.data(), B, N, w1, g1.data());
  const double s2 = ref.loss_grad(p.data(), x.data(), B, N, w2, g2.data());
  EXPECT_NEAR(s1, s2, 1e-10 * s2);
  EXPECT_LT(max_abs_diff(g1, g2), 1e-12);
}

TEST(Winograd, SwitchAndRefusals) {
  // The environment is the command line's default only: the layers never read it.
  ::setenv("CSLENS_NN_CONV", "im2col", 1);
  EXPECT_EQ(conv_algorithm_from_env(), ConvAlgorithm::Im2col);
  EXPECT_EQ(Conv2d<float>({8, 8, 8, 4, 2, 1}, 4).algorithm(), ConvAlgorithm::Winograd);
  EXPECT_EQ(Conv2d<float>({8, 8, 8, 4, 2, 1}, 4, parse_conv_algorithm("im2col")).algorithm(), ConvAlgorithm::Im2col);
  ::setenv("CSLENS_NN_CONV", "fast", 1);
  EXPECT_THROW(conv_algorithm_from_env(), std::invalid_argument);
  EXPECT_THROW(parse_conv_algorithm("fast"), std::invalid_argument);
  ::unsetenv("CSLENS_NN_CONV");
  EXPECT_EQ(conv_algorithm_from_env(), ConvAlgorithm::Auto);
  EXPECT_EQ(Conv2d<float>({8, 8, 8, 4, 2, 1}, 4).algorithm(), ConvAlgorithm::Winograd);
  EXPECT_EQ(Conv2d<float>({8, 8, 3, 4, 2, 1}, 4).algorithm(), ConvAlgorithm::Im2col);  // too few channels
  EXPECT_EQ(Conv2d<float>({8, 8, 8, 3, 2, 1}, 4).algorithm(), ConvAlgorithm::Im2col);  // kernel 3
  EXPECT_THROW(Conv2d<float>({8, 8, 8, 3, 2, 1}, 4, ConvAlgorithm::Winograd), std::invalid_argument);
  EXPECT_THROW(Deconv2d<float>({4, 4, 8}, 3, 4, 2, 1, ConvAlgorithm::Winograd), std::invalid_argument);
}
