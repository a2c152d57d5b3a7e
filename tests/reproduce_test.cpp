// End-to-end test of `cslens reproduce` on a small world (2 tools x 2 objects, the whole evaluation set),
// with a few epochs and iterations: every stage runs, writes its file, and a rerun resumes. Its run
// directory (build/test-runs/small) is the CTest fixture "small_run" that the export tests read.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/dataset.hpp"
#include "core/run_layout.hpp"

namespace fs = std::filesystem;

static std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Reproduce, SmallWorldEndToEnd) {
  const std::string dir = std::string(CSLENS_BINARY_DIR) + "/test-runs/small";
  fs::remove_all(dir);
  fs::create_directories(fs::path(dir).parent_path());
  std::string cmd = std::string(CSLENS_CLI) + " reproduce --out " + dir + " --config " + CSLENS_SOURCE_DIR +
                    "/tests/data/small_world.json --cae-epochs 1 --mtrnn-iterations 200 --recognition-iterations 30 --play 3";
  ASSERT_EQ(std::system((cmd + " > " + dir + ".log 2>&1").c_str()), 0) << slurp(dir + ".log");
  for (const char* f : {"world.h5", "eval.h5", "play.h5", "cae.h5", "features.h5", "eval_features.h5", "model.h5",
                        "recognized.h5", "generated.h5", "executed.h5", "report.json", "report.md", "placement.json",
                        "figures/README.md", "report.ipynb", "projector/projector_config.pbtxt", "report.html"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  cslens::Dataset w = cslens::read_dataset(dir + "/world.h5");
  EXPECT_EQ(w.N, 14);  // 2 tools x 2 objects x 4 actions, minus the tall box's low pull with each tool
  cslens::Dataset ex = cslens::read_dataset(dir + "/executed.h5");
  EXPECT_EQ(ex.kind, "execution");
  EXPECT_EQ(ex.N, 4);  // A_X, A_Y, B_X, B_Y
  EXPECT_EQ(cslens::read_dataset(dir + "/play.h5").N, 3);  // the CAE also learned these frames
  EXPECT_NE(slurp(dir + ".log").find("--extra " + dir + "/play.h5"), std::string::npos);
  auto report = nlohmann::json::parse(slurp(dir + "/report.json"));
  EXPECT_FALSE(report.empty());
  // A second run finds every output and skips every stage.
  std::string log2 = dir + ".log2";
  ASSERT_EQ(std::system((cmd + " > " + log2 + " 2>&1").c_str()), 0);
  std::string second = slurp(log2);
  EXPECT_NE(second.find("[encode] " + dir + "/features.h5 exists: skipped"), std::string::npos) << second;
  EXPECT_EQ(second.find("$ cslens encode"), std::string::npos) << second;
  // The training stages resume, and a finished checkpoint is left as it is.
  EXPECT_NE(second.find(dir + "/cae.h5 already holds 1 of 1 epochs: nothing to do"), std::string::npos) << second;
  EXPECT_NE(second.find(dir + "/model.h5 already holds 200 of 200 iterations: nothing to do"), std::string::npos) << second;
}

// A user's own evaluation set (another unknown tool, other objects and actions, experiments C, D
// and E whose Table II rows name object classes) through every stage: the verdict judges its
// experiments by its own rows, the grid holds its 8 tasks, every figure and export is made. Kept in
// the build tree (build/test-runs/user-reproduce) for a person to look at.
TEST(Reproduce, AUsersOwnEvaluationSetThroughEveryStage) {
  const std::string dir = std::string(CSLENS_BINARY_DIR) + "/test-runs/user-reproduce";
  fs::remove_all(dir);
  fs::create_directories(fs::path(dir).parent_path());
  const std::string cmd = std::string(CSLENS_CLI) + " reproduce --out " + dir + " --config " + CSLENS_SOURCE_DIR +
                          "/tests/data/user_eval_world.json --cae-epochs 1 --mtrnn-iterations 200 --recognition-iterations 30 --play 3";
  ASSERT_EQ(std::system((cmd + " > " + dir + ".log 2>&1").c_str()), 0) << slurp(dir + ".log");
  const std::string log = slurp(dir + ".log");
  EXPECT_EQ(log.find("left out"), std::string::npos) << log;
  EXPECT_EQ(log.find("failed"), std::string::npos) << log;
  const auto v = nlohmann::json::parse(slurp(dir + "/verdict.json"));
  EXPECT_TRUE(v["table_ii_present"].get<bool>());
  std::map<std::string, nlohmann::json> experiment;
  int grid = 0;
  for (const auto& s : v["sequences"]) {
    if (s["set"] == "experiment") experiment[s["name"]] = s;
    grid += s["set"] == "grid";
  }
  ASSERT_EQ(experiment.size(), 3u);
  EXPECT_EQ(grid, 8);  // the long stick with the cylinder and the ball, 4 actions each
  const nlohmann::json& cz = experiment.at("C_Z");
  EXPECT_EQ(cz["object_class"], "tall object");
  EXPECT_EQ(cz["acceptable_source"], "Table II (eval.h5 /experiments/expected)");
  ASSERT_EQ(cz["acceptable"].size(), 1u);
  EXPECT_EQ(cz["acceptable"][0]["object_class"], "tall object");
  EXPECT_EQ(experiment.at("D_W")["acceptable"][0]["tool"], "rake");
  for (const char* f : {"figures/fig6_image_grid.png", "figures/frames_C_Z.png", "figures/frames_E_Z.png",
                        "figures/fig9_pca.png", "report.ipynb", "report.html", "projector/projector_config.pbtxt"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
}

// --cae-lr-step-epoch reaches train-cae (the CAE's rate schedule), also with 0 (no step), and
// without it --cae-epochs N steps the rate down after two thirds of N; --cae-lr-warmup-steps, --cae-holdout-every, --cae-batch and --cae-checkpoint-every too. Only the first two stages
// run; the world is simulated once and each case trains its CAE anew on it.
TEST(Reproduce, CaeRateStepReachesTrainCae) {
  const std::string dir = std::string(CSLENS_BINARY_DIR) + "/test-runs/rate-step";
  fs::remove_all(dir);
  fs::create_directories(fs::path(dir).parent_path());
  std::string skip;  // every stage after train-cae, from the run layout
  for (const cslens::RunStage& s : cslens::run_stages(dir, false))
    if (s.name != "simulate" && s.name != "train-cae") skip += " --skip " + s.name;
  for (const auto& [opts, passed, schedule] :
       {std::tuple{" --cae-epochs 3 --cae-lr-step-epoch 0", " --epochs 3 --lr-step-epoch 0", "lr 0.001, seed"},
        {" --cae-epochs 3", " --epochs 3 --lr-step-epoch 2", "(x 0.2 after epoch 2)"},
        {" --cae-epochs 3 --cae-lr-step-epoch 1", " --epochs 3 --lr-step-epoch 1", "(x 0.2 after epoch 1)"},
        {" --cae-epochs 3 --cae-lr-warmup-steps 5", " --epochs 3 --lr-step-epoch 2 --lr-warmup-steps 5", "after a warmup of 5 steps"},
        {" --cae-epochs 3 --cae-holdout-every 2", " --epochs 3 --lr-step-epoch 2 --holdout-every 2", "held-out MSE"},
        {" --cae-epochs 3 --cae-batch 8", " --epochs 3 --lr-step-epoch 2 --batch 8", "batch 8 in 2 parts"},
        {" --cae-epochs 3 --cae-checkpoint-every 2", " --epochs 3 --lr-step-epoch 2 --checkpoint-every 2", "after epoch 3"}}) {
    fs::remove(dir + "/cae.h5");
    const std::string cmd = std::string(CSLENS_CLI) + " reproduce --out " + dir + " --config " + CSLENS_SOURCE_DIR +
                            "/tests/data/small_world.json --play 0" + opts + skip;
    ASSERT_EQ(std::system((cmd + " > " + dir + ".log 2>&1").c_str()), 0) << slurp(dir + ".log");
    const std::string log = slurp(dir + ".log");
    EXPECT_NE(log.find("--resume" + std::string(passed)), std::string::npos) << opts << "\n" << log;
    EXPECT_NE(log.find(schedule), std::string::npos) << opts << "\n" << log;
    EXPECT_TRUE(fs::exists(dir + "/cae.h5"));
    EXPECT_FALSE(fs::exists(dir + "/features.h5"));
  }
}
