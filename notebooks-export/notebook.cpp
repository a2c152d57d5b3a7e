#include "notebooks-export/notebook.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/pca.hpp"
#include "core/dataset.hpp"
#include "core/text_file.hpp"
#include "figures/inputs.hpp"
#include "mtrnn/checkpoint.hpp"

namespace cslens::exports {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// nbformat's multiline string: one entry per line, each keeping its "\n" but the last.
Json lines(const std::string& text) {
  Json a = Json::array();
  size_t i = 0;
  while (i < text.size()) {
    size_t j = text.find('\n', i);
    if (j == std::string::npos) j = text.size() - 1;
    a.push_back(text.substr(i, j - i + 1));
    i = j + 1;
  }
  return a;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  return s;
}

std::string py_list(const std::vector<int>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}
std::string py_str(const std::string& s) { return nlohmann::json(s).dump(); }  // a JSON string is a Python literal

class Builder {
 public:
  void markdown(const std::string& id, const std::string& text) {
    cells_.push_back({{"cell_type", "markdown"}, {"id", id}, {"metadata", Json::object()}, {"source", lines(text)}});
  }
  // A code cell whose pre-filled output is the toolkit's own PNG (when it exists).
  void code(const std::string& id, const std::string& source, const std::string& png = "", const std::string& alt = "") {
    Json outputs = Json::array();
    if (!png.empty() && fs::is_regular_file(png)) {
      const std::string bytes = slurp(png);
      outputs.push_back({{"output_type", "display_data"},
                         {"data", {{"image/png", base64(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size())},
                                   {"text/plain", lines("<" + alt + ": the figure cslens drew, " +
                                                        fs::path(png).filename().string() + ">")}}},
                         {"metadata", Json::object()}});
    }
    cells_.push_back({{"cell_type", "code"}, {"execution_count", nullptr}, {"id", id}, {"metadata", Json::object()},
                      {"outputs", outputs}, {"source", lines(source)}});
  }
  size_t size() const { return cells_.size(); }
  Json notebook() const {
    return {{"cells", cells_},
            {"metadata",
             {{"kernelspec", {{"display_name", "Python 3"}, {"language", "python"}, {"name", "python3"}}},
              {"language_info", {{"name", "python"}}}}},
            {"nbformat", 4},
            {"nbformat_minor", 5}};
  }

 private:
  Json cells_ = Json::array();
};

const char* kSetup = R"py(# The run's files are opened from RUN, relative to this notebook's folder (Jupyter starts
# kernels there), so the folder can be moved or shared with the notebook inside.
import json, os
import numpy as np
import h5py
import matplotlib
import matplotlib.pyplot as plt

RUN = @RUN@
DT = @DT@  # seconds per step

def path(name):
    return os.path.join(RUN, name)

def names(f, key):
    return list(f[key].asstr()[()])

print("run files:", sorted(n for n in os.listdir(RUN) if n.endswith((".h5", ".json", ".md"))))
)py";

const char* kFig5 = R"py(# Fig. 5: the six joint angles rescaled to [-1, 1] with the per-joint min and max of the training set;
# the trained task the experiment should recall dotted, the motion generated from its recognised Cs(0) solid.
EXPERIMENT, TARGET = @EXPERIMENT@, @TARGET@  # TARGET: world.h5 sequence @TARGET_NAME@
with h5py.File(path("world.h5"), "r") as w, h5py.File(path("recognized.h5"), "r") as r:
    joints = w["joints"][()]                                   # (N, T, 6) radians
    trained = joints[TARGET]
    generated = r["generated/joints"][names(r, "experiments/name").index(EXPERIMENT)]  # (T, 6)
