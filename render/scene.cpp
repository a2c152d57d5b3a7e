#include "render/scene.hpp"

#include <cmath>

namespace cslens::render {

Eigen::Matrix4d Camera::view() const {
  // Rows of the rotation are the camera's right, up and backward axes (gluLookAt).
  Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d s = f.cross(up).normalized();
  Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d Camera::projection(double aspect) const {
  // gluPerspective
  const double f = 1.0 / std::tan(fovy_deg * M_PI / 360.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2 * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1;
  return m;
}

Eigen::Vector2d Camera::project(const Eigen::Vector3d& p, int width, int height) const {
  Eigen::Vector4d clip = projection(double(width) / height) * view() * p.homogeneous();
  Eigen::Vector2d ndc = clip.head<2>() / clip[3];
  // NDC x in [-1, 1] maps to [0, width]; NDC y = +1 is the top row (v = 0).
  return {(ndc.x() + 1.0) * 0.5 * width, (1.0 - ndc.y()) * 0.5 * height};
}

}  // namespace cslens::render
