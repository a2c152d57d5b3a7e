#include "analysis/kmeans.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "analysis/parallel.hpp"

namespace cslens::analysis {

namespace {

constexpr size_t kBlock = 8192;

inline double dist2_row(const double* a, const double* b, Eigen::Index d) {
  double s = 0;
  for (Eigen::Index j = 0; j < d; ++j) {
    double t = a[j] - b[j];
    s += t * t;
  }
  return s;
}

}  // namespace

void assign_nearest(const Points& x, const Points& centers, std::vector<int>& labels,
                    std::vector<double>& dist2) {
  const Eigen::Index N = x.rows(), D = x.cols(), K = centers.rows();
  labels.resize(N);
  dist2.resize(N);
  parallel_blocks(N, kBlock, [&](size_t, size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const double* xi = x.data() + i * D;
      double best = std::numeric_limits<double>::infinity();
      int arg = 0;
      for (Eigen::Index k = 0; k < K; ++k) {
        double d2 = dist2_row(xi, centers.data() + k * D, D);
        if (d2 < best) best = d2, arg = static_cast<int>(k);
      }
      labels[i] = arg;
      dist2[i] = best;
    }
  });
}

Points kmeans_plus_plus(const Points& x, int k, uint64_t seed) {
  const Eigen::Index N = x.rows(), D = x.cols();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  const int trials = 2 + static_cast<int>(std::log(static_cast<double>(k)));
  Points c(k, D);  // (K, D)
  Eigen::Index first = static_cast<Eigen::Index>(std::uniform_int_distribution<uint64_t>(0, N - 1)(rng));
  c.row(0) = x.row(first);
  std::vector<double> closest(N);  // (N) D(x)^2 to the nearest chosen centre
  for (Eigen::Index i = 0; i < N; ++i) closest[i] = dist2_row(x.data() + i * D, c.data(), D);
  std::vector<double> cum(N);
  std::vector<double> cand_d(N * trials);  // (trials, N)
  for (int ci = 1; ci < k; ++ci) {
    double pot = 0;
    for (Eigen::Index i = 0; i < N; ++i) cum[i] = (pot += closest[i]);  // running sum of D^2
    std::vector<Eigen::Index> cand(trials);
    for (int t = 0; t < trials; ++t) {
      double r = unif(rng) * pot;
      // First index with cum >= r (numpy searchsorted, side='left').
      cand[t] = std::min<Eigen::Index>(std::lower_bound(cum.begin(), cum.end(), r) - cum.begin(), N - 1);
    }
    // Potential of each candidate: sum_i min(D(x_i)^2, ||x_i - c_t||^2), per-block sums in block order.
    std::vector<double> cand_pot(trials, 0.0);
    std::vector<double> part(n_blocks(N, kBlock) * trials);  // (blocks, trials)
    parallel_blocks(N, kBlock, [&](size_t b, size_t s0, size_t e0) {
      for (int t = 0; t < trials; ++t) {
        const double* ct = x.data() + cand[t] * D;
        double s = 0;
        for (size_t i = s0; i < e0; ++i) {
          double d2 = std::min(closest[i], dist2_row(x.data() + i * D, ct, D));
          cand_d[t * N + i] = d2;
          s += d2;
        }
        part[b * trials + t] = s;
      }
    });
    for (size_t b = 0; b < n_blocks(N, kBlock); ++b)
      for (int t = 0; t < trials; ++t) cand_pot[t] += part[b * trials + t];
    int best = 0;
    for (int t = 1; t < trials; ++t)
      if (cand_pot[t] < cand_pot[best]) best = t;
    c.row(ci) = x.row(cand[best]);
    std::copy(cand_d.begin() + best * N, cand_d.begin() + (best + 1) * N, closest.begin());
  }
  return c;
}

