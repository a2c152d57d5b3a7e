// Properties of cslens_analysis that need no reference implementation: orthonormal PCA axes and
// the sign rules; k-means inertia never rising and seeded reruns bit-identical; the k-d tree equal
// to brute force; Ward on a hand-checked example; spectral eigenpairs (||L u - lambda u||) from
// both eigen-solvers; EMI fast == naive; chi-square quantiles; refusals with their messages.
#include <gtest/gtest.h>

#include "analysis/chi2.hpp"
#include "analysis/factor_metrics.hpp"
#include "analysis/kmeans.hpp"
#include "analysis/knn.hpp"
#include "analysis/label_metrics.hpp"
#include "analysis/pca.hpp"
#include "analysis/point_metrics.hpp"
#include "analysis/spectral.hpp"
#include "analysis/ward.hpp"
#include "analysis_test_util.hpp"

using namespace cslens::analysis;

#define EXPECT_THROW_MSG(stmt, text)                                                  \
  try {                                                                               \
    stmt;                                                                             \
    ADD_FAILURE() << "no exception from " #stmt;                                      \
  } catch (const std::invalid_argument& e) {                                          \
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();       \
  }

TEST(Pca, AxesOrthonormalAndSignRules) {
  for (auto [n, d] : std::vector<std::pair<int, int>>{{20, 5}, {400, 5}, {4, 7}}) {
    Points x = test::gaussian(n, d, n);
    for (SignRule rule : {SignRule::Component, SignRule::Legacy}) {
      Pca p = fit_pca(x, rule);
      const int C = p.n_components();
      EXPECT_LT((p.components * p.components.transpose() - Eigen::MatrixXd::Identity(C, C)).norm(), 1e-10);
      for (int c = 1; c < C; ++c) EXPECT_GE(p.explained_variance(c - 1), p.explained_variance(c));
      Points s = p.transform(x);
      for (int c = 0; c < std::min(C, n - 1); ++c) {
        Eigen::Index i;
        if (rule == SignRule::Component) {
          p.components.row(c).cwiseAbs().maxCoeff(&i);
          EXPECT_GT(p.components(c, i), 0);
        } else {
          s.col(c).cwiseAbs().maxCoeff(&i);
          EXPECT_GT(s(i, c), 0);
        }
        // Variance of the scores = explained variance (n - 1 denominator).
        EXPECT_NEAR(s.col(c).squaredNorm() / (n - 1), p.explained_variance(c), 1e-9 * (1 + p.explained_variance(c)));
      }
      EXPECT_NEAR(p.explained_variance_ratio.sum(), 1.0, 1e-12);
    }
  }
}

TEST(Pca, SvdAndCovarianceRoutesAgree) {
  Points x = test::gaussian(60, 6, 3);  // 60 >= 10 * 6: covariance route
  Points y = x.topRows(59);             // 59 < 60: SVD route on nearly the same data
  Pca a = fit_pca(x), b = fit_pca(Points(x.topRows(60)));
  EXPECT_LT((a.components - b.components).norm(), 1e-12);
  Pca c = fit_pca(y);
  EXPECT_EQ(c.n_components(), 6);
  Pca w = fit_pca(x, SignRule::Component, Whiten::Yes);
  Points z = w.transform(x);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(z.col(j).squaredNorm() / 59.0, 1.0, 1e-9);
}

TEST(Pca, ComponentListsAndRefusals) {
  EXPECT_EQ(parse_components("1,4,6", 6), (std::vector<int>{0, 3, 5}));
  EXPECT_THROW_MSG(parse_components("1,7", 6), "component 7 requested but there are 6");
  EXPECT_THROW_MSG(parse_components("1,x", 6), "'x' is not a component number");
  EXPECT_THROW_MSG(fit_pca(Points(1, 3)), "at least 2 points");
  EXPECT_THROW_MSG(fit_pca(test::gaussian(10, 3, 1)).transform(Points(2, 4)), "4 dimensions");
}

TEST(KMeans, InertiaNeverRisesAndRerunsAreBitIdentical) {
  Points x = test::blobs(2000, 5, 6, 3.0, 4);
  KMeansOptions o;
  o.k = 6;
  o.n_init = 3;
  o.seed = 42;
  KMeansResult a = kmeans(x, o), b = kmeans(x, o);
  for (size_t i = 1; i < a.inertia_history.size(); ++i)
    EXPECT_LE(a.inertia_history[i], a.inertia_history[i - 1] * (1 + 1e-12));
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.inertia, b.inertia);
  EXPECT_TRUE((a.centers.array() == b.centers.array()).all());
  std::vector<int> l;
  std::vector<double> d2;
  assign_nearest(x, a.centers, l, d2);
  EXPECT_EQ(l, a.labels);
  double s = 0;
  for (double v : d2) s += v;
  EXPECT_NEAR(s, a.inertia, 1e-9 * a.inertia);
}

