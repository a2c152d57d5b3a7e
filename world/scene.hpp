// The world as the renderer sees it: table, object, tool in the hand, and the arm.
#pragma once
#include "render/scene.hpp"
#include "world/config.hpp"
#include "world/robot.hpp"

namespace cslens::world {

render::Camera head_camera(const WorldConfig& c);

// Primitives of the tool at grip pose `grip` (world frame).
render::Scene tool_primitives(const ToolSpec& tool, const Eigen::Isometry3d& grip);
render::Primitive object_primitive(const ObjectSpec& obj, const Eigen::Isometry3d& pose);
render::Scene table_primitives(const WorldConfig& c);

// The whole scene at joint angles q with the object at `object_pose`.
render::Scene task_scene(const WorldConfig& c, const Robot& robot, const Joints& q, const ToolSpec& tool,
                         const ObjectSpec& obj, const Eigen::Isometry3d& object_pose);

}  // namespace cslens::world
