// The machine's measured FP32 peak: independent fused multiply-adds on one thread, then on every
// thread at once, for each vector width this build's CPU flags allow (AVX-512, AVX2 + FMA), and the
// BF16 dot product (AVX-512 BF16) where the CPU has it.
// RESULTS.md gives each kernel's speed as a fraction of this figure beside the nominal peak
// (clock x FMA units x lanes x 2), which a VM cannot confirm: it shows neither the vector clock nor
// the FMA units per core, nor whether two of its cores share one physical core.
//
//   bench_peak [--threads T] [--millions N]    (T: threads, default the hardware's; N: millions of
//                                               FMAs per thread and width, default 200)
// Prints one JSON line per width: GFLOP/s of one thread (by its CPU time, and by wall time), and of
// T threads at once (wall time, all threads' work).
#include <immintrin.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

namespace {

double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// 12 independent accumulators per round: more than FMA latency (4 cycles) x 2 units needs.
#define CSLENS_TWELVE(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11)

struct Run {
  double flop = 0, cpu_seconds = 0, sink = 0;
};

// flop_per_lane: 2 for an FMA; 4 for a BF16 dot product (two products and two sums per FP32 lane).
template <class V, class Set, class Fma, class Sum>
Run fma_rounds(long rounds, Set set1, Fma fma, Sum sum, int flop_per_lane = 2) {
  const V b = set1(1.0000001f), c = set1(1e-7f);
#define CSLENS_DECLARE(i) V a##i = set1(float(i));
  CSLENS_TWELVE(CSLENS_DECLARE)
#undef CSLENS_DECLARE
  const double t0 = thread_cpu_seconds();
  for (long n = 0; n < rounds; ++n) {
#define CSLENS_FMA(i) a##i = fma(a##i, b, c);
    CSLENS_TWELVE(CSLENS_FMA)
#undef CSLENS_FMA
    // keeps every accumulator in a register and every FMA in the loop
    __asm__ volatile("" : "+v"(a0), "+v"(a1), "+v"(a2), "+v"(a3), "+v"(a4), "+v"(a5), "+v"(a6), "+v"(a7), "+v"(a8),
                     "+v"(a9), "+v"(a10), "+v"(a11));
  }
  Run r;
  r.cpu_seconds = thread_cpu_seconds() - t0;
  r.flop = double(rounds) * 12 * flop_per_lane * (sizeof(V) / sizeof(float));
#define CSLENS_SUM(i) r.sink += sum(a##i);
  CSLENS_TWELVE(CSLENS_SUM)
#undef CSLENS_SUM
  return r;
}

template <class Body>
void measure(const char* width, int threads, long rounds, Body body) {
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  const Run one = body(rounds);
  const double one_wall = std::chrono::duration<double>(clock::now() - t0).count();
  std::vector<Run> runs(static_cast<size_t>(threads));
  std::vector<std::thread> pool;
  t0 = clock::now();
  for (int t = 0; t < threads; ++t) pool.emplace_back([&, t] { runs[size_t(t)] = body(rounds); });
  for (auto& th : pool) th.join();
  const double all_wall = std::chrono::duration<double>(clock::now() - t0).count();
  double flop = 0, sink = 0, slowest_cpu = 0;
  for (const Run& r : runs) {
    flop += r.flop;
    sink += r.sink;
    slowest_cpu = std::max(slowest_cpu, r.cpu_seconds);
  }
  std::printf(
      "{\"width\": \"%s\", \"one_thread_gflops_cpu\": %.1f, \"one_thread_gflops_wall\": %.1f, \"threads\": %d, "
      "\"all_threads_gflops_wall\": %.1f, \"per_thread_gflops_cpu_slowest\": %.1f, \"sink\": %g}\n",
      width, one.flop / one.cpu_seconds / 1e9, one.flop / one_wall / 1e9, threads, flop / all_wall / 1e9,
      runs[0].flop / slowest_cpu / 1e9, one.sink + sink);
}

}  // namespace

int main(int argc, char** argv) {
  int threads = int(std::thread::hardware_concurrency());
  long millions = 200;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--threads" || a == "--millions") && i + 1 < argc) {
      char* end = nullptr;
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end || v < 1 || v > 100000) {
        std::fprintf(stderr, "bench_peak: %s %s: expected a whole number from 1 to 100000\n", a.c_str(), argv[i]);
        return 2;
      }
      (a == "--threads" ? threads = int(v) : millions = v);
    } else {
      std::fprintf(stderr, "usage: bench_peak [--threads T] [--millions N]\n");
      return 2;
    }
  }
  if (threads < 1) threads = 1;
  const long rounds = millions * 1000000 / 12;
  int widths = 0;
#ifdef __AVX512BF16__
  // VDPBF16PS: per FP32 lane, a += b0 c0 + b1 c1 over a pair of BF16 values (FP32 accumulation).
  measure("avx512_bf16", threads, rounds, [](long n) {
    return fma_rounds<__m512>(
        n, [](float x) { return _mm512_set1_ps(x); },
        [](__m512 a, __m512 b, __m512 c) { return _mm512_dpbf16_ps(a, (__m512bh)b, (__m512bh)c); },
        [](__m512 a) { return double(_mm512_reduce_add_ps(a)); }, 4);
  });
  ++widths;
#endif
#ifdef __AVX512F__
  measure("avx512", threads, rounds, [](long n) {
    return fma_rounds<__m512>(n, [](float x) { return _mm512_set1_ps(x); },
                              [](__m512 a, __m512 b, __m512 c) { return _mm512_fmadd_ps(a, b, c); },
                              [](__m512 a) { return double(_mm512_reduce_add_ps(a)); });
  });
  ++widths;
#endif
#if defined(__AVX2__) && defined(__FMA__)
  measure("avx2", threads, rounds, [](long n) {
    return fma_rounds<__m256>(n, [](float x) { return _mm256_set1_ps(x); },
                              [](__m256 a, __m256 b, __m256 c) { return _mm256_fmadd_ps(a, b, c); },
                              [](__m256 a) {
                                float v[8];
                                _mm256_storeu_ps(v, a);
                                double s = 0;
                                for (float x : v) s += x;
                                return s;
                              });
  });
  ++widths;
#endif
  if (!widths) {
    std::fprintf(stderr, "bench_peak: built without AVX2+FMA or AVX-512 (configure with -march=native)\n");
    return 1;
  }
  return 0;
}
