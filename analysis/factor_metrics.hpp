// How well a space separates one labelled factor (tool, object, action, effect, ...).
//
// Dimension legend:  N = points, D = dimensions, K = labels of the factor.
//   silhouette      silhouette of the points labelled by the factor (point_metrics.hpp), exact up
//                   to 20,000 points, else the mean over 5,000 sampled points (silhouette_auto);
//                   absent when K < 2 or K > N - 1
//   loo_accuracy    leave-one-out nearest-centroid accuracy: point i is assigned to the nearest of
//                   the K class means computed without i, c_l^(-i) = (n_l c_l - x_i) / (n_l - 1);
//                   a class of one point has no mean without it, so that point counts as wrong.
//                   Ties go to the lowest label code.
//   majority        fraction of the largest class: the accuracy of always guessing it
#pragma once
#include <string>

#include "analysis/types.hpp"

namespace cslens::analysis {

struct FactorSeparation {
  std::string factor;
  int n_labels = 0;
  bool has_silhouette = false;
  double silhouette = 0;
  int silhouette_sampled = 0;  // sample size, 0 when exact
  double loo_accuracy = 0;
  double majority = 0;
};

double loo_nearest_centroid_accuracy(const Points& x, const Labeling& y);
FactorSeparation factor_separation(const Points& x, const Labeling& y, const std::string& factor);

}  // namespace cslens::analysis
