// Principal component analysis, defined exactly as scikit-learn's PCA(svd_solver="full").
//
// Dimension legend:  N = training points, D = dimensions, C = min(N, D) components, M = new points.
//   mean                      (D)     training mean
//   components                (C, D)  one unit-norm principal axis per row, by decreasing variance
//   explained_variance        (C)     s_c^2 / (N - 1)   (s = singular values of the centred data)
//   explained_variance_ratio  (C)     explained_variance / sum over ALL C components
//   scores = (x - mean) components^T  (M, C), divided by sqrt(explained_variance) when whitening
// Computed from the thin SVD of the centred data, or from the eigendecomposition of the covariance
// (D x D, one pass over the data) when N >= 10 D; both give the same axes up to rounding.
// Sign of each axis (an SVD leaves it free):
//   SignRule::Component  the entry of largest magnitude of each component is positive
//                        (scikit-learn >= 1.5, svd_flip(u_based_decision=False))
//   SignRule::Legacy     the training score of largest magnitude on each component is positive
//                        (scikit-learn < 1.5, svd_flip on U; Debian 12 ships 1.2)
// Ties go to the first index, as numpy.argmax.
#pragma once
#include <string>
#include <vector>

#include "analysis/types.hpp"

namespace cslens::analysis {

enum class SignRule { Component, Legacy };
enum class Whiten { No, Yes };

SignRule parse_sign_rule(const std::string& s);  // "component" (default) | "legacy"

struct Pca {
  Eigen::RowVectorXd mean;                   // (D)
  Eigen::MatrixXd components;                // (C, D)
  Eigen::VectorXd explained_variance;        // (C)
  Eigen::VectorXd explained_variance_ratio;  // (C)
  Eigen::VectorXd singular_values;           // (C)
  int n_samples = 0;
  Whiten whiten = Whiten::No;

  int dim() const { return static_cast<int>(mean.size()); }
  int n_components() const { return static_cast<int>(components.rows()); }
  // Scores of any points (training or new) on all C components: (M, C).
  Points transform(const Points& x) const;
};

// Throws std::invalid_argument for N < 2 or D < 1. Check finiteness before (check_finite).
Pca fit_pca(const Points& x, SignRule sign = SignRule::Component, Whiten whiten = Whiten::No);

// "1,4,6" -> {0, 3, 5}; throws std::invalid_argument naming a number outside 1..C or a bad token.
std::vector<int> parse_components(const std::string& list, int n_components);
// Columns `idx` (0-based) of scores: (M, |idx|).
Points select_columns(const Points& scores, const std::vector<int>& idx);

}  // namespace cslens::analysis