namespace {

struct Run {
  std::vector<int> labels;
  Points centers;
  double inertia;
  int n_iter;
  bool converged;
  std::vector<double> history;
};

Run lloyd(const Points& x, Points c, int max_iter, double tol_abs) {
  const Eigen::Index N = x.rows(), D = x.cols(), K = c.rows();
  const size_t nb = n_blocks(N, kBlock);
  Run r;
  std::vector<int> labels(N, -1), prev;
  std::vector<double> d2(N);
  std::vector<Points> part_sum(nb, Points(K, D));              // per block: (K, D) sums
  std::vector<std::vector<int>> part_cnt(nb, std::vector<int>(K));
  r.converged = false;
  int it = 0;
  for (; it < max_iter; ++it) {
    prev = labels;
    assign_nearest(x, c, labels, d2);
    double inertia = 0;
    for (Eigen::Index i = 0; i < N; ++i) inertia += d2[i];
    r.history.push_back(inertia);
    if (labels == prev) {  // strict convergence: the centres are already the means
      r.converged = true;
      break;
    }
    // M-step: per-block partial sums combined in block order (deterministic).
    parallel_blocks(N, kBlock, [&](size_t b, size_t s, size_t e) {
      part_sum[b].setZero();
      std::fill(part_cnt[b].begin(), part_cnt[b].end(), 0);
      for (size_t i = s; i < e; ++i) {
        part_sum[b].row(labels[i]) += x.row(i);
        ++part_cnt[b][labels[i]];
      }
    });
    Points sum = Points::Zero(K, D);
    std::vector<int> cnt(K, 0);
    for (size_t b = 0; b < nb; ++b) {
      sum += part_sum[b];
      for (Eigen::Index k = 0; k < K; ++k) cnt[k] += part_cnt[b][k];
    }
    Points cn(K, D);
    std::vector<char> taken(N, 0);
    for (Eigen::Index k = 0; k < K; ++k) {
      if (cnt[k] > 0) {
        cn.row(k) = sum.row(k) / double(cnt[k]);
        continue;
      }
      // Empty cluster: move it onto the farthest point not yet used for relocation.
      Eigen::Index far = -1;
      for (Eigen::Index i = 0; i < N; ++i)
        if (!taken[i] && (far < 0 || d2[i] > d2[far])) far = i;
      taken[far] = 1;
      cn.row(k) = x.row(far);
    }
    double shift = (cn - c).squaredNorm();  // sum_k ||c_new - c_old||^2
    c = cn;
    if (shift <= tol_abs) {
      ++it;
      r.converged = true;
      assign_nearest(x, c, labels, d2);  // labels consistent with the final centres
      double in2 = 0;
      for (Eigen::Index i = 0; i < N; ++i) in2 += d2[i];
      r.history.push_back(in2);
      break;
    }
  }
  if (!r.converged) {
    assign_nearest(x, c, labels, d2);
    double in2 = 0;
    for (Eigen::Index i = 0; i < N; ++i) in2 += d2[i];
    r.history.push_back(in2);
  }
  r.labels = std::move(labels);
  r.centers = std::move(c);
  r.inertia = r.history.back();
  r.n_iter = std::max(it, 1);
  return r;
}

}  // namespace

KMeansResult kmeans(const Points& x, const KMeansOptions& opt) {
  const Eigen::Index N = x.rows();
  if (opt.k < 1) throw std::invalid_argument("k-means: k must be at least 1, got " + std::to_string(opt.k));
  if (opt.k > N)
    throw std::invalid_argument("k-means: k = " + std::to_string(opt.k) + " is larger than the number of points (" +
                                std::to_string(N) + ")");
  if (opt.n_init < 1) throw std::invalid_argument("k-means: n_init must be at least 1");
  if (opt.max_iter < 1) throw std::invalid_argument("k-means: max_iter must be at least 1");
  // Relative tolerance: tol * mean over dimensions of the (population) variance.
  Eigen::RowVectorXd mu = x.colwise().mean();
  double mean_var = 0;
  for (Eigen::Index j = 0; j < x.cols(); ++j) mean_var += (x.col(j).array() - mu(j)).square().sum() / double(N);
  mean_var /= double(std::max<Eigen::Index>(x.cols(), 1));
  const double tol_abs = opt.tol * mean_var;
  std::mt19937_64 seeder(opt.seed);
  Run best;
  bool have = false;
  for (int r = 0; r < opt.n_init; ++r) {
    Run run = lloyd(x, kmeans_plus_plus(x, opt.k, seeder()), opt.max_iter, tol_abs);
    if (!have || run.inertia < best.inertia) best = std::move(run), have = true;
  }
  KMeansResult out;
  out.labels = std::move(best.labels);
  out.centers = std::move(best.centers);
  out.inertia = best.inertia;
  out.n_iter = best.n_iter;
  out.converged = best.converged;
  out.inertia_history = std::move(best.history);
  return out;
}

}  // namespace cslens::analysis
