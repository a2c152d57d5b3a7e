#include "figures/registry.hpp"

#include <algorithm>

#include "analysis/io.hpp"
#include "analysis/pca.hpp"
#include "figures/csv.hpp"
#include "world/simulate.hpp"

namespace cslens::figures {

const std::vector<FigureEntry>& figure_registry() {
  static const std::vector<FigureEntry> r{
      {"fig5_joint_angles", "Fig. 5: the six joint angles rescaled to [-1, 1], trained data dotted, generated solid.",
       false, make_fig5_joint_angles},
      {"fig6_image_grid", "Fig. 6: given initial and goal images (blue) and the predicted images (red), one row per experiment.",
       false, make_fig6_image_grid},
      {"fig6_target_grid", "Fig. 6 reference: the given images (blue) beside the trained task each experiment should recall (grey).",
       false, make_fig6_target_grid},
      {"frames_", "Predicted vs trained frames with |difference| heatmaps and the RMSE per frame.", true, make_frames_compare},
      {"fig7_transitions", "Fig. 7: transition of the robot's movement (experiment A with object X), rendered in the world.",
       false, make_fig7_transitions},
      {"fig8_transitions", "Fig. 8: transition of the robot's movement (experiment B with object Y), rendered in the world.",
       false, make_fig8_transitions},
      {"fig_overlay_strip", "The arm of the URDF at the motion's joint angles drawn over the camera frames through time.",
       false, make_fig_overlay_strip},
      {"fig9_pca", "Fig. 9: PCA of Cs(0) of the pull tasks (PC1, PC4, PC6), recognised experiments added; 2-D projections; scree plot.",
       false, make_fig9_pca},
      {"fig_cluster_metrics", "Beyond the paper: silhouette and leave-one-out accuracy of Cs(0) per factor, with the majority baseline.",
       false, make_fig_cluster_metrics},
      {"fig_label_propagation", "Beyond the paper: labels propagated (harmonic) from the trained tasks to each recognised Cs(0).",
       false, make_fig_label_propagation},
  };
  return r;
}

namespace {

std::vector<uint8_t> copy_frames(const Dataset& d, int n) {
  return {d.frame(n, 0), d.frame(n, 0) + d.frame_size() * d.T};
}

LatentData read_latent(const RunDir& run) {
  LatentData d;
  const auto m = analysis::load_model(run.require("model.h5"));
  d.trained = m.points;
  for (auto [name, col] : std::vector<std::pair<const char*, std::vector<std::string>*>>{
           {"tool", &d.tool}, {"object", &d.object}, {"action", &d.action}, {"effect", &d.effect}, {"name", &d.name}})
    *col = m.labels.column(name);
  if (run.has("recognized.h5")) {
    const auto r = analysis::load_recognized(run.require("recognized.h5"));
    d.recognized = r.points, d.recognized_names = r.names;
  }
  return d;
}

}  // namespace

FigureJob::FigureJob(const RunDir& run_dir, const std::string& out_dir, const FigureSetOptions& o)
    : run(run_dir), options(o), data(run_dir), world(data.world()), eval(data.eval()), config(data.config()),
      out{out_dir, o.svg} {
  // Caller's choices first: nothing is written when one is out of range.
  steps = parse_steps(o.steps, world.T);
  transition_steps = parse_steps(o.transition_steps, world.T);
  // The paper's experiments (A_X for Figs. 5 and 7, B_Y for Fig. 8) fall back to the first and the
  // last experiment of an evaluation set that lacks them; a name the caller chose must exist.
  auto resolve = [&](const std::string& name, const char* paper_default, bool last) {
    const std::string chosen = name == paper_default ? default_experiment(eval, name, last) : name;
    experiment_index(eval, chosen);  // throws, listing the valid names
    return chosen;
  };
  joints_experiment = resolve(o.joints_experiment, "A_X", false);
  fig7_experiment = resolve(o.fig7_experiment, "A_X", false);
  fig8_experiment = resolve(o.fig8_experiment, "B_Y", true);
  rows = o.rows;
  if (rows.empty()) {
    for (const char* e : {"A_X", "B_X", "B_Y"})
      for (auto& n : eval.experiment_name)
        if (n == e) rows.push_back(n);
    for (auto& n : eval.experiment_name)
      if (std::find(rows.begin(), rows.end(), n) == rows.end()) rows.push_back(n);
  }
  for (auto& r : rows) experiment_index(eval, r);
  pca.components = o.components;
  pca.pull_only = o.pull_only;
  pca.altitude = o.altitude, pca.azimuth = o.azimuth;
  if (!(o.altitude >= 0 && o.altitude <= 90))
    throw std::invalid_argument("--altitude " + num(o.altitude) + " is outside the valid range 0..90 degrees");
  if (run.has("model.h5")) {
    latent_ = std::make_unique<LatentData>(read_latent(run));
    int n_pull = 0;
    for (auto& a : latent_->action) n_pull += (!o.pull_only || a.rfind("pull", 0) == 0);
    const int C = std::min<int>(n_pull, int(latent_->trained.cols()));
    try {
      analysis::parse_components(o.components, C);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(e.what()) + "; the valid range is 1.." + std::to_string(C));
    }
  }
  joint_bounds(world, joint_lo, joint_hi);
  transitions.steps = transition_steps, transitions.width = o.transition_width;
  transitions.height = o.transition_width * 3 / 4, transitions.dt = world.dt;
  generated = data.generated();
  const PredictedFrames* pred = data.predicted();
  if (pred && (pred->H != world.H || pred->W != world.W || pred->T != world.T))
    predicted_mismatch = run.path("generated.h5") + ": frames of " + std::to_string(pred->T) + " x " +
                         std::to_string(pred->H) + " x " + std::to_string(pred->W) + " do not match world.h5 (" +
                         std::to_string(world.T) + " x " + std::to_string(world.H) + " x " + std::to_string(world.W) + ")";
  predicted = predicted_mismatch.empty() ? pred : nullptr;
}

