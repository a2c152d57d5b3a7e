#include "world/simulate.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "core/thread_team.hpp"
#include "world/physics.hpp"
#include "world/scene.hpp"
#include "world/trajectory.hpp"

namespace cslens::world {

std::string task_name(const TaskSpec& t) { return t.tool + "/" + t.object + "/" + t.action; }

Eigen::Vector3d object_start(const WorldConfig& c, const ObjectSpec& obj) {
  return {c.object_position.x(), c.object_position.y(), c.table_height + obj.half_extents.z()};
}

Eigen::Vector2d placement_offset(const WorldConfig& c, const TaskSpec& task) {
  if (c.object_jitter <= 0) return Eigen::Vector2d::Zero();
  uint64_t h = 1469598103934665603ull;  // FNV-1a of the task's name, mixed with the seed
  for (unsigned char ch : task_name(task)) h = (h ^ ch) * 1099511628211ull;
  std::mt19937_64 rng(h ^ (c.seed * 0x9E3779B97F4A7C15ull));
  std::uniform_real_distribution<double> u(-c.object_jitter, c.object_jitter);
  double dx = u(rng);
  return {dx, u(rng)};
}

Recording play(const WorldConfig& c, const Robot& robot, render::Renderer& camera, const ToolSpec& tool,
               const ObjectSpec& obj, const std::function<Joints(double)>& q_of_t, bool render_frames,
               const Eigen::Vector2d& object_offset) {
  const int T = c.steps, H = camera.height(), W = camera.width();
  Recording r;
  r.images.resize(render_frames ? size_t(T) * H * W * 3 : 0);
  r.joints.resize(size_t(T) * 6);
  r.pose.resize(size_t(T) * 7);
  Eigen::Vector3d start = object_start(c, obj);
  start.head<2>() += object_offset;
  Physics physics(c, tool, obj, robot.grip_pose(q_of_t(0.0)), start);
  const render::Camera cam = head_camera(c);
  const int substeps = std::max(1, int(std::lround(c.dt * c.rate_hz)));
  const double h = c.dt / substeps;
  double t = 0;
  for (int k = 0; k < T; ++k) {
    Joints q = q_of_t(k * c.dt);
    Eigen::Isometry3d P = physics.object_pose();
    r.object_poses.push_back(P);
    for (int j = 0; j < 6; ++j) r.joints[size_t(k) * 6 + j] = float(q[j]);
    Eigen::Quaterniond qo(P.linear());
    float* pose = r.pose.data() + size_t(k) * 7;
    pose[0] = float(P.translation().x()); pose[1] = float(P.translation().y()); pose[2] = float(P.translation().z());
    pose[3] = float(qo.x()); pose[4] = float(qo.y()); pose[5] = float(qo.z()); pose[6] = float(qo.w());
    if (render_frames)
      camera.render(task_scene(c, robot, q, tool, obj, P), cam, r.images.data() + size_t(k) * H * W * 3);
    if (k + 1 < T)
      for (int s = 0; s < substeps; ++s) {
        t = k * c.dt + (s + 1) * h;
        physics.step(robot.grip_pose(q_of_t(t)));
      }
  }
  r.effect = classify_effect(r.object_poses, obj);
  return r;
}

Recording record_task(const WorldConfig& c, const Robot& robot, render::Renderer& camera, const TaskSpec& task) {
  const ToolSpec& tool = c.tool(task.tool);
  const ObjectSpec& obj = c.object(task.object);
  const ActionSpec& act = c.action(task.action);
  JointTrajectory traj(robot, plan_waypoints(c, tool, obj, act), task_name(task));
  const double limit = c.dt * c.steps - c.hold_after_s;
  if (traj.duration() > limit)
    throw std::runtime_error(task_name(task) + ": the motion takes " + std::to_string(traj.duration()) +
                             " s, longer than the " + std::to_string(limit) + " s recorded");
  Recording r = play(c, robot, camera, tool, obj, [&](double t) { return traj.at(t); }, true,
                     placement_offset(c, task));
  r.task = task;
  r.motion_seconds = traj.duration();
  return r;
}

namespace {

// Runs record_task over `tasks` on `threads` workers (each with its own renderer); output order
// is the task order, so the result does not depend on the thread count.
std::vector<Recording> record_all(const WorldConfig& c, const std::vector<TaskSpec>& tasks, int threads) {
  std::vector<Recording> out(tasks.size());
  for_each_index(long(tasks.size()), threads, [&] {
    return [&, robot = Robot::nextage(), cam = render::Renderer(c.camera.width, c.camera.height, c.camera.supersample)](
               long i) mutable {
      out[size_t(i)] = record_task(c, robot, cam, tasks[size_t(i)]);
    };
  });
  return out;
}

Dataset to_dataset(const WorldConfig& c, const std::vector<Recording>& recs, const std::string& kind) {
  Dataset d = empty_dataset(c, kind);
  for (const auto& r : recs) append_recording(d, r);
  return d;
}

}  // namespace

Dataset empty_dataset(const WorldConfig& c, const std::string& kind) {
  Dataset d;
  d.kind = kind;
  d.T = c.steps;
  d.H = c.camera.height;
  d.W = c.camera.width;
  d.dt = c.dt;
  d.seed = c.seed;
  d.config_json = c.json;
  return d;
}

void append_recording(Dataset& d, const Recording& r, const std::string& name) {
  d.images.insert(d.images.end(), r.images.begin(), r.images.end());
  d.joints.insert(d.joints.end(), r.joints.begin(), r.joints.end());
  d.object_pose.insert(d.object_pose.end(), r.pose.begin(), r.pose.end());
  d.labels.tool.push_back(r.task.tool);
  d.labels.object.push_back(r.task.object);
  d.labels.action.push_back(r.task.action);
  d.labels.effect.push_back(r.effect.effect);
  d.labels.name.push_back(name.empty() ? task_name(r.task) : name);
  ++d.N;
}

Dataset simulate_training(const WorldConfig& c, int threads, std::vector<Recording>* recs) {
  auto r = record_all(c, c.training_tasks(), threads);
  Dataset d = to_dataset(c, r, "training");
  if (recs) *recs = std::move(r);
  return d;
}

Dataset simulate_evaluation(const WorldConfig& c, int threads, std::vector<Recording>* recs) {
  auto tasks = c.evaluation_tasks();
  auto r = record_all(c, tasks, threads);
  Dataset d = to_dataset(c, r, "evaluation");
  Robot robot = Robot::nextage();
  render::Renderer cam(c.camera.width, c.camera.height, c.camera.supersample);
  const size_t F = d.frame_size();
  for (const auto& e : c.experiments) {
    int idx = -1;
    for (size_t i = 0; i < tasks.size(); ++i)
      if (tasks[i].object == e.object && tasks[i].action == e.action) idx = int(i);
    if (idx < 0) throw std::runtime_error("experiment " + e.name + ": no recorded task " + e.object + "/" + e.action);
    d.experiment_name.push_back(e.name);
    d.experiment_sequence.push_back(idx);
    std::vector<uint8_t> goal(F);
    if (!e.goal_unmoved) {
      std::copy_n(d.frame(idx, d.T - 1), F, goal.begin());
    } else {
      // The arm and tool at the final pose of the recorded task, the object where it started.
      Joints q;
      for (int j = 0; j < 6; ++j) q[j] = d.joint(idx, d.T - 1)[j];
      const ObjectSpec& obj = c.object(e.object);
      const float* p0 = d.pose(idx, 0);  // the recorded start pose
      Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
      P.translation() = Eigen::Vector3d(p0[0], p0[1], p0[2]);
      P.linear() = Eigen::Quaterniond(p0[6], p0[3], p0[4], p0[5]).normalized().toRotationMatrix();
      cam.render(task_scene(c, robot, q, c.eval_tool, obj, P), head_camera(c), goal.data());
    }
    d.goal_images.insert(d.goal_images.end(), goal.begin(), goal.end());
  }
  for (const auto& x : c.expected) d.expected.push_back({x.experiment, x.tool, x.object, x.action, x.effect});
  if (recs) *recs = std::move(r);
  return d;
}

Recording execute_frames(const WorldConfig& c, const std::string& tool, const std::string& object,
                         const std::vector<Joints>& frames) {
  if (frames.empty()) throw std::invalid_argument("execute: no joint angles given");
  Robot robot = Robot::nextage();
  render::Renderer cam(c.camera.width, c.camera.height, c.camera.supersample);
  const double dt = c.dt;
  auto q_of_t = [&](double t) -> Joints {
    double f = t / dt;
    int k = int(std::floor(f));
    if (k >= int(frames.size()) - 1) return frames.back();
    if (k < 0) return frames.front();
    double a = f - k;
    return (1 - a) * frames[k] + a * frames[k + 1];
  };
  Recording r = play(c, robot, cam, c.tool(tool), c.object(object), q_of_t);
  r.task = {tool, object, "executed"};
  return r;
}

}  // namespace cslens::world
