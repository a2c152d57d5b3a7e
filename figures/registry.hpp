// The figure set of a run as a table: one entry per figure (its name, its caption and the function
// that makes it from the run's inputs), so that make_figures (all_figures.hpp) is a loop over the
// table. A new figure is its own file, with its plot (figures.hpp) and its make_* function below,
// and one line in registry.cpp.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "figures/all_figures.hpp"
#include "figures/figures.hpp"
#include "figures/inputs.hpp"

namespace cslens::figures {

// A run's inputs as the figures use them, read and checked once: the caller's choices are checked
// by the constructor (std::invalid_argument), before any figure is written.
struct FigureJob {
  FigureJob(const RunDir& run, const std::string& out_dir, const FigureSetOptions& o);

  const RunDir& run;
  const FigureSetOptions& options;
  RunData data;
  const Dataset& world;
  const Dataset& eval;
  const world::WorldConfig& config;
  Output out;
  std::vector<int> steps, transition_steps;  // Fig. 6, overlays and frame comparisons; Figs. 7 and 8
  std::vector<std::string> rows;             // the experiments of Fig. 6, in order
  std::string joints_experiment, fig7_experiment, fig8_experiment;
  std::vector<float> joint_lo, joint_hi;     // (D) each, over the training set
  PcaFigureOptions pca;
  TransitionOptions transitions;
  const GeneratedJoints* generated = nullptr;  // nullptr: the reason is data.missing_generated()
  const PredictedFrames* predicted = nullptr;  // nullptr also when of another shape than world.h5's:
  std::string predicted_mismatch;              // then this says why

  const LatentData& latent();  // model.h5 (and recognized.h5 when present); MissingInput without model.h5
  // Fig. 6's rows: the predicted frames of each experiment, or (predicted false) its trained task.
  ImageGridData grid_rows(bool predicted) const;
  // The recorded evaluation sequence with the experiment's object and its expected action.
  int recorded_task(const std::string& experiment) const;
  // The motion of an experiment for Figs. 7 and 8: executed, else generated and played in the
  // world, else the recorded task of the expected action (said in oc.note).
  Motion motion_for(const std::string& experiment, FigureOutcome& oc);

 private:
  std::unique_ptr<LatentData> latent_;
  std::unique_ptr<Dataset> executed_;
};

struct FigureEntry {
  std::string name;     // the output stem; a per-experiment entry's outputs are name + experiment
  const char* caption;  // for OUT/README.md
  bool per_experiment;  // made once for each of Fig. 6's rows that has predicted frames
  // The files written; throws MissingInput when the run lacks an input (the figure is skipped).
  std::function<std::vector<std::string>(FigureJob&, const std::string& experiment, FigureOutcome&)> make;
};

const std::vector<FigureEntry>& figure_registry();

// Each in its figure's file.
std::vector<std::string> make_fig5_joint_angles(FigureJob& job, const std::string&, FigureOutcome& oc);
std::vector<std::string> make_fig6_image_grid(FigureJob& job, const std::string&, FigureOutcome& oc);
std::vector<std::string> make_fig6_target_grid(FigureJob& job, const std::string&, FigureOutcome& oc);
std::vector<std::string> make_frames_compare(FigureJob& job, const std::string& experiment, FigureOutcome& oc);
std::vector<std::string> make_fig7_transitions(FigureJob& job, const std::string&, FigureOutcome& oc);
std::vector<std::string> make_fig8_transitions(FigureJob& job, const std::string&, FigureOutcome& oc);
std::vector<std::string> make_fig_overlay_strip(FigureJob& job, const std::string&, FigureOutcome& oc);
std::vector<std::string> make_fig9_pca(FigureJob& job, const std::string&, FigureOutcome& oc);
std::vector<std::string> make_fig_cluster_metrics(FigureJob& job, const std::string&, FigureOutcome& oc);
std::vector<std::string> make_fig_label_propagation(FigureJob& job, const std::string&, FigureOutcome& oc);

}  // namespace cslens::figures
