// cslens score: every metric of a given assignment against a truth labelling (and, with points,
// the internal metrics of the assignment).
#include <cstdio>

#include "analysis/label_metrics.hpp"
#include "analysis/point_metrics.hpp"
#include "commands.hpp"
#include "points_input.hpp"

namespace cslens::cli {

namespace {

struct ScoreArgs {
  PointsInput in;
  std::string truth, pred;
  int silhouette_sample = analysis::kSilhouetteSample;
  long seed = 0;
  bool json = false;
};

void run_score(const ScoreArgs& a) {
  std::vector<std::string> t = read_label_spec(a.truth), p = read_label_spec(a.pred);
  if (t.size() != p.size())
    throw std::invalid_argument(a.truth + " has " + std::to_string(t.size()) + " labels but " + a.pred + " has " +
                                std::to_string(p.size()));
  analysis::Labeling yt = analysis::encode_labels(t), yp = analysis::encode_labels(p);
  analysis::LabelScores s = analysis::label_scores(yt, yp);
  nlohmann::json j = {{"n", t.size()}, {"truth_labels", yt.k()}, {"pred_labels", yp.k()},
                      {"purity", s.purity}, {"ari", s.ari}, {"nmi", s.nmi}, {"ami", s.ami},
                      {"homogeneity", s.homogeneity}, {"completeness", s.completeness}, {"v_measure", s.v_measure}};
  if (!a.in.model.empty() || !a.in.points.empty()) {
    LoadedPoints lp = load_input(a.in);
    analysis::check_count(lp.x, yp, lp.source + " against " + a.pred);
    analysis::check_label_range(lp.x, yp, "silhouette");
    int sampled = 0;
    j["silhouette"] = analysis::silhouette_auto(lp.x, yp, a.silhouette_sample, uint64_t(a.seed),
                                                analysis::kSilhouetteExactMax, &sampled);
    j["silhouette_sampled"] = sampled;
    j["davies_bouldin"] = analysis::davies_bouldin(lp.x, yp);
    j["calinski_harabasz"] = analysis::calinski_harabasz(lp.x, yp);
  }
  if (a.json) {
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("%s against %s (%zu points, %d true labels, %d predicted)\n", a.pred.c_str(), a.truth.c_str(), t.size(),
              yt.k(), yp.k());
  for (const char* key : {"purity", "ari", "nmi", "ami", "homogeneity", "completeness", "v_measure", "silhouette",
                          "davies_bouldin", "calinski_harabasz"})
    if (j.contains(key)) std::printf("  %-18s %.6f\n", key, j[key].get<double>());
}

}  // namespace

void add_score(CLI::App& app) {
  auto a = std::make_shared<ScoreArgs>();
  CLI::App* cmd = app.add_subcommand("score", "All metrics of an assignment against a truth labelling");
  cmd->add_option("--truth", a->truth, "FILE:COLUMN of the true labels (labels.csv:tool, model.h5:/labels/tool)")->required();
  cmd->add_option("--pred", a->pred, "FILE:COLUMN of the assignment (e.g. clusters.csv:cluster)")->required();
  add_points_options(cmd, a->in);
  cmd->add_option("--silhouette-sample", a->silhouette_sample,
                  "beyond 20,000 points, the silhouette is the mean over this many sampled points");
  cmd->add_option("--seed", a->seed, "seed of the silhouette sample");
  cmd->add_flag("--json", a->json, "print one JSON object");
  cmd->callback([a] { run_score(*a); });
}

}  // namespace cslens::cli
