#include "world/scene.hpp"

#include "world/physics.hpp"

namespace cslens::world {

render::Camera head_camera(const WorldConfig& c) {
  render::Camera cam;
  cam.eye = c.camera.eye;
  cam.target = c.camera.target;
  cam.fovy_deg = c.camera.fovy_deg;
  return cam;
}

render::Scene tool_primitives(const ToolSpec& tool, const Eigen::Isometry3d& grip) {
  render::Scene s;
  for (const auto& part : tool_parts(tool)) {
    render::Primitive p;
    p.shape = render::Shape::Box;
    p.size = part.half_extents;
    p.pose = grip * Eigen::Translation3d(part.centre);
    p.rgb = tool.rgb;
    s.push_back(p);
  }
  return s;
}

render::Primitive object_primitive(const ObjectSpec& obj, const Eigen::Isometry3d& pose) {
  render::Primitive p;
  p.shape = obj.shape == ObjectShape::Box ? render::Shape::Box
            : obj.shape == ObjectShape::Cylinder ? render::Shape::Cylinder
                                                 : render::Shape::Sphere;
  p.size = obj.half_extents;
  p.pose = pose;
  p.rgb = obj.rgb;
  return p;
}

render::Scene table_primitives(const WorldConfig& c) {
  render::Primitive t;
  t.shape = render::Shape::Box;
  t.size = Eigen::Vector3d(c.table_size.x() / 2, c.table_size.y() / 2, 0.02);
  t.pose = Eigen::Translation3d(0.15 + c.table_size.x() / 2, 0.0, c.table_height - 0.02) * Eigen::Isometry3d::Identity();
  t.rgb = c.table_rgb;
  return {t};
}

render::Scene task_scene(const WorldConfig& c, const Robot& robot, const Joints& q, const ToolSpec& tool,
                         const ObjectSpec& obj, const Eigen::Isometry3d& object_pose) {
  render::Scene s = table_primitives(c);
  s.push_back(object_primitive(obj, object_pose));
  for (auto& p : tool_primitives(tool, robot.grip_pose(q))) s.push_back(p);
  for (auto& p : robot.visuals(q)) s.push_back(p);
  return s;
}

}  // namespace cslens::world
