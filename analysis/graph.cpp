#include "analysis/graph.hpp"

#include <stdexcept>
#include <string>

namespace cslens::analysis {

SparseMatrix knn_affinity(const Neighbours& nb, int n) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(size_t(n) * nb.k * 2);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < nb.k; ++r) {
      int j = nb.index[size_t(i) * nb.k + r];
      if (j == i) continue;
      t.emplace_back(i, j, 0.5);  // (C + C^T) / 2: duplicates are summed
      t.emplace_back(j, i, 0.5);
    }
  SparseMatrix w(n, n);
  w.setFromTriplets(t.begin(), t.end());
  return w;
}

SparseMatrix knn_affinity(const Points& x, int k) {
  if (k < 2 || k > x.rows())
    throw std::invalid_argument("k-NN graph: " + std::to_string(k) +
                                " neighbours (self included) asked for " + std::to_string(x.rows()) +
                                " points; need 2 <= k <= N");
  return knn_affinity(knn_self(x, k - 1), static_cast<int>(x.rows()));
}

SparseMatrix normalized_adjacency(const SparseMatrix& w, Eigen::VectorXd& sqrt_degree) {
  const Eigen::Index n = w.rows();
  sqrt_degree.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = 0;
    for (SparseMatrix::InnerIterator it(w, j); it; ++it) if (it.row() != j) d += it.value();
    sqrt_degree(j) = d > 0 ? std::sqrt(d) : 1.0;
  }
  SparseMatrix a = w;
  for (Eigen::Index j = 0; j < n; ++j)
    for (SparseMatrix::InnerIterator it(a, j); it; ++it)
      it.valueRef() = it.row() == j ? 0.0 : it.value() / (sqrt_degree(it.row()) * sqrt_degree(j));  // w_ij / sqrt(d_i d_j)
  a.prune(0.0);
  return a;
}

std::vector<int> connected_components(const SparseMatrix& w, int* n_components) {
  const Eigen::Index n = w.rows();
  std::vector<int> comp(n, -1), stack;
  int nc = 0;
  for (Eigen::Index s = 0; s < n; ++s) {
    if (comp[s] >= 0) continue;
    comp[s] = nc;
    stack.push_back(static_cast<int>(s));
    while (!stack.empty()) {
      int v = stack.back();
      stack.pop_back();
      for (SparseMatrix::InnerIterator it(w, v); it; ++it)  // symmetric: column v lists v's neighbours
        if (comp[it.row()] < 0) comp[it.row()] = nc, stack.push_back(static_cast<int>(it.row()));
    }
    ++nc;
  }
  if (n_components) *n_components = nc;
  return comp;
}

}  // namespace cslens::analysis
