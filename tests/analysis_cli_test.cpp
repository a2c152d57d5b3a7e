// Input readers and the analysis commands end to end: a synthetic model.h5 / recognized.h5 made
// with core/h5.hpp, points as .npy, CSV, TSV and HDF5 paths; the JSON field names the README
// documents; bad input refused with messages naming rows, columns and counts.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "analysis/io.hpp"
#include "analysis_test_util.hpp"
#include "core/h5.hpp"
#include "mtrnn/results_io.hpp"
#include "core/npy.hpp"

using namespace cslens;
using namespace cslens::analysis;
using nlohmann::json;

namespace {

std::string dir() {
  static std::string d = test::temp_dir("analysis-cli");
  return d;
}

// 36 "tasks": tool x action x 4.5 objects, Cs(0) separated by action, 8-D.
void write_model(const std::string& path, int n = 36, bool bad_labels = false) {
  std::vector<int> truth;
  Points x = test::blobs(n, 8, 4, 30.0, 5, &truth);  // far apart: every method finds them
  H5::H5File f = h5::create(path);
  h5::write_format(f, "cslens-mtrnn", 1);
  h5::write<double>(f, "cs0", x.data(), {hsize_t(n), 8});
  H5::Group g = h5::require_group(f, "labels");
  const char* actions[] = {"pull low", "pull high", "push low", "push high"};
  std::vector<std::string> tool, action, name;
  for (int i = 0; i < n; ++i) {
    tool.push_back(i % 2 ? "stick" : "rake");
    action.push_back(actions[truth[i]]);
    name.push_back(tool.back() + "/" + action.back() + "/" + std::to_string(i));
  }
  if (bad_labels) tool.pop_back();
  h5::write_strings(g, "tool", tool);
  h5::write_strings(g, "action", action);
  h5::write_strings(g, "name", name);
}

// A recognized.h5 holding Cs(0) = x, through the format's writer (no generation to speak of: 2 steps
// of zeros).
void write_recognized(const std::string& path, const Points& x) {
  const int E = int(x.rows());
  std::vector<std::string> names = {"A_X", "A_Y", "B_X", "B_Y"};
  names.resize(E);
  mtrnn::RecognitionResult r;
  r.cs0 = x;
  r.loss = mtrnn::Vec<double>::Zero(E);
  r.prior = mtrnn::Vec<double>::Zero(E);
  r.restart_loss = mtrnn::MatR<double>::Zero(E, 1);
  r.restart_cs0 = x;
  r.best_restart.assign(E, 0);
  mtrnn::Generated g;
  g.B = E, g.T = 2, g.F = 1, g.D = 6;
  g.io.assign(size_t(E) * 2 * 7, 0.0);
  g.features.assign(size_t(E) * 2, 0.f);
  g.joints.assign(size_t(E) * 2 * 6, 0.f);
  mtrnn::write_recognized(path, names, std::vector<int>(E, 0), r, g, mtrnn::MatR<float>::Zero(E, 7), mtrnn::RecognitionRun{});
}

struct CliRun {
  int status;
  std::string out, err;
};

CliRun run_cli(const std::string& args) {
  std::string err = dir() + "/stderr.txt";
  std::string cmd = std::string(CSLENS_CLI) + " " + args + " 2>" + err;
  CliRun r;
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p.get())) > 0) r.out.append(buf.data(), n);
  r.status = pclose(p.release());
  std::ifstream e(err);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

void expect_error(const std::string& args, const std::string& text) {
  CliRun r = run_cli(args);
  EXPECT_NE(r.status, 0) << args;
  EXPECT_NE(r.err.find(text), std::string::npos) << args << "\nstderr: " << r.err;
}

}  // namespace

