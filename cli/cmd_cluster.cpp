// cslens cluster: k-means, Ward or spectral clustering of Cs(0) (or any points).
#include <cstdio>
#include <fstream>
#include <sstream>

#include "analysis/label_metrics.hpp"
#include "analysis/pca.hpp"
#include "cluster_run.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "core/atomic_file.hpp"
#include "core/text_file.hpp"
#include "points_input.hpp"

namespace cslens::cli {

namespace {

struct ClusterCmdArgs {
  PointsInput in;
  ClusterArgs c;
  std::string components, sign = "component", by, out;
  bool json = false;
};

std::string csv_quote(const std::string& v) {
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

void write_assignments(const std::string& path, const LoadedPoints& lp, const std::vector<int>& labels) {
  std::ostringstream o;
  o << "index,cluster";
  for (const auto& n : lp.labels.names) o << "," << n;
  o << "\n";
  for (size_t i = 0; i < labels.size(); ++i) {
    o << i << "," << labels[i];
    for (const auto& n : lp.labels.names) o << "," << csv_quote(lp.labels.columns.at(n)[i]);
    o << "\n";
  }
  write_text_file(path, o.str());  // checked and atomic: a failed write keeps the previous file
}

void run_cluster(const ClusterCmdArgs& a) {
  LoadedPoints lp = load_input(a.in);
  analysis::Points x = lp.x;
  if (!a.components.empty()) {
    analysis::Pca p = analysis::fit_pca(lp.x, analysis::parse_sign_rule(a.sign));
    x = analysis::select_columns(p.transform(lp.x), analysis::parse_components(a.components, p.n_components()));
  }
  analysis::Labeling truth;
  if (!a.by.empty()) truth = lp.factor(a.by);  // refuse an unknown column before the work
  nlohmann::json j;
  std::vector<int> labels = run_clustering(x, a.c, &j);
  j["method"] = a.c.method;
  j["k"] = a.c.k;
  j["n"] = x.rows();
  j["dim"] = x.cols();
  j["labels"] = labels;
  if (!a.by.empty()) {
    analysis::LabelScores s = analysis::label_scores(truth, analysis::encode_ids(labels));
    j["scores"] = {{"by", a.by}, {"purity", s.purity}, {"ari", s.ari}, {"nmi", s.nmi}, {"ami", s.ami},
                   {"homogeneity", s.homogeneity}, {"completeness", s.completeness}, {"v_measure", s.v_measure}};
  }
  if (!a.out.empty()) write_assignments(a.out, lp, labels);
  if (a.json) {
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::vector<int> size(a.c.k, 0);
  for (int l : labels) ++size[l];
  std::printf("%s clustering of %s into %d clusters (%ld points, %ld dimensions)\n", a.c.method.c_str(),
              lp.source.c_str(), a.c.k, long(x.rows()), long(x.cols()));
  for (int c = 0; c < a.c.k; ++c) std::printf("  cluster %d: %d points\n", c, size[c]);
  if (j.contains("inertia")) std::printf("inertia %.6g\n", j["inertia"].get<double>());
  if (j.contains("scores"))
    std::printf("against %s: purity %.4f  ARI %.4f  NMI %.4f  AMI %.4f\n", a.by.c_str(), j["scores"]["purity"].get<double>(),
                j["scores"]["ari"].get<double>(), j["scores"]["nmi"].get<double>(), j["scores"]["ami"].get<double>());
  if (!a.out.empty()) std::printf("assignments written to %s\n", a.out.c_str());
}

}  // namespace

void add_cluster(CLI::App& app) {
  auto a = std::make_shared<ClusterCmdArgs>();
  CLI::App* cmd = app.add_subcommand("cluster", "K-means, Ward or spectral clustering of Cs(0) or any points");
  add_points_options(cmd, a->in);
  cmd->add_option("--method", a->c.method, "kmeans, ward or spectral")->check(CLI::IsMember({"kmeans", "ward", "spectral"}));
  cmd->add_option("--k", a->c.k, "number of clusters")->required();
  cmd->add_option("--n-init", a->c.n_init, "k-means restarts (best inertia kept)");
  cmd->add_option("--seed", a->c.seed, "random seed");
  cmd->add_option("--neighbors", a->c.neighbors, "spectral: k-NN graph neighbours, the point itself included");
  cmd->add_option("--solver", a->c.solver, "spectral eigen-solver: auto, lanczos or shift-invert");
  add_pca_options(cmd, &a->components, &a->sign, "cluster in");
  cmd->add_option("--by", a->by, "label column to score the clusters against");
  cmd->add_option("--out", a->out, "write index,cluster[,labels...] as CSV");
  cmd->add_flag("--json", a->json, "print one JSON object");
  cmd->callback([a] { run_cluster(*a); });
}

}  // namespace cslens::cli
