// Exact k nearest neighbours (Euclidean) with a k-d tree, and a brute-force reference beside it.
//
// Dimension legend:  N = data points, D = dimensions, M = queries, k = neighbours per query.
// The tree splits on the dimension of largest spread at its median until leaves hold <= 16 points;
// a query descends to the nearer side first and visits the farther side only while the splitting
// plane is closer than the current k-th distance. Memory O(N + M k); nothing is O(N^2).
// Neighbours come sorted by (distance, index), so ties resolve the same way in both versions.
#pragma once
#include <vector>

#include "analysis/types.hpp"

namespace cslens::analysis {

struct Neighbours {
  int k = 0;
  std::vector<int> index;     // (M, k) row-major
  std::vector<double> dist;   // (M, k) Euclidean distances, ascending within a row
};

class KdTree {
 public:
  explicit KdTree(const Points& data);  // keeps a reference: `data` must outlive the tree
  // k nearest data points of q (D values); `exclude` (a data index) is skipped, -1 for none.
  void query(const double* q, int k, int exclude, int* idx, double* dist) const;

 private:
  struct Node {
    int begin, end;       // range in order_
    int dim = -1;         // split dimension, -1 for a leaf
    double split = 0;
    int left = -1, right = -1;
  };
  int build(int begin, int end);
  const Points& x_;
  std::vector<int> order_;  // (N) point indices, grouped by node
  std::vector<Node> nodes_;
};

// Queries (M, D) against data (N, D). Throws std::invalid_argument for k < 1 or k > N.
Neighbours knn(const Points& data, const Points& queries, int k);
Neighbours knn_brute(const Points& data, const Points& queries, int k);
// Each data point's k nearest OTHER data points (k <= N - 1).
Neighbours knn_self(const Points& data, int k);
Neighbours knn_self_brute(const Points& data, int k);

}  // namespace cslens::analysis
