#include "analysis/spectral.hpp"

#include <Eigen/CholmodSupport>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>

#include <algorithm>
#include <stdexcept>

#include "analysis/kmeans.hpp"

namespace cslens::analysis {

EigenSolver parse_eigen_solver(const std::string& s) {
  if (s == "auto") return EigenSolver::Auto;
  if (s == "lanczos") return EigenSolver::Lanczos;
  if (s == "shift-invert") return EigenSolver::ShiftInvert;
  throw std::invalid_argument("unknown eigen-solver '" + s + "' (use auto, lanczos or shift-invert)");
}

namespace {

// Null space of L_sym: one unit vector per connected component, D^1/2 1_component / norm.
// (N, c); eigenvalue 0 each.
Eigen::MatrixXd null_basis(const SparseMatrix& w, const Eigen::VectorXd& sqrt_deg) {
  int nc = 0;
  std::vector<int> comp = connected_components(w, &nc);
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(w.rows(), nc);
  for (Eigen::Index i = 0; i < w.rows(); ++i) u(i, comp[i]) = sqrt_deg(i);
  for (int c = 0; c < nc; ++c) u.col(c).normalize();
  return u;
}

// y = (A - 2 U0 U0^T) x: A with its eigenvalue-1 space (the null space of L_sym) moved to -1, the
// bottom of A's spectrum, so that Lanczos for the largest eigenvalues finds the next ones.
class DeflatedProd {
 public:
  using Scalar = double;
  DeflatedProd(const SparseMatrix& a, const Eigen::MatrixXd& u0) : a_(a), u0_(u0) {}
  Eigen::Index rows() const { return a_.rows(); }
  Eigen::Index cols() const { return a_.cols(); }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<const Eigen::VectorXd> xin(x, a_.rows());
    Eigen::Map<Eigen::VectorXd>(y, a_.rows()) = a_ * xin - 2.0 * (u0_ * (u0_.transpose() * xin));
    ++products;
  }
  mutable long products = 0;

 private:
  const SparseMatrix& a_;
  const Eigen::MatrixXd& u0_;
};

// y = P (L_sym - sigma I)^-1 P x, P = I - U0 U0^T, with L_sym - sigma I = (1 - sigma) I - A factorised
// by CHOLMOD. The null space maps to 0; the rest keeps 1 / (lambda - sigma) > 0.
class DeflatedShiftInvert {
 public:
  using Scalar = double;
  DeflatedShiftInvert(const SparseMatrix& a, const Eigen::MatrixXd& u0) : a_(a), u0_(u0) {}
  Eigen::Index rows() const { return a_.rows(); }
  Eigen::Index cols() const { return a_.cols(); }
  void set_shift(double sigma) {
    SparseMatrix id(a_.rows(), a_.cols());
    id.setIdentity();
    SparseMatrix m = (1.0 - sigma) * id - a_;  // L_sym - sigma I, SPD for sigma < 0
    llt_.compute(m);
    if (llt_.info() != Eigen::Success)
      throw std::runtime_error("spectral: CHOLMOD could not factorise L_sym - sigma I (sigma = " +
                               std::to_string(sigma) + "); use the Lanczos solver");
  }
  void perform_op(const double* x, double* y) const {
    Eigen::Map<const Eigen::VectorXd> xin(x, a_.rows());
    Eigen::VectorXd px = xin - u0_ * (u0_.transpose() * xin);
    Eigen::VectorXd z = llt_.solve(px);
    Eigen::Map<Eigen::VectorXd>(y, a_.rows()) = z - u0_ * (u0_.transpose() * z);
    ++solves;
  }
  mutable long solves = 0;

 private:
  const SparseMatrix& a_;
  const Eigen::MatrixXd& u0_;
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt_;
};

}  // namespace