lo, hi = joints.min(axis=(0, 1)), joints.max(axis=(0, 1))
rescale = lambda q: 2 * (q - lo) / np.where(hi > lo, hi - lo, 1) - 1
t = np.arange(len(generated)) * DT
fig, ax = plt.subplots(figsize=(8, 4))
for j in range(joints.shape[2]):
    colour = plt.cm.tab10(j)
    ax.plot(t, rescale(trained)[:, j], ":", color=colour)
    ax.plot(t, rescale(generated)[:, j], "-", color=colour, label=f"joint {j}")
ax.set(xlabel="time [s]", ylabel="joint angle, rescaled", ylim=(-1.1, 1.1),
       title=f"Fig. 5: joint angles of {EXPERIMENT} (solid: generated; dotted: trained task)")
ax.legend(ncol=6, fontsize=8, loc="lower center")
plt.show()
)py";

const char* kFig6 = R"py(# Fig. 6: per experiment, the given initial frame and goal (blue) and the frames predicted from its
# recognised Cs(0) (red).
ROWS, STEPS = @ROWS@, @STEPS@
with h5py.File(path("eval.h5"), "r") as e, h5py.File(path("generated.h5"), "r") as g:
    experiments, sequence = names(e, "experiments/name"), e["experiments/sequence"][()]
    generated = names(g, "names")
    rows = [n for n in ROWS if n in experiments and n in generated]
    fig, axes = plt.subplots(len(rows), len(STEPS) + 2, squeeze=False,
                             figsize=(1.25 * (len(STEPS) + 2), 1.05 * len(rows) + 0.6))
    for i, name in enumerate(rows):
        k = experiments.index(name)
        images = ([e["images"][sequence[k], 0]] + [g["frames"][generated.index(name), s] for s in STEPS]
                  + [e["experiments/goal"][k]])
        for j, image in enumerate(images):
            ax = axes[i][j]
            ax.imshow(image)
            ax.set_xticks([]), ax.set_yticks([])
            given = j in (0, len(images) - 1)
            for spine in ax.spines.values():
                spine.set_color("tab:blue" if given else "tab:red"), spine.set_linewidth(2)
            if i == 0:
                ax.set_title("initial" if j == 0 else "goal" if given else f"t = {STEPS[j - 1]}", fontsize=8)
        axes[i][0].set_ylabel(name, rotation=0, ha="right", va="center")
fig.suptitle("Fig. 6: given images (blue) and predicted images (red)")
plt.show()
)py";

const char* kTransitions = R"py(# Figs. 7 and 8: the motion generated for an experiment, played in the world with the unknown tool
# (executed.h5): the head camera's frames through time and the object's path on the table.
# (cslens draws the same motions rendered from an observer's viewpoint: the output below.)
EXPERIMENT, STEPS = @EXPERIMENT@, @STEPS@
with h5py.File(path("executed.h5"), "r") as x:
    k = names(x, "labels/name").index(EXPERIMENT)
    frames, pose = x["images"][k], x["object_pose"][k]        # (T, H, W, 3), (T, 7)
fig = plt.figure(figsize=(1.4 * len(STEPS) + 3, 2.2))
for j, s in enumerate(STEPS):
    ax = fig.add_subplot(1, len(STEPS) + 2, j + 1)
    ax.imshow(frames[s]), ax.set_xticks([]), ax.set_yticks([])
    ax.set_title(f"{s * DT:.1f} s", fontsize=8)
ax = fig.add_subplot(1, len(STEPS) + 2, (len(STEPS) + 1, len(STEPS) + 2))
ax.plot(pose[:, 1] * 100, pose[:, 0] * 100, "-", color="tab:red")
ax.plot(pose[0, 1] * 100, pose[0, 0] * 100, "o", color="tab:blue")
ax.set(xlabel="y [cm]", ylabel="x [cm]", title="object path")
ax.invert_xaxis(), ax.set_aspect("equal", "datalim")
fig.suptitle(f"@TITLE@: {EXPERIMENT} played in the world")
fig.tight_layout()
plt.show()
)py";

