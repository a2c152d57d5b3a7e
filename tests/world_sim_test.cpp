// Tests of the simulated world: the effects emerge from the physics as the paper's tasks need,
// determinism, the dataset file, and the CLI's handling of bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <set>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/dataset.hpp"
#include "core/h5.hpp"
#include "mtrnn/results_io.hpp"
#include "world/config.hpp"
#include "world/simulate.hpp"
#include "world/trajectory.hpp"
#include "temp_dir.hpp"

using namespace cslens;
using namespace cslens::world;
namespace fs = std::filesystem;

namespace {

Recording run(const std::string& tool, const std::string& object, const std::string& action) {
  const WorldConfig& c = default_config();
  Robot robot = Robot::nextage();
  render::Renderer cam(c.camera.width, c.camera.height, 1);
  return record_task(c, robot, cam, {tool, object, action});
}

std::string tmpdir(const std::string& name) {
  auto d = cslens_test::process_temp_dir("world-test") / name;
  fs::create_directories(d);
  return d.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run_cli(const std::string& args, std::string* err = nullptr, std::string* out = nullptr) {
  std::string errfile = tmpdir("cli") + "/stderr.txt", outfile = tmpdir("cli") + "/stdout.txt";
  int rc = std::system((std::string(CSLENS_CLI) + " " + args + " > " + outfile + " 2> " + errfile).c_str());
  if (err) *err = slurp(errfile);
  if (out) *out = slurp(outfile);
  return WEXITSTATUS(rc);
}

}  // namespace

TEST(Effects, RakeLowPullDrawsTheShortBoxTowardTheRobot) {
  Recording r = run("rake", "short box", "pull low");
  EXPECT_LT(r.effect.dx, -0.05);
  EXPECT_EQ(r.effect.effect, "slides toward");
}

TEST(Effects, StickLowPullPassesOverShortObjects) {
  for (const char* obj : {"short box", "short cylinder", "ball"}) {
    Recording r = run("stick", obj, "pull low");
    EXPECT_LT(std::hypot(r.effect.dx, r.effect.dy), 0.01) << obj;
    EXPECT_EQ(r.effect.effect, "does not move") << obj;
  }
}

TEST(Effects, RakeHighPushTopplesTallObjectsAndLeavesShortOnes) {
  for (const char* obj : {"tall box", "tall cylinder"}) {
    Recording r = run("rake", obj, "push high");
    EXPECT_GT(r.effect.tilt_deg, 45.0) << obj;
    EXPECT_EQ(r.effect.effect, "falls over") << obj;
  }
  Recording s = run("rake", "short box", "push high");
  EXPECT_EQ(s.effect.effect, "does not move");
}

TEST(Effects, RakeHighPullPassesOverShortObjects) {
  Recording r = run("rake", "short cylinder", "pull high");
  EXPECT_EQ(r.effect.effect, "does not move");
}

TEST(Effects, BallRolls) {
  Recording r = run("rake", "ball", "push low");
  EXPECT_EQ(r.effect.effect, "rolls");
  EXPECT_GT(r.effect.dy, 0.1);
}

TEST(Trajectory, RespectsJointVelocityLimitsAndDuration) {
  const WorldConfig& c = default_config();
  Robot robot = Robot::nextage();
  for (const auto& t : c.training_tasks()) {
    JointTrajectory traj(robot, plan_waypoints(c, c.tool(t.tool), c.object(t.object), c.action(t.action)), "t");
    EXPECT_LE(traj.max_joint_speed(), 0.5 * 1.03) << task_name(t);
    EXPECT_GE(traj.duration(), 7.5) << task_name(t);
    EXPECT_LE(traj.duration(), 14.4) << task_name(t);
  }
}

TEST(Simulation, EvaluationSetHasTheExperiments) {
  Dataset e = simulate_evaluation(default_config(), 2);
  ASSERT_EQ(e.experiment_name.size(), 4u);
  EXPECT_EQ(e.experiment_name[0], "A_X");
  EXPECT_EQ(e.N, 8);
  for (int i = 0; i < 2; ++i) {  // A: the recorded pull slides the box toward the robot
    int s = e.experiment_sequence[i];
    EXPECT_EQ(e.labels.action[s], "pull low");
    EXPECT_EQ(e.labels.effect[s], "slides toward");
    EXPECT_EQ(0, std::memcmp(e.goal_images.data() + i * e.frame_size(), e.frame(s, e.T - 1), e.frame_size()));
  }
  // B: same arm pose as A, but the object where it started: the goal differs from A's goal,
  // and matches A's first frame where the tool is not.
  EXPECT_NE(0, std::memcmp(e.goal_images.data() + 2 * e.frame_size(), e.goal_images.data(), e.frame_size()));
  EXPECT_EQ(e.expected.size(), 3u);
}

TEST(Cli, MalformedConfigNamesTheFieldAndWritesNothing) {
  std::string dir = tmpdir("badcfg");
  std::string cfg = default_config().json;
  cfg.replace(cfg.find("\"mass\": 0.1"), 11, "\"mass\": \"heavy\"");
  std::ofstream(dir + "/cfg.json") << cfg;
  std::string err;
  EXPECT_NE(run_cli("simulate --quiet --config " + dir + "/cfg.json --out " + dir + "/out", &err), 0);
  EXPECT_NE(err.find("objects[0].mass"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir + "/out/world.h5"));
}

TEST(Cli, UnreachableTargetNamesTheTaskAndTheWaypoint) {
  std::string dir = tmpdir("far");
  std::string cfg = default_config().json;
  cfg.replace(cfg.find("\"object_position\": [0.66, -0.26]"), 32, "\"object_position\": [1.60, -0.26]");
  std::ofstream(dir + "/cfg.json") << cfg;
  std::string err;
  EXPECT_NE(run_cli("simulate --quiet --config " + dir + "/cfg.json --out " + dir + "/out", &err), 0);
  EXPECT_NE(err.find("stick/ball/pull low: waypoint 1 (above the object"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir + "/out/world.h5"));
  for (auto& f : fs::directory_iterator(dir)) EXPECT_EQ(f.path().string().find(".tmp-"), std::string::npos);
}

TEST(Simulation, SeededJitterMovesTheObjectDeterministically) {
  WorldConfig c = default_config();
  TaskSpec t{"rake", "short box", "pull low"};
  EXPECT_EQ(placement_offset(c, t), Eigen::Vector2d::Zero());  // the default: the same spot every time
  c.object_jitter = 0.01;
  c.seed = 3;
  Eigen::Vector2d a = placement_offset(c, t), b = placement_offset(c, t);
  EXPECT_EQ(a, b);
  EXPECT_GT(a.norm(), 0.0);
  EXPECT_LE(a.cwiseAbs().maxCoeff(), 0.01);
  c.seed = 4;
  EXPECT_NE(placement_offset(c, t), a);
  Robot robot = Robot::nextage();
  render::Renderer cam(c.camera.width, c.camera.height, 1);
  Recording r = record_task(c, robot, cam, t);
  EXPECT_NEAR(r.pose[0], c.object_position.x() + placement_offset(c, t).x(), 1e-3);
}

// `cslens execute` plays joint angles from a generated.h5 (here: the recorded pull of box X,
// written in the generation layout) and reports the effect the physics gives.
TEST(Cli, ExecutePlaysJointAnglesAndMeasuresTheEffect) {
  const WorldConfig& c = default_config();
  Robot robot = Robot::nextage();
  render::Renderer cam(c.camera.width, c.camera.height, 1);
  Recording r = record_task(c, robot, cam, {"unknown rake", "box X", "pull low"});
  std::string dir = tmpdir("execute");
  {  // a generation of the recorded motion, through the format's writer
    mtrnn::Generated g;
    g.B = 1, g.T = c.steps, g.F = 1, g.D = 6;
    g.names = {"A_X"};
    g.cs0 = mtrnn::MatR<double>::Zero(1, 1);
    g.io0 = mtrnn::MatR<double>::Zero(1, 7);
    g.io.assign(size_t(c.steps) * 7, 0.0);
    g.features.assign(size_t(c.steps), 0.f);
    g.joints = r.joints;
    mtrnn::write_generated(dir + "/generated.h5", g, "model.h5", "");
  }
  std::string out;
  ASSERT_EQ(run_cli("execute --json --generated " + dir + "/generated.h5 --out " + dir + "/executed.h5", nullptr, &out), 0);
  auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["executed"][0]["effect"], "slides toward");
  EXPECT_EQ(j["executed"][0]["object"], "box X");
  EXPECT_LT(j["executed"][0]["dx_m"].get<double>(), -0.03);
  Dataset d = read_dataset(dir + "/executed.h5");
  EXPECT_EQ(d.kind, "execution");
  EXPECT_EQ(d.N, 1);
  EXPECT_EQ(d.labels.effect[0], "slides toward");
  // The same motion with the stick passes over the box.
  ASSERT_EQ(run_cli("execute --json --tool stick --generated " + dir + "/generated.h5", nullptr, &out), 0);
  EXPECT_EQ(nlohmann::json::parse(out)["executed"][0]["effect"], "does not move");
  // Bad input: a wrong shape and an unknown name are refused with messages.
  {
    H5::H5File f = h5::create(dir + "/bad.h5");
    std::vector<float> z(10 * 5, 0.f);
    h5::write<float>(f, "joints", z.data(), {1, 10, 5});
  }
  std::string err;
  EXPECT_NE(run_cli("execute --generated " + dir + "/bad.h5 --tool rake --object ball", &err), 0);
  EXPECT_NE(err.find("is neither cslens-generation (cslens generate) nor cslens-recognition"), std::string::npos) << err;
  {  // a generation of 5 joints
    mtrnn::Generated g;
    g.B = 1, g.T = 10, g.F = 1, g.D = 5;
    g.names = {"A_X"};
    g.cs0 = mtrnn::MatR<double>::Zero(1, 1);
    g.io0 = mtrnn::MatR<double>::Zero(1, 6);
    g.io.assign(60, 0.0);
    g.features.assign(10, 0.f);
    g.joints.assign(50, 0.f);
    mtrnn::write_generated(dir + "/bad5.h5", g, "model.h5", "");
  }
  EXPECT_NE(run_cli("execute --generated " + dir + "/bad5.h5 --tool rake --object ball", &err), 0);
  EXPECT_NE(err.find("its motions have 5 joints, the arm 6"), std::string::npos) << err;
  EXPECT_NE(run_cli("execute --generated " + dir + "/generated.h5 --name A_Z", &err), 0);
  EXPECT_NE(err.find("A_Z is not in"), std::string::npos) << err;
}

