// Sparse k-nearest-neighbour graphs over points.
//
// Dimension legend:  N = points, k = neighbours counted as scikit-learn's kneighbors_graph
// (include_self=True): the point itself plus its k - 1 nearest others.
//   connectivity C_ij = 1 if j is among the k - 1 nearest others of i
//   affinity     W = (C + C^T) / 2, zero diagonal    (SpectralClustering(affinity="nearest_neighbors"),
//                whose Laplacian ignores the self-loops)
//   normalised adjacency  A = D^-1/2 W D^-1/2,  D = diag(sum_j W_ij); L_sym = I - A
#pragma once
#include <Eigen/Sparse>

#include "analysis/knn.hpp"
#include "analysis/types.hpp"

namespace cslens::analysis {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, int indices

// (N, N) symmetric, entries in {0.5, 1}; throws std::invalid_argument for k < 2 or k > N.
SparseMatrix knn_affinity(const Points& x, int k);
SparseMatrix knn_affinity(const Neighbours& nb, int n);  // from precomputed k - 1 others per point

// A = D^-1/2 W D^-1/2 and sqrt_degree (N) = sqrt(D_ii) (1 for an isolated point).
SparseMatrix normalized_adjacency(const SparseMatrix& w, Eigen::VectorXd& sqrt_degree);

// Connected components: (N) component id of each node, ids 0.. in order of first node.
std::vector<int> connected_components(const SparseMatrix& w, int* n_components = nullptr);

}  // namespace cslens::analysis
