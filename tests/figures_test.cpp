// figures/: the whole set from a synthetic run, the numbers in the CSVs, missing stages and
// out-of-range choices; the CLI's messages.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <set>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "analysis/io.hpp"
#include "analysis/pca.hpp"
#include "core/dataset.hpp"
#include "core/h5.hpp"
#include "mtrnn/results_io.hpp"
#include "figures/all_figures.hpp"
#include "figures/figures.hpp"
#include "figures/inputs.hpp"
#include "figures/synthetic_run.hpp"
#include "world/config.hpp"
#include "temp_dir.hpp"

using namespace cslens;
namespace fs = std::filesystem;

namespace {
constexpr int kT = 48;

const fs::path& run_dir() {  // one synthetic run per test process, removed at exit
  static const fs::path dir = [] {
    const fs::path p = cslens_test::process_temp_dir("figures-test");
    figures::SyntheticRunOptions o;
    o.T = kT;
    figures::write_synthetic_run(p.string(), o);
    return p;
  }();
  return dir;
}

figures::FigureSetOptions small() {
  figures::FigureSetOptions o;
  o.steps = "10,30,47";
  o.transition_steps = "0,24,47";
  o.transition_width = 160;
  o.svg = false;
  return o;
}

std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(f, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::string run_cli(const std::string& args, int& rc) {
  const std::string cmd = std::string(CSLENS_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  rc = pclose(p);
  return out;
}
}  // namespace

TEST(Figures, WholeSetFromASyntheticRun) {
  const fs::path out = run_dir() / "figs";
  const auto res = figures::make_figures(figures::RunDir(run_dir().string()), out.string(), small());
  ASSERT_GE(res.size(), 13u);
  for (auto& r : res) {
    EXPECT_TRUE(r.skipped.empty()) << r.figure << ": " << r.skipped;
    EXPECT_TRUE(r.failed.empty()) << r.figure << ": " << r.failed;
    for (auto& f : r.files) {
      EXPECT_GT(fs::file_size(f), 100u) << f;
      if (fs::path(f).extension() == ".png") {
        cv::Mat img = cv::imread(f);
        ASSERT_FALSE(img.empty()) << f;
        double lo, hi;
        cv::minMaxLoc(img.reshape(1), &lo, &hi);
        EXPECT_LT(lo, hi) << f << " is one colour";
      }
      if (fs::path(f).extension() == ".csv") {
        EXPECT_GE(read_csv(f).size(), 2u) << f;
      }
    }
  }
}

TEST(Figures, JointAnglesCsvHoldsTheRescaledTrainedAndGeneratedAngles) {
  const Dataset world = read_dataset((run_dir() / "world.h5").string());
  const Dataset eval = read_dataset((run_dir() / "eval.h5").string());
  const int n = figures::target_sequence(world, figures::expected_for(eval, "A_X"), world::default_config());
  EXPECT_EQ(world.labels.name[n], "rake/short box/pull low");
  std::vector<float> lo, hi;
  figures::joint_bounds(world, lo, hi);
  figures::JointAnglesData d;
  d.T = world.T, d.lo = lo, d.hi = hi;
  d.trained.assign(world.joint(n, 0), world.joint(n, 0) + size_t(kT) * 6);
  d.generated = d.trained;
  for (auto& q : d.generated) q += 0.01f;
  const fs::path out = run_dir() / "fig5";
  fs::create_directories(out);
  figures::fig5_joint_angles(d, {out.string(), false});
  const cv::Mat png = cv::imread((out / "fig5_joint_angles.png").string());
  EXPECT_EQ(png.cols, 1100);  // the size the figure asks for
  EXPECT_EQ(png.rows, 620);
  const auto rows = read_csv(out / "fig5_joint_angles.csv");
  ASSERT_EQ(rows.size(), size_t(kT) + 1);
  ASSERT_EQ(rows[0].size(), 13u);
  for (int t = 0; t < kT; ++t)
    for (int j = 0; j < 6; ++j) {
      const double want = -1 + 2 * (d.trained[t * 6 + j] - lo[j]) / (hi[j] - lo[j]);
      EXPECT_NEAR(std::stod(rows[t + 1][1 + j]), want, 1e-5);
      EXPECT_NEAR(std::stod(rows[t + 1][7 + j]), want + 2 * 0.01 / (hi[j] - lo[j]), 1e-4);
      EXPECT_GE(std::stod(rows[t + 1][1 + j]), -1 - 1e-6);
    }
}

TEST(Figures, PcaCsvHoldsTheScoresOfTheChosenComponents) {
  figures::FigureSetOptions o = small();
  const fs::path out = run_dir() / "figs_pca";
  figures::make_figures(figures::RunDir(run_dir().string()), out.string(), o);
  const auto model = analysis::load_model((run_dir() / "model.h5").string());
  std::vector<int> pull;
  const auto& action = model.labels.column("action");
  for (int i = 0; i < int(action.size()); ++i)
    if (action[i].rfind("pull", 0) == 0) pull.push_back(i);
  ASSERT_EQ(pull.size(), 16u);  // the paper's 16 pull tasks
  analysis::Points X(pull.size(), model.points.cols());
  for (size_t i = 0; i < pull.size(); ++i) X.row(i) = model.points.row(pull[i]);
  const auto pca = analysis::fit_pca(X);
  const auto S = pca.transform(X);
  const auto rows = read_csv(out / "fig9_pca.csv");
  ASSERT_EQ(rows[0], (std::vector<std::string>{"set", "name", "tool", "action", "PC1", "PC4", "PC6"}));
  ASSERT_EQ(rows.size(), 1 + 16 + 4u);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(rows[i + 1][0], "trained");
    EXPECT_NEAR(std::stod(rows[i + 1][4]), S(i, 0), 1e-5);
    EXPECT_NEAR(std::stod(rows[i + 1][5]), S(i, 3), 1e-5);
    EXPECT_NEAR(std::stod(rows[i + 1][6]), S(i, 5), 1e-5);
  }
  EXPECT_EQ(rows[17][0], "recognised");
  EXPECT_EQ(rows[17][1], "A_X");
  // Scree: ratios over all components sum to 1; label propagation: each factor's distribution too.
  const auto scree = read_csv(out / "fig9_scree.csv");
  ASSERT_EQ(scree.size(), 7u);
  EXPECT_NEAR(std::stod(scree[6][3]), 1.0, 1e-9);
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(std::stod(scree[c + 1][2]), pca.explained_variance_ratio[c], 1e-5);
  std::map<std::string, double> sums;
  for (auto& r : read_csv(out / "fig_label_propagation.csv"))
    if (r[0] != "experiment") sums[r[0] + "/" + r[1]] += std::stod(r[3]);
  EXPECT_EQ(sums.size(), 4u * 4u);  // 4 experiments x 4 factors
  for (auto& [k, v] : sums) EXPECT_NEAR(v, 1.0, 1e-4) << k;
  EXPECT_EQ(read_csv(out / "fig_cluster_metrics.csv").size(), 1 + 2 * 4u);
}

TEST(Figures, ImageGridHasOneRowPerExperimentAndTheRightBorders) {
  const Dataset eval = read_dataset((run_dir() / "eval.h5").string());
  figures::ImageGridData d;
  d.T = eval.T, d.H = eval.H, d.W = eval.W, d.steps = {5, 20, 47}, d.scale = 3;
  for (int e = 0; e < 3; ++e) {
    figures::ImageGridRow r;
    r.label = eval.experiment_name[e];
    const int n = eval.experiment_sequence[e];
    r.initial.assign(eval.frame(n, 0), eval.frame(n, 0) + eval.frame_size());
    r.goal.assign(eval.goal_images.begin() + e * eval.frame_size(), eval.goal_images.begin() + (e + 1) * eval.frame_size());
    r.frames.assign(eval.frame(n, 0), eval.frame(n, 0) + eval.frame_size() * eval.T);
    d.rows.push_back(r);
  }
  render::GridGeometry geo;
  const cv::Mat img = figures::image_grid(d, &geo);
  ASSERT_EQ(geo.cells.size(), 3u);
  for (auto& row : geo.cells) {
    ASSERT_EQ(row.size(), 5u);  // initial, 3 steps, goal
    for (size_t c = 0; c < row.size(); ++c) {
      EXPECT_EQ(row[c].width, 64 * 3);
      EXPECT_EQ(row[c].height, 48 * 3);
      const cv::Vec3b px = img.at<cv::Vec3b>(row[c].y - 2, row[c].x + 10);  // inside the border ring
      const render::Rgb want = (c == 0 || c == row.size() - 1) ? render::kGivenBlue : render::kPredictedRed;
      EXPECT_EQ(px, cv::Vec3b(want.b, want.g, want.r)) << "column " << c;
    }
  }
  d.steps = {48};
  EXPECT_THROW(figures::image_grid(d), std::invalid_argument);
}

TEST(Figures, MissingStageIsSkippedNamingTheFileAndItsCommand) {
  const fs::path bare = fs::temp_directory_path() / ("cslens-figures-bare-" + std::to_string(::getpid()));
  figures::SyntheticRunOptions o;
  o.T = kT, o.model = o.recognized = o.generated = false;
  figures::write_synthetic_run(bare.string(), o);
  const auto res = figures::make_figures(figures::RunDir(bare.string()), (bare / "figs").string(), small());
  bool saw_pca = false, saw_grid = false;
  for (auto& r : res) {
    if (r.figure == "fig9_pca") {
      saw_pca = true;
      EXPECT_NE(r.skipped.find("model.h5 is missing"), std::string::npos) << r.skipped;
      EXPECT_NE(r.skipped.find("cslens train-mtrnn --features"), std::string::npos) << r.skipped;
    }
    if (r.figure == "fig6_image_grid") {
      saw_grid = true;
      EXPECT_NE(r.skipped.find("generated.h5"), std::string::npos) << r.skipped;
      EXPECT_NE(r.skipped.find("cslens generate"), std::string::npos) << r.skipped;
    }
    if (r.figure == "fig5_joint_angles") {
      EXPECT_TRUE(r.skipped.empty());
      EXPECT_NE(r.note.find("recognized.h5"), std::string::npos) << r.note;
    }
  }
  EXPECT_TRUE(saw_pca && saw_grid);
  fs::remove_all(bare);
}

// A user's own evaluation set without B_Y: the paper's default experiments fall back to the set's
// own (Fig. 8 to its last experiment), while a name the caller chose must exist.
TEST(Figures, DefaultExperimentsFallBackToTheEvaluationSetsOwn) {
  const fs::path dir = fs::temp_directory_path() / ("cslens-figures-onlyx-" + std::to_string(::getpid()));
  figures::SyntheticRunOptions o;
  o.T = kT, o.model = o.recognized = o.generated = false;
  figures::write_synthetic_run(dir.string(), o);
  Dataset ev = read_dataset((dir / "eval.h5").string());
  ASSERT_EQ(ev.experiment_name.size(), 4u);
  Dataset kept = ev;  // keep A_X and B_X only
  kept.experiment_name = {ev.experiment_name[0], ev.experiment_name[2]};
  kept.experiment_sequence = {ev.experiment_sequence[0], ev.experiment_sequence[2]};
  kept.goal_images.assign(ev.goal_images.begin(), ev.goal_images.begin() + ev.frame_size());
  kept.goal_images.insert(kept.goal_images.end(), ev.goal_images.begin() + 2 * ev.frame_size(),
                          ev.goal_images.begin() + 3 * ev.frame_size());
  write_dataset((dir / "eval.h5").string(), kept);
  std::vector<figures::FigureOutcome> res;
  ASSERT_NO_THROW(res = figures::make_figures(figures::RunDir(dir.string()), (dir / "figs").string(), small()));
  bool fig8 = false;
  for (auto& r : res) fig8 |= r.figure == "fig8_transitions" && r.skipped.empty() && r.failed.empty();
  EXPECT_TRUE(fig8);
  figures::FigureSetOptions chosen = small();
  chosen.fig8_experiment = "B_Z";
  EXPECT_THROW(figures::make_figures(figures::RunDir(dir.string()), (dir / "figs2").string(), chosen),
               std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Figures, AUsersOwnEvaluationSetMakesEveryFigure) {
  // A world config of a user's own: another unknown tool (a long stick, no head), other objects (a
  // tall cylinder and a ball), other actions and three experiments named C, D and E, whose
  // expected rows name object classes ("tall object") rather than objects. Simulated for real;
  // the model outputs are synthetic.
  // Kept in the build tree, as the small run is, for a person to look at the figures.
  const fs::path dir = fs::path(CSLENS_BINARY_DIR) / "test-runs" / "user-eval";
  fs::remove_all(dir);
  int rc = 0;
  const std::string out = run_cli("simulate --config " + std::string(CSLENS_SOURCE_DIR) +
                                  "/tests/data/user_eval_world.json --out " + dir.string() + " --play 0 --quiet", rc);
  ASSERT_EQ(rc, 0) << out;
  figures::SyntheticRunOptions o;
  o.world = false;
  figures::write_synthetic_run(dir.string(), o);
  std::vector<figures::FigureOutcome> res;
  ASSERT_NO_THROW(res = figures::make_figures(figures::RunDir(dir.string()), (dir / "figs").string(), small()));
  std::set<std::string> made;
  for (auto& r : res) {
    EXPECT_TRUE(r.failed.empty()) << r.figure << ": " << r.failed;
    EXPECT_TRUE(r.skipped.empty()) << r.figure << ": " << r.skipped;
    made.insert(r.figure);
  }
  for (const char* f : {"fig5_joint_angles", "fig6_image_grid", "fig6_target_grid", "frames_C_Z", "frames_D_W",
                        "frames_E_Z", "fig7_transitions", "fig8_transitions", "fig9_pca"})
    EXPECT_EQ(made.count(f), 1u) << f;
  // The experiments stand in for the paper's (Fig. 5 and 7: the first, Fig. 8: the last), and a
  // "tall object" is the trained tall box.
  const auto fig5 = read_csv(dir / "figs" / "fig5_joint_angles.csv");
  ASSERT_FALSE(fig5.empty());
  const Dataset world = read_dataset((dir / "world.h5").string());
  const Dataset eval = read_dataset((dir / "eval.h5").string());
  const world::WorldConfig c = world::parse_config(world.config_json);
  EXPECT_EQ(world.labels.object[figures::target_sequence(world, figures::expected_for(eval, "C_Z"), c)], "tall box");
  EXPECT_EQ(world.labels.object[figures::target_sequence(world, figures::expected_for(eval, "D_W"), c)], "short box");
}

TEST(Figures, AFigureThatFailsIsReportedAndTheOthersAreMade) {
  const fs::path bad = fs::temp_directory_path() / ("cslens-figures-badgen-" + std::to_string(::getpid()));
  figures::SyntheticRunOptions o;
  o.T = kT;
  figures::write_synthetic_run(bad.string(), o);
  {  // frames of the wrong size: 4 x kT x 24 x 32 x 3
    mtrnn::GeneratedFile f = mtrnn::read_generated((bad / "generated.h5").string());
    f.g.H = 24, f.g.W = 32;
    f.g.frames.assign(size_t(4) * kT * 24 * 32 * 3, 7);
    mtrnn::write_generated((bad / "generated.h5").string(), f.g, f.model, f.cae);
  }
  const auto res = figures::make_figures(figures::RunDir(bad.string()), (bad / "figs").string(), small());
  int made = 0;
  for (auto& r : res) {
    if (r.figure == "fig6_image_grid") {
      EXPECT_NE(r.failed.find("do not match world.h5"), std::string::npos) << r.failed;
    }
    made += r.failed.empty() && r.skipped.empty();
  }
  EXPECT_GE(made, 8);
  EXPECT_TRUE(fs::exists(bad / "figs" / "README.md"));
  fs::remove_all(bad);
}

TEST(Figures, OutOfRangeChoicesAreRefusedWithTheValidRange) {
  figures::FigureSetOptions o = small();
  o.components = "1,4,9";
  try {
    figures::make_figures(figures::RunDir(run_dir().string()), (run_dir() / "bad").string(), o);
    FAIL() << "component 9 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1..6"), std::string::npos) << e.what();
  }
  o = small();
  o.steps = "10,48";
  try {
    figures::make_figures(figures::RunDir(run_dir().string()), (run_dir() / "bad").string(), o);
    FAIL() << "step 48 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("0..47"), std::string::npos) << e.what();
  }
  o = small();
  o.joints_experiment = "C_Z";
  EXPECT_THROW(figures::make_figures(figures::RunDir(run_dir().string()), (run_dir() / "bad").string(), o),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(run_dir() / "bad"));
  EXPECT_THROW(figures::RunDir("/nonexistent/run"), std::invalid_argument);
}

