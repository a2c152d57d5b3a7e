// Fig. 9: PCA of the learned Cs(0) of the training tasks (the paper: the 16 pull tasks, PC1, PC4,
// PC6), colour by action, marker by tool, the recognised Cs(0) of the experiments projected on
// the same axes. Also the three 2-D projections and a scree plot. PCA: analysis/pca.hpp.
#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "analysis/pca.hpp"
#include "figures/palette.hpp"
#include "figures/csv.hpp"
#include "figures/figures.hpp"
#include "figures/registry.hpp"
#include "render/plot.hpp"

namespace cslens::figures {
namespace {

std::vector<int> selected(const LatentData& d, bool pull_only) {
  std::vector<int> idx;
  for (int i = 0; i < int(d.trained.rows()); ++i)
    if (!pull_only || d.action[i].rfind("pull", 0) == 0) idx.push_back(i);
  if (idx.size() < 2)
    throw std::invalid_argument(std::string("fig9: fewer than 2 ") + (pull_only ? "pull " : "") + "tasks to analyse");
  return idx;
}

// "PC4 (6.0 %)"; below 1 %, two significant digits ("PC6 (0.034 %)"), so that a small component's
// share does not read as zero.
std::string axis_title(const analysis::Pca& p, int c) {
  char b[64];
  const double pct = 100.0 * p.explained_variance_ratio[c];
  std::snprintf(b, sizeof b, pct < 1.0 ? "PC%d (%.2g %%)" : "PC%d (%.1f %%)", c + 1, pct);
  return b;
}

void check(const LatentData& d) {
  const size_t n = size_t(d.trained.rows());
  if (n == 0 || d.tool.size() != n || d.action.size() != n || d.name.size() != n)
    throw std::invalid_argument("latent figures: " + std::to_string(n) + " trained points need as many tool, action and name labels");
  if (d.recognized.rows() > 0 && d.recognized.cols() != d.trained.cols())
    throw std::invalid_argument("latent figures: recognised points have " + std::to_string(d.recognized.cols()) +
                                " dimensions, the trained ones " + std::to_string(d.trained.cols()));
  if (size_t(d.recognized.rows()) != d.recognized_names.size())
    throw std::invalid_argument("latent figures: recognised points and names differ in number");
}

}  // namespace

namespace {

// The PCA of the selected trained points, with them and the recognised points in its components.
struct Projected {
  std::vector<int> idx;  // the trained points fitted, rows of d.trained
  analysis::Pca pca;
  analysis::Points S, R;  // scores of the trained (idx order) and of the recognised points
  std::map<std::pair<std::string, std::string>, std::vector<int>> groups;  // (action, tool) -> rows of S
};

Projected project(const LatentData& d, bool pull_only) {
  Projected p;
  p.idx = selected(d, pull_only);
  analysis::Points X(p.idx.size(), d.trained.cols());
  for (size_t i = 0; i < p.idx.size(); ++i) X.row(i) = d.trained.row(p.idx[i]);
  p.pca = analysis::fit_pca(X);
  p.S = p.pca.transform(X);
  p.R = d.recognized.rows() ? p.pca.transform(d.recognized) : analysis::Points(0, p.pca.n_components());
  for (size_t i = 0; i < p.idx.size(); ++i) p.groups[{d.action[p.idx[i]], d.tool[p.idx[i]]}].push_back(int(i));
  return p;
}

// One series per (action, tool) group, in a stable order, then one per recognised point, on
// components a, b (and c unless it is -1).
std::vector<render::Series> pca_series(const LatentData& d, const Projected& p, int a, int b, int c) {
  std::vector<render::Series> ss;
  for (const auto& [key, members] : p.groups) {
    render::Series s;
    s.label = key.first + ", " + key.second;
    s.colour = figures::colour("action", key.first);
    s.marker = figures::marker("tool", key.second);
    s.line = render::LineStyle::None;
    s.marker_scale = 1.3;
    s.drop_lines = c >= 0;
    for (int i : members) {
      s.x.push_back(p.S(i, a)), s.y.push_back(p.S(i, b));
      if (c >= 0) s.z.push_back(p.S(i, c));
    }
    ss.push_back(s);
  }
  for (int m = 0; m < int(p.R.rows()); ++m) {
    render::Series s;
    s.label = d.recognized_names[m] + " (recognised)";
    s.colour = figures::colour("experiment", d.recognized_names[m]);
    s.marker = figures::marker("experiment", d.recognized_names[m]);
    s.line = render::LineStyle::None;
    s.marker_scale = 1.6;
    s.drop_lines = c >= 0;
    s.x = {p.R(m, a)}, s.y = {p.R(m, b)};
    if (c >= 0) s.z = {p.R(m, c)};
    ss.push_back(s);
  }
  return ss;
}

// The points on the chosen components (shared by the 3-D and 2-D figures).
Csv points_csv(const LatentData& d, const Projected& p, const std::vector<int>& comp) {
  std::vector<std::string> header{"set", "name", "tool", "action"};
  for (int c : comp) header.push_back("PC" + std::to_string(c + 1));
  Csv pts(header);
  for (size_t i = 0; i < p.idx.size(); ++i) {
    std::vector<std::string> r{"trained", d.name[p.idx[i]], d.tool[p.idx[i]], d.action[p.idx[i]]};
    for (int c : comp) r.push_back(num(p.S(i, c)));
    pts.row(r);
  }
  for (int m = 0; m < int(p.R.rows()); ++m) {
    std::vector<std::string> r{"recognised", d.recognized_names[m], "", ""};
    for (int c : comp) r.push_back(num(p.R(m, c)));
    pts.row(r);
  }
  return pts;
}

// Scree plot: explained variance ratio per component and its running sum; its table into scree.
render::Figure scree_figure(const analysis::Pca& pca, const std::vector<int>& comp, const std::string& what, Csv& scree) {
  render::Panel ps;
  ps.xlabel = "principal component", ps.ylabel = "explained variance ratio";
  render::Series ratio, cum, chosen;
  double run = 0;
  for (int c = 0; c < pca.n_components(); ++c) {
    run += pca.explained_variance_ratio[c];
    ratio.x.push_back(c + 1), ratio.y.push_back(pca.explained_variance_ratio[c]);
    cum.x.push_back(c + 1), cum.y.push_back(run);
    const bool shown = std::find(comp.begin(), comp.end(), c) != comp.end();
    if (shown) chosen.x.push_back(c + 1), chosen.y.push_back(pca.explained_variance_ratio[c]);
    scree.row({num(c + 1), num(pca.explained_variance[c]), num(pca.explained_variance_ratio[c]), num(run), shown ? "1" : "0"});
  }
  ratio.label = "per component", ratio.colour = figures::colour("action", "pull low"), ratio.marker = "●";
  cum.label = "cumulative", cum.colour = render::kInk, cum.line = render::LineStyle::Dashed;
  chosen.label = "shown in Fig. 9", chosen.colour = figures::colour("action", "pull high"), chosen.marker = "★";
  chosen.line = render::LineStyle::None, chosen.marker_scale = 1.5;
  ps.series = {cum, ratio, chosen};
  ps.x = {0.5, pca.n_components() + 0.5}, ps.y = {0, 1.05};
  render::Figure fs;
  fs.width = 1000, fs.height = 520;
  fs.title = "Scree plot: PCA of Cs(0) of " + what;
  fs.panels = {ps};
  return fs;
}

}  // namespace

std::vector<std::string> fig9_pca(const LatentData& d, const PcaFigureOptions& o, const Output& out) {
  check(d);
  const Projected p = project(d, o.pull_only);
  const analysis::Pca& pca = p.pca;
  const std::vector<int> comp = analysis::parse_components(o.components, pca.n_components());
  if (comp.size() != 2 && comp.size() != 3)
    throw std::invalid_argument("fig9: give 2 or 3 components (e.g. 1,4,6), not " + std::to_string(comp.size()));
  const size_t n = p.idx.size();
  const std::string what = o.pull_only ? "the " + std::to_string(n) + " pull tasks" : "all " + std::to_string(n) + " training tasks";
  std::vector<std::string> files;
  auto save = [&](const render::Figure& f, const std::string& stem) {
    files.push_back(out.path(stem, ".png"));
    render::draw(f, files.back());
    if (out.svg) files.push_back(out.path(stem, ".svg")), render::draw(f, files.back());
  };
  const Csv pts = points_csv(d, p, comp);
  if (comp.size() == 3) {
    render::Panel p3;
    p3.kind = render::PanelKind::XYZ;
    p3.xlabel = axis_title(pca, comp[0]), p3.ylabel = axis_title(pca, comp[1]), p3.zlabel = axis_title(pca, comp[2]);
    p3.altitude = o.altitude, p3.azimuth = o.azimuth;
    p3.series = pca_series(d, p, comp[0], comp[1], comp[2]);
    render::Figure f;
    f.width = 1150, f.height = 850;
    f.title = "PCA of Cs(0): " + what + " (colour: action, marker: tool)";
    f.legend_title = "action, tool";
    f.panels = {p3};
    save(f, "fig9_pca");
    files.push_back(out.path("fig9_pca", ".csv")), pts.write(files.back());
  }
  // 2-D projections: every pair of the chosen components.
  render::Figure f2;
  for (size_t i = 0; i < comp.size(); ++i)
    for (size_t j = i + 1; j < comp.size(); ++j) {
      render::Panel panel;
      panel.xlabel = axis_title(pca, comp[i]), panel.ylabel = axis_title(pca, comp[j]);
      panel.series = pca_series(d, p, comp[i], comp[j], -1);
      f2.panels.push_back(panel);
    }
  f2.cols = int(f2.panels.size());
  f2.width = 560 * f2.cols + 300, f2.height = 560;
  f2.title = "PCA of Cs(0), 2-D projections: " + what;
  f2.legend_title = "action, tool";
  save(f2, "fig9_pca_2d");
  files.push_back(out.path("fig9_pca_2d", ".csv")), pts.write(files.back());
  Csv scree({"component", "explained_variance", "ratio", "cumulative", "shown"});
  save(scree_figure(pca, comp, what, scree), "fig9_scree");
  files.push_back(out.path("fig9_scree", ".csv")), scree.write(files.back());
  return files;
}

// From a run (registry.hpp).
std::vector<std::string> make_fig9_pca(FigureJob& job, const std::string&, FigureOutcome& oc) {
  const LatentData& latent = job.latent();
  if (latent.recognized.rows() == 0) oc.note = "trained tasks only: " + job.run.path("recognized.h5") + " is missing";
  return fig9_pca(latent, job.pca, job.out);
}

}  // namespace cslens::figures
