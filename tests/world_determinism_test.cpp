// Slow tests of the simulated world: the whole training set is bit-identical across thread
// counts and runs, and the files it writes read back.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/dataset.hpp"
#include "world/config.hpp"
#include "world/simulate.hpp"
#include "temp_dir.hpp"

using namespace cslens;
using namespace cslens::world;
namespace fs = std::filesystem;

namespace {

std::string tmpdir(const std::string& name) {
  auto d = cslens_test::process_temp_dir("world-det") / name;
  fs::create_directories(d);
  return d.string();
}

int run_cli(const std::string& args) {
  return WEXITSTATUS(std::system((std::string(CSLENS_CLI) + " " + args + " > /dev/null").c_str()));
}

}  // namespace

TEST(Simulation, TrainingSetIsDeterministicAcrossThreadCounts) {
  const WorldConfig& c = default_config();
  Dataset a = simulate_training(c, 1);
  Dataset b = simulate_training(c, 2);
  EXPECT_EQ(a.N, 36);
  EXPECT_EQ(a.T, 144);
  EXPECT_EQ(a.H, 48);
  EXPECT_EQ(a.W, 64);
  EXPECT_TRUE(a.images == b.images);
  EXPECT_TRUE(a.joints == b.joints);
  EXPECT_TRUE(a.object_pose == b.object_pose);
  EXPECT_EQ(a.labels.effect, b.labels.effect);
  // Effects really differ by tool, object and action.
  std::set<std::string> effects(a.labels.effect.begin(), a.labels.effect.end());
  EXPECT_GE(effects.size(), 5u);
}

TEST(Cli, SimulateWritesBitIdenticalFilesAndReadsBack) {
  std::string a = tmpdir("a"), b = tmpdir("b");
  ASSERT_EQ(run_cli("simulate --quiet --threads 2 --play 6 --out " + a), 0);
  ASSERT_EQ(run_cli("simulate --quiet --threads 1 --play 6 --format both --out " + b), 0);
  for (const char* f : {"/world.h5", "/eval.h5", "/play.h5"}) {
    std::ifstream fa(a + f, std::ios::binary), fb(b + f, std::ios::binary);
    std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_GT(sa.size(), 50000u);
    EXPECT_TRUE(sa == sb) << f << " differs between two runs";
  }
  Dataset d = read_dataset(a + "/world.h5");
  EXPECT_EQ(d.N, 36);
  EXPECT_EQ(d.labels.name.size(), 36u);
  EXPECT_NE(d.config_json.find("cslens-world-config"), std::string::npos);
  EXPECT_TRUE(fs::exists(b + "/eipl/train/images.npy"));
  EXPECT_TRUE(fs::exists(b + "/eipl/joint_bounds.npy"));
  EXPECT_TRUE(fs::exists(b + "/eipl/eval/images.npy"));
  EXPECT_EQ(read_dataset(a + "/play.h5").N, 6);
}

