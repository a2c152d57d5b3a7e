#include "figures/all_figures.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>

#include "analysis/io.hpp"
#include "analysis/pca.hpp"
#include "core/atomic_file.hpp"
#include "core/text_file.hpp"
#include "figures/csv.hpp"
#include "figures/inputs.hpp"
#include "world/simulate.hpp"

namespace cslens::figures {
namespace {

std::vector<uint8_t> copy_frames(const Dataset& d, int n) {
  return {d.frame(n, 0), d.frame(n, 0) + d.frame_size() * d.T};
}
std::vector<uint8_t> copy_frame(const uint8_t* p, size_t n) { return {p, p + n}; }

// The recorded evaluation sequence with the experiment's object and the expected action.
int eval_sequence_for(const Dataset& eval, int e, const std::string& action) {
  const std::string& object = eval.labels.object[eval.experiment_sequence[e]];
  for (int n = 0; n < eval.N; ++n)
    if (eval.labels.object[n] == object && eval.labels.action[n] == action) return n;
  return eval.experiment_sequence[e];
}

LatentData read_latent(const RunDir& run, bool need_recognized) {
  LatentData d;
  const auto m = analysis::load_model(run.require("model.h5"));
  d.trained = m.points;
  for (auto [name, col] : std::vector<std::pair<const char*, std::vector<std::string>*>>{
           {"tool", &d.tool}, {"object", &d.object}, {"action", &d.action}, {"effect", &d.effect}, {"name", &d.name}})
    *col = m.labels.column(name);
  if (need_recognized || run.has("recognized.h5")) {
    const auto r = analysis::load_recognized(run.require("recognized.h5"));
    d.recognized = r.points, d.recognized_names = r.names;
  }
  return d;
}

const char* describe(const std::string& figure) {
  static const std::vector<std::pair<std::string, const char*>> d{
      {"fig5_joint_angles", "Fig. 5: the six joint angles rescaled to [-1, 1], trained data dotted, generated solid."},
      {"fig6_image_grid", "Fig. 6: given initial and goal images (blue) and the predicted images (red), one row per experiment."},
      {"fig6_target_grid", "Fig. 6 reference: the given images (blue) beside the trained task each experiment should recall (grey)."},
      {"frames_", "Predicted vs trained frames with |difference| heatmaps and the RMSE per frame."},
      {"fig7_transitions", "Fig. 7: transition of the robot's movement (experiment A with object X), rendered in the world."},
      {"fig8_transitions", "Fig. 8: transition of the robot's movement (experiment B with object Y), rendered in the world."},
      {"fig_overlay_strip", "The arm of the URDF at the motion's joint angles drawn over the camera frames through time."},
      {"fig9_pca", "Fig. 9: PCA of Cs(0) of the pull tasks (PC1, PC4, PC6), recognised experiments added; 2-D projections; scree plot."},
      {"fig_cluster_metrics", "Beyond the paper: silhouette and leave-one-out accuracy of Cs(0) per factor, with the majority baseline."},
      {"fig_label_propagation", "Beyond the paper: labels propagated (harmonic) from the trained tasks to each recognised Cs(0)."},
  };
  for (auto& [k, v] : d)
    if (figure.rfind(k, 0) == 0) return v;
  return "";
}

// OUT/README.md: what was made, from what, and what was skipped and why (reproduce checks it).
void write_index(const std::string& out_dir, const std::string& run, const std::vector<FigureOutcome>& res) {
  std::string md = "# Figures of run `" + run + "`\n\nMade by `cslens figures --run " + run + " --out " + out_dir +
                   "`. Each figure has a CSV beside it with the numbers it plots.\n";
  for (auto& r : res) {
    md += "\n## " + r.figure + "\n\n" + describe(r.figure) + "\n\n";
    if (!r.skipped.empty() || !r.failed.empty()) {
      md += (r.failed.empty() ? "Not made: " + r.skipped : "Failed: " + r.failed) + "\n";
      continue;
    }
    if (!r.note.empty()) md += "Note: " + r.note + "\n\n";
    for (auto& f : r.files) {
      const std::string name = std::filesystem::path(f).filename().string();
      if (std::filesystem::path(f).extension() == ".png") md += "![" + name + "](" + name + ")\n\n";
      else md += "- [" + name + "](" + name + ")\n";
    }
  }
  write_text_file(out_dir + "/README.md", md);
}

}  // namespace

std::vector<FigureOutcome> make_figures(const RunDir& run, const std::string& out_dir, const FigureSetOptions& o) {
  RunData data(run);
  const Dataset& world = data.world();
  const Dataset& eval = data.eval();
  const world::WorldConfig& config = data.config();
  // Caller's choices first: nothing is written when one is out of range.
  const std::vector<int> steps = parse_steps(o.steps, world.T);
  const std::vector<int> tsteps = parse_steps(o.transition_steps, world.T);
  // The paper's experiments (A_X for Figs. 5 and 7, B_Y for Fig. 8) fall back to the first and the
  // last experiment of an evaluation set that lacks them; a name the caller chose must exist.
  auto resolve = [&](const std::string& name, const char* paper_default, bool last) {
    const auto& names = eval.experiment_name;
    if (name == paper_default && !names.empty() && std::find(names.begin(), names.end(), name) == names.end())
      return last ? names.back() : names.front();
    experiment_index(eval, name);  // throws, listing the valid names
    return name;
  };
  const std::string joints_exp = resolve(o.joints_experiment, "A_X", false);
  const std::string fig7_exp = resolve(o.fig7_experiment, "A_X", false);
  const std::string fig8_exp = resolve(o.fig8_experiment, "B_Y", true);
  std::vector<std::string> rows = o.rows;
  if (rows.empty()) {
    for (const char* e : {"A_X", "B_X", "B_Y"})
      for (auto& n : eval.experiment_name)
        if (n == e) rows.push_back(n);
    for (auto& n : eval.experiment_name)
      if (std::find(rows.begin(), rows.end(), n) == rows.end()) rows.push_back(n);
  }
  for (auto& r : rows) experiment_index(eval, r);
  PcaFigureOptions po;
  po.components = o.components;
  po.pull_only = o.pull_only;
  po.altitude = o.altitude, po.azimuth = o.azimuth;
  if (!(o.altitude >= 0 && o.altitude <= 90))
    throw std::invalid_argument("--altitude " + num(o.altitude) + " is outside the valid range 0..90 degrees");
  std::unique_ptr<LatentData> latent;
  if (run.has("model.h5")) {
    latent = std::make_unique<LatentData>(read_latent(run, false));
    int n_pull = 0;
    for (auto& a : latent->action) n_pull += (!o.pull_only || a.rfind("pull", 0) == 0);
    const int C = std::min<int>(n_pull, int(latent->trained.cols()));
    try {
      analysis::parse_components(o.components, C);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(e.what()) + "; the valid range is 1.." + std::to_string(C));
    }
  }
  std::filesystem::create_directories(out_dir);
  Output out{out_dir, o.svg};
  const GeneratedJoints* gen = data.generated();
  const PredictedFrames* pred_file = data.predicted();
  std::string pred_mismatch;  // predicted frames of another shape than the world's are not used
  if (pred_file && (pred_file->H != world.H || pred_file->W != world.W || pred_file->T != world.T))
    pred_mismatch = run.path("generated.h5") + ": frames of " + std::to_string(pred_file->T) + " x " +
                    std::to_string(pred_file->H) + " x " + std::to_string(pred_file->W) + " do not match world.h5 (" +
                    std::to_string(world.T) + " x " + std::to_string(world.H) + " x " + std::to_string(world.W) + ")";
  const PredictedFrames* pred = pred_mismatch.empty() ? pred_file : nullptr;

