// What the renderer draws: primitives with poses and colours, seen by a pinhole camera.
// render/ knows nothing of the world, the models or the analysis: callers hand it primitives.
//
// Frames: world x forward, y left, z up (metres). Images are row-major RGB, row 0 at the top.
#pragma once
#include <Eigen/Geometry>
#include <vector>

namespace cslens::render {

enum class Shape { Box, Cylinder, Sphere };

struct Primitive {
  Shape shape = Shape::Box;
  // Box: half extents (x, y, z). Cylinder: (radius, unused, half height), axis along local z.
  // Sphere: (radius, unused, unused).
  Eigen::Vector3d size = Eigen::Vector3d::Constant(0.05);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // local -> world
  Eigen::Vector3f rgb = Eigen::Vector3f::Constant(0.5f);   // in [0, 1]
  float alpha = 1.0f;                                      // < 1 draws blended, after opaque ones
};

using Scene = std::vector<Primitive>;

// A pinhole camera looking from `eye` at `target`; `fovy_deg` is the vertical field of view.
struct Camera {
  Eigen::Vector3d eye{0.0, 0.0, 1.0};
  Eigen::Vector3d target{0.5, 0.0, 0.0};
  Eigen::Vector3d up{0.0, 0.0, 1.0};
  double fovy_deg = 50.0;
  double near_m = 0.05, far_m = 5.0;

  Eigen::Matrix4d view() const;                     // world -> eye (OpenGL convention)
  Eigen::Matrix4d projection(double aspect) const;  // eye -> clip
  // Continuous pixel coordinates (u right, v down; pixel (r, c) covers [c, c+1) x [r, r+1)) of a
  // world point in a width x height image; z_out (optional) gets the eye-space depth.
  Eigen::Vector2d project(const Eigen::Vector3d& p, int width, int height) const;
};

}  // namespace cslens::render
