// Cluster spread: centroid and regularised covariance of each cluster, Mahalanobis distances, and
// whether a point lies inside the spread.
//
// Dimension legend:  N = trained points, D = dimensions, K = clusters, n_c = points in cluster c.
//   S_c = sample covariance of cluster c (denominator n_c - 1; 0 for n_c = 1)
//   Regularisation (shrinkage towards a sphere of the same total variance, which keeps S_c
//   invertible when n_c <= D, the usual case for a few tasks in a Cs space):
//     Sigma_c = (1 - alpha_c) S_c + alpha_c (tr S_c / D) I,   alpha_c = D / (n_c + D)
//   When tr S_c = 0 (a single point, or identical points) the pooled within-cluster covariance
//   (denominator N - K) takes its place with alpha = D / (N - K + D); when that too is 0,
//   Sigma = I (the distance is Euclidean). Every cluster's covariance kind is reported.
//   Mahalanobis d_M(q, c) = sqrt((q - mu_c)^T Sigma_c^-1 (q - mu_c))
//   inside the spread: d_M^2 <= chi2 quantile (D degrees of freedom, default level 0.95), the region
//   holding that share of a Gaussian cluster.
#pragma once
#include <string>
#include <vector>

#include "analysis/types.hpp"

namespace cslens::analysis {

struct ClusterSpread {
  std::string name;
  int size = 0;
  Eigen::RowVectorXd centroid;   // (D)
  Eigen::MatrixXd covariance;    // (D, D) regularised Sigma_c
  Eigen::MatrixXd precision;     // (D, D) Sigma_c^-1
  double alpha = 0;              // shrinkage weight used
  std::string kind;              // "cluster", "pooled" or "identity"
};

struct SpreadModel {
  std::vector<ClusterSpread> clusters;  // (K)
  double level = 0.95;
  double threshold = 0;                 // chi2 quantile: inside when d_M^2 <= threshold
  double mahalanobis(const Eigen::RowVectorXd& q, int c) const;
};

// Throws std::invalid_argument on a count mismatch or level outside (0, 1).
SpreadModel fit_spread(const Points& x, const Labeling& clusters, double level = 0.95);

}  // namespace cslens::analysis