  std::vector<FigureOutcome> res;
  auto run_one = [&](const std::string& name, const std::function<std::vector<std::string>(FigureOutcome&)>& f) {
    FigureOutcome oc;
    oc.figure = name;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      oc.files = f(oc);
    } catch (const MissingInput& e) {
      oc.skipped = e.what();
    } catch (const std::exception& e) {
      oc.failed = e.what();
      oc.files.clear();
    }
    oc.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.push_back(oc);
  };

  std::vector<float> lo, hi;
  joint_bounds(world, lo, hi);
  run_one("fig5_joint_angles", [&](FigureOutcome& oc) {
    const Expected ex = expected_for(eval, joints_exp);
    const int n = target_sequence(world, ex);
    JointAnglesData d;
    d.T = world.T, d.D = world.D, d.dt = world.dt, d.lo = lo, d.hi = hi;
    d.trained.assign(world.joint(n, 0), world.joint(n, 0) + size_t(world.T) * world.D);
    d.title = "Joint angles, experiment " + joints_exp + " (trained: " + world.labels.name[n] + ")";
    const int g = gen ? gen->index(joints_exp) : -1;
    if (g >= 0 && gen->T == world.T && gen->D == world.D) {
      d.generated.assign(gen->of(g), gen->of(g) + size_t(gen->T) * gen->D);
      d.generated_label = "generated";
    } else {
      oc.note = "trained data only: " + (gen ? "no generated motion of " + joints_exp : data.missing_generated());
    }
    return fig5_joint_angles(d, out);
  });

  auto grid_rows = [&](bool predicted) {
    ImageGridData d;
    d.T = world.T, d.H = world.H, d.W = world.W, d.steps = steps, d.scale = o.scale;
    for (auto& r : rows) {
      const int e = experiment_index(eval, r);
      ImageGridRow row;
      row.initial = copy_frame(eval.frame(eval.experiment_sequence[e], 0), eval.frame_size());
      row.goal = copy_frame(eval.goal_images.data() + eval.frame_size() * e, eval.frame_size());
      if (predicted) {
        const int b = pred->index(r);
        if (b < 0) continue;
        row.frames = copy_frame(pred->frame(b, 0), eval.frame_size() * pred->T);
        row.label = "Exp. " + r;
      } else {
        const Expected ex = expected_for(eval, r);
        const int n = target_sequence(world, ex);
        row.frames = copy_frames(world, n);
        row.frames_border = render::kRecordedGrey;
        row.label = "Exp. " + r + "\n" + world.labels.name[n];
      }
      d.rows.push_back(std::move(row));
    }
    return d;
  };
  run_one("fig6_image_grid", [&](FigureOutcome&) -> std::vector<std::string> {
    if (!pred_mismatch.empty()) throw std::runtime_error(pred_mismatch);
    if (!pred) throw MissingInput(data.missing_predicted());
    ImageGridData d = grid_rows(true);
    d.title = "Given (blue) and predicted (red) images";
    if (d.rows.empty()) throw MissingInput(run.path("generated.h5") + " has none of the experiments " + rows[0] + "...");
    return fig6_image_grid(d, out);
  });
  run_one("fig6_target_grid", [&](FigureOutcome&) {
    ImageGridData d = grid_rows(false);
    d.frames_word = "trained";
    d.title = "Given frames (blue) and the trained task each experiment should recall (grey)";
    return fig6_image_grid(d, out, "fig6_target_grid");
  });
  if (pred)
    for (auto& r : rows) {
      const int b = pred->index(r);
      if (b < 0) continue;
      run_one("frames_" + r, [&](FigureOutcome&) {
        const int n = target_sequence(world, expected_for(eval, r));
        FrameCompareData d;
        d.T = world.T, d.H = world.H, d.W = world.W, d.steps = steps;
        d.predicted = copy_frame(pred->frame(b, 0), world.frame_size() * world.T);
        d.reference = copy_frames(world, n);
        d.predicted_label = "predicted (" + r + ")", d.reference_label = "trained: " + world.labels.name[n];
        d.title = "Experiment " + r + ": predicted vs trained frames";
        return frames_compare(d, out, "frames_" + r);
      });
    }

  std::unique_ptr<Dataset> executed;
  auto motion_for = [&](const std::string& exp, FigureOutcome& oc) {
    const int e = experiment_index(eval, exp);
    const Expected ex = expected_for(eval, exp);
    Motion m;
    m.T = world.T;
    m.tool = eval.labels.tool[eval.experiment_sequence[e]];
    m.object = eval.labels.object[eval.experiment_sequence[e]];
    if (run.has("executed.h5")) {  // cslens execute: the generated motion as the world played it
      if (!executed) executed = std::make_unique<Dataset>(read_dataset(run.path("executed.h5")));
      for (int n = 0; n < executed->N; ++n)
        if (executed->labels.name[n] == exp) {
          m.T = executed->T;
          m.joints.assign(executed->joint(n, 0), executed->joint(n, 0) + size_t(m.T) * 6);
          m.pose.assign(executed->pose(n, 0), executed->pose(n, 0) + size_t(m.T) * 7);
          m.tool = executed->labels.tool[n], m.object = executed->labels.object[n];
          m.source = "joint angles generated from the recognised Cs(0), executed in the world (executed.h5)";
          return m;
        }
    }
    const int g = gen ? gen->index(exp) : -1;
    if (g >= 0 && gen->D == 6) {
      std::vector<world::Joints> frames(gen->T);
      for (int t = 0; t < gen->T; ++t)
        for (int j = 0; j < 6; ++j) frames[t][j] = gen->of(g)[size_t(t) * 6 + j];
      world::Recording rec = world::execute_frames(config, m.tool, m.object, frames);
      m.T = int(rec.joints.size() / 6);
      m.joints = rec.joints, m.pose = rec.pose;
      m.source = "joint angles generated from the recognised Cs(0), executed in the world";
    } else {
      const int n = eval_sequence_for(eval, e, ex.action);
      m.joints.assign(eval.joint(n, 0), eval.joint(n, 0) + size_t(eval.T) * 6);
      m.pose.assign(eval.pose(n, 0), eval.pose(n, 0) + size_t(eval.T) * 7);
      m.source = "recorded task '" + eval.labels.name[n] + "' (the expected action; no generated motion yet)";
      oc.note = "recorded motion: " + (gen ? "no generated motion of " + exp : data.missing_generated());
    }
    return m;
  };
  TransitionOptions to;
  to.steps = tsteps, to.width = o.transition_width, to.height = o.transition_width * 3 / 4, to.dt = world.dt;
  run_one("fig7_transitions", [&](FigureOutcome& oc) {
    return fig7_8_transitions(config, motion_for(fig7_exp, oc), to, out, "fig7_transitions",
                              "Transition of the robot's movement, experiment " + fig7_exp);
  });
  run_one("fig8_transitions", [&](FigureOutcome& oc) {
    return fig7_8_transitions(config, motion_for(fig8_exp, oc), to, out, "fig8_transitions",
                              "Transition of the robot's movement, experiment " + fig8_exp);
  });
  run_one("fig_overlay_strip", [&](FigureOutcome& oc) {
    const std::string& exp = fig7_exp;
    const int e = experiment_index(eval, exp);
    OverlayData d;
    d.T = world.T, d.H = world.H, d.W = world.W, d.steps = steps;
    const int g = gen ? gen->index(exp) : -1, b = pred ? pred->index(exp) : -1;
    if (g >= 0 && b >= 0 && gen->T == world.T && gen->D == 6) {
      d.frames = copy_frame(pred->frame(b, 0), world.frame_size() * world.T);
      d.joints.assign(gen->of(g), gen->of(g) + size_t(world.T) * 6);
      d.frames_label = "predicted by the model", d.joints_label = "the generated motion";
    } else {
      const int n = eval_sequence_for(eval, e, expected_for(eval, exp).action);
      d.frames = copy_frames(eval, n);
      d.joints.assign(eval.joint(n, 0), eval.joint(n, 0) + size_t(eval.T) * 6);
      d.frames_label = "recorded head camera, '" + eval.labels.name[n] + "'";
      d.joints_label = "the same recording";
      oc.note = "recorded frames and joints: " + (!pred_mismatch.empty() ? pred_mismatch
                                                   : pred ? data.missing_generated() : data.missing_predicted());
    }
    d.title = "Arm overlay through time, experiment " + exp;
    return fig_overlay_strip(config, d, out);
  });

  run_one("fig9_pca", [&](FigureOutcome& oc) -> std::vector<std::string> {
    if (!latent) run.require("model.h5");
    if (latent->recognized.rows() == 0) oc.note = "trained tasks only: " + run.path("recognized.h5") + " is missing";
    return fig9_pca(*latent, po, out);
  });
  run_one("fig_cluster_metrics", [&](FigureOutcome&) -> std::vector<std::string> {
    if (!latent) run.require("model.h5");
    return fig_cluster_metrics(*latent, po, out);
  });
  run_one("fig_label_propagation", [&](FigureOutcome&) -> std::vector<std::string> {
    if (!latent) run.require("model.h5");
    run.require("recognized.h5");
    return fig_label_propagation(*latent, po, out);
  });
  write_index(out_dir, run.dir(), res);
  return res;
}

}  // namespace cslens::figures