// Motions played side by side (--threads) give the recording and the report of one at a time, in
// the sequences' order.
TEST(Cli, ExecuteOnThreadsGivesTheRecordingsOfOneThread) {
  const WorldConfig& c = default_config();
  Robot robot = Robot::nextage();
  render::Renderer cam(c.camera.width, c.camera.height, 1);
  const Recording pull = record_task(c, robot, cam, {"unknown rake", "box X", "pull low"});
  const Recording push = record_task(c, robot, cam, {"unknown rake", "box Y", "push high"});
  std::string dir = tmpdir("execute_threads");
  {
    mtrnn::Generated g;
    g.B = 3, g.T = c.steps, g.F = 1, g.D = 6;
    g.names = {"A_X", "B_Y", "A_Y"};
    g.cs0 = mtrnn::MatR<double>::Zero(3, 1);
    g.io0 = mtrnn::MatR<double>::Zero(3, 7);
    g.io.assign(size_t(3 * c.steps) * 7, 0.0);
    g.features.assign(size_t(3 * c.steps), 0.f);
    for (const Recording* r : {&pull, &push, &pull}) g.joints.insert(g.joints.end(), r->joints.begin(), r->joints.end());
    mtrnn::write_generated(dir + "/generated.h5", g, "model.h5", "");
  }
  std::string one, three;
  ASSERT_EQ(run_cli("execute --json --threads 1 --generated " + dir + "/generated.h5 --out " + dir + "/one.h5", nullptr, &one), 0);
  ASSERT_EQ(run_cli("execute --json --threads 3 --generated " + dir + "/generated.h5 --out " + dir + "/three.h5", nullptr, &three), 0);
  auto j1 = nlohmann::json::parse(one)["executed"], j3 = nlohmann::json::parse(three)["executed"];
  EXPECT_EQ(j1, j3);
  ASSERT_EQ(j1.size(), 3u);
  EXPECT_EQ(j1[0]["name"], "A_X");
  EXPECT_EQ(j1[1]["name"], "B_Y");
  EXPECT_EQ(j1[0]["effect"], "slides toward");
  const Dataset d1 = read_dataset(dir + "/one.h5"), d3 = read_dataset(dir + "/three.h5");
  EXPECT_EQ(d1.N, 3);
  EXPECT_TRUE(d1.images == d3.images);
  EXPECT_TRUE(d1.joints == d3.joints);
  EXPECT_TRUE(d1.object_pose == d3.object_pose);
  EXPECT_EQ(d1.labels.effect, d3.labels.effect);
}
