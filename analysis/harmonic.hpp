// Harmonic label propagation (Zhu, Ghahramani and Lafferty 2003) from labelled to unlabelled points.
//
// Dimension legend:  L = labelled points, M = unlabelled points, n = L + M, K = labels, k = neighbours.
//   Graph over all n points: i ~ j when j is among the k nearest others of i or i among those of j,
//   w_ij = exp(-||x_i - x_j||^2 / sigma^2), sigma = median k-NN distance unless given.
//   Laplacian Lap = Deg - W, split into labelled (l) and unlabelled (u) blocks.
//   Harmonic solution: Lap_uu F_u = W_ul F_l,  F_l (L, K) one-hot labels, F_u (M, K) distributions.
//   Lap_uu is SPD when every unlabelled point is connected to some labelled one; it is factorised
//   by CHOLMOD (sparse supernodal LLT). Each row of F_u sums to 1 (harmonic mean of neighbours).
//   Unlabelled points in a graph component without any labelled point are "not reached": they are
//   left out of the system and get the uniform distribution. An edge whose weight underflows to 0
//   (length above ~26 sigma) is no edge, so a point that far from all its neighbours is not reached.
#pragma once
#include <vector>

#include "analysis/graph.hpp"
#include "analysis/types.hpp"

namespace cslens::analysis {

enum class LinearSolver { Cholmod, DenseReference };

struct HarmonicOptions {
  int k = 5;
  double sigma = 0;  // <= 0: median k-NN distance
  LinearSolver solver = LinearSolver::Cholmod;
};

struct HarmonicResult {
  Eigen::MatrixXd distribution;  // (M, K) rows over y.names
  std::vector<char> reached;     // (M) 1 when connected to a labelled point
  double sigma = 0;
};

// The linear system alone, for tests: Lap_uu (M', M') sparse and W_ul F_l (M', K).
struct HarmonicSystem {
  SparseMatrix lap_uu;
  Eigen::MatrixXd rhs;
  std::vector<int> unknowns;  // (M') positions 0..M-1 of the reached unlabelled points
  std::vector<char> reached;  // (M)
  double sigma = 0;
};

HarmonicSystem harmonic_system(const Points& labelled, const Labeling& y, const Points& unlabelled,
                               const HarmonicOptions& opt);
Eigen::MatrixXd solve_harmonic(const HarmonicSystem& s, LinearSolver solver);  // (M', K)

// Throws std::invalid_argument on count or dimension mismatch, k < 1, or k >= L + M.
HarmonicResult harmonic_propagation(const Points& labelled, const Labeling& y, const Points& unlabelled,
                                    const HarmonicOptions& opt);

}  // namespace cslens::analysis
