// The verdict: the acceptable-combination rule reproduces Table II from the world's own training
// labels; every kind of evidence reads a recorded training task as that task; a point halfway
// between two tasks of different tools is never read as a confident tool.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "verdict/evidence.hpp"
#include "verdict/rule.hpp"
#include "verdict/sweep_summary.hpp"
#include "verdict/verdict.hpp"
#include "world/config.hpp"
#include "world/simulate.hpp"
#include "mtrnn/recognition.hpp"
#include "nn/quality.hpp"

using namespace cslens;

namespace {

// The default world's 36 training tasks, recorded once for all tests of this file.
const Dataset& training() {
  static const Dataset d = world::simulate_training(world::default_config(), 2);
  return d;
}

int task(const std::string& name) {
  const auto& n = training().labels.name;
  auto it = std::find(n.begin(), n.end(), name);
  EXPECT_NE(it, n.end()) << name;
  return int(it - n.begin());
}

// Well separated synthetic Cs(0): one random point per task (the latent evidence needs no trained model).
analysis::Points synthetic_cs0(int N) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0, 1);
  analysis::Points x(N, 6);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < 6; ++j) x(i, j) = g(rng);
  return x;
}

std::vector<float> joints_of(const Dataset& d, int n) {
  return std::vector<float>(d.joint(n, 0), d.joint(n, 0) + size_t(d.T) * d.D);
}

verdict::Combination row(const char* tool, const char* action) { return {tool, verdict::kShortObject, action, 0}; }

}  // namespace

TEST(VerdictRule, ReproducesTableIIFromTheTrainingLabels) {
  const world::WorldConfig& c = world::default_config();
  const Labels& l = training().labels;
  EXPECT_EQ(verdict::object_class(c, "box X"), verdict::kShortObject);
  EXPECT_EQ(verdict::object_class(c, "tall cylinder"), verdict::kTallObject);
  EXPECT_EQ(verdict::trained_tool_like(c, "unknown rake"), "rake");
  // A: the box slides toward the robot after a low pull with the unknown rake.
  auto a = verdict::acceptable(c, l, verdict::kShortObject, "slides toward", "unknown rake", "pull low");
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0], row("rake", "pull low"));
  // B: the same pull, but the box does not move: a stick's low pull or a rake's high pull.
  auto b = verdict::acceptable(c, l, verdict::kShortObject, "does not move", "unknown rake", "pull low");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_NE(std::find(b.begin(), b.end(), row("stick", "pull low")), b.end());
  EXPECT_NE(std::find(b.begin(), b.end(), row("rake", "pull high")), b.end());
  // Feasible alone (without the least departure) admits more, e.g. every stick action.
  EXPECT_GT(verdict::feasible(c, l, verdict::kShortObject, "does not move").size(), 2u);
  // And what the config stores as Table II is the same.
  std::vector<verdict::Combination> stored;
  for (const auto& e : c.expected) stored.push_back({e.tool, verdict::class_of_field(c, e.object), e.action, 0});
  EXPECT_NE(std::find(stored.begin(), stored.end(), a[0]), stored.end());
  for (const auto& k : b) EXPECT_NE(std::find(stored.begin(), stored.end(), k), stored.end());
}

TEST(VerdictEvidence, MotionReadsEveryTrainedAction) {
  const world::WorldConfig& c = world::default_config();
  const world::Robot robot = world::Robot::nextage();
  const Dataset& d = training();
  for (int n = 0; n < d.N; ++n) {
    const auto j = joints_of(d, n);
    const verdict::Evidence e = verdict::motion_evidence(c, robot, j.data(), d.T);
    EXPECT_TRUE(e.factors.at("action").decided) << d.labels.name[n] << ": " << e.factors.at("action").why;
    EXPECT_EQ(e.factors.at("action").label, d.labels.action[n]) << d.labels.name[n] << ": " << e.factors.at("action").why;
  }
}

TEST(VerdictEvidence, ImagesReadEveryTrainedToolObjectAndMotion) {
  const world::WorldConfig& c = world::default_config();
  const Dataset& d = training();
  for (int n = 0; n < d.N; ++n) {
    const verdict::Evidence e = verdict::image_evidence(c, d.frame(n, 0), d.T, d.H, d.W);
    const std::string& name = d.labels.name[n];
    EXPECT_TRUE(e.factors.at("tool").decided) << name << ": " << e.factors.at("tool").why;
    EXPECT_EQ(e.factors.at("tool").label, d.labels.tool[n]) << name;
    EXPECT_EQ(e.factors.at("object_class").label, verdict::object_class(c, d.labels.object[n])) << name;
    if (d.labels.effect[n] != "falls over") {  // images show no tilt
      EXPECT_EQ(e.factors.at("effect").label, d.labels.effect[n]) << name << ": " << e.factors.at("effect").why;
    }
  }
}