const char* kPca = R"py(# Fig. 9: PCA of Cs(0), exactly as cslens computes it (scikit-learn's PCA: centred SVD; each axis's sign
# makes its entry of largest magnitude positive), of the pull tasks, with the recognised experiments.
def pca(X):
    mean = X.mean(axis=0)
    _, s, components = np.linalg.svd(X - mean, full_matrices=False)
    components *= np.sign(components[np.arange(len(components)), np.abs(components).argmax(axis=1)])[:, None]
    variance = s ** 2 / (len(X) - 1)
    return mean, components, variance / variance.sum()

with h5py.File(path("model.h5"), "r") as m:
    cs0, tool, action = m["cs0"][()], names(m, "labels/tool"), names(m, "labels/action")
recognised, recognised_names = np.zeros((0, cs0.shape[1])), []
if os.path.exists(path("recognized.h5")):
    with h5py.File(path("recognized.h5"), "r") as r:
        recognised, recognised_names = r["cs0"][()], names(r, "experiments/name")

_, _, ratio_all = pca(cs0)
print("PCA of all trained Cs(0), explained variance ratio:", np.round(ratio_all, 4))
print(f"PC1 explained_variance_ratio (all trained Cs(0)): {ratio_all[0]:.9f}")

pull = [i for i, a in enumerate(action) if a.startswith("pull")]
mean, components, ratio = pca(cs0[pull])
AXES = @AXES@  # 0-based: PC@AXES_TITLE@
scores = (cs0[pull] - mean) @ components.T
placed = (recognised - mean) @ components.T
fig = plt.figure(figsize=(7, 6))
ax = fig.add_subplot(projection="3d")
groups = sorted({(action[i], tool[i]) for i in pull})
markers = {"stick": "o", "rake": "^"}
for g, (a, t) in enumerate(groups):
    members = [k for k, i in enumerate(pull) if (action[i], tool[i]) == (a, t)]
    ax.scatter(*[scores[members, c] for c in AXES], s=40, color=plt.cm.tab10(sorted({x for x, _ in groups}).index(a)),
               marker=markers.get(t, "s"), label=f"{a}, {t}")
for k, name in enumerate(recognised_names):
    ax.scatter(*[placed[k:k + 1, c] for c in AXES], s=90, marker="*", color="k")
    ax.text(*[placed[k, c] for c in AXES], " " + name, fontsize=9)
ax.set_xlabel(f"PC{AXES[0] + 1} ({100 * ratio[AXES[0]]:.1f} %)"), ax.set_ylabel(f"PC{AXES[1] + 1} ({100 * ratio[AXES[1]]:.1f} %)")
if len(AXES) == 3:
    ax.set_zlabel(f"PC{AXES[2] + 1} ({100 * ratio[AXES[2]]:.1f} %)")
ax.view_init(elev=24, azim=38)
ax.legend(fontsize=8, loc="upper left")
ax.set_title(f"Fig. 9: Cs(0) of the {len(pull)} pull tasks; recognised experiments as stars")
plt.show()
)py";

const char* kMetrics = R"py(# Beyond the paper: how well each factor separates in the Cs(0) space (report.json): silhouette, and the
# leave-one-out nearest-centroid accuracy beside the majority baseline.
with open(path("report.json")) as f:
    report = json.load(f)
factors = [r["factor"] for r in report["factors"]]
x = np.arange(len(factors))
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6))
a.bar(x, [r["silhouette"] for r in report["factors"]], color="tab:blue")
a.set(xticks=x, xticklabels=factors, ylabel="silhouette", title="silhouette of Cs(0) per factor")
a.axhline(0, color="k", linewidth=0.8)
b.bar(x - 0.2, [r["loo_accuracy"] for r in report["factors"]], 0.4, label="leave-one-out accuracy", color="tab:green")
b.bar(x + 0.2, [r["majority"] for r in report["factors"]], 0.4, label="majority baseline", color="tab:gray")
b.set(xticks=x, xticklabels=factors, ylim=(0, 1), title="nearest-centroid accuracy per factor")
b.legend(fontsize=8)
plt.show()
)py";

