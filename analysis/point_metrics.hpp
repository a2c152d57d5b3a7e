// Internal cluster-quality metrics of points with a labelling (scikit-learn 1.2 definitions).
//
// Dimension legend:  N = points, D = dimensions, K = labels present (2 <= K <= N - 1 required).
//   silhouette s_i = (b_i - a_i) / max(a_i, b_i), a_i = mean distance to the other points of its
//       cluster, b_i = smallest mean distance to the points of another cluster; s_i = 0 in a
//       cluster of one. Exact: mean over all i, O(N^2 D) time, O(N K) memory.
//       Sampled: mean of s_i over `sample` points drawn without replacement, each s_i still exact
//       (against all N points): an unbiased estimate of the exact score in O(sample N D).
//   Davies-Bouldin = mean_k max_{l != k} (S_k + S_l) / ||c_k - c_l||,  S_k = mean ||x - c_k|| in k
//       (0 when all S_k or all centroid distances are 0, as scikit-learn)
//   Calinski-Harabasz = [sum_k n_k ||c_k - c||^2 / (K - 1)] / [sum_i ||x_i - c_{y_i}||^2 / (N - K)]
//       (1 when the within-cluster dispersion is 0)
// Caller mistakes (label count, K outside 2..N-1) throw std::invalid_argument.
#pragma once
#include <cstdint>
#include <vector>

#include "analysis/types.hpp"

namespace cslens::analysis {

std::vector<double> silhouette_samples(const Points& x, const Labeling& y);  // (N)
double silhouette(const Points& x, const Labeling& y);
double silhouette_sampled(const Points& x, const Labeling& y, int sample, uint64_t seed);
// Exact up to `exact_max` points, else silhouette_sampled with `sample` points; *sampled_out
// receives the sample size used (0 when exact).
inline constexpr int kSilhouetteExactMax = 20000, kSilhouetteSample = 5000;
double silhouette_auto(const Points& x, const Labeling& y, int sample = kSilhouetteSample, uint64_t seed = 0,
                       int exact_max = kSilhouetteExactMax, int* sampled_out = nullptr);
double davies_bouldin(const Points& x, const Labeling& y);
double calinski_harabasz(const Points& x, const Labeling& y);

// Throws unless 2 <= K <= N - 1 (K = labels present), naming the metric.
void check_label_range(const Points& x, const Labeling& y, const char* metric);

}  // namespace cslens::analysis