TEST(Verdict, PointOnATrainedTaskGivesThatTaskFromEveryEvidence) {
  const world::WorldConfig& c = world::default_config();
  const Dataset& d = training();
  const verdict::LatentSpace s = verdict::make_latent_space(synthetic_cs0(d.N), d.labels, c);
  const int k = task("rake/short box/pull low");
  const auto lat = verdict::latent_evidence(s, s.trained.row(k));
  const auto j = joints_of(d, k);
  verdict::SequenceInput in{"A_X", "experiment", "rake", "pull low", "box X", verdict::kShortObject, "slides toward",
                            {row("rake", "pull low")}, {row("rake", "pull low")}, "test"};
  const verdict::SequenceVerdict v =
      verdict::judge(in, lat[0], verdict::image_evidence(c, d.frame(k, 0), d.T, d.H, d.W),
                     verdict::motion_evidence(c, world::Robot::nextage(), j.data(), d.T), std::string("slides toward"), "");
  EXPECT_EQ(v.detected.at("tool").label, "rake");
  EXPECT_EQ(v.detected.at("tool").status, "agreed");
  EXPECT_EQ(v.detected.at("object_class").label, verdict::kShortObject);
  EXPECT_EQ(v.detected.at("action").label, "pull low");
  EXPECT_EQ(v.detected.at("effect").label, "slides toward");
  EXPECT_EQ(v.detected.at("effect").status, "agreed");
  EXPECT_TRUE(v.satisfied);
  EXPECT_TRUE(v.effect_reproduced);
  for (const auto& [kind, a] : v.agreement) EXPECT_EQ(a, 1.0) << kind;
  EXPECT_NEAR(v.distance_relative, 0.0, 1e-12);
  // With a stick detected, execution with the rake in the hand cannot test the detection.
  const verdict::Evidence ex = verdict::execution_evidence(std::string("slides toward"), "", "rake", "stick");
  EXPECT_FALSE(ex.factors.at("effect").decided);
  EXPECT_NE(ex.factors.at("effect").why.find("not testable"), std::string::npos);
}

TEST(Verdict, HalfwayBetweenTwoToolsIsNeverAConfidentTool) {
  const world::WorldConfig& c = world::default_config();
  const Dataset& d = training();
  const verdict::LatentSpace s = verdict::make_latent_space(synthetic_cs0(d.N), d.labels, c);
  const int a = task("rake/short box/pull low"), b = task("stick/short box/pull low");
  const analysis::Points q = 0.5 * (s.trained.row(a) + s.trained.row(b));
  const auto lat = verdict::latent_evidence(s, q);
  EXPECT_FALSE(lat[0].factors.at("tool").decided) << lat[0].factors.at("tool").why;
  // Predicted frames and motion halfway too: the mean of the two recordings.
  std::vector<uint8_t> frames(size_t(d.T) * d.frame_size());
  for (size_t i = 0; i < frames.size(); ++i) frames[i] = uint8_t((int(d.frame(a, 0)[i]) + d.frame(b, 0)[i] + 1) / 2);
  std::vector<float> j(size_t(d.T) * d.D);
  for (size_t i = 0; i < j.size(); ++i) j[i] = 0.5f * (d.joint(a, 0)[i] + d.joint(b, 0)[i]);
  verdict::SequenceInput in{"A_X", "experiment", "rake", "pull low", "box X", verdict::kShortObject, "slides toward",
                            {row("rake", "pull low")}, {row("rake", "pull low")}, "test"};
  const verdict::SequenceVerdict v = verdict::judge(in, lat[0], verdict::image_evidence(c, frames.data(), d.T, d.H, d.W),
                                                    verdict::motion_evidence(c, world::Robot::nextage(), j.data(), d.T),
                                                    std::nullopt, "not executed");
  const auto& tool = v.detected.at("tool");
  EXPECT_TRUE(tool.status == "split" || tool.status == "undecided" || tool.voters == 1)
      << tool.status << " " << tool.label << " " << tool.votes << "/" << tool.voters;
  EXPECT_NE(tool.status, "agreed") << "a halfway point must not be read as a tool by every evidence";
  EXPECT_FALSE(v.evidence[3].available);
}

