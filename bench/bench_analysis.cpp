// Benchmark of cslens_analysis (issue 5 targets; a program, not a timed test).
//   Part 1: 1,000,000 x 6 points with 4 label columns: PCA (fit + scores), k-means (k = 8) and
//           every label metric of the 4 columns against the k-means labels; total <= 5 s, peak
//           memory <= 2 GB (getrusage's maximum resident set size, measured after part 1).
//   Part 2: spectral clustering of 100,000 x 6 points with 10 nearest neighbours <= 60 s, and
//           scikit-learn's SpectralClustering(affinity="nearest_neighbors") on the same points in
//           the same run (OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset for that command alone),
//           ours >= 5x faster.
// Usage: bench_analysis [--n 1000000] [--n-spectral 100000] [--n-init 1] [--no-sklearn] [--python PY]
//                       [--sklearn-timeout 3600]   (seconds; scikit-learn is stopped after that, and
//                                                   the speed-up is reported as a lower bound)
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "analysis/kmeans.hpp"
#include "analysis/label_metrics.hpp"
#include "analysis/parallel.hpp"
#include "analysis/pca.hpp"
#include "analysis/spectral.hpp"
#include "core/npy.hpp"

using namespace cslens::analysis;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // KB on Linux
}

// 8 Gaussian blobs in 6-D; labels are functions of the blob plus noise, so the metrics have work.
Points make_points(int n, uint64_t seed, std::vector<int>* blob) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-3, 3);  // overlapping blobs: k-means has to iterate
  Points c(8, 6), x(n, 6);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 6; ++j) c(i, j) = u(rng);
  blob->resize(n);
  for (int i = 0; i < n; ++i) {
    int b = static_cast<int>(rng() % 8);
    (*blob)[i] = b;
    for (int j = 0; j < 6; ++j) x(i, j) = c(b, j) + g(rng);
  }
  return x;
}

}  // namespace

