// cslens verdict and cslens sweep as a user runs them: a missing stage file is named with the
// command that makes it; an evaluation set without Table II is judged by the generalised rule; a
// tiny two-seed sweep runs, its counts match the per-seed verdicts, and it resumes after a seed
// folder is deleted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& args, const std::string& log) {
  return std::system((std::string(CSLENS_CLI) + " " + args + " > " + log + " 2>&1").c_str());
}

std::string tmp(const std::string& what) {
  return (cslens_test::process_temp_dir("verdict-test") / what).string();
}

const std::string kTiny = std::string("--config ") + CSLENS_SOURCE_DIR +
                          "/tests/data/small_world.json --cae-epochs 1 --mtrnn-iterations 200 "
                          "--recognition-iterations 30 --play 3";

}  // namespace

TEST(VerdictCli, MissingStageFileIsNamedWithItsCommand) {
  const std::string dir = tmp("verdict-empty");
  fs::create_directories(dir);
  EXPECT_NE(run("verdict --run " + dir, dir + ".log"), 0);
  const std::string log = slurp(dir + ".log");
  EXPECT_NE(log.find(dir + "/eval.h5 is missing; make it with: cslens simulate"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dir + "/verdict.json"));
  fs::remove_all(dir);
}

TEST(VerdictCli, SweepCountsMatchTheSeedsAndResume) {
  const std::string dir = tmp("sweep");
  fs::remove_all(dir);
  const std::string cmd = "sweep --seeds 2 --share-cae --jobs 2 --threads 2 --out " + dir + " " + kTiny;
  ASSERT_EQ(run(cmd, dir + ".log"), 0) << slurp(dir + ".log");
  auto check = [&] {
    const auto s = nlohmann::json::parse(slurp(dir + "/sweep.json"));
    EXPECT_EQ(s["seeds"].size(), 2u);
    std::map<std::string, int> satisfied;
    for (const char* seed : {"seed-0", "seed-1"}) {
      const auto v = nlohmann::json::parse(slurp(dir + "/" + seed + "/verdict.json"));
      EXPECT_EQ(v["sequences"].size(), 26u);  // A_X, A_Y, B_X, B_Y, the 8 recorded tasks, the 14 training tasks
      for (const auto& q : v["sequences"]) satisfied[q["name"]] += q["satisfied"].get<bool>();
    }
    ASSERT_EQ(s["sequences"].size(), 26u);
    int total = 0;
    for (const auto& q : s["sequences"]) {
      EXPECT_EQ(q["satisfied"].get<int>(), satisfied[q["name"]]) << q["name"];
      EXPECT_EQ(q["seeds"].get<int>(), 2);
      total += q["set"] == "experiment" ? q["satisfied"].get<int>() : 0;
    }
    EXPECT_EQ(s["totals"]["experiments_satisfied"].get<int>(), total);
    EXPECT_EQ(s["totals"]["experiment_seeds"].get<int>(), 8);
    EXPECT_TRUE(fs::exists(dir + "/sweep.png"));
    EXPECT_TRUE(fs::exists(dir + "/sweep.md"));
  };
  check();
  // The MTRNN differs between the seeds, the CAE is one file.
  EXPECT_TRUE(fs::is_symlink(dir + "/seed-1/cae.h5"));
  EXPECT_NE(slurp(dir + "/seed-0/model.h5"), slurp(dir + "/seed-1/model.h5"));
  // Delete one seed: the rerun redoes it and skips the other.
  fs::remove_all(dir + "/seed-1");
  ASSERT_EQ(run(cmd, dir + ".log2"), 0) << slurp(dir + ".log2");
  EXPECT_TRUE(fs::exists(dir + "/seed-1/verdict.json"));
  EXPECT_NE(slurp(dir + "/seed-0.log").find("model.h5 already holds 200 of 200 iterations: nothing to do"), std::string::npos);
  EXPECT_NE(slurp(dir + "/seed-1.log").find("$ cslens train-mtrnn"), std::string::npos);
  check();
  // Without Table II in eval.h5 the experiments are judged by the generalised rule, and it says so.
  const std::string seed0 = dir + "/seed-0";
  fs::remove(seed0 + "/eval.h5");
  fs::copy_file(dir + "/shared-cae/eval.h5", seed0 + "/eval.h5");
  ASSERT_EQ(std::system((std::string(CSLENS_PYTHON) + " -c \"import h5py; f = h5py.File('" + seed0 +
                         "/eval.h5', 'a'); del f['experiments/expected']\"").c_str()),
            0);
  ASSERT_EQ(run("verdict --run " + seed0 + " --json", dir + ".log3"), 0) << slurp(dir + ".log3");
  const auto v = nlohmann::json::parse(slurp(seed0 + "/verdict.json"));
  EXPECT_FALSE(v["table_ii_present"].get<bool>());
  EXPECT_NE(v["notes"].dump().find("no /experiments/expected"), std::string::npos);
  for (const auto& q : v["sequences"]) EXPECT_NE(q["acceptable_source"].get<std::string>().find("derived"), std::string::npos);
  fs::remove_all(dir);
}