SpectralEmbedding spectral_embedding(const SparseMatrix& w, const SpectralOptions& opt) {
  const Eigen::Index N = w.rows();
  const int K = opt.k;
  if (K < 1 || K >= N)
    throw std::invalid_argument("spectral: k = " + std::to_string(K) + " clusters need at least k + 1 = " +
                                std::to_string(K + 1) + " points, got " + std::to_string(N));
  Eigen::VectorXd sqrt_deg;  // (N)
  SparseMatrix a = normalized_adjacency(w, sqrt_deg);
  const Eigen::MatrixXd u0 = null_basis(w, sqrt_deg);  // (N, c)
  const int c = static_cast<int>(u0.cols());
  EigenSolver solver = opt.solver;
  if (solver == EigenSolver::Auto) solver = N <= 2000 ? EigenSolver::ShiftInvert : EigenSolver::Lanczos;
  SpectralEmbedding out;
  out.solver_used = solver;
  out.converged = true;
  const int nev = K - c;       // eigenvectors still to find beyond the null space
  Eigen::MatrixXd v;           // (N, nev) next eigenvectors of L_sym
  Eigen::VectorXd lambda;      // (nev) their eigenvalues
  if (nev > 0 && solver == EigenSolver::ShiftInvert) {
    if (!(opt.shift < 0)) throw std::invalid_argument("spectral: the shift must be negative (L_sym - sigma I SPD)");
    const Eigen::Index ncv = std::min<Eigen::Index>(N, std::max(2 * nev + 1, 20));
    DeflatedShiftInvert op(a, u0);
    Spectra::SymEigsShiftSolver<DeflatedShiftInvert> eigs(op, nev, ncv, opt.shift);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 1000, opt.tol, Spectra::SortRule::SmallestAlge);
    out.converged = eigs.info() == Spectra::CompInfo::Successful;
    if (!out.converged) throw std::runtime_error("spectral: shift-invert Lanczos did not converge");
    lambda = eigs.eigenvalues();  // back-transformed: eigenvalues of L_sym
    v = eigs.eigenvectors();
    out.matrix_ops = op.solves;
  } else if (nev > 0) {
    const Eigen::Index ncv = std::min<Eigen::Index>(N, std::max(4 * nev, 40));
    DeflatedProd op(a, u0);
    Spectra::SymEigsSolver<DeflatedProd> eigs(op, nev, ncv);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestAlge, 100000, opt.tol, Spectra::SortRule::LargestAlge);
    out.converged = eigs.info() == Spectra::CompInfo::Successful;
    if (!out.converged) throw std::runtime_error("spectral: Lanczos did not converge");
    lambda = 1.0 - eigs.eigenvalues().array();  // lambda(L_sym) = 1 - mu(A)
    v = eigs.eigenvectors();
    out.matrix_ops = op.products;
  }
  // Null space first, then the found eigenvectors by ascending eigenvalue.
  std::vector<int> order(std::max(nev, 0));
  for (int j = 0; j < nev; ++j) order[j] = j;
  std::stable_sort(order.begin(), order.end(), [&](int p, int q) { return lambda(p) < lambda(q); });
  const int cols = std::max(K, c);
  Eigen::MatrixXd u(N, cols);  // (N, cols) eigenvectors of L_sym
  out.eigenvalues = Eigen::VectorXd::Zero(cols);
  u.leftCols(c) = u0;
  for (int j = 0; j < nev; ++j) {
    u.col(c + j) = v.col(order[j]);
    out.eigenvalues(c + j) = lambda(order[j]);
  }
  out.embedding.resize(N, cols);
  for (int j = 0; j < cols; ++j) {
    Eigen::VectorXd e = u.col(j).cwiseQuotient(sqrt_deg);  // D^-1/2 u
    Eigen::Index m = 0;
    for (Eigen::Index i = 1; i < N; ++i) if (std::abs(e(i)) > std::abs(e(m))) m = i;
    if (e(m) < 0) e = -e;  // deterministic sign: largest |entry| positive
    out.embedding.col(j) = e;
  }
  return out;
}

SpectralResult spectral_clustering(const Points& x, const SpectralOptions& opt) {
  if (opt.k < 1 || opt.k >= x.rows())
    throw std::invalid_argument("spectral: k = " + std::to_string(opt.k) + " clusters need more than k points, got " +
                                std::to_string(x.rows()));
  const int nn = std::min<int>(opt.n_neighbors, static_cast<int>(x.rows()));
  SparseMatrix w = knn_affinity(x, nn);
  SpectralResult r;
  connected_components(w, &r.graph_components);
  r.spectral = spectral_embedding(w, opt);
  KMeansOptions ko;
  ko.k = opt.k;
  ko.n_init = opt.n_init;
  ko.seed = opt.seed;
  KMeansResult km = kmeans(r.spectral.embedding, ko);
  r.labels = std::move(km.labels);
  r.kmeans_inertia = km.inertia;
  return r;
}

}  // namespace cslens::analysis
