// k-means as scikit-learn's KMeans(algorithm="lloyd", init="k-means++").
//
// Dimension legend:  N = points, D = dimensions, K = clusters.
// Seeding: greedy k-means++ — the first centre uniformly at random; each next centre is the best
//   (lowest total potential) of 2 + floor(ln K) candidates drawn with probability ∝ D(x)^2.
// Lloyd iterations: assign to the nearest centre, move centres to their means. Stops when no label
//   changes, or when sum_k ||c_k(new) - c_k(old)||^2 <= tol * mean_d var(x_d) (scikit-learn's
//   relative tolerance), or after max_iter; then labels are recomputed for the final centres.
// An emptied cluster is moved onto the point farthest from its centre (as scikit-learn does).
// The run of lowest inertia = sum_i ||x_i - c_{label_i}||^2 among n_init seeds is returned.
#pragma once
#include <cstdint>
#include <vector>

#include "analysis/types.hpp"

namespace cslens::analysis {

struct KMeansOptions {
  int k = 8;
  int n_init = 10;
  int max_iter = 300;
  double tol = 1e-4;
  uint64_t seed = 0;
};

struct KMeansResult {
  std::vector<int> labels;   // (N)
  Points centers;            // (K, D)
  double inertia = 0;        // sum of squared distances to the assigned centre
  int n_iter = 0;            // iterations of the returned run
  bool converged = false;    // false when the returned run stopped at max_iter
  std::vector<double> inertia_history;  // (n_iter + 1) inertia after each assignment, best run
};

// Throws std::invalid_argument when k < 1, k > N, n_init < 1 or max_iter < 1.
KMeansResult kmeans(const Points& x, const KMeansOptions& opt);

// Greedy k-means++ seeding alone (exposed for tests): (K, D) initial centres.
Points kmeans_plus_plus(const Points& x, int k, uint64_t seed);

// Nearest centre of each point and the squared distance to it.
void assign_nearest(const Points& x, const Points& centers, std::vector<int>& labels,
                    std::vector<double>& dist2);

}  // namespace cslens::analysis
