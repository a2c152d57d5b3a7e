// cslens place: where recognised Cs(0) land in the trained space — nearest trained tasks, nearest
// cluster with Mahalanobis distance and spread, harmonic label distributions per factor.
#include <cstdio>

#include "analysis/kmeans.hpp"
#include "analysis/pca.hpp"
#include "analysis/placement.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "points_input.hpp"

namespace cslens::cli {

namespace {

struct PlaceArgs {
  PointsInput in;
  std::string recognized, new_points, components, sign = "component", by, clusters, factors;
  analysis::PlaceOptions opt;
  bool json = false;
};

analysis::RecognizedPoints recognised_points(const PlaceArgs& a) {
  if (a.recognized.empty() == a.new_points.empty())
    throw std::invalid_argument("give exactly one of --recognized recognized.h5 or --new-points FILE");
  if (!a.recognized.empty()) return analysis::load_recognized(a.recognized);
  analysis::RecognizedPoints rec;
  rec.points = analysis::load_points(a.new_points);
  for (Eigen::Index i = 0; i < rec.points.rows(); ++i) rec.names.push_back(std::to_string(i));
  return rec;
}

// Clusters of the trained points tr: k-means in the space (--clusters kmeans:K) or a label column;
// `by` names the choice.
analysis::Labeling trained_clusters(const PlaceArgs& a, const LoadedPoints& lp, const analysis::Points& tr, std::string& by) {
  if (a.clusters.empty()) {
    by = !a.by.empty() ? a.by : (lp.labels.columns.count("tool") ? "tool" : "");
    if (by.empty()) throw std::invalid_argument("give --by COLUMN or --clusters kmeans:K");
    return lp.factor(by);
  }
  if (a.clusters.rfind("kmeans:", 0) != 0) throw std::invalid_argument("--clusters '" + a.clusters + "': expected kmeans:K");
  analysis::KMeansOptions ko;
  try {
    ko.k = std::stoi(a.clusters.substr(7));
  } catch (const std::exception&) {
    throw std::invalid_argument("--clusters '" + a.clusters + "': K is not a number");
  }
  by = a.clusters;
  return analysis::encode_ids(analysis::kmeans(tr, ko).labels);
}

nlohmann::json placement_json(const PlaceArgs& a, const LoadedPoints& lp, const analysis::RecognizedPoints& rec,
                              const std::vector<int>& sel, const analysis::Points& q, const std::string& clusters_by,
                              const analysis::PlacementResult& r) {
  nlohmann::json j;
  std::vector<int> numbers;
  for (int c : sel) numbers.push_back(c + 1);
  j["space"] = {{"component_numbers", numbers}, {"sign", a.sign}};
  j["clusters_by"] = clusters_by;
  j["level"] = r.spread.level;
  j["threshold"] = r.spread.threshold;
  j["harmonic"] = {{"k", a.opt.harmonic.k}, {"sigma", r.harmonic_sigma}};
  for (const auto& c : r.spread.clusters)
    j["clusters"].push_back({{"name", c.name}, {"size", c.size}, {"centroid", to_json(c.centroid)},
                             {"covariance", c.kind}, {"alpha", c.alpha}});
  const bool named = lp.labels.columns.count("name") > 0;
  for (size_t m = 0; m < r.points.size(); ++m) {
    const analysis::Placed& p = r.points[m];
    nlohmann::json pj = {{"name", rec.names[m]}, {"coords", to_json(Eigen::RowVectorXd(q.row(m)))}};
    for (size_t i = 0; i < p.nearest.size(); ++i) {
      nlohmann::json nj = {{"index", p.nearest[i]}, {"distance", p.nearest_dist[i]}};
      if (named) nj["name"] = lp.labels.columns.at("name")[p.nearest[i]];
      pj["nearest"].push_back(nj);
    }
    pj["cluster"] = {{"name", r.spread.clusters[p.cluster].name}, {"centroid_distance", p.centroid_distance},
                     {"mahalanobis", p.mahalanobis}, {"inside", p.inside}};
    pj["factors"] = nlohmann::json::object();
    for (const auto& f : p.factors)
      pj["factors"][f.factor] = {{"labels", f.labels}, {"p", f.p}, {"most_likely", f.most_likely}, {"reached", f.reached}};
    j["points"].push_back(pj);
  }
  return j;
}

void print_placement(const nlohmann::json& j, const LoadedPoints& lp) {
  const nlohmann::json points = j.value("points", nlohmann::json::array());
  std::printf("placement of %zu recognised points in the PCA space of %s (clusters by %s, %.0f%% spread)\n",
              points.size(), lp.source.c_str(), j.at("clusters_by").get<std::string>().c_str(),
              100 * j.at("level").get<double>());
  for (const auto& pj : points) {
    std::printf("%s: nearest", pj["name"].get<std::string>().c_str());
    for (const auto& nj : pj.value("nearest", nlohmann::json::array()))
      std::printf(" %s (%.3g)", nj.contains("name") ? nj["name"].get<std::string>().c_str()
                                                    : std::to_string(nj["index"].get<int>()).c_str(),
                  nj["distance"].get<double>());
    std::printf("\n  cluster %s: Mahalanobis %.3g, %s\n", pj["cluster"]["name"].get<std::string>().c_str(),
                pj["cluster"]["mahalanobis"].get<double>(), pj["cluster"]["inside"].get<bool>() ? "inside" : "outside");
    for (auto& [f, fj] : pj["factors"].items())
      std::printf("  %-8s %s%s\n", f.c_str(), fj["most_likely"].get<std::string>().c_str(),
                  fj["reached"].get<bool>() ? "" : " (not reached: uniform)");
  }
}

void run_place(PlaceArgs a) {
  LoadedPoints lp = load_input(a.in);
  const analysis::RecognizedPoints rec = recognised_points(a);
  if (rec.points.cols() != lp.x.cols())
    throw std::invalid_argument("recognised points have " + std::to_string(rec.points.cols()) +
                                " dimensions but the trained points " + std::to_string(lp.x.cols()));
  // The space: the trained PCA (all components unless --components).
  analysis::Pca pca = analysis::fit_pca(lp.x, analysis::parse_sign_rule(a.sign));
  std::vector<int> sel;
  if (a.components.empty())
    for (int c = 0; c < pca.n_components(); ++c) sel.push_back(c);
  else
    sel = analysis::parse_components(a.components, pca.n_components());
  analysis::Points tr = analysis::select_columns(pca.transform(lp.x), sel);
  analysis::Points q = analysis::select_columns(pca.transform(rec.points), sel);
  std::string clusters_by;
  const analysis::Labeling clusters = trained_clusters(a, lp, tr, clusters_by);
  std::vector<analysis::NamedLabeling> factors;
  if (lp.has_labels())
    for (const auto& f : a.factors.empty() ? default_factors(lp.labels) : split_list(a.factors))
      factors.push_back({f, lp.factor(f)});
  const analysis::PlacementResult r = analysis::place(tr, q, clusters, factors, a.opt);
  const nlohmann::json j = placement_json(a, lp, rec, sel, q, clusters_by, r);
  if (a.json)
    std::printf("%s\n", j.dump().c_str());
  else
    print_placement(j, lp);
}

}  // namespace

void add_place(CLI::App& app) {
  auto a = std::make_shared<PlaceArgs>();
  CLI::App* cmd = app.add_subcommand("place", "Place recognised Cs(0) in the trained latent space");
  add_points_options(cmd, a->in);
  cmd->add_option("--recognized", a->recognized, "recognized.h5 from `cslens recognize` (/cs0, /experiments/name)");
  cmd->add_option("--new-points", a->new_points, "recognised points in any points format instead");
  add_pca_options(cmd, &a->components, &a->sign, "place in");
  cmd->add_option("--by", a->by, "label column whose groups are the clusters (default tool)");
  cmd->add_option("--clusters", a->clusters, "kmeans:K to cluster the trained points instead");
  cmd->add_option("--factors", a->factors, "label columns to propagate, e.g. tool,object,action,effect");
  cmd->add_option("--k", a->opt.k_nearest, "nearest trained tasks to list");
  cmd->add_option("--neighbors,--graph-k", a->opt.harmonic.k, "neighbours of the label-propagation graph (as cluster and report name it)");
  cmd->add_option("--sigma", a->opt.harmonic.sigma, "edge weight scale (default: median neighbour distance)");
  cmd->add_option("--level", a->opt.level, "share of a cluster's spread counted as inside (chi-square quantile)");
  cmd->add_flag("--json", a->json, "print one JSON object");
  cmd->callback([a] { run_place(*a); });
}

}  // namespace cslens::cli
