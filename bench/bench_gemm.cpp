// The CAE's products, one thread, shape by shape, in three ways side by side: Eigen's FP32 kernel
// (gemm<float>, the baseline), our packed FP32 kernel (gemm_fp32, what the CAE runs at fp32) and BF16
// (gemm_bf16):
// the shapes one 32-frame part of a training minibatch runs (Winograd's channel products of the two
// middle convolutions, forward and both gradients; the big linear layers in both orientations, those
// that Linear runs marked "used"; the first convolution's im2col product). Prints one JSON line per
// shape: GFLOP/s (2 M N K per product) of each.
//
//   bench_gemm [--seconds S]    (S: time per shape and precision, default 0.3)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "nn/gemm.hpp"

using namespace cslens::nn;

namespace {

struct Shape {
  const char* what;
  Op oa, ob;
  long M, N, K;
};

template <class Fn>
double gflops(const Shape& s, double seconds, Fn fn) {
  using clock = std::chrono::steady_clock;
  fn();  // warm-up: packs allocated, caches filled
  long reps = 0;
  const auto t0 = clock::now();
  double dt = 0;
  do {
    fn();
    ++reps;
    dt = std::chrono::duration<double>(clock::now() - t0).count();
  } while (dt < seconds);
  return 2.0 * double(s.M) * double(s.N) * double(s.K) * double(reps) / dt / 1e9;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0.3;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
      if (!(seconds > 0 && seconds < 100)) {
        std::fprintf(stderr, "bench_gemm: --seconds %s: expected a number of seconds from 0 to 100\n", argv[i]);
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: bench_gemm [--seconds S]\n");
      return 2;
    }
  }
  const Shape shapes[] = {
      {"conv1 winograd forward (M = U' V)", Op::T, Op::N, 64, 384, 128},
      {"conv1 winograd filter grad (dU = V dM')", Op::N, Op::T, 128, 64, 384},
      {"conv1 winograd input grad (dV = U dM)", Op::N, Op::N, 128, 384, 64},
      {"conv2 winograd forward", Op::T, Op::N, 128, 192, 256},
      {"conv2 winograd filter grad", Op::N, Op::T, 256, 128, 192},
      {"conv2 winograd input grad", Op::N, Op::N, 256, 192, 128},
      {"linear 6144->254 forward (not used)", Op::T, Op::N, 254, 32, 6144},
      {"linear 6144->254 weight grad (used)", Op::N, Op::T, 6144, 254, 32},
      {"linear 6144->254 input grad (dx = Wt dy, used)", Op::N, Op::N, 6144, 32, 254},
      {"linear forward, transposed (y' = x' W', used)", Op::T, Op::N, 32, 254, 6144},
      {"linear input grad, transposed (dx' = dy' W, not used)", Op::T, Op::T, 32, 6144, 254},
      {"decoder linear forward (254 -> 6144, not used)", Op::T, Op::N, 6144, 32, 254},
      {"decoder linear forward, transposed (used)", Op::T, Op::N, 32, 6144, 254},
      {"decoder linear input grad (dx = W' dy, 6144 -> 254, used)", Op::N, Op::N, 254, 32, 6144},
      {"decoder linear input grad, transposed (not used)", Op::T, Op::T, 32, 254, 6144},
      {"decoder linear weight grad (dW' = x dy', used)", Op::N, Op::T, 254, 6144, 32},
      {"conv0 im2col forward (4 frames)", Op::T, Op::N, 32, 3072, 48},
  };
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  for (const Shape& s : shapes) {
    const long ra = s.oa == Op::N ? s.M : s.K, ca = s.oa == Op::N ? s.K : s.M;
    const long rb = s.ob == Op::N ? s.K : s.N, cb = s.ob == Op::N ? s.N : s.K;
    std::vector<float> A(size_t(ra * ca)), B(size_t(rb * cb)), C(size_t(s.M * s.N));
    for (float& x : A) x = u(rng);
    for (float& x : B) x = u(rng);
    const double eigen = gflops(s, seconds, [&] {
      gemm<float>(s.oa, s.ob, s.M, s.N, s.K, A.data(), ra, B.data(), rb, C.data(), s.M, false);
    });
    const double f32 = gflops(s, seconds, [&] {
      gemm_fp32(s.oa, s.ob, s.M, s.N, s.K, A.data(), ra, B.data(), rb, C.data(), s.M, false);
    });
    const double b16 = gflops(s, seconds, [&] {
      gemm_bf16(s.oa, s.ob, s.M, s.N, s.K, A.data(), ra, B.data(), rb, C.data(), s.M, false);
    });
    std::printf("{\"shape\": \"%s\", \"M\": %ld, \"N\": %ld, \"K\": %ld, \"eigen_fp32_gflops\": %.1f, "
                "\"fp32_gflops\": %.1f, \"bf16_gflops\": %.1f, \"fp32_packed\": %s, \"bf16_native\": %s, "
                "\"fp32_over_eigen\": %.2f, \"bf16_over_fp32\": %.2f}\n",
                s.what, s.M, s.N, s.K, eigen, f32, b16, gemm_fp32_is_packed() ? "true" : "false",
                gemm_bf16_is_native() ? "true" : "false", f32 / eigen, b16 / f32);
  }
  return 0;
}
