// What happened to the object, measured from its recorded pose (never from the task's name).
#pragma once
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "world/config.hpp"

namespace cslens::world {

struct EffectMeasure {
  double dx = 0, dy = 0, dz = 0;  // final - initial centre (m); dx < 0 is toward the robot
  double tilt_deg = 0;            // final angle between the object's z axis and the world's
  double rolled_rad = 0;          // accumulated rotation about horizontal axes
  std::string effect;             // slides toward | slides sideways | rolls | falls over | does not move
};

inline constexpr double kMovedThreshold = 0.01;  // m
inline constexpr double kFallenTiltDeg = 45.0;

// poses: (T) object poses through the task.
EffectMeasure classify_effect(const std::vector<Eigen::Isometry3d>& poses, const ObjectSpec& obj);

}  // namespace cslens::world