int main(int argc, char** argv) {
  int n = 1000000, n_spec = 100000, n_init = 1, sk_timeout = 3600;
  bool sklearn = true;
  std::string py = "/usr/bin/python3";
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--n" && i + 1 < argc) n = std::atoi(argv[++i]);
    else if (a == "--n-spectral" && i + 1 < argc) n_spec = std::atoi(argv[++i]);
    else if (a == "--n-init" && i + 1 < argc) n_init = std::atoi(argv[++i]);
    else if (a == "--no-sklearn") sklearn = false;
    else if (a == "--python" && i + 1 < argc) py = argv[++i];
    else if (a == "--sklearn-timeout" && i + 1 < argc) sk_timeout = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: bench_analysis [--n N] [--n-spectral N] [--n-init R] [--no-sklearn] [--python PY] "
                   "[--sklearn-timeout S]\n");
      return 2;
    }
  }
  std::printf("threads: %d (hardware concurrency, at most 8)\n", analysis_threads());

  // ---- Part 1: 1e6 x 6, PCA + k-means + every label metric of 4 columns.
  std::vector<int> blob;
  Points x = make_points(n, 1, &blob);
  std::mt19937_64 rng(2);
  std::vector<int> tool(n), object(n), action(n), effect(n);
  for (int i = 0; i < n; ++i) {
    tool[i] = blob[i] % 2;
    action[i] = blob[i] % 4;
    object[i] = (blob[i] + static_cast<int>(rng() % 2)) % 5;
    effect[i] = rng() % 10 < 7 ? blob[i] % 5 : static_cast<int>(rng() % 5);
  }
  Labeling cols[4] = {encode_ids(tool), encode_ids(object), encode_ids(action), encode_ids(effect)};
  const char* names[4] = {"tool", "object", "action", "effect"};
  auto t0 = Clock::now();
  Pca p = fit_pca(x);
  Points scores = p.transform(x);
  double t_pca = seconds_since(t0);
  auto t1 = Clock::now();
  KMeansOptions ko;
  ko.k = 8;
  ko.n_init = n_init;
  KMeansResult km = kmeans(x, ko);
  double t_km = seconds_since(t1);
  auto t2 = Clock::now();
  Labeling pred = encode_ids(km.labels);
  LabelScores ls[4];
  for (int c = 0; c < 4; ++c) ls[c] = label_scores(cols[c], pred);
  double t_metrics = seconds_since(t2);
  double total = seconds_since(t0);
  double rss = peak_rss_mb();
  std::printf("\npart 1: %d x 6 points, 4 label columns\n", n);
  std::printf("  PCA fit + scores          %8.3f s   (first ratio %.4f)\n", t_pca, p.explained_variance_ratio(0));
  std::printf("  k-means k=8, n_init=%d     %8.3f s   (%d iterations, inertia %.6g)\n", n_init, t_km, km.n_iter, km.inertia);
  std::printf("  7 label metrics x 4 cols  %8.3f s\n", t_metrics);
  for (int c = 0; c < 4; ++c)
    std::printf("    %-7s purity %.4f ARI %.4f NMI %.4f AMI %.4f V %.4f\n", names[c], ls[c].purity, ls[c].ari, ls[c].nmi,
                ls[c].ami, ls[c].v_measure);
  std::printf("  total                     %8.3f s   (target <= 5 s)\n", total);
  std::printf("  peak memory               %8.1f MB  (target <= 2048 MB)\n", rss);

  // ---- Part 2: spectral clustering, ours and scikit-learn's on the same points.
  std::vector<int> blob2;
  Points y = make_points(n_spec, 3, &blob2);
  SpectralOptions so;
  so.k = 8;
  so.n_neighbors = 10;
  auto t3 = Clock::now();
  double c3 = cpu_seconds();
  SpectralResult sr = spectral_clustering(y, so);
  double t_spec = seconds_since(t3), cpu_spec = cpu_seconds() - c3;
  double ari_truth = adjusted_rand(contingency(encode_ids(sr.labels), encode_ids(blob2)));
  std::printf("\npart 2: spectral clustering of %d x 6 points, 10 neighbours, k = 8\n", n_spec);
  std::printf("  cslens                    %8.3f s   (CPU %.3f s; solver %s, %ld products, graph components %d, ARI vs blobs %.4f)\n",
              t_spec, cpu_spec, sr.spectral.solver_used == EigenSolver::Lanczos ? "lanczos" : "shift-invert", sr.spectral.matrix_ops,
              sr.graph_components, ari_truth);
  if (sklearn) {
    const std::string dir = "/tmp/cslens-bench-analysis";
    std::system(("mkdir -p " + dir).c_str());
    cslens::npy::write_f64(dir + "/points.npy", y.data(), {size_t(y.rows()), size_t(y.cols())});
    std::string cmd = "env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE timeout " + std::to_string(sk_timeout) + " " + py +
                      " " CSLENS_BENCH_DIR
                      "/bench_sklearn_spectral.py " + dir + "/points.npy 8 10 " + dir + "/labels.npy";
    std::printf("  running: %s\n", cmd.c_str());
    FILE* f = popen(cmd.c_str(), "r");
    double t_sk = -1, cpu_sk = -1;
    if (f && std::fscanf(f, "%lf %lf", &t_sk, &cpu_sk) != 2) t_sk = -1;
    if (f) pclose(f);
    if (t_sk > 0) {
      auto sk = cslens::npy::read(dir + "/labels.npy");
      std::vector<int> skl(sk.values.begin(), sk.values.end());
      double agree = adjusted_rand(contingency(encode_ids(sr.labels), encode_ids(skl)));
      std::printf("  scikit-learn              %8.3f s   (CPU %.3f s; ARI vs ours %.4f)\n", t_sk, cpu_sk, agree);
      std::printf("  speed-up                  %8.1fx     (CPU time %.1fx; target >= 5x; ours <= 60 s)\n", t_sk / t_spec,
                  cpu_sk / cpu_spec);
    } else {
      std::printf("  scikit-learn did not finish within %d s (or failed: is python3-sklearn installed?);\n"
                  "  speed-up > %.1fx if it was the time-out\n", sk_timeout, sk_timeout / t_spec);
    }
  }
  return 0;
}
