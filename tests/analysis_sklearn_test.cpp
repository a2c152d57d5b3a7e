// Cross-checks of cslens_analysis against scikit-learn / scipy on seeded random data of several
// sizes: PCA (both sign rules, whitening, new points), every label metric, silhouette,
// Davies-Bouldin, Calinski-Harabasz to 1e-9; k-means inertia against scikit-learn's best of the
// same n_init; Ward merge heights against scipy's linkage; spectral labels against
// SpectralClustering on separated blobs. Skipped only when no python3 with sklearn is found.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "analysis/kmeans.hpp"
#include "analysis/label_metrics.hpp"
#include "analysis/pca.hpp"
#include "analysis/point_metrics.hpp"
#include "analysis/spectral.hpp"
#include "analysis/ward.hpp"
#include "analysis_test_util.hpp"
#include "core/npy.hpp"

using namespace cslens::analysis;
using nlohmann::json;

namespace {

struct Cases {
  std::vector<Points> pca_x, pca_new;
  std::vector<std::pair<std::vector<int>, std::vector<int>>> labels;
  std::vector<std::pair<Points, std::vector<int>>> points;
  std::vector<std::tuple<Points, int, int>> kmeans;  // x, k, n_init
  std::vector<std::pair<Points, int>> ward, spectral;
};

void save(const std::string& path, const Points& x) {
  cslens::npy::write_f64(path, x.data(), {size_t(x.rows()), size_t(x.cols())});
}
void save(const std::string& path, const std::vector<int>& y) {
  std::vector<double> v(y.begin(), y.end());
  cslens::npy::write_f64(path, v.data(), {v.size()});
}

Labeling lab(const std::vector<int>& y) { return encode_ids(y); }

void expect_near_matrix(const Points& ours, const json& ref, double tol, const std::string& what) {
  ASSERT_EQ(size_t(ours.rows()), ref.size()) << what;
  for (Eigen::Index i = 0; i < ours.rows(); ++i)
    for (Eigen::Index j = 0; j < ours.cols(); ++j)
      ASSERT_NEAR(ours(i, j), ref[i][j].get<double>(), tol) << what << " at (" << i << ", " << j << ")";
}

class Sklearn : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    py_ = test::python_with_sklearn();
    if (py_.empty()) return;
    dir_ = test::temp_dir("sklearn");
    json man;
    // PCA: n < D, n < 10 D (SVD route) and n >= 10 D (covariance route).
    int pca_sizes[][2] = {{5, 8}, {40, 6}, {300, 6}, {2000, 12}};
    for (auto [n, d] : pca_sizes) {
      c_.pca_x.push_back(test::gaussian(n, d, 100 + n));
      c_.pca_new.push_back(test::gaussian(7, d, 200 + n));
    }
    int label_sizes[][3] = {{12, 2, 3}, {60, 3, 4}, {1000, 5, 8}, {20000, 12, 7}, {5000, 1, 4}, {300, 4, 1}};
    for (auto [n, r, c] : label_sizes)
      c_.labels.push_back({test::random_labels(n, r, 7 * n + r), test::random_labels(n, c, 11 * n + c)});
    int point_sizes[][3] = {{30, 3, 3}, {400, 6, 5}, {1500, 8, 7}};
    for (auto [n, d, k] : point_sizes) {
      std::vector<int> truth;
      Points x = test::blobs(n, d, k, 3.0, 31 + n, &truth);
      c_.points.push_back({x, test::random_labels(n, k, n) /*noisy labels*/});
      c_.points.push_back({x, truth});
    }
    c_.kmeans.push_back({test::blobs(300, 4, 5, 4.0, 5), 5, 10});
    c_.kmeans.push_back({test::gaussian(3000, 6, 9), 8, 4});
    c_.ward.push_back({test::gaussian(60, 5, 13), 4});
    c_.ward.push_back({test::blobs(400, 6, 6, 6.0, 17), 6});
    c_.spectral.push_back({test::blobs(600, 6, 4, 12.0, 19), 4});
    for (size_t i = 0; i < c_.pca_x.size(); ++i) {
      std::string a = "pca" + std::to_string(i) + "_x.npy", b = "pca" + std::to_string(i) + "_new.npy";
      save(dir_ + "/" + a, c_.pca_x[i]), save(dir_ + "/" + b, c_.pca_new[i]);
      man["pca"].push_back({{"x", a}, {"new", b}});
    }
    for (size_t i = 0; i < c_.labels.size(); ++i) {
      std::string a = "lab" + std::to_string(i) + "_t.npy", b = "lab" + std::to_string(i) + "_p.npy";
      save(dir_ + "/" + a, c_.labels[i].first), save(dir_ + "/" + b, c_.labels[i].second);
      man["labels"].push_back({{"truth", a}, {"pred", b}});
    }
    for (size_t i = 0; i < c_.points.size(); ++i) {
      std::string a = "pt" + std::to_string(i) + "_x.npy", b = "pt" + std::to_string(i) + "_y.npy";
      save(dir_ + "/" + a, c_.points[i].first), save(dir_ + "/" + b, c_.points[i].second);
      man["points"].push_back({{"x", a}, {"y", b}});
    }
    for (size_t i = 0; i < c_.kmeans.size(); ++i) {
      std::string a = "km" + std::to_string(i) + ".npy";
      save(dir_ + "/" + a, std::get<0>(c_.kmeans[i]));
      man["kmeans"].push_back({{"x", a}, {"k", std::get<1>(c_.kmeans[i])}, {"n_init", std::get<2>(c_.kmeans[i])}});
    }
    for (size_t i = 0; i < c_.ward.size(); ++i) {
      std::string a = "ward" + std::to_string(i) + ".npy";
      save(dir_ + "/" + a, c_.ward[i].first);
      man["ward"].push_back({{"x", a}, {"k", c_.ward[i].second}});
    }
    for (size_t i = 0; i < c_.spectral.size(); ++i) {
      std::string a = "sp" + std::to_string(i) + ".npy";
      save(dir_ + "/" + a, c_.spectral[i].first);
      man["spectral"].push_back({{"x", a}, {"k", c_.spectral[i].second}, {"n_neighbors", 10}});
    }
    for (const char* sec : {"pca", "labels", "points", "kmeans", "ward", "spectral"})
      if (!man.contains(sec)) man[sec] = json::array();
    std::ofstream(dir_ + "/manifest.json") << man.dump();
  }
  // scikit-learn's values for one section (ctest runs each test in its own process: compute only
  // what the test needs).
  static const json& ref(const std::string& section) {
    if (!ref_.contains(section)) {
      std::string cmd = "'" + py_ + "' '" CSLENS_SOURCE_DIR "/tests/sklearn_reference.py' '" + dir_ + "' " + section;
      if (std::system(cmd.c_str()) != 0) throw std::runtime_error("failed: " + cmd);
      ref_[section] = json::parse(std::ifstream(dir_ + "/reference_" + section + ".json"))[section];
    }
    return ref_[section];
  }
  void SetUp() override {
    if (py_.empty()) GTEST_SKIP() << "no python3 with scikit-learn and scipy (install python3-sklearn)";
  }
  static inline std::string py_, dir_;
  static inline Cases c_;
  static inline json ref_;
};

}  // namespace

