#include "analysis/point_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "analysis/parallel.hpp"

namespace cslens::analysis {

namespace {

// Codes renumbered over the labels actually present: (N) codes in 0..K-1 and (K) sizes.
struct Dense {
  std::vector<int> code;
  std::vector<int64_t> size;
};

Dense densify(const Labeling& y) {
  std::vector<int> map(y.k(), -1);
  Dense d;
  d.code.resize(y.n());
  for (int i = 0; i < y.n(); ++i) {
    int& m = map[y.codes[i]];
    if (m < 0) m = 0;
  }
  int K = 0;
  for (auto& m : map) if (m == 0) m = K++;
  d.size.assign(K, 0);
  for (int i = 0; i < y.n(); ++i) ++d.size[d.code[i] = map[y.codes[i]]];
  return d;
}

// s_i for the listed points against all points.
std::vector<double> silhouette_of(const Points& x, const Dense& d, const std::vector<Eigen::Index>& which) {
  const Eigen::Index N = x.rows(), D = x.cols();
  const int K = static_cast<int>(d.size.size());
  std::vector<double> s(which.size());
  parallel_blocks(which.size(), 64, [&](size_t, size_t b, size_t e) {
    std::vector<double> sums(K);  // (K) summed distances from point i to each cluster
    for (size_t w = b; w < e; ++w) {
      const Eigen::Index i = which[w];
      std::fill(sums.begin(), sums.end(), 0.0);
      const double* xi = x.data() + i * D;
      for (Eigen::Index j = 0; j < N; ++j) {
        const double* xj = x.data() + j * D;
        double d2 = 0;
        for (Eigen::Index c = 0; c < D; ++c) d2 += (xi[c] - xj[c]) * (xi[c] - xj[c]);
        sums[d.code[j]] += std::sqrt(d2);
      }
      const int li = d.code[i];
      if (d.size[li] <= 1) {
        s[w] = 0.0;
        continue;
      }
      double a = sums[li] / double(d.size[li] - 1);  // mean over the others of its cluster
      double bmin = std::numeric_limits<double>::infinity();
      for (int k = 0; k < K; ++k)
        if (k != li) bmin = std::min(bmin, sums[k] / double(d.size[k]));
      double den = std::max(a, bmin);
      s[w] = den > 0 ? (bmin - a) / den : 0.0;
    }
  });
  return s;
}

}  // namespace

void check_label_range(const Points& x, const Labeling& y, const char* metric) {
  check_count(x, y, metric);
  const int K = static_cast<int>(densify(y).size.size());
  if (K < 2 || K > x.rows() - 1)
    throw std::invalid_argument(std::string(metric) + ": needs between 2 and N - 1 = " +
                                std::to_string(x.rows() - 1) + " distinct labels, got " + std::to_string(K) +
                                (K < 2 ? " (a single cluster has no silhouette or separation)" : ""));
}

std::vector<double> silhouette_samples(const Points& x, const Labeling& y) {
  check_label_range(x, y, "silhouette");
  std::vector<Eigen::Index> all(x.rows());
  std::iota(all.begin(), all.end(), Eigen::Index(0));
  return silhouette_of(x, densify(y), all);
}

double silhouette(const Points& x, const Labeling& y) {
  auto s = silhouette_samples(x, y);
  return std::accumulate(s.begin(), s.end(), 0.0) / double(s.size());
}

double silhouette_sampled(const Points& x, const Labeling& y, int sample, uint64_t seed) {
  check_label_range(x, y, "silhouette");
  if (sample < 1) throw std::invalid_argument("silhouette: sample size must be at least 1");
  std::vector<Eigen::Index> idx(x.rows());
  std::iota(idx.begin(), idx.end(), Eigen::Index(0));
  if (sample < x.rows()) {
    std::mt19937_64 rng(seed);
    for (int i = 0; i < sample; ++i)  // partial Fisher-Yates
      std::swap(idx[i], idx[std::uniform_int_distribution<Eigen::Index>(i, x.rows() - 1)(rng)]);
    idx.resize(sample);
  }
  auto s = silhouette_of(x, densify(y), idx);
  return std::accumulate(s.begin(), s.end(), 0.0) / double(s.size());
}

double silhouette_auto(const Points& x, const Labeling& y, int sample, uint64_t seed, int exact_max, int* sampled_out) {
  const bool sampled = x.rows() > exact_max;
  if (sampled_out) *sampled_out = sampled ? sample : 0;
  return sampled ? silhouette_sampled(x, y, sample, seed) : silhouette(x, y);
}

namespace {

Points centroids(const Points& x, const Dense& d) {
  Points c = Points::Zero(static_cast<Eigen::Index>(d.size.size()), x.cols());  // (K, D)
  for (Eigen::Index i = 0; i < x.rows(); ++i) c.row(d.code[i]) += x.row(i);
  for (size_t k = 0; k < d.size.size(); ++k) c.row(k) /= double(d.size[k]);
  return c;
}

}  // namespace

double davies_bouldin(const Points& x, const Labeling& y) {
  check_label_range(x, y, "Davies-Bouldin");
  Dense d = densify(y);
  const int K = static_cast<int>(d.size.size());
  Points c = centroids(x, d);
  Eigen::VectorXd intra = Eigen::VectorXd::Zero(K);  // (K) S_k
  for (Eigen::Index i = 0; i < x.rows(); ++i) intra(d.code[i]) += (x.row(i) - c.row(d.code[i])).norm();
  for (int k = 0; k < K; ++k) intra(k) /= double(d.size[k]);
  Eigen::MatrixXd cd(K, K);  // (K, K) centroid distances
  for (int k = 0; k < K; ++k)
    for (int l = 0; l < K; ++l) cd(k, l) = (c.row(k) - c.row(l)).norm();
  // numpy.allclose(v, 0): |v| <= 1e-8 everywhere.
  auto all_close0 = [](const auto& v) { return (v.array().abs() <= 1e-8).all(); };
  if (all_close0(intra) || all_close0(cd)) return 0.0;
  double total = 0;
  for (int k = 0; k < K; ++k) {
    double worst = 0;
    for (int l = 0; l < K; ++l) {
      if (cd(k, l) == 0) continue;  // scikit-learn sets zero distances to inf: ratio 0
      worst = std::max(worst, (intra(k) + intra(l)) / cd(k, l));
    }
    total += worst;
  }
  return total / K;
}

double calinski_harabasz(const Points& x, const Labeling& y) {
  check_label_range(x, y, "Calinski-Harabasz");
  Dense d = densify(y);
  const int K = static_cast<int>(d.size.size());
  const double N = double(x.rows());
  Points c = centroids(x, d);
  Eigen::RowVectorXd mean = x.colwise().mean();
  double extra = 0, intra = 0;
  for (int k = 0; k < K; ++k) extra += double(d.size[k]) * (c.row(k) - mean).squaredNorm();
  for (Eigen::Index i = 0; i < x.rows(); ++i) intra += (x.row(i) - c.row(d.code[i])).squaredNorm();
  if (intra == 0) return 1.0;
  return extra * (N - K) / (intra * (K - 1.0));
}

}  // namespace cslens::analysis
