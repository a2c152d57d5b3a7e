// Ward agglomerative clustering with its merge tree (scipy.cluster.hierarchy.linkage(method="ward")).
//
// Dimension legend:  N = points, D = dimensions, K = clusters after cutting the tree.
// Clusters are kept as (size, centroid); merging A and B raises the within-cluster sum of squares by
//   dSSE = |A||B| / (|A| + |B|) * ||c_A - c_B||^2,   merge height = sqrt(2 dSSE)
// (for two single points the height is their Euclidean distance, as scipy). The nearest-neighbour
// chain algorithm finds the same merges as the greedy rule in O(N^2 D) time and O(N D) memory.
// Linkage rows, sorted by height: (id_a, id_b, height, size) with id < N an original point and
// id = N + i the cluster made by row i, id_a < id_b (scipy's layout, ready for a dendrogram).
#pragma once
#include <vector>

#include "analysis/types.hpp"

namespace cslens::analysis {

struct Merge {
  int a, b;       // cluster ids, a < b
  double height;  // sqrt(2 dSSE)
  int size;       // points in the merged cluster
};

struct WardTree {
  int n = 0;
  std::vector<Merge> merges;  // (N - 1) sorted by height
  // Labels 0..K-1 after undoing the last K - 1 merges, numbered by first point (throws for K outside 1..N).
  std::vector<int> cut(int k) const;
};

WardTree ward_tree(const Points& x);  // throws std::invalid_argument for N < 1

}  // namespace cslens::analysis
