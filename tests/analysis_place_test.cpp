// Placement of recognised points: the CHOLMOD harmonic solve equals the dense one; harmonic
// distributions are distributions and follow the labelled neighbours; unreached points are uniform;
// the spread's Mahalanobis distance and inside flag; nearest trained points.
#include <gtest/gtest.h>

#include "analysis/harmonic.hpp"
#include "analysis/placement.hpp"
#include "analysis/spread.hpp"
#include "analysis_test_util.hpp"

using namespace cslens::analysis;

TEST(Harmonic, SparseSolveEqualsDenseSolve) {
  std::vector<int> truth;
  Points lab = test::blobs(300, 5, 3, 4.0, 3, &truth);
  Points unl = test::blobs(120, 5, 3, 4.0, 3).array() + 0.3;  // same centres, shifted
  HarmonicOptions o;
  o.k = 6;
  HarmonicSystem s = harmonic_system(lab, encode_ids(truth), unl, o);
  ASSERT_GT(s.lap_uu.rows(), 0);
  Eigen::MatrixXd sparse = solve_harmonic(s, LinearSolver::Cholmod);
  Eigen::MatrixXd dense = solve_harmonic(s, LinearSolver::DenseReference);
  EXPECT_LT((sparse - dense).cwiseAbs().maxCoeff(), 1e-10);
  // The solution satisfies the system, and each row is a distribution.
  EXPECT_LT((Eigen::MatrixXd(s.lap_uu * sparse) - s.rhs).norm(), 1e-9 * (1 + s.rhs.norm()));
  for (Eigen::Index i = 0; i < sparse.rows(); ++i) {
    EXPECT_NEAR(sparse.row(i).sum(), 1.0, 1e-10);
    EXPECT_GE(sparse.row(i).minCoeff(), -1e-12);
  }
}

TEST(Harmonic, FollowsNeighboursAndMarksUnreached) {
  Points lab(6, 2);
  lab << 0, 0, 0, 1, 1, 0, 20, 20, 20, 21, 21, 20;
  Labeling y = encode_labels({"rake", "rake", "rake", "stick", "stick", "stick"});
  Points unl(3, 2);
  unl << 0.5, 0.5, 20.5, 20.5, 500, 500;
  // k = 1: two far points that are each other's nearest form a component without labels.
  Points unl2(4, 2);
  unl2 << 0.5, 0.5, 20.5, 20.5, 500, 500, 500.5, 500;
  HarmonicOptions o;
  o.k = 1;
  HarmonicResult r = harmonic_propagation(lab, y, unl2, o);
  EXPECT_GT(r.distribution(0, 0), 0.99);  // rake
  EXPECT_GT(r.distribution(1, 1), 0.99);  // stick
  EXPECT_FALSE(r.reached[2]);
  EXPECT_FALSE(r.reached[3]);
  EXPECT_DOUBLE_EQ(r.distribution(2, 0), 0.5);
  // k = 3: (500, 500) links to labelled points, but ~700 sigma away its weights underflow.
  o.k = 3;
  HarmonicResult q = harmonic_propagation(lab, y, unl, o);
  EXPECT_TRUE(q.reached[0]);
  EXPECT_FALSE(q.reached[2]);
  o.sigma = 1000;  // a scale that reaches it: it sits nearer the stick points
  HarmonicResult w = harmonic_propagation(lab, y, unl, o);
  EXPECT_TRUE(w.reached[2]);
  EXPECT_GT(w.distribution(2, 1), 0.5);
}

// A pair of recognised points close to each other but ~6 sigma from every labelled point (seen
// in a short training run): their links to the labelled points weigh ~1e-18, which made Lap_uu
// numerically singular. They must come back as unreached, not as a factorisation error.
TEST(Harmonic, FarPairIsUnreachedNotAnError) {
  Points lab(6, 2);
  lab << 0, 0, 0, 1, 1, 0, 20, 20, 20, 21, 21, 20;
  Labeling y = encode_labels({"rake", "rake", "rake", "stick", "stick", "stick"});
  Points unl(2, 2);
  unl << 5, 5, 5.05, 5;
  HarmonicOptions o;
  o.k = 3;
  HarmonicResult r;
  ASSERT_NO_THROW(r = harmonic_propagation(lab, y, unl, o));
  EXPECT_FALSE(r.reached[0]);
  EXPECT_FALSE(r.reached[1]);
  EXPECT_DOUBLE_EQ(r.distribution(0, 0), 0.5);
}

TEST(Spread, MahalanobisAndInside) {
  // One cluster with many points: shrinkage is small, the distance close to the plain one.
  Points x = test::gaussian(4000, 2, 5);  // variances about 1 and 1.7^2
  Labeling y = encode_ids(std::vector<int>(4000, 0));
  SpreadModel m = fit_spread(x, y, 0.95);
  ASSERT_EQ(m.clusters.size(), 1u);
  EXPECT_EQ(m.clusters[0].kind, "cluster");
  EXPECT_NEAR(m.threshold, 5.991464547107979, 1e-9);
  Eigen::RowVectorXd c = m.clusters[0].centroid;
  Eigen::RowVectorXd q = c;
  q(0) += 1.0;  // one standard deviation along the first axis
  EXPECT_NEAR(m.mahalanobis(q, 0), 1.0, 0.05);
  // Singular clusters: one point -> pooled covariance, identical points everywhere -> identity.
  Points p(3, 2);
  p << 0, 0, 1, 1, 5, 5;
  SpreadModel s = fit_spread(p, encode_ids({0, 0, 1}));
  EXPECT_EQ(s.clusters[0].kind, "cluster");
  EXPECT_EQ(s.clusters[1].kind, "pooled");
  Points same = Points::Zero(2, 2);
  EXPECT_EQ(fit_spread(same, encode_ids({0, 1})).clusters[0].kind, "identity");
}

TEST(Place, NearestClusterAndDistributions) {
  std::vector<int> truth;
  Points tr = test::blobs(40, 4, 4, 10.0, 7, &truth);
  Labeling clusters = encode_ids(truth);
  std::vector<std::string> tool;
  for (int t : truth) tool.push_back(t < 2 ? "rake" : "stick");
  Points rec = tr.topRows(4).array() + 0.01;  // next to trained points 0..3 (clusters 0..3)
  PlaceOptions o;
  o.harmonic.k = 4;
  PlacementResult r = place(tr, rec, clusters, {{"tool", encode_labels(tool)}}, o);
  ASSERT_EQ(r.points.size(), 4u);
  for (int m = 0; m < 4; ++m) {
    EXPECT_EQ(r.points[m].nearest[0], m);
    EXPECT_EQ(r.spread.clusters[r.points[m].cluster].name, std::to_string(truth[m]));
    EXPECT_TRUE(r.points[m].inside);
    EXPECT_EQ(r.points[m].factors[0].most_likely, tool[m]);
  }
  Points far = Points::Constant(1, 4, 1e3);
  EXPECT_FALSE(place(tr, far, clusters, {}, o).points[0].inside);
  EXPECT_THROW(place(tr, Points(1, 3), clusters, {}, o), std::invalid_argument);
}
