#include "analysis/spread.hpp"

#include <stdexcept>

#include "analysis/chi2.hpp"

namespace cslens::analysis {

namespace {

// (1 - alpha) S + alpha (tr S / D) I
Eigen::MatrixXd shrink(const Eigen::MatrixXd& s, double alpha) {
  const Eigen::Index D = s.rows();
  return (1 - alpha) * s + alpha * (s.trace() / double(D)) * Eigen::MatrixXd::Identity(D, D);
}

}  // namespace

SpreadModel fit_spread(const Points& x, const Labeling& y, double level) {
  check_count(x, y, "cluster spread");
  if (!(level > 0 && level < 1)) throw std::invalid_argument("cluster spread: level must lie in (0, 1)");
  const Eigen::Index N = x.rows(), D = x.cols();
  const int K = y.k();
  SpreadModel m;
  m.level = level;
  m.threshold = chi2_quantile(level, static_cast<int>(D));
  std::vector<int> n = y.counts();
  Points mu = Points::Zero(K, D);  // (K, D)
  for (Eigen::Index i = 0; i < N; ++i) mu.row(y.codes[i]) += x.row(i);
  for (int c = 0; c < K; ++c) if (n[c] > 0) mu.row(c) /= double(n[c]);
  std::vector<Eigen::MatrixXd> scatter(K, Eigen::MatrixXd::Zero(D, D));  // sum (x - mu)(x - mu)^T
  for (Eigen::Index i = 0; i < N; ++i) {
    Eigen::RowVectorXd r = x.row(i) - mu.row(y.codes[i]);
    scatter[y.codes[i]] += r.transpose() * r;
  }
  Eigen::MatrixXd pooled = Eigen::MatrixXd::Zero(D, D);
  int present = 0;
  for (int c = 0; c < K; ++c) pooled += scatter[c], present += n[c] > 0;
  const double pooled_dof = double(N - present);
  if (pooled_dof > 0) pooled /= pooled_dof;
  for (int c = 0; c < K; ++c) {
    if (n[c] == 0) continue;
    ClusterSpread s;
    s.name = y.names[c];
    s.size = n[c];
    s.centroid = mu.row(c);
    Eigen::MatrixXd cov = n[c] > 1 ? Eigen::MatrixXd(scatter[c] / double(n[c] - 1)) : Eigen::MatrixXd::Zero(D, D);
    if (cov.trace() > 0) {
      s.alpha = double(D) / (n[c] + double(D));
      s.covariance = shrink(cov, s.alpha);
      s.kind = "cluster";
    } else if (pooled_dof > 0 && pooled.trace() > 0) {
      s.alpha = double(D) / (pooled_dof + double(D));
      s.covariance = shrink(pooled, s.alpha);
      s.kind = "pooled";
    } else {
      s.alpha = 1;
      s.covariance = Eigen::MatrixXd::Identity(D, D);
      s.kind = "identity";
    }
    s.precision = s.covariance.ldlt().solve(Eigen::MatrixXd::Identity(D, D));
    m.clusters.push_back(std::move(s));
  }
  return m;
}

double SpreadModel::mahalanobis(const Eigen::RowVectorXd& q, int c) const {
  const ClusterSpread& s = clusters.at(c);
  Eigen::RowVectorXd r = q - s.centroid;
  return std::sqrt(std::max(0.0, (r * s.precision * r.transpose())(0, 0)));
}

}  // namespace cslens::analysis
