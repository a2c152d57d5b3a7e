#include "analysis/factor_metrics.hpp"

#include <algorithm>
#include <limits>

#include "analysis/point_metrics.hpp"

namespace cslens::analysis {

double loo_nearest_centroid_accuracy(const Points& x, const Labeling& y) {
  check_count(x, y, "nearest-centroid accuracy");
  const Eigen::Index N = x.rows();
  if (N == 0) return 0.0;
  const int K = y.k();
  std::vector<int> n = y.counts();        // (K)
  Points sum = Points::Zero(K, x.cols());  // (K, D) class sums
  for (Eigen::Index i = 0; i < N; ++i) sum.row(y.codes[i]) += x.row(i);
  int64_t correct = 0;
  for (Eigen::Index i = 0; i < N; ++i) {
    const int li = y.codes[i];
    double best = std::numeric_limits<double>::infinity();
    int arg = -1;
    for (int l = 0; l < K; ++l) {
      int nl = n[l] - (l == li);
      if (nl <= 0) continue;  // no mean without point i
      Eigen::RowVectorXd c = (l == li ? Eigen::RowVectorXd(sum.row(l) - x.row(i)) : Eigen::RowVectorXd(sum.row(l))) / double(nl);
      double d2 = (x.row(i) - c).squaredNorm();
      if (d2 < best) best = d2, arg = l;
    }
    correct += arg == li;
  }
  return double(correct) / double(N);
}

FactorSeparation factor_separation(const Points& x, const Labeling& y, const std::string& factor) {
  check_count(x, y, factor);
  FactorSeparation f;
  f.factor = factor;
  auto counts = y.counts();
  f.n_labels = static_cast<int>(std::count_if(counts.begin(), counts.end(), [](int c) { return c > 0; }));
  f.majority = x.rows() ? double(*std::max_element(counts.begin(), counts.end())) / double(x.rows()) : 0.0;
  if (f.n_labels >= 2 && f.n_labels <= x.rows() - 1) {
    f.has_silhouette = true;
    f.silhouette = silhouette_auto(x, y, kSilhouetteSample, 0, kSilhouetteExactMax, &f.silhouette_sampled);
  }
  f.loo_accuracy = loo_nearest_centroid_accuracy(x, y);
  return f;
}

}  // namespace cslens::analysis