TEST_F(Sklearn, PcaBothSignRulesWhiteningAndNewPoints) {
  for (size_t i = 0; i < c_.pca_x.size(); ++i) {
    const json& r = ref("pca")[i];
    const std::string tag = "pca case " + std::to_string(i);
    Pca legacy = fit_pca(c_.pca_x[i], SignRule::Legacy);
    Pca comp = fit_pca(c_.pca_x[i], SignRule::Component);
    Pca white = fit_pca(c_.pca_x[i], SignRule::Legacy, Whiten::Yes);
    // n < D: the last axis has no variance and no defined direction; compare the defined ones.
    const Eigen::Index C = std::min<Eigen::Index>(legacy.n_components(), c_.pca_x[i].rows() - 1);
    for (Eigen::Index c = 0; c < legacy.n_components(); ++c) {
      ASSERT_NEAR(legacy.explained_variance(c), r["explained_variance"][c].get<double>(), 1e-9) << tag;
      ASSERT_NEAR(legacy.explained_variance_ratio(c), r["explained_variance_ratio"][c].get<double>(), 1e-9) << tag;
    }
    for (Eigen::Index j = 0; j < legacy.dim(); ++j) ASSERT_NEAR(legacy.mean(j), r["mean"][j].get<double>(), 1e-12);
    auto cols = [&](const Points& m) { return Points(m.leftCols(C)); };
    auto rows = [&](const Eigen::MatrixXd& m) { return Points(m.topRows(C)); };
    auto ref_cols = [&](const json& m) {
      json o = json::array();
      for (auto& row : m) o.push_back(std::vector<double>(row.begin(), row.begin() + C));
      return o;
    };
    auto ref_rows = [&](const json& m) { return json(std::vector<json>(m.begin(), m.begin() + C)); };
    expect_near_matrix(rows(legacy.components), ref_rows(r["components_legacy"]), 1e-9, tag + " legacy components");
    expect_near_matrix(cols(legacy.transform(c_.pca_x[i])), ref_cols(r["scores_legacy"]), 1e-9, tag + " legacy scores");
    expect_near_matrix(rows(comp.components), ref_rows(r["components_component"]), 1e-9, tag + " components");
    expect_near_matrix(cols(comp.transform(c_.pca_x[i])), ref_cols(r["scores_component"]), 1e-9, tag + " scores");
    expect_near_matrix(cols(comp.transform(c_.pca_new[i])), ref_cols(r["new_component"]), 1e-9, tag + " new points");
    expect_near_matrix(cols(white.transform(c_.pca_x[i])), ref_cols(r["whitened_legacy"]), 1e-9, tag + " whitened");
  }
}

