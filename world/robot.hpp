// The NEXTAGE right arm: its URDF (read with urdfdom), a KDL chain from WAIST to the tool grip
// frame, forward kinematics for every link (for drawing) and inverse kinematics for the grip.
//
// Dimension legend: J = 6 arm joints (RARM_JOINT0..5), the paper's motion data, in radians.
#pragma once
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "render/scene.hpp"

namespace cslens::world {

using Joints = Eigen::Matrix<double, 6, 1>;  // (J) radians

struct LinkVisual {  // one primitive visual of a link, in the link's frame
  std::string link;
  render::Primitive primitive;  // pose = visual origin in the link frame
};

struct IkResult {
  Joints q = Joints::Zero();
  double position_error = 0;     // metres
  double orientation_error = 0;  // radians
  bool ok = false;               // within tolerance and inside the joint limits
  std::string message;           // why not, when !ok
};

class Robot {
 public:
  // Parses URDF text; throws std::invalid_argument naming what is missing.
  explicit Robot(const std::string& urdf_xml);
  ~Robot();
  Robot(Robot&&) noexcept;

  static Robot nextage();  // the URDF embedded in the toolkit

  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const Joints& lower() const { return lower_; }
  const Joints& upper() const { return upper_; }
  const Joints& velocity_limit() const { return vmax_; }

  Eigen::Isometry3d grip_pose(const Joints& q) const;  // RARM_TOOL_Link in WAIST (world) frame
  // Frame of every link with a visual, in the world frame.
  std::vector<std::pair<std::string, Eigen::Isometry3d>> link_poses(const Joints& q) const;
  Eigen::Isometry3d joint_origin(const std::string& joint_name, const Joints& q) const;
  // Visual primitives of the whole robot at q, in the world frame.
  render::Scene visuals(const Joints& q) const;

  // Inverse kinematics of the grip frame from `seed` (Levenberg-Marquardt, KDL).
  IkResult ik(const Eigen::Isometry3d& target, const Joints& seed, double tol_m = 5e-4) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> joint_names_;
  Joints lower_, upper_, vmax_;
};

}  // namespace cslens::world