TEST(KMeans, Refusals) {
  Points x = test::gaussian(5, 2, 1);
  KMeansOptions o;
  o.k = 6;
  EXPECT_THROW_MSG(kmeans(x, o), "k = 6 is larger than the number of points (5)");
  o.k = 5;
  EXPECT_EQ(kmeans(x, o).inertia, 0.0);  // every point its own centre
}

TEST(Knn, TreeEqualsBruteForce) {
  Points x = test::blobs(3000, 6, 5, 2.0, 8);
  Points q = test::gaussian(200, 6, 9);
  Neighbours a = knn(x, q, 7), b = knn_brute(x, q, 7);
  EXPECT_EQ(a.index, b.index);
  for (size_t i = 0; i < a.dist.size(); ++i) EXPECT_NEAR(a.dist[i], b.dist[i], 1e-12);
  Neighbours s = knn_self(x, 9), t = knn_self_brute(x, 9);
  EXPECT_EQ(s.index, t.index);
  // Duplicated points: ties resolve by index in both.
  Points dup(40, 2);
  for (int i = 0; i < 40; ++i) dup(i, 0) = i % 4, dup(i, 1) = 0;
  EXPECT_EQ(knn_self(dup, 12).index, knn_self_brute(dup, 12).index);
  EXPECT_THROW_MSG(knn_self(x, 3000), "3000 neighbours asked");
}