TEST_F(Sklearn, EveryLabelMetric) {
  for (size_t i = 0; i < c_.labels.size(); ++i) {
    const json& r = ref("labels")[i];
    LabelScores s = label_scores(lab(c_.labels[i].first), lab(c_.labels[i].second));
    const std::string tag = "label case " + std::to_string(i) + " (n = " + std::to_string(c_.labels[i].first.size()) + ")";
    EXPECT_NEAR(s.ari, r["ari"].get<double>(), 1e-9) << tag;
    EXPECT_NEAR(s.nmi, r["nmi"].get<double>(), 1e-9) << tag;
    EXPECT_NEAR(s.ami, r["ami"].get<double>(), 1e-9) << tag;
    EXPECT_NEAR(s.homogeneity, r["homogeneity"].get<double>(), 1e-9) << tag;
    EXPECT_NEAR(s.completeness, r["completeness"].get<double>(), 1e-9) << tag;
    EXPECT_NEAR(s.v_measure, r["v_measure"].get<double>(), 1e-9) << tag;
    EXPECT_NEAR(s.purity, r["purity"].get<double>(), 1e-12) << tag;
  }
}

TEST_F(Sklearn, SilhouetteDaviesBouldinCalinskiHarabasz) {
  for (size_t i = 0; i < c_.points.size(); ++i) {
    const json& r = ref("points")[i];
    const auto& [x, y] = c_.points[i];
    const std::string tag = "points case " + std::to_string(i);
    EXPECT_NEAR(silhouette(x, lab(y)), r["silhouette"].get<double>(), 1e-9) << tag;
    EXPECT_NEAR(davies_bouldin(x, lab(y)), r["davies_bouldin"].get<double>(), 1e-9) << tag;
    double ch = r["calinski_harabasz"].get<double>();
    EXPECT_NEAR(calinski_harabasz(x, lab(y)), ch, 1e-9 * std::max(1.0, ch)) << tag;
  }
}

TEST_F(Sklearn, KMeansInertiaNoWorseThanSklearnBest) {
  for (size_t i = 0; i < c_.kmeans.size(); ++i) {
    const auto& [x, k, n_init] = c_.kmeans[i];
    KMeansOptions o;
    o.k = k;
    o.n_init = n_init;
    o.seed = 1;
    double ours = kmeans(x, o).inertia, theirs = ref("kmeans")[i]["inertia"].get<double>();
    EXPECT_LE(ours, theirs * (1 + 1e-3)) << "k-means case " << i << ": ours " << ours << ", sklearn " << theirs;
  }
}

TEST_F(Sklearn, WardHeightsAndCut) {
  for (size_t i = 0; i < c_.ward.size(); ++i) {
    const auto& [x, k] = c_.ward[i];
    const json& r = ref("ward")[i];
    WardTree t = ward_tree(x);
    ASSERT_EQ(t.merges.size(), r["heights"].size());
    for (size_t m = 0; m < t.merges.size(); ++m) {
      EXPECT_NEAR(t.merges[m].height, r["heights"][m].get<double>(), 1e-9) << "merge " << m;
      EXPECT_EQ(t.merges[m].size, r["sizes"][m].get<double>()) << "merge " << m;
    }
    Labeling theirs = lab(r["labels"].get<std::vector<int>>());
    EXPECT_DOUBLE_EQ(adjusted_rand(contingency(lab(t.cut(k)), theirs)), 1.0) << "ward case " << i;
  }
}

TEST_F(Sklearn, SpectralAgreesWithSpectralClustering) {
  for (size_t i = 0; i < c_.spectral.size(); ++i) {
    const auto& [x, k] = c_.spectral[i];
    for (EigenSolver solver : {EigenSolver::Lanczos, EigenSolver::ShiftInvert}) {
      SpectralOptions o;
      o.k = k;
      o.solver = solver;
      SpectralResult r = spectral_clustering(x, o);
      Labeling theirs = lab(ref("spectral")[i]["labels"].get<std::vector<int>>());
      EXPECT_DOUBLE_EQ(adjusted_rand(contingency(lab(r.labels), theirs)), 1.0) << "spectral case " << i;
    }
  }
}