const char* kPropagation = R"py(# Beyond the paper: the labels propagated (harmonic function on the k-NN graph) from the trained tasks
# to each recognised Cs(0) (placement.json), one panel per factor.
with open(path("placement.json")) as f:
    placement = json.load(f)
points = placement["points"]
factors = list(points[0]["factors"]) if points else []
fig, axes = plt.subplots(1, max(1, len(factors)), figsize=(3.2 * max(1, len(factors)), 2.8), squeeze=False)
for ax, factor in zip(axes[0], factors):
    left = np.zeros(len(points))
    labels = points[0]["factors"][factor]["labels"]
    for j, label in enumerate(labels):
        p = np.array([q["factors"][factor]["p"][j] for q in points])
        ax.barh([q["name"] for q in points], p, left=left, label=label, color=plt.cm.tab10(j % 10))
        left += p
    ax.set(xlim=(0, 1), title=factor, xlabel="propagated probability")
    ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.25), ncol=2)
plt.tight_layout()
plt.show()
)py";

std::string placement_markdown(const std::string& path) try {
  std::ifstream in(path);
  const nlohmann::json p = nlohmann::json::parse(in, nullptr, false);
  if (p.is_discarded() || !p.contains("points")) return "`placement.json` could not be read.\n";
  std::ostringstream md;
  md << "## Placement of the recognised points in the trained space\n\n"
     << "From `placement.json` (`cslens place`): the cluster of trained tasks by " << p.value("clusters_by", "")
     << " each recognised Cs(0) falls in, and the most likely label of each factor by harmonic propagation.\n\n";
  std::vector<std::string> factors;
  if (!p["points"].empty())
    for (auto& [k, v] : p["points"][0]["factors"].items()) factors.push_back(k);
  md << "| point | cluster | inside | Mahalanobis |";
  for (auto& f : factors) md << " " << f << " |";
  md << "\n|---|---|---|---:|";
  for (size_t i = 0; i < factors.size(); ++i) md << "---|";
  md << "\n";
  for (const auto& q : p["points"]) {
    const auto& c = q.value("cluster", nlohmann::json::object());
    char m[32];
    std::snprintf(m, sizeof m, "%.2f", c.value("mahalanobis", 0.0));
    md << "| " << q.value("name", "") << " | " << c.value("name", "") << " | " << (c.value("inside", false) ? "yes" : "no")
       << " | " << m << " |";
    for (auto& f : factors) {
      const auto& fj = q["factors"][f];
      double best = 0;
      for (double v : fj.value("p", std::vector<double>{})) best = std::max(best, v);
      char b[16];
      std::snprintf(b, sizeof b, "%.2f", best);
      md << " " << fj.value("most_likely", "") << " (" << b << ") |";
    }
    md << "\n";
  }
  return md.str();
} catch (const nlohmann::json::exception& e) {
  return "`" + path + "` could not be read: " + e.what() + "\n";
}

// The notebook being written: its cells, what was left out, and the run it reads.
struct Draft {
  const figures::RunDir& run;
  const NotebookOptions& o;
  int T;  // the model's steps
  Builder nb;
  NotebookResult res;
  std::string fig;  // RUN/figures/, whose PNGs are the cells' stored outputs

  // Whether every file of `part` is in the run; a note for each one missing when not.
  bool need(const std::string& part, std::initializer_list<const char*> files) {
    std::string md;
    for (const char* f : files)
      if (!run.has(f)) {
        const std::string why = part + " left out: " + run.path(f) + " is missing; make it with: " + figures::command_for(f, run.dir());
        res.left_out.push_back(why);
        md += "*" + why + "*\n\n";
      }
    if (!md.empty()) nb.markdown("left-out-" + std::to_string(res.left_out.size()), md);
    return md.empty();
  }
  void left_out(const std::string& id, const std::string& why, const std::string& end = "") {
    res.left_out.push_back(why);
    nb.markdown(id, "*" + why + end + "*\n");
  }
  std::vector<int> clamp_steps(std::vector<int> v) const {
    for (int& s : v) s = std::min(std::max(s, 0), T - 1);
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
  }

