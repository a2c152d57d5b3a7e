#include "analysis/harmonic.hpp"

#include <Eigen/CholmodSupport>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "analysis/knn.hpp"

namespace cslens::analysis {

HarmonicSystem harmonic_system(const Points& lab, const Labeling& y, const Points& unl, const HarmonicOptions& opt) {
  check_count(lab, y, "label propagation");
  if (lab.cols() != unl.cols())
    throw std::invalid_argument("label propagation: labelled points have " + std::to_string(lab.cols()) +
                                " dimensions, unlabelled " + std::to_string(unl.cols()));
  const int L = static_cast<int>(lab.rows()), M = static_cast<int>(unl.rows()), n = L + M, K = y.k();
  if (opt.k < 1 || opt.k >= n)
    throw std::invalid_argument("label propagation: k = " + std::to_string(opt.k) + " neighbours need more than k = " +
                                std::to_string(opt.k) + " points, have " + std::to_string(n));
  Points all(n, lab.cols());  // (n, D) labelled first
  all << lab, unl;
  Neighbours nb = knn_self(all, opt.k);
  HarmonicSystem s;
  s.sigma = opt.sigma;
  if (s.sigma <= 0) {
    std::vector<double> d = nb.dist;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    s.sigma = d[d.size() / 2];
    if (s.sigma <= 0) s.sigma = 1.0;  // duplicates everywhere: any scale gives the same weights 1
  }
  // Symmetric Gaussian weights on the union of directed k-NN edges.
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < nb.k; ++r) {
      int j = nb.index[size_t(i) * nb.k + r];
      double w = std::exp(-nb.dist[size_t(i) * nb.k + r] * nb.dist[size_t(i) * nb.k + r] / (s.sigma * s.sigma));
      t.emplace_back(i, j, w), t.emplace_back(j, i, w);
    }
  SparseMatrix wd(n, n);
  wd.setFromTriplets(t.begin(), t.end(), [](double a, double) { return a; });  // an edge found twice: same w
  // Weights below 1e-8 (d > ~4.3 sigma) are no edges: were they kept, a point linked to the labelled ones
  // only through them would make Lap_uu numerically singular (its smallest eigenvalue ~ that weight).
  wd.prune(1e-8, 1.0);
  // Components holding a labelled point.
  std::vector<int> comp = connected_components(wd);
  std::vector<char> comp_has_label(n, 0);
  for (int i = 0; i < L; ++i) comp_has_label[comp[i]] = 1;
  s.reached.assign(M, 0);
  std::vector<int> pos(M, -1);  // unknown index of unlabelled point m
  for (int m = 0; m < M; ++m)
    if (comp_has_label[comp[L + m]]) s.reached[m] = 1, pos[m] = static_cast<int>(s.unknowns.size()), s.unknowns.push_back(m);
  const int U = static_cast<int>(s.unknowns.size());
  // Lap_uu = Deg_uu - W_uu and rhs = W_ul F_l.
  std::vector<Eigen::Triplet<double>> lt;
  s.rhs = Eigen::MatrixXd::Zero(U, K);
  for (int u = 0; u < U; ++u) {
    const int node = L + s.unknowns[u];
    double deg = 0;
    for (SparseMatrix::InnerIterator it(wd, node); it; ++it) {
      const int j = static_cast<int>(it.row());
      deg += it.value();
      if (j < L) s.rhs(u, y.codes[j]) += it.value();                     // W_ul F_l
      else if (pos[j - L] >= 0) lt.emplace_back(u, pos[j - L], -it.value());  // -W_uu
    }
    lt.emplace_back(u, u, deg);  // Deg_uu
  }
  s.lap_uu.resize(U, U);
  s.lap_uu.setFromTriplets(lt.begin(), lt.end());
  return s;
}

Eigen::MatrixXd solve_harmonic(const HarmonicSystem& s, LinearSolver solver) {
  if (s.lap_uu.rows() == 0) return Eigen::MatrixXd(0, s.rhs.cols());
  if (solver == LinearSolver::DenseReference) {
    Eigen::MatrixXd a = Eigen::MatrixXd(s.lap_uu);
    Eigen::LLT<Eigen::MatrixXd> llt(a);
    if (llt.info() != Eigen::Success) throw std::runtime_error("label propagation: dense Lap_uu is not SPD");
    return llt.solve(s.rhs);
  }
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt(s.lap_uu);
  if (llt.info() != Eigen::Success) throw std::runtime_error("label propagation: CHOLMOD could not factorise Lap_uu");
  Eigen::MatrixXd f = llt.solve(s.rhs);
  return f;
}

HarmonicResult harmonic_propagation(const Points& lab, const Labeling& y, const Points& unl, const HarmonicOptions& opt) {
  HarmonicSystem s = harmonic_system(lab, y, unl, opt);
  Eigen::MatrixXd fu = solve_harmonic(s, opt.solver);  // (U, K)
  HarmonicResult r;
  r.sigma = s.sigma;
  r.reached = s.reached;
  const int M = static_cast<int>(unl.rows()), K = y.k();
  r.distribution = Eigen::MatrixXd::Constant(M, K, K > 0 ? 1.0 / K : 0.0);
  for (size_t u = 0; u < s.unknowns.size(); ++u) r.distribution.row(s.unknowns[u]) = fu.row(u);
  return r;
}

}  // namespace cslens::analysis
