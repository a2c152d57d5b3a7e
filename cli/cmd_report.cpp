// cslens report: which factors the space separates — per factor the silhouette and leave-one-out
// nearest-centroid accuracy, and with --purity the purity (and ARI) of k-means, Ward and spectral
// clusterings with k = the factor's number of labels. Markdown table, or the same numbers as JSON.
#include <cstdio>
#include <fstream>

#include "analysis/factor_metrics.hpp"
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

struct ReportArgs {
  PointsInput in;
  std::string components, sign = "component", factors, methods = "kmeans,ward,spectral", json_out;
  ClusterArgs c;
  bool purity = false, json = false;
};

std::string fmt(const nlohmann::json& v) {
  if (v.is_null()) return "–";
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v.get<double>());
  return b;
}

void run_report(const ReportArgs& a) {
  LoadedPoints lp = load_input(a.in);
  analysis::Points x = lp.x;
  if (!a.components.empty()) {
    analysis::Pca p = analysis::fit_pca(lp.x, analysis::parse_sign_rule(a.sign));
    x = analysis::select_columns(p.transform(lp.x), analysis::parse_components(a.components, p.n_components()));
  }
  if (!lp.has_labels()) throw std::invalid_argument("report needs labels: --model with /labels, or --labels FILE");
  std::vector<std::string> factors = a.factors.empty() ? default_factors(lp.labels) : split_list(a.factors);
  std::vector<std::string> methods = split_list(a.methods);
  nlohmann::json j = {{"source", lp.source}, {"n", x.rows()}, {"dim", x.cols()}, {"factors", nlohmann::json::array()}};
  for (const auto& f : factors) {
    analysis::Labeling y = lp.factor(f);
    analysis::FactorSeparation s = analysis::factor_separation(x, y, f);
    nlohmann::json fj = {{"factor", f}, {"labels", s.n_labels}, {"loo_accuracy", s.loo_accuracy},
                         {"majority", s.majority}, {"silhouette", nullptr}};
    if (s.has_silhouette) fj["silhouette"] = s.silhouette;
    fj["silhouette_sampled"] = s.silhouette_sampled;
    if (a.purity) {
      fj["purity"] = nlohmann::json::object();
      fj["ari"] = nlohmann::json::object();
      for (const auto& m : methods) {
        ClusterArgs c = a.c;
        c.method = m;
        c.k = s.n_labels;
        if (c.k < 1 || c.k >= x.rows()) {
          fj["purity"][m] = nullptr, fj["ari"][m] = nullptr;
          continue;
        }
        analysis::LabelScores ls = analysis::label_scores(y, analysis::encode_ids(run_clustering(x, c, nullptr)));
        fj["purity"][m] = ls.purity;
        fj["ari"][m] = ls.ari;
      }
    }
    j["factors"].push_back(fj);
  }
  if (!a.json_out.empty()) {
    write_text_file(a.json_out, j.dump(2) + "\n");  // checked and atomic
  }
  if (a.json) {
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("Factors separated by the space of %s (%ld points, %ld dimensions)\n\n", lp.source.c_str(),
              long(x.rows()), long(x.cols()));
  std::printf("| factor | labels | silhouette | LOO nearest-centroid acc. | majority |");
  if (a.purity)
    for (const auto& m : methods) std::printf(" purity %s |", m.c_str());
  std::printf("\n|---|---:|---:|---:|---:|");
  if (a.purity)
    for (size_t i = 0; i < methods.size(); ++i) std::printf("---:|");
  std::printf("\n");
  for (const auto& fj : j["factors"]) {
    std::printf("| %s | %d | %s | %s | %s |", fj["factor"].get<std::string>().c_str(), fj["labels"].get<int>(),
                fmt(fj["silhouette"]).c_str(), fmt(fj["loo_accuracy"]).c_str(), fmt(fj["majority"]).c_str());
    if (a.purity)
      for (const auto& m : methods) std::printf(" %s |", fmt(fj["purity"][m]).c_str());
    std::printf("\n");
  }
}

}  // namespace

void add_report(CLI::App& app) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report", "Which factors the latent space separates (Markdown table or JSON)");
  add_points_options(cmd, a->in);
  cmd->add_flag("--purity", a->purity, "add the purity of k-means, Ward and spectral clusterings (k = labels of the factor)");
  cmd->add_option("--factors", a->factors, "label columns, e.g. tool,object,action,effect (default those present)");
  cmd->add_option("--methods", a->methods, "clusterings for --purity, from kmeans,ward,spectral");
  add_pca_options(cmd, &a->components, &a->sign, "work in");
  cmd->add_option("--n-init", a->c.n_init, "k-means restarts");
  cmd->add_option("--seed", a->c.seed, "random seed");
  cmd->add_option("--neighbors", a->c.neighbors, "spectral: k-NN graph neighbours, the point itself included");
  cmd->add_option("--out", a->json_out, "also write the JSON object to this file");
  cmd->add_option("--json-out", a->json_out, "the old name of --out")->group("");  // hidden alias, one version
  cmd->add_flag("--json", a->json, "print one JSON object instead of the table");
  cmd->callback([a] { run_report(*a); });
}

}  // namespace cslens::cli
