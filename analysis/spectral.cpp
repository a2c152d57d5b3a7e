#include "analysis/spectral.hpp"

#include <Eigen/CholmodSupport>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>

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

// y = (L_sym - sigma I)^-1 x with L_sym - sigma I = (1 - sigma) I - A factorised by CHOLMOD.
class CholmodShiftInvert {
 public:
  using Scalar = double;
  explicit CholmodShiftInvert(const SparseMatrix& a) : a_(a) {}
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
    Eigen::Map<Eigen::VectorXd>(y, a_.rows()) = llt_.solve(xin);
    ++solves;
  }
  mutable long solves = 0;

 private:
  const SparseMatrix& a_;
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
  EigenSolver solver = opt.solver;
  if (solver == EigenSolver::Auto) solver = N <= 2000 ? EigenSolver::ShiftInvert : EigenSolver::Lanczos;
  SpectralEmbedding out;
  out.solver_used = solver;
  Eigen::MatrixXd u;  // (N, K) eigenvectors of L_sym, ascending eigenvalues
  if (solver == EigenSolver::ShiftInvert) {
    if (!(opt.shift < 0)) throw std::invalid_argument("spectral: the shift must be negative (L_sym - sigma I SPD)");
    const Eigen::Index ncv = std::min<Eigen::Index>(N, std::max(2 * K + 1, 20));
    CholmodShiftInvert op(a);
    Spectra::SymEigsShiftSolver<CholmodShiftInvert> eigs(op, K, ncv, opt.shift);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestMagn, 1000, opt.tol, Spectra::SortRule::SmallestAlge);
    out.converged = eigs.info() == Spectra::CompInfo::Successful;
    if (!out.converged) throw std::runtime_error("spectral: shift-invert Lanczos did not converge");
    out.eigenvalues = eigs.eigenvalues();  // back-transformed: eigenvalues of L_sym
    u = eigs.eigenvectors();
    out.matrix_ops = op.solves;
  } else {
    const Eigen::Index ncv = std::min<Eigen::Index>(N, std::max(4 * K, 40));
    Spectra::SparseSymMatProd<double> op(a);
    Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> eigs(op, K, ncv);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestAlge, 100000, opt.tol, Spectra::SortRule::LargestAlge);
    out.converged = eigs.info() == Spectra::CompInfo::Successful;
    if (!out.converged) throw std::runtime_error("spectral: Lanczos did not converge");
    out.eigenvalues = 1.0 - eigs.eigenvalues().array();  // lambda(L_sym) = 1 - mu(A)
    u = eigs.eigenvectors();
    out.matrix_ops = eigs.num_operations();
  }
  // Ascending eigenvalues of L_sym.
  std::vector<int> order(K);
  for (int j = 0; j < K; ++j) order[j] = j;
  std::stable_sort(order.begin(), order.end(), [&](int p, int q) { return out.eigenvalues(p) < out.eigenvalues(q); });
  Eigen::VectorXd ev(K);
  out.embedding.resize(N, K);
  for (int j = 0; j < K; ++j) {
    ev(j) = out.eigenvalues(order[j]);
    Eigen::VectorXd v = u.col(order[j]).cwiseQuotient(sqrt_deg);  // D^-1/2 u
    Eigen::Index m = 0;
    for (Eigen::Index i = 1; i < N; ++i) if (std::abs(v(i)) > std::abs(v(m))) m = i;
    if (v(m) < 0) v = -v;  // deterministic sign: largest |entry| positive
    out.embedding.col(j) = v;
  }
  out.eigenvalues = ev;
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
