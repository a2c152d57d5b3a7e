// Every figure of the paper (Figs. 5-9) and beyond, each from plain data so that tests can feed
// synthetic inputs; all_figures.hpp reads a run directory and makes the whole set.
// Each function writes <out>/<stem>.png (plots also .svg) and <out>/<stem>.csv with the numbers
// it plots, and returns the paths written.
//
// Dimension legend: T = steps, D = joints (6), H x W x 3 = camera frame, N = trained sequences,
//                   Cs = slow context nodes, M = recognised experiments.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "analysis/types.hpp"
#include "render/frame_grid.hpp"
#include "render/overlay.hpp"
#include "world/config.hpp"
#include "world/robot.hpp"

namespace cslens::figures {

struct Output {
  std::string dir;
  bool svg = true;  // plots also as SVG
  std::string path(const std::string& stem, const std::string& ext) const { return dir + "/" + stem + ext; }
};

// Fig. 5: the six joint angles rescaled to [-1, 1] (per-joint training min/max), trained dotted,
// generated solid, one colour per joint.
struct JointAnglesData {
  int T = 0, D = 6;
  double dt = 0.1;
  std::vector<float> trained;    // (T, D) radians
  std::vector<float> generated;  // (T, D) radians, or empty (only the trained data is drawn)
  std::vector<float> lo, hi;     // (D) per-joint min and max of the training set
  std::string title, trained_label = "trained", generated_label = "generated";
};
std::vector<std::string> fig5_joint_angles(const JointAnglesData& d, const Output& out,
                                           const std::string& stem = "fig5_joint_angles");

// Fig. 6: one row per experiment: the given initial frame (blue), frames at `steps` (red when
// predicted), the given goal (blue); nearest-neighbour upscaling by `scale`.
struct ImageGridRow {
  std::string label;
  std::vector<uint8_t> initial, goal;  // (H, W, 3) each
  std::vector<uint8_t> frames;         // (T, H, W, 3)
  render::Rgb frames_border = render::kPredictedRed;
};
struct ImageGridData {
  int T = 0, H = 0, W = 0;
  std::vector<ImageGridRow> rows;
  std::vector<int> steps;
  int scale = 3;
  std::string title, frames_word = "predicted";  // frames_word names the middle columns in the key
};
cv::Mat image_grid(const ImageGridData& d, render::GridGeometry* geometry = nullptr);
std::vector<std::string> fig6_image_grid(const ImageGridData& d, const Output& out,
                                         const std::string& stem = "fig6_image_grid");

// `cslens frames`: predicted and reference frames side by side with |difference| heatmaps and the
// RMSE (0-255 intensity units over all pixels and channels) per frame; a second plot gives the
// RMSE through all T steps. A reference of one frame (e.g. the goal) is compared with every step.
struct FrameCompareData {
  int T = 0, H = 0, W = 0;
  std::vector<uint8_t> predicted;  // (T, H, W, 3)
  std::vector<uint8_t> reference;  // (T, H, W, 3) or (1, H, W, 3)
  std::vector<int> steps;
  int scale = 4;
  std::string title, predicted_label = "predicted", reference_label = "reference";
};
std::vector<double> frame_rmse(const FrameCompareData& d);  // (T)
std::vector<std::string> frames_compare(const FrameCompareData& d, const Output& out, const std::string& stem);

// Figs. 7 and 8: a motion (joints and object poses per step) rendered as full scenes at high
// resolution from an observer's viewpoint (or the head camera), at `steps`.
struct Motion {
  int T = 0;
  std::vector<float> joints;  // (T, 6) radians
  std::vector<float> pose;    // (T, 7) object x y z qx qy qz qw
  std::string tool, object, source;  // source: where the motion came from (caption)
};
enum class View { Observer, Head };
struct TransitionOptions {
  std::vector<int> steps;
  int width = 400, height = 300, supersample = 2;
  View view = View::Observer;
  double dt = 0.1;
};
render::Camera observer_camera(const world::WorldConfig& c);
std::vector<std::string> fig7_8_transitions(const world::WorldConfig& c, const Motion& m, const TransitionOptions& o,
                                            const Output& out, const std::string& stem, const std::string& title);

// Arm overlays: the arm of the URDF at joint angles q drawn semi-transparently over a camera frame
// (upscaled by `scale`), through time.
cv::Mat arm_overlay(const world::WorldConfig& c, const world::Robot& robot, render::Renderer& r, const uint8_t* frame,
                    int H, int W, const world::Joints& q, double opacity, render::Matte* matte_out = nullptr);
struct OverlayData {
  int T = 0, H = 0, W = 0;
  std::vector<uint8_t> frames;  // (T, H, W, 3)
  std::vector<float> joints;    // (T, 6) radians
  std::vector<int> steps;
  int scale = 6;
  double opacity = 0.55;
  std::string title, frames_label, joints_label;
};
std::vector<std::string> fig_overlay_strip(const world::WorldConfig& c, const OverlayData& d, const Output& out,
                                           const std::string& stem = "fig_overlay_strip");

// Fig. 9 and the charts beyond the paper: the learned Cs(0) of the training sequences with their
// labels, and the recognised Cs(0) of the experiments.
struct LatentData {
  analysis::Points trained;  // (N, Cs)
  std::vector<std::string> tool, object, action, effect, name;  // (N) each
  analysis::Points recognized;  // (M, Cs), M may be 0
  std::vector<std::string> recognized_names;  // (M)
};
struct PcaFigureOptions {
  std::string components = "1,4,6";  // 1-based; checked against the components there are
  bool pull_only = true;             // the paper's 16 pull tasks
  double altitude = 24, azimuth = 38;
  int harmonic_k = 5;
};
std::vector<std::string> fig9_pca(const LatentData& d, const PcaFigureOptions& o, const Output& out);
std::vector<std::string> fig_cluster_metrics(const LatentData& d, const PcaFigureOptions& o, const Output& out);
std::vector<std::string> fig_label_propagation(const LatentData& d, const PcaFigureOptions& o, const Output& out);

}  // namespace cslens::figures
