// Tests of the play episodes (world/play.hpp): the frames kept, the labels, determinism across
// thread counts, variety of the drawn tools and objects, and refusals of bad specs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <unistd.h>

#include "core/dataset.hpp"
#include "world/config.hpp"
#include "world/play.hpp"
#include "temp_dir.hpp"

using namespace cslens;
using namespace cslens::world;

namespace {

WorldConfig small_world() {
  WorldConfig c = default_config();
  c.camera.supersample = 1;  // faster; the play logic does not depend on it
  return c;
}

}  // namespace

TEST(Play, KeepsEveryStrideThFrameAndLabelsTheDraw) {
  const WorldConfig c = small_world();
  const Dataset d = simulate_play(c, {3, 12, 5}, 2);
  EXPECT_EQ(d.kind, "play");
  EXPECT_EQ(d.N, 3);
  EXPECT_EQ(d.T, 12);  // 144 / 12
  EXPECT_DOUBLE_EQ(d.dt, 1.2);
  ASSERT_EQ(d.images.size(), size_t(3) * 12 * 48 * 64 * 3);
  ASSERT_EQ(d.joints.size(), size_t(3) * 12 * 6);
  for (int n = 0; n < d.N; ++n) {
    EXPECT_EQ(d.labels.name[n].rfind("play " + std::to_string(n) + ": ", 0), 0u) << d.labels.name[n];
    EXPECT_EQ(d.labels.tool[n].rfind("play ", 0), 0u);
    EXPECT_FALSE(d.labels.effect[n].empty());
    // The arm moves between the kept frames: the first and last joint vectors differ.
    double moved = 0;
    for (int j = 0; j < 6; ++j) moved += std::abs(d.joint(n, 0)[j] - d.joint(n, d.T - 1)[j]);
    EXPECT_GT(moved, 0.05) << d.labels.name[n];
  }
  EXPECT_NO_THROW(d.validate());
}

TEST(Play, SameSeedSameFramesOnAnyThreadCountAndSeedsDiffer) {
  const WorldConfig c = small_world();
  const Dataset a = simulate_play(c, {4, 36, 1}, 1), b = simulate_play(c, {4, 36, 1}, 2);
  EXPECT_EQ(a.images, b.images);
  EXPECT_EQ(a.labels.name, b.labels.name);
  const Dataset other = simulate_play(c, {4, 36, 2}, 2);
  EXPECT_NE(a.labels.name, other.labels.name);
}

TEST(Play, PartsOfTheSetAreTheSameEpisodesAsTheWholeSet) {
  // simulate --sequences records and writes a part at a time: the parts must be the whole set's.
  const WorldConfig c = small_world();
  const Dataset whole = simulate_play(c, {5, 36, 3}, 2);
  const Dataset head = simulate_play(c, {5, 36, 3}, 2, 0, 2), tail = simulate_play(c, {5, 36, 3}, 1, 2, 3);
  ASSERT_EQ(head.N, 2);
  ASSERT_EQ(tail.N, 3);
  std::vector<uint8_t> images = head.images;
  images.insert(images.end(), tail.images.begin(), tail.images.end());
  EXPECT_EQ(images, whole.images);
  std::vector<std::string> names = head.labels.name;
  names.insert(names.end(), tail.labels.name.begin(), tail.labels.name.end());
  EXPECT_EQ(names, whole.labels.name);
  EXPECT_EQ(simulate_play(c, {5, 36, 3}, 1, 0, 0).N, 0);
  EXPECT_THROW(simulate_play(c, {5, 36, 3}, 1, 4, 2), std::invalid_argument);
}

TEST(PlayCli, SimulateSequencesWritesEveryFrameOfEachSequenceAPartAtATime) {
  // 33 sequences: two parts of the writer (32 and 1), the second part the whole set's last episode.
  const std::string dir = (cslens_test::process_temp_dir("play-test") / "sequences").string();
  const std::string config = std::string(CSLENS_SOURCE_DIR) + "/tests/data/small_world.json";
  const std::string cmd = std::string(CSLENS_CLI) + " simulate --config " + config + " --out " + dir +
                          " --play 0 --sequences 33 --quiet --threads 2 > " + dir + ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const Dataset d = read_dataset(dir + "/sequences.h5");
  EXPECT_EQ(d.kind, "play");
  ASSERT_EQ(d.N, 33);
  EXPECT_EQ(d.T, 144);  // every frame
  EXPECT_EQ(d.labels.name[32].rfind("play 32: ", 0), 0u) << d.labels.name[32];
  const WorldConfig c = load_config(config);
  const Dataset last = simulate_play(c, {33, 1, c.seed + 1}, 2, 32, 1);  // seed + 1: not the play episodes
  EXPECT_TRUE(std::equal(last.images.begin(), last.images.end(), d.frame(32, 0)));
  EXPECT_EQ(last.labels.name[0], d.labels.name[32]);
  std::filesystem::remove_all(dir);
}

TEST(Play, DrawsVariedToolsAndObjects) {
  const WorldConfig c = small_world();
  const Dataset d = simulate_play(c, {12, 144, 3}, 2);  // one frame per episode: cheap
  std::set<std::string> tools(d.labels.tool.begin(), d.labels.tool.end()),
      objects(d.labels.object.begin(), d.labels.object.end()), names(d.labels.name.begin(), d.labels.name.end());
  EXPECT_EQ(tools.size(), 2u);    // play stick and play rake
  EXPECT_EQ(objects.size(), 3u);  // box, cylinder, ball
  EXPECT_EQ(names.size(), 12u);
}

TEST(Play, RefusesBadSpecs) {
  const WorldConfig c = small_world();
  EXPECT_THROW(simulate_play(c, {-1, 4, 0}, 1), std::invalid_argument);
  EXPECT_THROW(simulate_play(c, {2, 0, 0}, 1), std::invalid_argument);
  EXPECT_THROW(simulate_play(c, {2, 145, 0}, 1), std::invalid_argument);
  const Dataset none = simulate_play(c, {0, 4, 0}, 1);
  EXPECT_EQ(none.N, 0);
}