TEST(VerdictSweep, WilsonIntervalMatchesTheClosedForm) {
  // 9 of 10: the Wilson 95 % interval is 0.596 to 0.982 (e.g. statsmodels proportion_confint(method="wilson")).
  const verdict::Interval w = verdict::wilson(9, 10);
  EXPECT_NEAR(w.lo, 0.5958, 1e-3);
  EXPECT_NEAR(w.hi, 0.9821, 1e-3);
  EXPECT_EQ(verdict::wilson(0, 0).lo, 0.0);
  EXPECT_NEAR(verdict::wilson(0, 5).lo, 0.0, 1e-12);
  EXPECT_NEAR(verdict::wilson(5, 5).hi, 1.0, 1e-12);
}

TEST(VerdictSweep, SummaryKeepsEachSeedsNumberForTheFigure) {
  // A --seed-list 3,4,5 sweep: sweep.png places its seeds at 3, 4, 5 (/seed_numbers), not at 0, 1, 2.
  const nlohmann::json v = {{"sequences", nlohmann::json::array()},
                            {"latent", {{"pull_purity", 0.5}, {"pull_height_loo", 0.75}, {"separation", nlohmann::json::object()}}}};
  std::vector<verdict::SeedResult> seeds;
  for (long n : {3, 4, 5}) seeds.push_back({"seed-" + std::to_string(n), n, v, nullptr});
  const nlohmann::json s = verdict::summarise(seeds);
  EXPECT_EQ(s["seed_numbers"], nlohmann::json({3, 4, 5}));
  EXPECT_EQ(s["seeds"], nlohmann::json({"seed-3", "seed-4", "seed-5"}));
  EXPECT_EQ(s["latent_per_seed"]["pull_purity"].size(), 3u);
}

TEST(VerdictValidation, LeftOutCandidateDoesNotDrawThePrior) {
  mtrnn::MatR<float> cand(2, 2), cs(2, 2);
  cand << 0, 0, 1, 0;
  cs << 0, 0, 0, 0;  // both rows sit on candidate 0
  const std::vector<int> exclude = {-1, 0};
  mtrnn::MatR<float> grad = mtrnn::MatR<float>::Zero(2, 2);
  const auto P = mtrnn::soft_min_prior(cs, cand, 0.1, 1.0, &grad, &exclude);
  EXPECT_NEAR(P[0], 0.0, 1e-6);                 // drawn to itself
  EXPECT_NEAR(P[1], 1.0, 1e-6);                 // only candidate 1 remains, at distance 1
  EXPECT_NEAR(grad(0, 0), 0.0, 1e-6);
  EXPECT_NEAR(grad(1, 0), -2.0, 1e-5);          // 2 (c - c_1) pulls it toward candidate 1
}

TEST(VerdictEvidence, OnePassPaletteEqualsOneTargetAtATime) {
  const Dataset& d = training();
  const auto& c = world::default_config();
  std::vector<nn::Rgb> palette = {{204, 189, 158}, {128, 128, 128}};
  for (const auto& t : c.tools) palette.push_back({uint8_t(255 * t.rgb.x()), uint8_t(255 * t.rgb.y()), uint8_t(255 * t.rgb.z())});
  for (const auto& o : c.objects) palette.push_back({uint8_t(255 * o.rgb.x()), uint8_t(255 * o.rgb.y()), uint8_t(255 * o.rgb.z())});
  const uint8_t* frame = d.frame(task("rake/short box/pull low"), 100);
  const auto all = nn::palette_centroids(frame, d.H, d.W, palette);
  long total = 0;
  for (int k = 0; k < int(palette.size()); ++k) {
    const nn::Centroid one = nn::palette_centroid(frame, d.H, d.W, palette, k);
    EXPECT_EQ(all[k].pixels, one.pixels) << k;
    EXPECT_DOUBLE_EQ(all[k].x, one.x) << k;
    EXPECT_DOUBLE_EQ(all[k].y, one.y) << k;
    total += all[k].pixels;
  }
  EXPECT_GT(all[2 + 1].pixels, 0);  // the rake is in the frame
  EXPECT_LE(total, long(d.H) * d.W);
}
