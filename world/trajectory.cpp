#include "world/trajectory.hpp"

#include <cmath>
#include <stdexcept>

namespace cslens::world {

namespace {
constexpr int kSamples = 200;  // joint-path samples per segment

double smooth_step(double x) { return x <= 0 ? 0 : x >= 1 ? 1 : x * x * (3 - 2 * x); }        // s(tau)
double smooth_step_rate(double x) { return x <= 0 || x >= 1 ? 0 : 6 * x * (1 - x); }          // ds/dtau
}  // namespace

Eigen::Isometry3d grip_target(const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = p;
  return T;
}

std::vector<Waypoint> plan_waypoints(const WorldConfig& c, const ToolSpec& tool, const ObjectSpec& obj,
                                     const ActionSpec& a) {
  const double zt = c.table_height;
  const Eigen::Vector2d o = c.object_position;
  const double r = obj.radius_xy();
  const double tip_x = o.x() + r + c.tip_past_object;  // the tool's tip just past the object
  const double grip_x = tip_x - tool.handle_length;
  const double h = zt + a.hand_height, travel = zt + c.travel_height;
  std::vector<Waypoint> w;
  w.push_back({Eigen::Vector3d(c.hand_start.x(), c.hand_start.y(), zt + c.hand_start.z()), 0.0, "start"});
  if (a.kind == ActionKind::Pull) {
    // Reach over the object, lower behind it, draw back toward the robot.
    w.push_back({{grip_x, o.y(), travel}, 2.0, "above the object"});
    w.push_back({{grip_x, o.y(), h}, 1.5, "lowered behind the object"});
    w.push_back({{grip_x - c.pull_distance, o.y(), h}, c.stroke_s, "pulled back"});
  } else {
    // Lower beside the object (on its right, -y) with the tip at the object's x, so that a rake's
    // head meets it; sweep sideways to the left (+y).
    const double push_grip_x = o.x() + (tool.has_head ? tool.head_half_thickness : 0.0) - tool.handle_length;
    const double side = tool.has_head ? tool.head_half_width : tool.handle_half_width;
    const double y0 = o.y() - r - c.push_clearance - side;
    w.push_back({{push_grip_x, y0, travel}, 2.0, "above the side of the object"});
    w.push_back({{push_grip_x, y0, h}, 1.5, "lowered beside the object"});
    w.push_back({{push_grip_x, y0 + c.push_distance, h}, c.stroke_s, "pushed sideways"});
  }
  return w;
}

JointTrajectory::JointTrajectory(const Robot& robot, const std::vector<Waypoint>& wps, const std::string& task) {
  if (wps.size() < 2) throw std::invalid_argument("trajectory needs at least two waypoints");
  // A comfortable posture to start the IK from: elbow bent, forearm forward.
  Joints seed;
  seed << 0.0, -0.3, -1.8, 0.0, 0.2, 0.0;
  IkResult first = robot.ik(grip_target(wps[0].grip), seed);
  if (!first.ok) throw std::runtime_error(task + ": waypoint 0 (" + wps[0].label + ") " + first.message);
  Joints q = first.q;
  double t = 0;
  for (size_t i = 1; i < wps.size(); ++i) {
    std::vector<Joints> path;
    path.reserve(kSamples + 1);
    path.push_back(q);
    for (int k = 1; k <= kSamples; ++k) {  // straight line in Cartesian space, IK seeded by the last sample
      double s = double(k) / kSamples;
      Eigen::Vector3d p = (1 - s) * wps[i - 1].grip + s * wps[i].grip;
      IkResult ik = robot.ik(grip_target(p), q);
      if (!ik.ok)
        throw std::runtime_error(task + ": waypoint " + std::to_string(i) + " (" + wps[i].label + ", grip at " +
                                 std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " +
                                 std::to_string(p.z()) + " m) " + ik.message);
      if ((ik.q - q).cwiseAbs().maxCoeff() > 0.2)
        throw std::runtime_error(task + ": waypoint " + std::to_string(i) + " (" + wps[i].label +
                                 ") needs a jump in joint space (IK branch change)");
      q = ik.q;
      path.push_back(q);
    }
    // Segment time: the nominal one, stretched so that max |dq/dt| <= the joint velocity limit.
    double T = std::max(wps[i].duration, 1e-3);
    double need = 0;
    for (int k = 0; k < kSamples; ++k) {
      double tau = (k + 0.5) / kSamples;
      // dq/dt = dq/ds * ds/dtau / T; dq/ds ~ (q_{k+1} - q_k) * K
      Eigen::Array<double, 6, 1> dqds = (path[k + 1] - path[k]).array().abs() * kSamples;
      Eigen::Array<double, 6, 1> v = dqds * smooth_step_rate(tau) / robot.velocity_limit().array();
      need = std::max(need, v.maxCoeff());  // seconds needed to keep v <= limit
    }
    T = std::max(T, need * 1.02);
    t += T;
    end_.push_back(t);
    path_.push_back(std::move(path));
  }
}

Joints JointTrajectory::at(double t) const {
  double start = 0;
  for (size_t i = 0; i < end_.size(); ++i) {
    if (t < end_[i]) {
      double s = smooth_step((t - start) / (end_[i] - start)) * kSamples;
      int k = std::min(int(s), kSamples - 1);
      double f = s - k;
      return (1 - f) * path_[i][k] + f * path_[i][k + 1];
    }
    start = end_[i];
  }
  return path_.back().back();
}

double JointTrajectory::max_joint_speed() const {
  double vmax = 0, h = 1e-3;
  for (double t = 0; t < duration(); t += 0.01)
    vmax = std::max(vmax, ((at(t + h) - at(t)) / h).cwiseAbs().maxCoeff());
  return vmax;
}

}  // namespace cslens::world
