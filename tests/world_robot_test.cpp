// Tests of world/robot, world/config and the camera model: forward kinematics against the
// URDF's joint origins, IK round trips, a rendered marker where the camera projects it.
#include <gtest/gtest.h>

#include <random>

#include "render/renderer.hpp"
#include "world/config.hpp"
#include "world/robot.hpp"
#include "world/scene.hpp"
#include "world/trajectory.hpp"

using namespace cslens;
using namespace cslens::world;

namespace {
Eigen::Isometry3d origin(double x, double y, double z, double roll = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << x, y, z;
  T.linear() = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return T;
}
}  // namespace

TEST(Robot, ForwardKinematicsMatchesUrdfJointOriginsAtZero) {
  Robot r = Robot::nextage();
  // The chain of ../shared/robot facts: shoulder 0.145 m right, 0.370296 m up, rolled 15 degrees;
  // elbow offset (0, -0.095, -0.25); (-0.03, 0, 0); forearm (0, 0, -0.235); wrist (-0.047, 0, -0.09).
  Eigen::Isometry3d T0 = origin(0, -0.145, 0.370296, 0.261799);
  Eigen::Isometry3d T2 = T0 * origin(0, -0.095, -0.25);
  Eigen::Isometry3d T3 = T2 * origin(-0.03, 0, 0);
  Eigen::Isometry3d T4 = T3 * origin(0, 0, -0.235);
  Eigen::Isometry3d T5 = T4 * origin(-0.047, 0, -0.09);
  Joints q = Joints::Zero();
  EXPECT_LT((r.joint_origin("RARM_JOINT0", q).translation() - T0.translation()).norm(), 1e-9);
  EXPECT_LT((r.joint_origin("RARM_JOINT2", q).translation() - T2.translation()).norm(), 1e-9);
  EXPECT_LT((r.joint_origin("RARM_JOINT3", q).translation() - T3.translation()).norm(), 1e-9);
  EXPECT_LT((r.joint_origin("RARM_JOINT4", q).translation() - T4.translation()).norm(), 1e-9);
  EXPECT_LT((r.joint_origin("RARM_JOINT5", q).translation() - T5.translation()).norm(), 1e-9);
  EXPECT_LT((r.joint_origin("RARM_JOINT5", q).linear() - T5.linear()).norm(), 1e-9);
}

TEST(Robot, ShoulderYawRotatesTheElbowAboutTheShoulderAxis) {
  Robot r = Robot::nextage();
  Joints q = Joints::Zero();
  q[0] = 0.7;
  Eigen::Isometry3d T0 = origin(0, -0.145, 0.370296, 0.261799);
  Eigen::Vector3d axis = T0.linear().col(2);
  Eigen::Vector3d elbow0 = r.joint_origin("RARM_JOINT2", Joints::Zero()).translation();
  Eigen::Vector3d expect = T0.translation() + Eigen::AngleAxisd(0.7, axis) * (elbow0 - T0.translation());
  EXPECT_LT((r.joint_origin("RARM_JOINT2", q).translation() - expect).norm(), 1e-9);
}

TEST(Robot, JointLimitsComeFromTheUrdf) {
  Robot r = Robot::nextage();
  EXPECT_NEAR(r.lower()[1], -2.44346, 1e-9);
  EXPECT_NEAR(r.upper()[1], 1.0472, 1e-9);
  EXPECT_NEAR(r.upper()[2], 0.0, 1e-12);
  EXPECT_NEAR(r.velocity_limit()[4], 0.5, 1e-12);
  EXPECT_EQ(r.joint_names()[5], "RARM_JOINT5");
}

TEST(Robot, IkRoundTripUnderOneMillimetre) {
  Robot r = Robot::nextage();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Joints base;
  base << 0.0, -0.3, -1.8, 0.0, 0.2, 0.0;  // a working posture
  int solved = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Joints q = base;
    for (int j = 0; j < 6; ++j) q[j] += 0.3 * u(rng);
    q = q.cwiseMax(r.lower()).cwiseMin(r.upper());
    Eigen::Isometry3d target = r.grip_pose(q);
    Joints seed = q;
    for (int j = 0; j < 6; ++j) seed[j] += 0.1 * u(rng);
    IkResult ik = r.ik(target, seed);
    ASSERT_TRUE(ik.ok) << ik.message;
    Eigen::Isometry3d got = r.grip_pose(ik.q);
    EXPECT_LT((got.translation() - target.translation()).norm(), 1e-3);
    EXPECT_LT(Eigen::AngleAxisd(got.linear().transpose() * target.linear()).angle(), 1e-3);
    ++solved;
  }
  EXPECT_EQ(solved, 30);
}