TEST(AnalysisIo, AllPointFormatsReadTheSame) {
  Points x = test::gaussian(5, 3, 1);
  npy::write_f64(dir() + "/p.npy", x.data(), {5, 3});
  {
    std::ofstream c(dir() + "/p.csv"), t(dir() + "/p.tsv");
    c.precision(17), t.precision(17);
    c << "a,b,c\n";
    for (int i = 0; i < 5; ++i) c << x(i, 0) << "," << x(i, 1) << "," << x(i, 2) << "\n", t << x(i, 0) << "\t" << x(i, 1) << "\t" << x(i, 2) << "\n";
  }
  {
    H5::H5File f = h5::create(dir() + "/p.h5");
    H5::Group g = h5::require_group(f, "group");
    std::vector<float> v(x.data(), x.data() + 15);
    h5::write<float>(g, "name", v.data(), {5, 3});
  }
  EXPECT_EQ(load_points(dir() + "/p.npy"), x);
  EXPECT_LT((load_points(dir() + "/p.csv") - x).norm(), 1e-15);
  EXPECT_LT((load_points(dir() + "/p.tsv") - x).norm(), 1e-15);
  EXPECT_LT((load_points(dir() + "/p.h5:/group/name") - x).norm(), 1e-6);  // float32 on disk
  EXPECT_EQ(split_delimited("a,\"b,c\",\"d\"\"e\"", ','), (std::vector<std::string>{"a", "b,c", "d\"e"}));
}

TEST(AnalysisIo, BadPointsAreNamed) {
  {
    std::ofstream c(dir() + "/nan.csv");
    c << "1,2,3\n4,nan,6\n";
    std::ofstream d(dir() + "/ragged.csv");
    d << "1,2,3\n4,5\n";
    std::ofstream o(dir() + "/obj.npy", std::ios::binary);  // numpy object array header
    std::string h = "{'descr': '|O', 'fortran_order': False, 'shape': (2,), }";
    h.resize(117, ' ');
    h += '\n';
    o << "\x93NUMPY" << char(1) << char(0) << char(h.size() & 0xff) << char(h.size() >> 8) << h << std::string(16, '\0');
  }
  try {
    load_points(dir() + "/nan.csv");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at row 1, column 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_points(dir() + "/ragged.csv"), std::runtime_error);
  EXPECT_THROW(load_points(dir() + "/obj.npy"), std::runtime_error);
  EXPECT_THROW(load_points(dir() + "/missing.npy"), std::runtime_error);
}

