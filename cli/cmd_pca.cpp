// cslens pca: principal components of Cs(0) (or any points), scikit-learn's definitions.
#include <cstdio>

#include "analysis/pca.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "points_input.hpp"

namespace cslens::cli {

namespace {

struct PcaArgs {
  PointsInput in;
  std::string components, sign = "component", project;
  bool whiten = false, json = false;
};

void run_pca(const PcaArgs& a) {
  LoadedPoints lp = load_input(a.in);
  analysis::Pca p = analysis::fit_pca(lp.x, analysis::parse_sign_rule(a.sign),
                                      a.whiten ? analysis::Whiten::Yes : analysis::Whiten::No);
  std::vector<int> sel;
  if (a.components.empty())
    for (int c = 0; c < p.n_components(); ++c) sel.push_back(c);
  else
    sel = analysis::parse_components(a.components, p.n_components());
  analysis::Points scores = analysis::select_columns(p.transform(lp.x), sel);  // (N, |sel|)
  analysis::Points projected;  // (M, |sel|) new points, training mean and components
  if (!a.project.empty()) {
    analysis::Points nx = a.project.size() > 3 && a.project.substr(a.project.size() - 3) == ".h5"
                              ? analysis::load_recognized(a.project).points
                              : analysis::load_points(a.project);
    projected = analysis::select_columns(p.transform(nx), sel);
  }
  if (a.json) {
    nlohmann::json j;
    j["n"] = lp.x.rows();
    j["dim"] = lp.x.cols();
    j["sign"] = a.sign;
    j["whiten"] = a.whiten;
    std::vector<int> numbers;
    for (int c : sel) numbers.push_back(c + 1);
    j["component_numbers"] = numbers;
    j["mean"] = to_json(p.mean);
    nlohmann::json comps = nlohmann::json::array(), ev = nlohmann::json::array(), evr = nlohmann::json::array();
    for (int c : sel) {
      comps.push_back(to_json(Eigen::RowVectorXd(p.components.row(c))));
      ev.push_back(p.explained_variance(c));
      evr.push_back(p.explained_variance_ratio(c));
    }
    j["components"] = comps;
    j["explained_variance"] = ev;
    j["explained_variance_ratio"] = evr;
    j["scores"] = to_json(scores);
    if (!a.project.empty()) j["projected"] = to_json(projected);
    if (lp.has_labels()) j["labels"] = lp.labels.columns;
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("PCA of %s: %ld points x %ld dimensions, sign rule %s%s\n", lp.source.c_str(), long(lp.x.rows()),
              long(lp.x.cols()), a.sign.c_str(), a.whiten ? ", whitened" : "");
  std::printf("%4s %14s %10s %10s\n", "PC", "variance", "ratio", "cumul.");
  double cum = 0;
  for (int c = 0; c < p.n_components(); ++c) {
    cum += p.explained_variance_ratio(c);
    std::printf("%4d %14.6g %10.4f %10.4f\n", c + 1, p.explained_variance(c), p.explained_variance_ratio(c), cum);
  }
  if (!a.project.empty()) std::printf("%ld points of %s projected (see --json)\n", long(projected.rows()), a.project.c_str());
  std::printf("(--json prints the mean, components and scores)\n");
}

}  // namespace

void add_pca(CLI::App& app) {
  auto a = std::make_shared<PcaArgs>();
  CLI::App* cmd = app.add_subcommand("pca", "Principal components of Cs(0) or any points (scikit-learn definitions)");
  add_points_options(cmd, a->in);
  add_pca_options(cmd, &a->components, &a->sign, "report");
  cmd->add_option("--project", a->project,
                  "new points to project with the training mean and components (recognized.h5 or any points file)");
  cmd->add_flag("--whiten", a->whiten, "divide scores by the square root of the explained variance");
  cmd->add_flag("--json", a->json, "print one JSON object");
  cmd->callback([a] { run_pca(*a); });
}

}  // namespace cslens::cli
