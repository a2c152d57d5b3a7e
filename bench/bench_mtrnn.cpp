// Times MTRNN training iterations (forward + BPTT + Adam) and recognition iterations at the paper's
// shapes, single thread, and prints one JSON object per measurement; see bench/RESULTS.md.
//
//   bench_mtrnn [--iterations N] [--warmup W] [--sequences B] [--steps T] [--recognition-iterations R]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <ctime>

#include "mtrnn/recognition.hpp"
#include "mtrnn/trainer.hpp"

using namespace cslens::mtrnn;
using Clock = std::chrono::steady_clock;

// CPU time of this process: robust to other processes sharing the cores, unlike wall time.
static double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

int main(int argc, char** argv) {
  long iterations = 1000, warmup = 20, rec_iterations = 300;
  int B = 36, T = 144, E = 4, R = 8, threads = 1, parts = 4;  // parts: train-mtrnn's default
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const long v = std::atol(argv[i + 1]);
    if (k == "--iterations") iterations = v;
    else if (k == "--warmup") warmup = v;
    else if (k == "--sequences") B = int(v);
    else if (k == "--steps") T = int(v);
    else if (k == "--recognition-iterations") rec_iterations = v;
    else if (k == "--threads") threads = int(v);
    else if (k == "--parts") parts = int(v);
    else { std::fprintf(stderr, "bench_mtrnn: unknown option %s\n", k.c_str()); return 2; }
  }
  const Architecture arch = Architecture::paper();
  std::mt19937 rng(0);
  std::uniform_real_distribution<float> u(-0.8f, 0.8f);
  MatR<float> teacher(long(T) * B, arch.n_io);  // random data in [-0.8, 0.8], as torch_mtrnn.py
  for (long k = 0; k < teacher.size(); ++k) teacher.data()[k] = u(rng);
  TrainConfig cfg;  // Adam, lr 1e-3, open loop: the work torch_mtrnn.py times
  cfg.parts = parts;
  Trainer tr(arch, cfg, teacher, B, T, threads);
  for (long i = 0; i < warmup; ++i) tr.step();
  const auto t0 = Clock::now();
  const double c0 = cpu_seconds();
  double last = 0;
  for (long i = 0; i < iterations; ++i) last = tr.step().loss;
  const double dt = std::chrono::duration<double>(Clock::now() - t0).count() / double(iterations);
  const double dc = (cpu_seconds() - c0) / double(iterations);
  std::printf("{\"impl\": \"cslens\", \"what\": \"train\", \"scalar\": \"float32\", \"threads\": %d, \"parts\": %d, \"sequences\": %d, "
              "\"steps\": %d, \"iterations\": %ld, \"seconds_per_iteration\": %.6g, \"iterations_per_second\": %.6g, "
              "\"minutes_for_150000\": %.4g, \"cpu_seconds_per_iteration\": %.6g, \"cpu_minutes_for_150000\": %.4g, "
              "\"final_loss\": %.17g}\n",
              threads, parts, B, T, iterations, dt, 1.0 / dt, dt * 150000 / 60, dc, dc * 150000 / 60, last);

  // Recognition: E tasks x R restarts batched, weights frozen, Cs(0) only.
  RecognitionTask task;
  task.T = T;
  task.io0 = teacher.topRows(E);
  task.first = teacher.middleRows(B, E);
  task.goal = teacher.middleRows(long(T - 1) * B, E).leftCols(arch.n_image);
  RecognitionConfig rc;
  rc.iterations = int(rec_iterations);
  rc.restarts = R;
  rc.threads = threads;
  MatR<float> cand = tr.cs0();
  const auto t1 = Clock::now();
  const double c1 = cpu_seconds();
  const RecognitionResult rr = recognize(arch, tr.params(), task, cand, rc);
  const double dr = std::chrono::duration<double>(Clock::now() - t1).count() / double(rec_iterations);
  const double dcr = (cpu_seconds() - c1) / double(rec_iterations);
  std::printf("{\"impl\": \"cslens\", \"what\": \"recognition\", \"tasks\": %d, \"restarts\": %d, \"iterations\": %ld, "
              "\"seconds_per_iteration\": %.6g, \"iterations_per_second\": %.6g, \"cpu_seconds_per_iteration\": %.6g, "
              "\"final_loss_sum\": %.17g}\n",
              E, R, rec_iterations, dr, 1.0 / dr, dcr, rr.restart_loss.sum());
  return 0;
}