TEST(AnalysisCli, PcaJsonFieldsAndComponents) {
  write_model(dir() + "/model.h5");
  CliRun r = run_cli("pca --model " + dir() + "/model.h5 --components 1,4,6 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  json j = json::parse(r.out);
  for (const char* f : {"mean", "components", "explained_variance", "explained_variance_ratio", "scores"})
    EXPECT_TRUE(j.contains(f)) << f;
  EXPECT_EQ(j["components"].size(), 3u);
  EXPECT_EQ(j["scores"].size(), 36u);
  EXPECT_EQ(j["scores"][0].size(), 3u);
  EXPECT_EQ(j["component_numbers"], json({1, 4, 6}));
  CliRun legacy = run_cli("pca --model " + dir() + "/model.h5 --sign legacy --json");
  ASSERT_EQ(legacy.status, 0) << legacy.err;
  // Training points projected as new points land on their own scores.
  CliRun proj = run_cli("pca --model " + dir() + "/model.h5 --components 1,4,6 --project " + dir() + "/model.h5:/cs0 --json");
  ASSERT_EQ(proj.status, 0) << proj.err;
  json pj = json::parse(proj.out);
  ASSERT_EQ(pj["projected"].size(), 36u);
  for (int i = 0; i < 36; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(pj["projected"][i][c].get<double>(), j["scores"][i][c].get<double>(), 1e-12);
  expect_error("pca --model " + dir() + "/model.h5 --components 1,9", "component 9 requested but there are 8");
}

TEST(AnalysisCli, ClusterScoreReportPlace) {
  write_model(dir() + "/model.h5");
  for (const char* m : {"kmeans", "ward", "spectral"}) {
    CliRun r = run_cli(std::string("cluster --model ") + dir() + "/model.h5 --method " + m + " --k 4 --by action --json --out " +
                   dir() + "/cl_" + m + ".csv");
    ASSERT_EQ(r.status, 0) << r.err;
    json j = json::parse(r.out);
    EXPECT_EQ(j["labels"].size(), 36u);
    EXPECT_NEAR(j["scores"]["ari"].get<double>(), 1.0, 1e-12) << m;  // blobs far apart
    if (std::string(m) == "ward") {
      EXPECT_EQ(j["linkage"].size(), 35u);
    }
  }
  CliRun s = run_cli("score --truth " + dir() + "/model.h5:/labels/action --pred " + dir() + "/cl_ward.csv:cluster --model " +
                 dir() + "/model.h5 --json");
  ASSERT_EQ(s.status, 0) << s.err;
  json sj = json::parse(s.out);
  for (const char* f : {"purity", "ari", "nmi", "ami", "homogeneity", "completeness", "v_measure", "silhouette",
                        "davies_bouldin", "calinski_harabasz"})
    EXPECT_TRUE(sj.contains(f)) << f;
  CliRun rep = run_cli("report --model " + dir() + "/model.h5 --purity");
  ASSERT_EQ(rep.status, 0) << rep.err;
  EXPECT_NE(rep.out.find("| action | 4 |"), std::string::npos) << rep.out;
  CliRun rj = run_cli("report --model " + dir() + "/model.h5 --purity --json");
  ASSERT_EQ(rj.status, 0) << rj.err;
  json rjj = json::parse(rj.out);
  EXPECT_NEAR(rjj["factors"][1]["purity"]["kmeans"].get<double>(), 1.0, 1e-12);
  // Recognised points next to trained tasks 0..3.
  Points x = load_model(dir() + "/model.h5").points;
  write_recognized(dir() + "/rec.h5", Points(x.topRows(4).array() + 0.01));
  CliRun p = run_cli("place --model " + dir() + "/model.h5 --recognized " + dir() + "/rec.h5 --by action --json");
  ASSERT_EQ(p.status, 0) << p.err;
  json pj = json::parse(p.out);
  ASSERT_EQ(pj["points"].size(), 4u);
  EXPECT_EQ(pj["points"][2]["name"], "B_X");
  EXPECT_EQ(pj["points"][2]["nearest"][0]["index"], 2);
  EXPECT_TRUE(pj["points"][2]["cluster"]["inside"].get<bool>());
  EXPECT_TRUE(pj["points"][0]["factors"].contains("tool"));
}

TEST(AnalysisCli, BadInputIsRefusedWithMessages) {
  write_model(dir() + "/model.h5");
  write_model(dir() + "/bad_labels.h5", 36, true);
  const std::string m = " --model " + dir() + "/model.h5";
  expect_error("cluster" + m + " --k 40", "--k 40: must lie between 1 and the number of points (36)");
  expect_error("cluster" + m + " --k 4 --by colour", "unknown label column 'colour'");
  expect_error("pca --model " + dir() + "/bad_labels.h5", "/labels/tool holds 35 labels but /cs0 has 36 rows");
  {
    std::ofstream c(dir() + "/nan.csv");
    c << "1,2\n3,4\ninf,5\n";
    std::ofstream l(dir() + "/two.csv");
    l << "tool\nrake\nstick\n";
    std::ofstream one(dir() + "/one.csv");
    one << "c\n1\n1\n1\n";
  }
  expect_error("pca --points " + dir() + "/nan.csv", "non-finite value inf at row 2, column 0");
  npy::write_f64(dir() + "/three.npy", std::vector<double>(6, 1.0).data(), {3, 2});
  expect_error("report --points " + dir() + "/three.npy --labels " + dir() + "/two.csv",
               "has 3 points but " + dir() + "/two.csv has 2 label rows");
  expect_error("score --truth " + dir() + "/one.csv:c --pred " + dir() + "/one.csv:c --points " + dir() + "/three.npy",
               "a single cluster");
  expect_error("score --truth " + dir() + "/one.csv:c --pred " + dir() + "/two.csv:tool", "has 3 labels but");
}
