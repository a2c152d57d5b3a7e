// Arm overlays: the matte's pixels land where forward kinematics and the camera model put them.
#include <gtest/gtest.h>

#include <cmath>

#include "render/composite.hpp"
#include "render/overlay.hpp"
#include "world/config.hpp"
#include "world/robot.hpp"
#include "world/scene.hpp"
#include "world/simulate.hpp"
#include "figures/figures.hpp"

using namespace cslens;

namespace {
// Largest alpha within r pixels of (u, v).
float coverage_near(const render::Matte& m, Eigen::Vector2d uv, int r) {
  float best = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int x = int(std::floor(uv.x())) + dx, y = int(std::floor(uv.y())) + dy;
      if (x >= 0 && y >= 0 && x < m.width && y < m.height) best = std::max(best, m.at(y, x));
    }
  return best;
}
}  // namespace

TEST(Overlay, SphereMatteCentroidIsTheProjectedCentreWithin2Px) {
  const world::WorldConfig& c = world::default_config();
  const render::Camera cam = world::head_camera(c);
  render::Renderer r(512, 384, 2);
  for (const Eigen::Vector3d& centre : {Eigen::Vector3d(0.55, -0.2, 0.05), Eigen::Vector3d(0.45, -0.05, 0.12)}) {
    render::Primitive s;
    s.shape = render::Shape::Sphere;
    s.size = Eigen::Vector3d(0.015, 0, 0);
    s.pose.translation() = centre;
    const render::Matte m = render::render_matte(r, {s}, cam);
    double sx = 0, sy = 0, sw = 0;
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x) sx += m.at(y, x) * (x + 0.5), sy += m.at(y, x) * (y + 0.5), sw += m.at(y, x);
    ASSERT_GT(sw, 20);
    const Eigen::Vector2d uv = cam.project(centre, m.width, m.height);
    EXPECT_NEAR(sx / sw, uv.x(), 2.0);
    EXPECT_NEAR(sy / sw, uv.y(), 2.0);
  }
}

TEST(Overlay, ArmPixelsLandWhereKinematicsAndCameraPutThem) {
  const world::WorldConfig& c = world::default_config();
  const world::Robot robot = world::Robot::nextage();
  render::Renderer cam64(c.camera.width, c.camera.height, 1);
  // A recorded motion gives reachable joint angles and a real frame to draw over.
  const world::Recording rec = world::record_task(c, robot, cam64, {"rake", "short box", "pull low"});
  const int H = c.camera.height, W = c.camera.width, scale = 8;
  render::Renderer r(W * scale, H * scale, 2);
  const render::Camera cam = world::head_camera(c);
  int checked = 0;
  for (int t : {20, 40, 60}) {
    world::Joints q;
    for (int j = 0; j < 6; ++j) q[j] = rec.joints[size_t(t) * 6 + j];
    render::Matte m;
    const uint8_t* frame = rec.images.data() + size_t(t) * H * W * 3;
    const cv::Mat out = figures::arm_overlay(c, robot, r, frame, H, W, q, 0.6, &m);
    ASSERT_EQ(out.cols, W * scale);
    ASSERT_EQ(out.rows, H * scale);
    // Every link origin that projects inside the image is covered by the arm within 2 px.
    for (auto& [name, pose] : robot.link_poses(q)) {
      const Eigen::Vector2d uv = cam.project(pose.translation(), m.width, m.height);
      if (uv.x() < 2 || uv.y() < 2 || uv.x() > m.width - 3 || uv.y() > m.height - 3) continue;
      EXPECT_GT(coverage_near(m, uv, 2), 0.5f) << name << " at t " << t << " projects to " << uv.transpose();
      ++checked;
    }
    // Uncovered pixels keep the upscaled frame exactly; covered ones change.
    const cv::Mat base = render::to_bgr(frame, W, H, scale);
    int same = 0, changed = 0;
    for (int y = 0; y < m.height; y += 3)
      for (int x = 0; x < m.width; x += 3) {
        const bool eq = out.at<cv::Vec3b>(y, x) == base.at<cv::Vec3b>(y, x);
        if (m.at(y, x) == 0.f) {
          EXPECT_TRUE(eq) << x << "," << y;
          same += eq;
        }
        if (m.at(y, x) > 0.9f) changed += !eq;
      }
    EXPECT_GT(same, 100);
    EXPECT_GT(changed, 50);
  }
  EXPECT_GE(checked, 3) << "too few link origins inside the image to test";
}
