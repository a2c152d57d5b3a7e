// Spectral clustering on a symmetric k-NN graph, as scikit-learn's
// SpectralClustering(affinity="nearest_neighbors", assign_labels="kmeans").
//
// Dimension legend:  N = points, K = clusters (= eigenvectors used), k = neighbours (self included).
//   W (N, N) sparse affinity (graph.hpp), L_sym = I - D^-1/2 W D^-1/2 (normalised Laplacian)
//   U (N, K) eigenvectors of the K smallest eigenvalues of L_sym. The null space (eigenvalue 0,
//       one vector D^1/2 1_component per connected component c of the graph) is known exactly and
//       deflated; only the next K - c eigenvectors are computed, so a disconnected graph (e.g. tasks
//       that form separate groups) does not ask a Krylov solver for a repeated eigenvalue. When
//       c >= K the embedding is the c component vectors.
//   embedding (N, max(K, c)) = D^-1/2 U, each column's entry of largest magnitude made positive
//   labels = k-means (n_init, seed) on the embedding rows
// Eigen-solvers (Spectra, restarted Lanczos):
//   Lanczos      largest eigenvalues of A = D^-1/2 W D^-1/2 (1 - eigenvalue of L_sym), products
//                with the sparse A only: O(nnz) memory and time per step
//   ShiftInvert  eigenvalues of L_sym nearest a shift sigma < 0 through y = (L_sym - sigma I)^-1 x,
//                the SPD matrix factorised once by CHOLMOD (supernodal LLT); few steps, but the
//                factor fills in on graphs of high intrinsic dimension
//   Auto         ShiftInvert up to 2,000 points, Lanczos beyond (measured: at 5,000 and 20,000
//                6-D points Lanczos took 1.4 s and 3.0 s, shift-invert 2.0 s and 8.6 s)
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/graph.hpp"
#include "analysis/types.hpp"

namespace cslens::analysis {

enum class EigenSolver { Auto, Lanczos, ShiftInvert };
EigenSolver parse_eigen_solver(const std::string& s);  // "auto" | "lanczos" | "shift-invert"

struct SpectralOptions {
  int k = 8;
  int n_neighbors = 10;
  int n_init = 10;
  uint64_t seed = 0;
  EigenSolver solver = EigenSolver::Auto;
  double shift = -1e-3;  // sigma for ShiftInvert
  double tol = 1e-10;    // Spectra's relative tolerance on the Ritz values
};

struct SpectralEmbedding {
  Points embedding;                 // (N, max(K, c))
  Eigen::VectorXd eigenvalues;      // (max(K, c)) of L_sym, ascending (c zeros first)
  EigenSolver solver_used = EigenSolver::Lanczos;
  bool converged = false;
  long matrix_ops = 0;              // products (Lanczos) or solves (ShiftInvert)
};

struct SpectralResult {
  std::vector<int> labels;  // (N)
  SpectralEmbedding spectral;
  double kmeans_inertia = 0;
  int graph_components = 0;  // connected components of the k-NN graph
};

// Spectral embedding of a given affinity (N, N); throws std::invalid_argument for K >= N.
// Throws std::runtime_error when CHOLMOD cannot factorise or the eigen-solver does not converge.
SpectralEmbedding spectral_embedding(const SparseMatrix& w, const SpectralOptions& opt);
SpectralResult spectral_clustering(const Points& x, const SpectralOptions& opt);

}  // namespace cslens::analysis
