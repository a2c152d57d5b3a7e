// Recording tasks: the arm follows its joint trajectory, the tool drives the physics, the head
// camera renders every frame. Dimension legend: T = frames (144), H x W x 3 = camera image.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/dataset.hpp"
#include "render/renderer.hpp"
#include "world/config.hpp"
#include "world/effects.hpp"
#include "world/robot.hpp"

namespace cslens::world {

struct Recording {
  TaskSpec task;
  std::vector<uint8_t> images;  // (T, H, W, 3)
  std::vector<float> joints;    // (T, 6) radians
  std::vector<float> pose;      // (T, 7) x y z qx qy qz qw
  std::vector<Eigen::Isometry3d> object_poses;  // (T)
  EffectMeasure effect;
  double motion_seconds = 0;    // until the arm stops
};

std::string task_name(const TaskSpec& t);  // "rake/short box/pull low"
Eigen::Vector3d object_start(const WorldConfig& c, const ObjectSpec& obj);
// Seeded placement noise of a task's object (uniform in +-object_jitter in x and y; zero by
// default). Depends only on the seed and the task's name, not on the order tasks run in.
Eigen::Vector2d placement_offset(const WorldConfig& c, const TaskSpec& task);

// Plays q(t) in the world with a tool and an object; renders T frames at dt.
Recording play(const WorldConfig& c, const Robot& robot, render::Renderer& camera, const ToolSpec& tool,
               const ObjectSpec& obj, const std::function<Joints(double)>& q_of_t, bool render_frames = true,
               const Eigen::Vector2d& object_offset = Eigen::Vector2d::Zero());

// Plans and records one task (throws naming the task and waypoint if unreachable).
Recording record_task(const WorldConfig& c, const Robot& robot, render::Renderer& camera, const TaskSpec& task);

// The 36 training tasks, or the evaluation set with its experiments; `threads` workers.
Dataset simulate_training(const WorldConfig& c, int threads, std::vector<Recording>* recs = nullptr);
Dataset simulate_evaluation(const WorldConfig& c, int threads, std::vector<Recording>* recs = nullptr);

// An empty dataset for recordings of this world (sizes, dt, seed, config), and appending one
// recording as a sequence labelled by its task and effect (`name` default: task_name).
Dataset empty_dataset(const WorldConfig& c, const std::string& kind);
void append_recording(Dataset& d, const Recording& r, const std::string& name = "");

// Plays joint angles given per frame (T, 6), linearly interpolated between frames, as `cslens
// execute` does for a generated motion.
Recording execute_frames(const WorldConfig& c, const std::string& tool, const std::string& object,
                         const std::vector<Joints>& frames);

}  // namespace cslens::world
