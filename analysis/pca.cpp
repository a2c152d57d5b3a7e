#include "analysis/pca.hpp"

#include <sstream>
#include <stdexcept>

namespace cslens::analysis {

SignRule parse_sign_rule(const std::string& s) {
  if (s == "component" || s == "default" || s.empty()) return SignRule::Component;
  if (s == "legacy") return SignRule::Legacy;
  throw std::invalid_argument("unknown sign rule '" + s + "' (use 'component' or 'legacy')");
}

namespace {

// Index of the entry of largest magnitude; first one on ties (numpy.argmax).
template <class V>
Eigen::Index argmax_abs(const V& v) {
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < v.size(); ++i)
    if (std::abs(v(i)) > std::abs(v(best))) best = i;
  return best;
}

}  // namespace

Pca fit_pca(const Points& x, SignRule sign, Whiten whiten) {
  const Eigen::Index N = x.rows(), D = x.cols();
  if (N < 2) throw std::invalid_argument("PCA needs at least 2 points, got " + std::to_string(N));
  if (D < 1) throw std::invalid_argument("PCA needs at least 1 dimension");
  const Eigen::Index C = std::min(N, D);
  Pca p;
  p.n_samples = static_cast<int>(N);
  p.whiten = whiten;
  p.mean = x.colwise().mean();                       // (D)
  Eigen::MatrixXd V;                                 // (D, C) axes as columns
  Eigen::VectorXd s;                                 // (C) singular values
  if (N >= 10 * D) {
    // Covariance route: S = Xc^T Xc, eigenvalues = s^2.
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(D, D);  // (D, D)
    const Eigen::Index block = 65536;
    for (Eigen::Index r0 = 0; r0 < N; r0 += block) {
      Eigen::Index nr = std::min(block, N - r0);
      Eigen::MatrixXd xc = x.middleRows(r0, nr).rowwise() - p.mean;  // (nr, D)
      S.selfadjointView<Eigen::Lower>().rankUpdate(xc.transpose());  // S += xc^T xc
    }
    S = S.selfadjointView<Eigen::Lower>();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
    // Ascending -> descending.
    V = eig.eigenvectors().rowwise().reverse();
    s = eig.eigenvalues().reverse().cwiseMax(0.0).cwiseSqrt();
  } else {
    Eigen::MatrixXd xc = x.rowwise() - p.mean;  // (N, D)
    Eigen::BDCSVD<Eigen::MatrixXd> svd(xc, Eigen::ComputeThinV);
    V = svd.matrixV().leftCols(C);
    s = svd.singularValues().head(C);
  }
  p.components = V.transpose();                                  // (C, D)
  p.singular_values = s;
  p.explained_variance = s.array().square() / double(N - 1);    // s^2 / (N-1)
  double total = p.explained_variance.sum();
  p.explained_variance_ratio =
      total > 0 ? Eigen::VectorXd(p.explained_variance / total) : Eigen::VectorXd::Zero(C);

  // Sign of each axis.
  if (sign == SignRule::Component) {
    for (Eigen::Index c = 0; c < C; ++c) {
      auto row = p.components.row(c);
      if (row(argmax_abs(row)) < 0) row *= -1.0;
    }
  } else {
    // Largest |score| over the training points, score_ic = (x_i - mean) . v_c.
    Eigen::VectorXd best = Eigen::VectorXd::Zero(C);  // (C) signed score of largest magnitude
    const Eigen::Index block = 65536;
    for (Eigen::Index r0 = 0; r0 < N; r0 += block) {
      Eigen::Index nr = std::min(block, N - r0);
      Eigen::MatrixXd sc = (x.middleRows(r0, nr).rowwise() - p.mean) * p.components.transpose();
      for (Eigen::Index c = 0; c < C; ++c) {
        Eigen::Index i = argmax_abs(sc.col(c));
        if (std::abs(sc(i, c)) > std::abs(best(c))) best(c) = sc(i, c);
      }
    }
    for (Eigen::Index c = 0; c < C; ++c)
      if (best(c) < 0) p.components.row(c) *= -1.0;
  }
  return p;
}

Points Pca::transform(const Points& x) const {
  if (x.cols() != mean.size())
    throw std::invalid_argument("PCA transform: points have " + std::to_string(x.cols()) +
                                " dimensions, the PCA was fitted on " + std::to_string(mean.size()));
  Points z = (x.rowwise() - mean) * components.transpose();  // (M, C)
  if (whiten == Whiten::Yes)
    for (Eigen::Index c = 0; c < z.cols(); ++c) {
      double sd = std::sqrt(explained_variance(c));
      // A zero-variance axis has no scale; its whitened score is defined as 0.
      z.col(c) = sd > 0 ? Eigen::VectorXd(z.col(c) / sd) : Eigen::VectorXd::Zero(z.rows());
    }
  return z;
}

std::vector<int> parse_components(const std::string& list, int n_components) {
  std::vector<int> idx;
  std::stringstream ss(list);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    size_t pos = 0;
    int c = 0;
    try {
      c = std::stoi(tok, &pos);
    } catch (const std::exception&) {
      pos = 0;
    }
    if (pos == 0 || pos != tok.size())
      throw std::invalid_argument("--components: '" + tok + "' is not a component number");
    if (c < 1 || c > n_components)
      throw std::invalid_argument("--components: component " + std::to_string(c) +
                                  " requested but there are " + std::to_string(n_components) +
                                  " (numbered from 1)");
    idx.push_back(c - 1);
  }
  if (idx.empty()) throw std::invalid_argument("--components: empty list");
  return idx;
}

Points select_columns(const Points& scores, const std::vector<int>& idx) {
  Points out(scores.rows(), static_cast<Eigen::Index>(idx.size()));
  for (size_t j = 0; j < idx.size(); ++j) out.col(j) = scores.col(idx[j]);
  return out;
}

}  // namespace cslens::analysis
