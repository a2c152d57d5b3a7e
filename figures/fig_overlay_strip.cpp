// Arm overlays: the arm of the URDF at q(t), rendered by the head camera's model at the size of
// the upscaled frame, composited semi-transparently (render/overlay.hpp) over the camera frame.
#include <stdexcept>

#include "figures/csv.hpp"
#include "figures/figures.hpp"
#include "figures/registry.hpp"
#include "figures/inputs.hpp"
#include "render/composite.hpp"
#include "world/scene.hpp"

namespace cslens::figures {
namespace {
constexpr render::Rgb kArmTint{0, 200, 255};
}

cv::Mat arm_overlay(const world::WorldConfig& c, const world::Robot& robot, render::Renderer& r, const uint8_t* frame,
                    int H, int W, const world::Joints& q, double opacity, render::Matte* matte_out) {
  if (r.width() * H != r.height() * W)
    throw std::invalid_argument("arm_overlay: renderer " + std::to_string(r.width()) + "x" + std::to_string(r.height()) +
                                " does not have the frame's aspect " + std::to_string(W) + "x" + std::to_string(H));
  render::Matte m = render::render_matte(r, robot.visuals(q), world::head_camera(c));
  cv::Mat img = render::overlay(render::to_bgr(frame, W, H), m, opacity, &kArmTint);
  if (matte_out) *matte_out = std::move(m);
  return img;
}

std::vector<std::string> fig_overlay_strip(const world::WorldConfig& c, const OverlayData& d, const Output& out,
                                           const std::string& stem) {
  const size_t fs = size_t(d.H) * d.W * 3;
  if (d.T < 1 || d.frames.size() != fs * d.T || d.joints.size() != size_t(d.T) * 6)
    throw std::invalid_argument("overlay: expected " + std::to_string(d.T) + " frames of " + std::to_string(d.H) + " x " +
                                std::to_string(d.W) + " x 3 and (T, 6) joints");
  check_steps(d.steps, d.T);
  if (d.scale < 1 || d.scale > 32) throw std::invalid_argument("overlay: scale must lie in 1..32");
  const world::Robot robot = world::Robot::nextage();
  render::Renderer r(d.W * d.scale, d.H * d.scale, 2);
  const render::Camera cam = world::head_camera(c);
  render::GridRow row{"", {}};
  Csv csv({"step", "q1", "q2", "q3", "q4", "q5", "q6", "grip_u_px", "grip_v_px"});
  for (int t : d.steps) {
    world::Joints q;
    for (int j = 0; j < 6; ++j) q[j] = d.joints[size_t(t) * 6 + j];
    row.cells.push_back({arm_overlay(c, robot, r, d.frames.data() + fs * t, d.H, d.W, q, d.opacity), true,
                         render::kRecordedGrey, "t = " + std::to_string(t)});
    const Eigen::Vector2d g = cam.project(robot.grip_pose(q).translation(), r.width(), r.height());
    std::vector<std::string> cells{num(t)};
    for (int j = 0; j < 6; ++j) cells.push_back(num(q[j]));
    cells.push_back(num(g.x())), cells.push_back(num(g.y()));
    csv.row(cells);
  }
  render::GridStyle st;
  st.title = d.title;
  st.border_px = 1;
  st.text_px = std::max(15.0, 4.0 * d.scale);
  st.footnotes = {"Frames: " + d.frames_label + ". Cyan: the arm of the URDF at the joint angles of " + d.joints_label +
                  ", drawn by the head camera's model at " + num(int(d.opacity * 100)) + " % opacity."};
  std::vector<std::string> files{out.path(stem, ".png"), out.path(stem, ".csv")};
  render::write_png(files[0], render::frame_grid({row}, st));
  csv.write(files[1]);
  return files;
}

// From a run (registry.hpp): the predicted frames under the generated motion, else a recording.
std::vector<std::string> make_fig_overlay_strip(FigureJob& job, const std::string&, FigureOutcome& oc) {
  const Dataset& world = job.world;
  const std::string& exp = job.fig7_experiment;
  const GeneratedJoints* gen = job.generated;
  const PredictedFrames* pred = job.predicted;
  OverlayData d;
  d.T = world.T, d.H = world.H, d.W = world.W, d.steps = job.steps;
  const int g = gen ? gen->index(exp) : -1, b = pred ? pred->index(exp) : -1;
  if (g >= 0 && b >= 0 && gen->T == world.T && gen->D == 6) {
    d.frames.assign(pred->frame(b, 0), pred->frame(b, 0) + world.frame_size() * world.T);
    d.joints.assign(gen->of(g), gen->of(g) + size_t(world.T) * 6);
    d.frames_label = "predicted by the model", d.joints_label = "the generated motion";
  } else {
    const Dataset& eval = job.eval;
    const int n = job.recorded_task(exp);
    d.frames.assign(eval.frame(n, 0), eval.frame(n, 0) + eval.frame_size() * eval.T);
    d.joints.assign(eval.joint(n, 0), eval.joint(n, 0) + size_t(eval.T) * 6);
    d.frames_label = "recorded head camera, '" + eval.labels.name[n] + "'";
    d.joints_label = "the same recording";
    oc.note = "recorded frames and joints: " + (!job.predicted_mismatch.empty() ? job.predicted_mismatch
                                                : pred ? job.data.missing_generated() : job.data.missing_predicted());
  }
  d.title = "Arm overlay through time, experiment " + exp;
  return fig_overlay_strip(job.config, d, job.out);
}

}  // namespace cslens::figures
