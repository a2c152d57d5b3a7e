// Beyond the paper: how well Cs(0) separates each factor (cluster metrics), and, for each
// recognised experiment, the label distribution that harmonic propagation from the trained tasks
// gives it (analysis/factor_metrics.hpp, analysis/harmonic.hpp).
#include <stdexcept>

#include "analysis/factor_metrics.hpp"
#include "figures/palette.hpp"
#include "analysis/harmonic.hpp"
#include "analysis/pca.hpp"
#include "figures/csv.hpp"
#include "figures/figures.hpp"
#include "figures/registry.hpp"
#include "render/plot.hpp"

namespace cslens::figures {
namespace {

const std::vector<std::string>& column(const LatentData& d, const std::string& f) {
  if (f == "tool") return d.tool;
  if (f == "object") return d.object;
  if (f == "action") return d.action;
  return d.effect;
}

std::vector<std::string> factors_of(const LatentData& d) {
  std::vector<std::string> out;
  const size_t n = size_t(d.trained.rows());
  for (const char* f : {"tool", "object", "action", "effect"})
    if (column(d, f).size() == n) out.push_back(f);
  if (out.empty()) throw std::invalid_argument("latent charts: no label column matches the " + std::to_string(n) + " trained points");
  return out;
}

void save(const render::Figure& f, const Output& out, const std::string& stem, std::vector<std::string>& files) {
  files.push_back(out.path(stem, ".png"));
  render::draw(f, files.back());
  if (out.svg) files.push_back(out.path(stem, ".svg")), render::draw(f, files.back());
}

}  // namespace

std::vector<std::string> fig_cluster_metrics(const LatentData& d, const PcaFigureOptions& o, const Output& out) {
  const auto factors = factors_of(d);
  const analysis::Pca pca = analysis::fit_pca(d.trained);
  const auto comp = analysis::parse_components(o.components, pca.n_components());
  std::string comp_name;
  for (int c : comp) comp_name += (comp_name.empty() ? "PC" : ", PC") + std::to_string(c + 1);
  const std::vector<std::pair<std::string, analysis::Points>> spaces{
      {"Cs(0), all " + std::to_string(d.trained.cols()) + " dimensions", d.trained},
      {comp_name + " (PCA of all tasks)", analysis::select_columns(pca.transform(d.trained), comp)}};
  Csv csv({"space", "factor", "labels", "silhouette", "loo_nearest_centroid_accuracy", "majority_baseline"});
  render::Figure f;
  f.cols = 2, f.width = 1400, f.height = 600;
  f.title = "How well Cs(0) of the " + std::to_string(d.trained.rows()) + " training tasks separates each factor";
  for (auto& [name, X] : spaces) {
    render::Panel p;
    p.kind = render::PanelKind::Bars;
    p.title = name;
    p.ylabel = "score";
    p.y = {-0.25, 1.1};
    p.bars.categories = factors;
    p.bars.value_labels = true;
    render::BarSegment sil{"silhouette", figures::colour("action", "pull low"), {}, ""},
        loo{"leave-one-out nearest-centroid accuracy", figures::colour("action", "push low"), {}, ""},
        maj{"majority baseline (accuracy of always guessing the largest label)", render::kRecordedGrey, {}, ""};
    for (auto& fac : factors) {
      const auto sep = analysis::factor_separation(X, analysis::encode_labels(column(d, fac)), fac);
      const double s = sep.has_silhouette ? sep.silhouette : std::numeric_limits<double>::quiet_NaN();
      sil.values.push_back(s), loo.values.push_back(sep.loo_accuracy), maj.values.push_back(sep.majority);
      csv.row({name, fac, num(sep.n_labels), num(s), num(sep.loo_accuracy), num(sep.majority)});
    }
    p.bars.segments = {sil, loo, maj};
    f.panels.push_back(p);
  }
  f.legend = render::LegendPlace::Bottom;
  std::vector<std::string> files;
  save(f, out, "fig_cluster_metrics", files);
  files.push_back(out.path("fig_cluster_metrics", ".csv")), csv.write(files.back());
  return files;
}

std::vector<std::string> fig_label_propagation(const LatentData& d, const PcaFigureOptions& o, const Output& out) {
  const int M = int(d.recognized.rows());
  if (M == 0) throw std::invalid_argument("label propagation: no recognised points");
  if (d.recognized.cols() != d.trained.cols())
    throw std::invalid_argument("label propagation: recognised points have " + std::to_string(d.recognized.cols()) +
                                " dimensions, the trained ones " + std::to_string(d.trained.cols()));
  const auto factors = factors_of(d);
  analysis::HarmonicOptions ho;
  ho.k = std::min(o.harmonic_k, int(d.trained.rows() + M) - 1);
  Csv csv({"experiment", "factor", "label", "probability", "reached"});
  std::vector<render::Panel> panels(M);
  for (size_t fi = 0; fi < factors.size(); ++fi) {
    const auto y = analysis::encode_labels(column(d, factors[fi]));
    const auto h = analysis::harmonic_propagation(d.trained, y, d.recognized, ho);  // distribution (M, K)
    for (int m = 0; m < M; ++m)
      for (int k = 0; k < y.k(); ++k) {
        // One segment per label: its probability in this factor's bar, 0 in the others.
        render::BarSegment s{factors[fi] + ": " + y.names[k], figures::colour(factors[fi], y.names[k]),
                             std::vector<double>(factors.size(), 0.0), y.names[k]};
        s.values[fi] = h.distribution(m, k);
        panels[m].bars.segments.push_back(s);
        csv.row({d.recognized_names[m], factors[fi], y.names[k], num(h.distribution(m, k)), h.reached[m] ? "1" : "0"});
      }
  }
  render::Figure f;
  f.cols = std::min(M, 4), f.rows = (M + 3) / 4;
  f.width = 430 * f.cols + 380, f.height = 560 * f.rows;
  f.title = "Labels propagated to each recognised Cs(0) (harmonic, " + std::to_string(ho.k) + "-NN graph of the trained tasks)";
  for (int m = 0; m < M; ++m) {
    auto& p = panels[m];
    p.kind = render::PanelKind::Bars;
    p.title = d.recognized_names[m];
    p.ylabel = m % f.cols == 0 ? "probability" : "";
    p.y = {0, 1.02};
    p.bars.categories = factors;
    p.bars.stacked = true;
    p.bars.value_labels = true;
    f.panels.push_back(p);
  }
  std::vector<std::string> files;
  save(f, out, "fig_label_propagation", files);
  files.push_back(out.path("fig_label_propagation", ".csv")), csv.write(files.back());
  return files;
}

// From a run (registry.hpp).
std::vector<std::string> make_fig_cluster_metrics(FigureJob& job, const std::string&, FigureOutcome&) {
  return fig_cluster_metrics(job.latent(), job.pca, job.out);
}

std::vector<std::string> make_fig_label_propagation(FigureJob& job, const std::string&, FigureOutcome&) {
  const LatentData& latent = job.latent();
  job.run.require("recognized.h5");
  return fig_label_propagation(latent, job.pca, job.out);
}

}  // namespace cslens::figures
