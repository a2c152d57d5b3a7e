// Rigid-body physics of one task (Bullet): a static table, one dynamic object, and the tool as a
// kinematic compound body that the arm drives. Nothing about the object's motion is scripted.
#pragma once
#include <Eigen/Geometry>
#include <memory>

#include "world/config.hpp"

namespace cslens::world {

class Physics {
 public:
  Physics(const WorldConfig& c, const ToolSpec& tool, const ObjectSpec& obj,
          const Eigen::Isometry3d& grip0, const Eigen::Vector3d& object_start);
  ~Physics();
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;

  // Moves the tool to `grip` (its pose at the end of the step) and advances one fixed step.
  void step(const Eigen::Isometry3d& grip);
  Eigen::Isometry3d object_pose() const;  // world frame
  double step_seconds() const { return 1.0 / rate_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double rate_;
};

// The tool's parts in the grip frame: handle along +x from the grip, the rake's head at the tip
// spanning y and hanging `head_drop` below the handle axis. (half extents, centre) per part.
struct ToolPart { Eigen::Vector3d half_extents, centre; };
std::vector<ToolPart> tool_parts(const ToolSpec& tool);

}  // namespace cslens::world