  void fig5(const Dataset* world, const Dataset* eval) {
    nb.markdown("fig5-title", "## Fig. 5: joint angles\n");
    if (!need("Fig. 5", {"world.h5", "eval.h5", "recognized.h5"})) return;
    try {
      const std::string exp = figures::default_experiment(*eval, "A_X", false);  // as cslens figures chooses
      const Expected e = figures::expected_for(*eval, exp);
      const int target = figures::target_sequence(*world, e, figures::config_of(*world));
      std::string src = replace_all(kFig5, "@EXPERIMENT@", py_str(exp));
      src = replace_all(src, "@TARGET_NAME@", world->labels.name[target]);
      nb.code("fig5", replace_all(src, "@TARGET@", std::to_string(target)), fig + "fig5_joint_angles.png", "Fig. 5");
    } catch (const std::exception& ex) {
      left_out("fig5-left-out", std::string("Fig. 5 left out: ") + ex.what());
    }
  }

  void fig6(const Dataset* eval) {
    nb.markdown("fig6-title", "## Fig. 6: given and predicted images\n");
    if (!need("Fig. 6", {"eval.h5", "generated.h5"})) return;
    std::vector<std::string> rows{"A_X", "B_X", "B_Y"};
    for (const auto& n : eval->experiment_name)
      if (std::find(rows.begin(), rows.end(), n) == rows.end()) rows.push_back(n);
    std::string r = "[";
    for (size_t i = 0; i < rows.size(); ++i) r += (i ? ", " : "") + py_str(rows[i]);
    std::string src = replace_all(kFig6, "@ROWS@", r + "]");
    nb.code("fig6", replace_all(src, "@STEPS@", py_list(clamp_steps(o.steps))), fig + "fig6_image_grid.png", "Fig. 6");
  }

  void transitions() {
    nb.markdown("transitions-title", "## Figs. 7 and 8: transitions of the robot's movement\n");
    if (!need("Figs. 7 and 8", {"executed.h5"})) return;
    const Dataset ex = read_dataset(run.path("executed.h5"));
    for (auto [id, name, title, png] : {std::tuple<const char*, const char*, const char*, const char*>{"fig7", "A_X", "Fig. 7", "fig7_transitions.png"},
                                        {"fig8", "B_Y", "Fig. 8", "fig8_transitions.png"}}) {
      if (std::find(ex.labels.name.begin(), ex.labels.name.end(), name) == ex.labels.name.end()) continue;
      std::string src = replace_all(kTransitions, "@EXPERIMENT@", py_str(name));
      src = replace_all(src, "@TITLE@", title);
      nb.code(id, replace_all(src, "@STEPS@", py_list(clamp_steps(o.transition_steps))), fig + png, title);
    }
  }

  void fig9(const mtrnn::Checkpoint& ck) {
    nb.markdown("fig9-title", "## Fig. 9: PCA of Cs(0)\n");
    int pull = 0;
    for (const auto& a : ck.labels.action) pull += a.rfind("pull", 0) == 0;
    const int C = std::min(pull, ck.arch.n_cs);
    std::vector<int> axes;
    try {
      axes = analysis::parse_components(o.components, C);
    } catch (const std::exception&) {
      for (int c = 0; c < std::min(3, C); ++c) axes.push_back(c);
    }
    if (pull < 2 || axes.size() < 2) return left_out("fig9-left-out", "Fig. 9 left out: model.h5 has fewer than 2 pull tasks", ".");
    std::string title;
    for (size_t i = 0; i < axes.size(); ++i) title += (i ? ", PC" : "") + std::to_string(axes[i] + 1);
    std::string src = replace_all(kPca, "@AXES@", py_list(axes));
    nb.code("fig9", replace_all(src, "@AXES_TITLE@", title), fig + "fig9_pca.png", "Fig. 9");
  }

