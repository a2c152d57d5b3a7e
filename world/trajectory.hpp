// Motions: Cartesian waypoints of the tool grip for each action, turned into a joint trajectory
// by inverse kinematics, with a smooth-step time profile between waypoints and each segment
// stretched until no joint exceeds its velocity limit.
#pragma once
#include <string>
#include <vector>

#include "world/config.hpp"
#include "world/robot.hpp"

namespace cslens::world {

struct Waypoint {
  Eigen::Vector3d grip;  // grip position in the world frame (orientation: tool level, along +x)
  double duration;       // nominal seconds from the previous waypoint
  std::string label;     // "start", "above", "down", "stroke", for messages
};

// Waypoints of an action for a tool and an object at the config's placement.
std::vector<Waypoint> plan_waypoints(const WorldConfig& c, const ToolSpec& tool, const ObjectSpec& obj,
                                     const ActionSpec& action);

// The grip's orientation in every task: tool x forward (world +x), tool z up.
Eigen::Isometry3d grip_target(const Eigen::Vector3d& p);

class JointTrajectory {
 public:
  // Throws std::runtime_error naming `task` and the waypoint when IK fails or a joint limit is hit.
  JointTrajectory(const Robot& robot, const std::vector<Waypoint>& waypoints, const std::string& task);
  Joints at(double t) const;           // joint angles at time t (held after the end)
  double duration() const { return end_.empty() ? 0 : end_.back(); }
  double max_joint_speed() const;      // rad/s over the whole motion (sampled)

 private:
  std::vector<double> end_;                  // (S) end time of each segment
  std::vector<std::vector<Joints>> path_;    // (S, K) joint path sampled uniformly in s in [0, 1]
};

}  // namespace cslens::world