TEST(Figures, FrameComparisonRmseAndCsv) {
  figures::FrameCompareData d;
  d.T = 4, d.H = 6, d.W = 8, d.steps = {0, 3}, d.scale = 2;
  d.predicted.assign(4 * 6 * 8 * 3, 100);
  d.reference.assign(6 * 8 * 3, 100);  // one frame for all steps
  for (int i = 0; i < 6 * 8 * 3; ++i) d.predicted[3 * 6 * 8 * 3 + i] = 110;
  const auto rmse = figures::frame_rmse(d);
  EXPECT_DOUBLE_EQ(rmse[0], 0.0);
  EXPECT_DOUBLE_EQ(rmse[3], 10.0);
  const fs::path out = run_dir() / "cmp";
  fs::create_directories(out);
  figures::frames_compare(d, {out.string(), false}, "cmp");
  const auto rows = read_csv(out / "cmp.csv");
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[4][1], "10");
  EXPECT_EQ(rows[4][2], "1");
}

TEST(FiguresCli, MessagesForMissingRunsBadStepsAndComponents) {
  int rc = 0;
  std::string out = run_cli("figures --run /nonexistent/run", rc);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("cslens figures: error: run directory /nonexistent/run does not exist"), std::string::npos) << out;
  out = run_cli("figures --run " + run_dir().string() + " --out " + (run_dir() / "cli").string() +
                    " --steps 1,2 --transition-steps 1,2 --components 2,4,7", rc);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("1..6"), std::string::npos) << out;
  const std::string w = (run_dir() / "world.h5").string();
  out = run_cli("frames --predicted " + w + ":0 --reference " + w + ":1 --steps 0,99 --out " + (run_dir() / "f.png").string(), rc);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("time step 99 is outside the valid range 0..47"), std::string::npos) << out;
  out = run_cli("frames --predicted " + w + ":0 --reference " + w + ":nosuch --out " + (run_dir() / "f.png").string(), rc);
  EXPECT_NE(rc, 0);
  EXPECT_NE(out.find("no sequence 'nosuch'"), std::string::npos) << out;
  out = run_cli("frames --predicted " + w + ":0 --reference " + (run_dir() / "eval.h5").string() + ":goal:A_X --steps 0,47 --out " +
                    (run_dir() / "f.png").string(),
                rc);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_TRUE(fs::exists(run_dir() / "f.csv"));
}
