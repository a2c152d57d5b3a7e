// Figs. 7 and 8: the transition of the robot's movement, a strip of full scenes rendered at high
// resolution (OSMesa, supersampled) from the joint angles and object poses of a motion.
#include <stdexcept>

#include "figures/csv.hpp"
#include "figures/figures.hpp"
#include "figures/registry.hpp"
#include "figures/inputs.hpp"
#include "render/composite.hpp"
#include "render/renderer.hpp"
#include "world/scene.hpp"

namespace cslens::figures {

render::Camera observer_camera(const world::WorldConfig& c) {
  // In front of the table, to the robot's right, looking back at the arm and the object.
  render::Camera cam;
  const Eigen::Vector3d obj(c.object_position.x(), c.object_position.y(), c.table_height);
  cam.target = Eigen::Vector3d(0.5 * obj.x() + 0.12, 0.75 * obj.y(), c.table_height + 0.14);
  cam.eye = Eigen::Vector3d(obj.x() + 0.75, obj.y() - 0.85, c.table_height + 0.70);
  cam.fovy_deg = 38;
  return cam;
}

std::vector<std::string> fig7_8_transitions(const world::WorldConfig& c, const Motion& m, const TransitionOptions& o,
                                            const Output& out, const std::string& stem, const std::string& title) {
  if (m.T < 1 || m.joints.size() != size_t(m.T) * 6 || m.pose.size() != size_t(m.T) * 7)
    throw std::invalid_argument("transitions: a motion needs (T, 6) joints and (T, 7) object poses, T = " + std::to_string(m.T));
  check_steps(o.steps, m.T);
  if (o.width < 64 || o.height < 48 || o.width > 4096 || o.height > 4096)
    throw std::invalid_argument("transitions: frame size must lie in 64..4096 x 48..4096");
  const world::Robot robot = world::Robot::nextage();
  const world::ToolSpec& tool = c.tool(m.tool);
  const world::ObjectSpec& obj = c.object(m.object);
  const render::Camera cam = o.view == View::Head ? world::head_camera(c) : observer_camera(c);
  render::Renderer r(o.width, o.height, o.supersample);
  r.background = Eigen::Vector3f(1.0f, 1.0f, 1.0f);
  Csv csv({"step", "time_s", "q1", "q2", "q3", "q4", "q5", "q6", "object_x", "object_y", "object_z"});
  const int per_row = int(o.steps.size()) <= 6 ? int(o.steps.size()) : (int(o.steps.size()) + 1) / 2;
  std::vector<render::GridRow> rows;
  for (size_t i = 0; i < o.steps.size(); ++i) {
    const int t = o.steps[i];
    world::Joints q;
    for (int j = 0; j < 6; ++j) q[j] = m.joints[size_t(t) * 6 + j];
    const float* p = m.pose.data() + size_t(t) * 7;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    pose.linear() = Eigen::Quaterniond(p[6], p[3], p[4], p[5]).normalized().toRotationMatrix();
    render::Image img = r.render(world::task_scene(c, robot, q, tool, obj, pose), cam);
    if (i % per_row == 0) rows.push_back({"", {}});
    char cap[64];
    std::snprintf(cap, sizeof cap, "t = %.1f s", t * o.dt);
    rows.back().cells.push_back({render::to_bgr(img.rgb.data(), img.width, img.height), true, render::kRecordedGrey, cap});
    std::vector<std::string> row{num(t), num(t * o.dt)};
    for (int j = 0; j < 6; ++j) row.push_back(num(q[j]));
    for (int k = 0; k < 3; ++k) row.push_back(num(double(p[k])));
    csv.row(row);
  }
  render::GridStyle st;
  st.title = title;
  st.border_px = 1;
  st.text_px = std::max(15.0, o.height / 14.0);
  st.footnotes = {"Motion: " + m.source + ".", "Tool: " + m.tool + "; object: " + m.object + "; observer camera."};
  if (o.view == View::Head) st.footnotes.back() = "Tool: " + m.tool + "; object: " + m.object + "; head camera.";
  std::vector<std::string> files{out.path(stem, ".png"), out.path(stem, ".csv")};
  render::write_png(files[0], render::frame_grid(rows, st));
  csv.write(files[1]);
  return files;
}

// From a run (registry.hpp).
std::vector<std::string> make_fig7_transitions(FigureJob& job, const std::string&, FigureOutcome& oc) {
  return fig7_8_transitions(job.config, job.motion_for(job.fig7_experiment, oc), job.transitions, job.out,
                            "fig7_transitions", "Transition of the robot's movement, experiment " + job.fig7_experiment);
}

std::vector<std::string> make_fig8_transitions(FigureJob& job, const std::string&, FigureOutcome& oc) {
  return fig7_8_transitions(job.config, job.motion_for(job.fig8_experiment, oc), job.transitions, job.out,
                            "fig8_transitions", "Transition of the robot's movement, experiment " + job.fig8_experiment);
}

}  // namespace cslens::figures
