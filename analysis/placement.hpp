// Placement of recognised points in a trained latent space.
//
// Dimension legend:  N = trained points, M = recognised points, D = dimensions of the space the
// caller chose (e.g. all PCA scores, or PC1, PC4, PC6), K = clusters, F = factors.
// For each recognised point q:
//   nearest      the k nearest trained points and their Euclidean distances
//   cluster      the cluster whose centroid is nearest (Euclidean), the Mahalanobis distance to it
//                under the cluster's regularised covariance and inside = d_M^2 <= chi2 quantile
//                (spread.hpp says how the covariance is regularised)
//   factors      per factor, the harmonic label distribution (harmonic.hpp) over that factor's labels
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "analysis/harmonic.hpp"
#include "analysis/spread.hpp"
#include "analysis/types.hpp"

namespace cslens::analysis {

struct PlaceOptions {
  int k_nearest = 3;
  double level = 0.95;
  HarmonicOptions harmonic;
};

struct FactorDistribution {
  std::string factor;
  std::vector<std::string> labels;  // (K_f)
  std::vector<double> p;            // (K_f) sums to 1
  bool reached = true;
  std::string most_likely;
};

struct Placed {
  std::vector<int> nearest;          // (k) trained indices
  std::vector<double> nearest_dist;  // (k)
  int cluster = -1;                  // index into SpreadModel::clusters
  double centroid_distance = 0;      // Euclidean
  double mahalanobis = 0;
  bool inside = false;
  std::vector<FactorDistribution> factors;  // (F)
};

struct PlacementResult {
  SpreadModel spread;
  std::vector<Placed> points;  // (M)
  double harmonic_sigma = 0;   // of the last factor's graph (the same graph for all factors)
};

using NamedLabeling = std::pair<std::string, Labeling>;

// Throws std::invalid_argument on dimension or count mismatches, k_nearest outside 1..N.
PlacementResult place(const Points& trained, const Points& recognised, const Labeling& clusters,
                      const std::vector<NamedLabeling>& factors, const PlaceOptions& opt);

}  // namespace cslens::analysis