  void metric_charts() {
    nb.markdown("metrics-title", "## Cluster metrics and label propagation\n");
    if (need("The cluster metric chart", {"report.json"}))
      nb.code("cluster-metrics-chart", kMetrics, fig + "fig_cluster_metrics.png", "cluster metrics");
    if (need("The label propagation chart", {"placement.json"}))
      nb.code("label-propagation-chart", kPropagation, fig + "fig_label_propagation.png", "label propagation");
  }
};

}  // namespace

std::string notebook_json(const figures::RunDir& run, const std::string& notebook_dir, const NotebookOptions& o,
                          NotebookResult* result) {
  // The model gives T and the labels; everything else is optional.
  const mtrnn::Checkpoint ck = mtrnn::load_checkpoint(run.require("model.h5"));
  Draft d{run, o, ck.T, Builder(), NotebookResult(), run.path("figures") + "/"};
  std::string rel = fs::relative(fs::absolute(run.dir()), fs::absolute(notebook_dir)).generic_string();
  if (rel.empty()) rel = ".";
  double dt = 0.1;
  std::unique_ptr<Dataset> world, eval;
  if (run.has("world.h5")) world = std::make_unique<Dataset>(read_dataset(run.path("world.h5"))), dt = world->dt;
  if (run.has("eval.h5")) eval = std::make_unique<Dataset>(read_dataset(run.path("eval.h5")));
  char dts[32];
  std::snprintf(dts, sizeof dts, "%.6g", dt);

  d.nb.markdown("title", "# cslens run: `" + fs::path(fs::absolute(run.dir())).lexically_normal().filename().string() +
                             "`\n\nThe results of a `cslens` run of the CAE + MTRNN model (Saito et al.): the verdict on Table II, "
                             "the cluster metrics of the slow context's initial states Cs(0), where the recognised points land, "
                             "and every figure. Each code cell opens the run's HDF5 files with h5py and redraws a figure with "
                             "matplotlib; the output stored below each cell is the figure cslens drew. Run all cells to redraw "
                             "them from the data (numpy, h5py and matplotlib are needed).\n");
  d.nb.code("setup", replace_all(replace_all(kSetup, "@RUN@", py_str(rel)), "@DT@", dts));
  if (d.need("The verdict", {"verdict.md"})) d.nb.markdown("verdict", slurp(run.path("verdict.md")));
  if (d.need("The cluster metrics", {"report.md"}))
    d.nb.markdown("cluster-metrics", "## Cluster metrics of Cs(0)\n\n" + slurp(run.path("report.md")));
  if (d.need("The placement", {"placement.json"})) d.nb.markdown("placement", placement_markdown(run.path("placement.json")));
  d.fig5(world.get(), eval.get());
  d.fig6(eval.get());
  d.transitions();
  d.fig9(ck);
  d.metric_charts();
  if (!fs::is_directory(run.path("figures")))
    d.left_out("no-figures", "Pre-filled outputs left out: " + run.path("figures") + " is missing; make it with: cslens figures --run " +
                                 run.dir() + " --out " + run.path("figures"));
  d.res.cells = int(d.nb.size());
  if (result) *result = d.res;
  return d.nb.notebook().dump(1) + "\n";
}

NotebookResult write_notebook(const figures::RunDir& run, const NotebookOptions& o) {
  NotebookOptions opt = o;
  if (opt.out.empty()) opt.out = run.path("report.ipynb");
  const std::string dir = fs::path(opt.out).parent_path().empty() ? "." : fs::path(opt.out).parent_path().string();
  fs::create_directories(dir);
  NotebookResult res;
  const std::string text = notebook_json(run, dir, opt, &res);
  write_text_file(opt.out, text);
  res.path = opt.out;
  return res;
}

}  // namespace cslens::exports