TEST(Ward, HandExample) {
  // 0 and 1 at distance 1, 2 and 3 at distance 2, the pairs 10 apart.
  Points x(4, 1);
  x << 0, 1, 10, 12;
  WardTree t = ward_tree(x);
  ASSERT_EQ(t.merges.size(), 3u);
  EXPECT_EQ(t.merges[0].a, 0); EXPECT_EQ(t.merges[0].b, 1); EXPECT_DOUBLE_EQ(t.merges[0].height, 1.0);
  EXPECT_EQ(t.merges[1].a, 2); EXPECT_EQ(t.merges[1].b, 3); EXPECT_DOUBLE_EQ(t.merges[1].height, 2.0);
  EXPECT_EQ(t.merges[2].a, 4); EXPECT_EQ(t.merges[2].b, 5); EXPECT_EQ(t.merges[2].size, 4);
  // sqrt(2 * (2 * 2 / 4) * (11 - 0.5)^2) = 10.5 * sqrt(2)
  EXPECT_NEAR(t.merges[2].height, 10.5 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(t.cut(2), (std::vector<int>{0, 0, 1, 1}));
  EXPECT_EQ(t.cut(4), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_THROW_MSG(t.cut(5), "k = 5 clusters asked for 4 points");
}

TEST(Spectral, EigenpairsFromBothSolvers) {
  Points x = test::blobs(1500, 6, 4, 5.0, 21);
  SparseMatrix w = knn_affinity(x, 10);
  Eigen::VectorXd sd;
  SparseMatrix a = normalized_adjacency(w, sd);
  SparseMatrix id(a.rows(), a.cols());
  id.setIdentity();
  SparseMatrix l = id - a;  // L_sym
  SpectralOptions o;
  o.k = 4;
  Eigen::VectorXd ev[2];
  int s = 0;
  for (EigenSolver solver : {EigenSolver::Lanczos, EigenSolver::ShiftInvert}) {
    o.solver = solver;
    SpectralEmbedding e = spectral_embedding(w, o);
    EXPECT_TRUE(e.converged);
    for (int j = 0; j < 4; ++j) {
      Eigen::VectorXd u = e.embedding.col(j).cwiseProduct(sd);  // back to L_sym's eigenvector
      u.normalize();
      EXPECT_LT((l * u - e.eigenvalues(j) * u).norm(), 1e-7) << "solver " << s << " vector " << j;
    }
    EXPECT_NEAR(e.eigenvalues(0), 0.0, 1e-9);
    ev[s++] = e.eigenvalues;
  }
  EXPECT_LT((ev[0] - ev[1]).norm(), 1e-8);
  std::vector<int> truth;
  Points y = test::blobs(800, 6, 4, 12.0, 23, &truth);
  o.solver = EigenSolver::Auto;
  SpectralResult r = spectral_clustering(y, o);
  EXPECT_DOUBLE_EQ(adjusted_rand(contingency(encode_ids(r.labels), encode_ids(truth))), 1.0);
  o.k = 800;
  EXPECT_THROW_MSG(spectral_clustering(y, o), "k = 800 clusters");
}

TEST(Spectral, DisconnectedGraphNullSpaceIsDeflated) {
  // Four groups of 9 points far apart: with 9 neighbours (8 others) each group is one component.
  std::vector<int> truth;
  Points x = test::blobs(36, 6, 4, 1000.0, 3, &truth);
  SparseMatrix w = knn_affinity(x, 9);
  int nc = 0;
  connected_components(w, &nc);
  ASSERT_EQ(nc, 4);
  Eigen::VectorXd sd;
  SparseMatrix a = normalized_adjacency(w, sd);
  SparseMatrix id(a.rows(), a.cols());
  id.setIdentity();
  SparseMatrix l = id - a;
  for (EigenSolver solver : {EigenSolver::Lanczos, EigenSolver::ShiftInvert}) {
    SpectralOptions o;
    o.solver = solver;
    o.n_neighbors = 9;
    o.k = 4;  // exactly the components
    SpectralResult r = spectral_clustering(x, o);
    EXPECT_DOUBLE_EQ(adjusted_rand(contingency(encode_ids(r.labels), encode_ids(truth))), 1.0);
    EXPECT_EQ(r.graph_components, 4);
    o.k = 6;  // two more eigenvectors beyond the null space
    SpectralEmbedding e = spectral_embedding(w, o);
    ASSERT_EQ(e.embedding.cols(), 6);
    for (int j = 0; j < 6; ++j) {
      Eigen::VectorXd u = e.embedding.col(j).cwiseProduct(sd);
      u.normalize();
      EXPECT_LT((l * u - e.eigenvalues(j) * u).norm(), 1e-7) << j;
      if (j < 4) {
        EXPECT_EQ(e.eigenvalues(j), 0.0);
      } else {
        EXPECT_GT(e.eigenvalues(j), 1e-3);
      }
    }
  }
}

TEST(LabelMetrics, KnownValuesAndFastEmi) {
  Labeling a = encode_ids({0, 0, 1, 1, 2, 2}), b = encode_ids({5, 5, 3, 3, 9, 9});
  LabelScores s = label_scores(a, b);  // same partition, other names
  EXPECT_DOUBLE_EQ(s.ari, 1.0);
  EXPECT_NEAR(s.nmi, 1.0, 1e-15);
  EXPECT_NEAR(s.ami, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.purity, 1.0);
  Labeling c = encode_ids({0, 1, 0, 1, 0, 1});
  EXPECT_NEAR(label_scores(a, c).purity, 1.0 / 3.0, 1e-15);  // each cluster holds one of each class pair
  for (auto [n, r, k] : std::vector<std::tuple<int, int, int>>{{50, 3, 4}, {5000, 6, 9}, {30000, 4, 3}}) {
    Contingency t = contingency(encode_ids(test::random_labels(n, r, n)), encode_ids(test::random_labels(n, k, n + 1)));
    double fast = expected_mutual_info(t), naive = expected_mutual_info_naive(t);
    EXPECT_NEAR(fast, naive, 1e-13 * std::max(1.0, naive)) << "n = " << n;
  }
  EXPECT_THROW_MSG(contingency(a, encode_ids({1, 2})), "6 truth labels but 2 predicted labels");
}

TEST(PointMetrics, RefusalsAndSampledSilhouette) {
  std::vector<int> truth;
  Points x = test::blobs(600, 4, 3, 5.0, 2, &truth);
  Labeling y = encode_ids(truth);
  EXPECT_THROW_MSG(silhouette(x, encode_ids(std::vector<int>(600, 1))), "a single cluster");
  EXPECT_THROW_MSG(davies_bouldin(x, encode_ids({1, 2, 3})), "600 points but 3 labels");
  double exact = silhouette(x, y);
  EXPECT_DOUBLE_EQ(silhouette_sampled(x, y, 600, 1), exact);  // the whole set
  EXPECT_NEAR(silhouette_sampled(x, y, 200, 1), exact, 0.05);
}

TEST(FactorMetrics, LeaveOneOutNearestCentroid) {
  // Two tight classes far apart, plus one point of class 1 sitting inside class 0.
  Points x(7, 1);
  x << 0, 0.1, 0.2, 10, 10.1, 10.2, 0.15;
  Labeling y = encode_ids({0, 0, 0, 1, 1, 1, 1});
  EXPECT_NEAR(loo_nearest_centroid_accuracy(x, y), 6.0 / 7.0, 1e-15);
  FactorSeparation f = factor_separation(x, y, "tool");
  EXPECT_EQ(f.n_labels, 2);
  EXPECT_TRUE(f.has_silhouette);
  EXPECT_NEAR(f.majority, 4.0 / 7.0, 1e-15);
  // A class of one point cannot be recognised without it.
  x(6) = 30;
  Labeling z = encode_ids({0, 0, 0, 1, 1, 1, 2});
  EXPECT_NEAR(loo_nearest_centroid_accuracy(x, z), 6.0 / 7.0, 1e-15);
}

TEST(Chi2, Quantiles) {
  EXPECT_NEAR(chi2_quantile(0.95, 1), 3.841458820694124, 1e-9);
  EXPECT_NEAR(chi2_quantile(0.95, 6), 12.591587243743977, 1e-9);
  EXPECT_NEAR(chi2_quantile(0.99, 20), 37.56623478662507, 1e-9);
  EXPECT_NEAR(chi2_cdf(2.0, 2), 1 - std::exp(-1.0), 1e-14);
}