const LatentData& FigureJob::latent() {
  if (!latent_) run.require("model.h5");  // throws MissingInput naming the command
  return *latent_;
}

ImageGridData FigureJob::grid_rows(bool with_predicted) const {
  ImageGridData d;
  d.T = world.T, d.H = world.H, d.W = world.W, d.steps = steps, d.scale = options.scale;
  const size_t fs = eval.frame_size();
  for (auto& r : rows) {
    const int e = experiment_index(eval, r);
    ImageGridRow row;
    const uint8_t* initial = eval.frame(eval.experiment_sequence[e], 0);
    const uint8_t* goal = eval.goal_images.data() + fs * e;
    row.initial.assign(initial, initial + fs);
    row.goal.assign(goal, goal + fs);
    if (with_predicted) {
      const int b = predicted->index(r);
      if (b < 0) continue;
      row.frames.assign(predicted->frame(b, 0), predicted->frame(b, 0) + fs * predicted->T);
      row.label = "Exp. " + r;
    } else {
      const int n = target_sequence(world, expected_for(eval, r), config);
      row.frames = copy_frames(world, n);
      row.frames_border = render::kRecordedGrey;
      row.label = "Exp. " + r + "\n" + world.labels.name[n];
    }
    d.rows.push_back(std::move(row));
  }
  return d;
}

int FigureJob::recorded_task(const std::string& experiment) const {
  const int e = experiment_index(eval, experiment);
  const std::string& action = expected_for(eval, experiment).action;
  const std::string& object = eval.labels.object[eval.experiment_sequence[e]];
  for (int n = 0; n < eval.N; ++n)
    if (eval.labels.object[n] == object && eval.labels.action[n] == action) return n;
  return eval.experiment_sequence[e];
}

Motion FigureJob::motion_for(const std::string& exp, FigureOutcome& oc) {
  const int e = experiment_index(eval, exp);
  Motion m;
  m.T = world.T;
  m.tool = eval.labels.tool[eval.experiment_sequence[e]];
  m.object = eval.labels.object[eval.experiment_sequence[e]];
  if (run.has("executed.h5")) {  // cslens execute: the generated motion as the world played it
    if (!executed_) executed_ = std::make_unique<Dataset>(read_dataset(run.path("executed.h5")));
    const Dataset& x = *executed_;
    for (int n = 0; n < x.N; ++n)
      if (x.labels.name[n] == exp) {
        m.T = x.T;
        m.joints.assign(x.joint(n, 0), x.joint(n, 0) + size_t(m.T) * 6);
        m.pose.assign(x.pose(n, 0), x.pose(n, 0) + size_t(m.T) * 7);
        m.tool = x.labels.tool[n], m.object = x.labels.object[n];
        m.source = "joint angles generated from the recognised Cs(0), executed in the world (executed.h5)";
        return m;
      }
  }
  const int g = generated ? generated->index(exp) : -1;
  if (g >= 0 && generated->D == 6) {
    std::vector<world::Joints> frames(generated->T);
    for (int t = 0; t < generated->T; ++t)
      for (int j = 0; j < 6; ++j) frames[t][j] = generated->of(g)[size_t(t) * 6 + j];
    world::Recording rec = world::execute_frames(config, m.tool, m.object, frames);
    m.T = int(rec.joints.size() / 6);
    m.joints = rec.joints, m.pose = rec.pose;
    m.source = "joint angles generated from the recognised Cs(0), executed in the world";
  } else {
    const int n = recorded_task(exp);
    m.joints.assign(eval.joint(n, 0), eval.joint(n, 0) + size_t(eval.T) * 6);
    m.pose.assign(eval.pose(n, 0), eval.pose(n, 0) + size_t(eval.T) * 7);
    m.source = "recorded task '" + eval.labels.name[n] + "' (the expected action; no generated motion yet)";
    oc.note = "recorded motion: " + (generated ? "no generated motion of " + exp : data.missing_generated());
  }
  return m;
}

}  // namespace cslens::figures