TEST(Robot, UnreachableTargetIsReported) {
  Robot r = Robot::nextage();
  Joints seed;
  seed << 0.0, -0.3, -1.8, 0.0, 0.2, 0.0;
  IkResult ik = r.ik(grip_target({1.5, -0.3, 0.1}), seed);
  EXPECT_FALSE(ik.ok);
  EXPECT_NE(ik.message.find("unreachable"), std::string::npos);
}

TEST(Robot, BadUrdfIsRefusedWithAMessage) {
  EXPECT_THROW(Robot("<robot name='x'><link name='WAIST'/></robot>"), std::invalid_argument);
  EXPECT_THROW(Robot("not xml"), std::invalid_argument);
}

// Renders a small white sphere on a black background and checks that its pixel centroid is
// where Camera::project puts its centre.
static void check_marker(int W, int H, const Eigen::Vector3d& p) {
  render::Renderer rr(W, H, 1);
  rr.background = Eigen::Vector3f::Zero();
  render::Camera cam = head_camera(default_config());
  render::Primitive s;
  s.shape = render::Shape::Sphere;
  s.size = Eigen::Vector3d::Constant(0.006);
  s.pose = Eigen::Translation3d(p) * Eigen::Isometry3d::Identity();
  s.rgb = Eigen::Vector3f::Ones();
  render::Image img = rr.render({s}, cam);
  double su = 0, sv = 0, sw = 0;
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      double w = img.rgb[(size_t(r) * W + c) * 3 + 1];
      su += w * (c + 0.5);
      sv += w * (r + 0.5);
      sw += w;
    }
  ASSERT_GT(sw, 0) << "marker not visible";
  Eigen::Vector2d uv = cam.project(p, W, H);
  EXPECT_NEAR(su / sw, uv.x(), 1.0) << "at " << p.transpose();
  EXPECT_NEAR(sv / sw, uv.y(), 1.0) << "at " << p.transpose();
}

TEST(Camera, RenderedMarkerLandsWhereTheCameraModelProjectsIt) {
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.66, -0.26, 0.02), Eigen::Vector3d(0.45, -0.1, 0.0),
                                   Eigen::Vector3d(0.7, -0.35, 0.1)}) {
    check_marker(64, 48, p);
    check_marker(320, 240, p);
  }
}

TEST(Camera, RowsComeTopFirst) {
  // A point further from the robot (larger x) must appear higher in the image (smaller v).
  render::Camera cam = head_camera(default_config());
  EXPECT_LT(cam.project({0.75, -0.2, 0}, 64, 48).y(), cam.project({0.45, -0.2, 0}, 64, 48).y());
}

TEST(Config, DefaultHasThirtySixTrainingTasks) {
  const WorldConfig& c = default_config();
  auto tasks = c.training_tasks();
  EXPECT_EQ(tasks.size(), 36u);
  for (auto& t : tasks) EXPECT_FALSE(t.action == "pull low" && (t.object == "tall box" || t.object == "tall cylinder"));
  EXPECT_EQ(c.evaluation_tasks().size(), 8u);
}

static std::string error_of(const std::string& json) {
  try {
    parse_config(json);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Config, MalformedFieldsAreNamed) {
  std::string good = default_config().json;
  EXPECT_NE(error_of("{ not json").find("not valid JSON"), std::string::npos);
  std::string bad_size = good;
  bad_size.replace(bad_size.find("\"size\": [0.05, 0.05, 0.12]"), 26, "\"size\": [0.05, 0.12]");
  EXPECT_NE(error_of(bad_size).find("objects[1].size"), std::string::npos) << error_of(bad_size);
  std::string bad_shape = good;
  bad_shape.replace(bad_shape.find("\"shape\": \"sphere\""), 17, "\"shape\": \"cone\"");
  EXPECT_NE(error_of(bad_shape).find("objects[0].shape"), std::string::npos) << error_of(bad_shape);
  std::string no_cam = good;
  no_cam.replace(no_cam.find("\"fovy_deg\""), 10, "\"fov_deg\"");
  EXPECT_NE(error_of(no_cam).find("camera.fovy_deg: missing"), std::string::npos) << error_of(no_cam);
  std::string bad_ref = good;
  bad_ref.replace(bad_ref.find("\"training_tools\": [\"stick\""), 26, "\"training_tools\": [\"spoon\"");
  EXPECT_NE(error_of(bad_ref).find("training_tools[0]"), std::string::npos) << error_of(bad_ref);
}
