// Behaviour of MTRNN training and recognition: a sine whose phase only Cs(0) can tell; recognition
// that recovers the Cs(0) that generated a held-out sequence; checkpoint round trip; resume equal
// to an uninterrupted run bit for bit; divergence keeps the last good checkpoint; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include "mtrnn/generation.hpp"
#include "mtrnn/recognition.hpp"
#include "mtrnn/session.hpp"
#include "mtrnn_test_util.hpp"

using namespace cslens;
using namespace cslens::mtrnn;
using mtrnn_test::tmp;

using mtrnn_test::bit_equal;
using mtrnn_test::message_of;

TEST(MtrnnTraining, SineAndItsPhaseThroughCs0) {
  // Two sequences start at the same value 0 and run in opposite directions: IO(0) is identical,
  // so closed-loop generation can only tell them apart through the learned Cs(0).
  const int B = 2, T = 40;
  MatR<float> teacher(long(T) * B, 1);
  for (int t = 0; t < T; ++t)
    for (int n = 0; n < B; ++n) teacher(long(t) * B + n, 0) = float((n ? -0.7 : 0.7) * std::sin(2 * M_PI * t / 20.0));
  Architecture arch = Architecture::grouped(1, 12, 2, 1.0, 4.0, 12.0, 1);
  TrainConfig cfg;
  cfg.lr = 0.01;
  cfg.mixing = 0.3;
  cfg.init_scale = 0.3;
  cfg.seed = 3;
  Trainer tr(arch, cfg, teacher, B, T);
  const double E0 = tr.loss();
  for (int i = 0; i < 4000; ++i) ASSERT_TRUE(tr.step().finite);
  MatR<float> io0 = teacher.topRows(B);
  MatR<float> gen = generate<float>(arch, tr.params(), tr.cs0(), io0, T);
  const double rmse = std::sqrt((gen - teacher).squaredNorm() / double(gen.size()));
  EXPECT_LT(rmse, 0.05) << "closed-loop RMSE, loss went " << E0 << " -> " << tr.loss();
  EXPECT_GT((tr.cs0().row(0) - tr.cs0().row(1)).norm(), 0.1) << "the phases must live in Cs(0)";
  // Swapping the Cs(0) values swaps the generated phases.
  MatR<float> swapped(2, 2);
  swapped.row(0) = tr.cs0().row(1);
  swapped.row(1) = tr.cs0().row(0);
  MatR<float> gen2 = generate<float>(arch, tr.params(), swapped, io0, T);
  EXPECT_LT(std::abs(gen2(5 * B, 0) - teacher(5 * B + 1, 0)), 0.1);
  // With one shared Cs(0) the two sequences cannot both be generated.
  MatR<float> shared(2, 2);
  shared.row(0) = shared.row(1) = tr.cs0().row(0);
  MatR<float> gen3 = generate<float>(arch, tr.params(), shared, io0, T);
  EXPECT_GT(std::sqrt((gen3 - teacher).squaredNorm() / double(gen3.size())), 0.3);
}

TEST(MtrnnRecognition, RecoversHeldOutCs0) {
  const mtrnn_test::HeldOutTask h;
  const Architecture& arch = h.arch;
  const ParamsView<float> p = h.params();
  const RecognitionTask& task = h.task;
  MatR<float> candidates(3, 2);  // trained-like values far from the truth
  candidates << -1.0f, 1.0f, 0.0f, 0.5f, 1.5f, 1.5f;
  RecognitionConfig rc;
  rc.iterations = 1500;
  rc.lr = 0.02;
  rc.restarts = 4;
  RecognitionConfig none = rc;
  none.iterations = 0;
  EXPECT_GT(recognize(arch, p, task, candidates, none).loss[0], 1e-3) << "the start must be far from the answer";
  RecognitionResult r = recognize(arch, p, task, candidates, rc);
  EXPECT_LT(r.loss[0], 1e-6);
  EXPECT_LT((r.cs0.row(0).cast<float>() - h.truth.row(0)).norm(), 0.02) << r.cs0;
  // The best restart is never worse than any other, and the zero restart was one of them.
  for (int k = 0; k < rc.restarts; ++k) EXPECT_LE(r.loss[0], r.restart_loss(0, k));
  EXPECT_EQ(r.restart_cs0.row(0).norm(), 0.0);
  // A goal of the wrong dimension is refused.
  RecognitionTask bad = task;
  bad.goal = h.seq.row(h.T - 1).head(2);
  EXPECT_THROW(recognize(arch, p, bad, candidates, rc), std::invalid_argument);
}

// Recognition split over threads by task: the same result, bit for bit, for any thread count.
TEST(MtrnnRecognition, ThreadsChangeNothing) {
  const mtrnn_test::HeldOutTask h;
  RecognitionTask task;
  const int E = 5;
  task.T = h.task.T;
  task.io0.resize(E, h.task.io0.cols());
  task.first.resize(E, h.task.first.cols());
  task.goal.resize(E, h.task.goal.cols());
  for (int e = 0; e < E; ++e) {  // the held-out task with goals moved a little, one per task
    task.io0.row(e) = h.task.io0.row(0);
    task.first.row(e) = h.task.first.row(0);
    task.goal.row(e) = h.task.goal.row(0).array() + 0.02f * float(e);
  }
  MatR<float> candidates(3, 2);
  candidates << -1.0f, 1.0f, 0.0f, 0.5f, 1.5f, 1.5f;
  RecognitionConfig rc;
  rc.iterations = 200;
  rc.restarts = 3;
  rc.prior = 0.5;
  const RecognitionResult one = recognize(h.arch, h.params(), task, candidates, rc);
  for (int threads : {2, 3, 8}) {
    rc.threads = threads;
    const RecognitionResult r = recognize(h.arch, h.params(), task, candidates, rc);
    EXPECT_TRUE(bit_equal(r.cs0, one.cs0)) << threads;
    EXPECT_TRUE(bit_equal(r.loss, one.loss)) << threads;
    EXPECT_TRUE(bit_equal(r.restart_loss, one.restart_loss)) << threads;
    EXPECT_EQ(r.best_restart, one.best_restart);
  }
}

// The batch split into parts: the same gradient as the whole batch (to float rounding), and for a
// given number of parts the same model bit for bit whatever the number of threads.
TEST(MtrnnTraining, PartsGiveTheWholeBatchGradientAndThreadsChangeNothing) {
  mtrnn_test::SyntheticFeatures sf;
  sf.write(tmp("parts_features.h5"));
  TrainingData data = read_training_data(tmp("parts_features.h5"));
  Architecture arch = Architecture::grouped(data.F + data.D, 7, 3, 1.0, 4.0, 20.0, data.F);
  TrainConfig cfg;
  cfg.optimizer = OptimizerKind::Sgd;  // theta moves by lr * gradient: compares the gradients
  cfg.lr = 1e-3;
  cfg.io0_noise = 0.3;
  cfg.cs0_l2 = 0.1;
  cfg.final_weight = 3;
  cfg.mixing = 0.4;
  Trainer whole(arch, cfg, data.io(), data.N, data.T);
  cfg.parts = 3;
  Trainer one(arch, cfg, data.io(), data.N, data.T, 1), two(arch, cfg, data.io(), data.N, data.T, 2),
      three(arch, cfg, data.io(), data.N, data.T, 3);
  for (int i = 0; i < 5; ++i) {
    const StepResult rw = whole.step(), r1 = one.step(), r2 = two.step(), r3 = three.step();
    EXPECT_NEAR(r1.loss, rw.loss, 1e-5 * rw.loss);
    EXPECT_NEAR(r1.grad_norm, rw.grad_norm, 1e-4 * rw.grad_norm);
    EXPECT_EQ(r1.loss, r2.loss);
    EXPECT_EQ(r1.loss, r3.loss);
  }
  EXPECT_LT((one.theta() - whole.theta()).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_TRUE(bit_equal(one.theta(), two.theta()));
  EXPECT_TRUE(bit_equal(one.theta(), three.theta()));
  cfg.parts = data.N + 1;
  EXPECT_NE(message_of([&] { Trainer t(arch, cfg, data.io(), data.N, data.T); }).find("cannot be split"),
            std::string::npos);
}

TEST(MtrnnCheckpoint, RoundTrip) {
  mtrnn_test::SyntheticFeatures sf;
  sf.write(tmp("rt_features.h5"));
  TrainingData data = read_training_data(tmp("rt_features.h5"));
  Architecture arch = Architecture::grouped(data.F + data.D, 7, 3, 1.0, 4.0, 20.0, data.F);
  TrainConfig cfg;
  Trainer tr(arch, cfg, data.io(), data.N, data.T);
  std::vector<double> log;
  SessionOptions so;
  so.iterations = 7;
  so.log_every = 2;
  so.out = tmp("rt_model.h5");
  SessionResult r = run_session(tr, data, so, log);
  ASSERT_EQ(r.status, SessionStatus::Finished);
  EXPECT_EQ(r.saved_iteration, 7);
  Checkpoint ck = load_checkpoint(so.out);
  EXPECT_TRUE(bit_equal(ck.theta, tr.theta()));
  EXPECT_TRUE(bit_equal(ck.adam.m, tr.adam_state().m));
  EXPECT_TRUE(bit_equal(ck.adam.v, tr.adam_state().v));
  EXPECT_EQ(ck.adam.t, 7);
  EXPECT_EQ(ck.iteration, 7);
  EXPECT_EQ(ck.arch.tau, arch.tau);
  EXPECT_EQ(ck.arch.n_image, data.F);
  EXPECT_EQ(ck.labels.name, data.labels.name);
  EXPECT_EQ(ck.norm.joints_max, data.norm.joints_max);
  EXPECT_EQ(ck.cae, tmp("cae.h5"));  // the features file's "cae.h5", found from its folder
  EXPECT_EQ(ck.io0.cast<float>(), data.io_frame(0));
  EXPECT_EQ(ck.loss_log.size(), 8u);  // iterations 0, 2, 4, 6
  EXPECT_EQ(ck.cs0(), tr.cs0());
}

TEST(MtrnnCheckpoint, ResumeEqualsUninterruptedRun) {
  mtrnn_test::SyntheticFeatures sf;
  sf.write(tmp("res_features.h5"));
  TrainingData data = read_training_data(tmp("res_features.h5"));
  Architecture arch = Architecture::grouped(data.F + data.D, 7, 3, 1.0, 4.0, 20.0, data.F);
  TrainConfig cfg;
  cfg.mixing = 0.5;
  cfg.clip_norm = 5.0;
  SessionOptions so;
  so.log_every = 3;
  so.checkpoint_every = 10;
  // Uninterrupted: 25 iterations.
  Trainer a(arch, cfg, data.io(), data.N, data.T);
  std::vector<double> log_a;
  so.iterations = 25;
  so.out = tmp("res_a.h5");
  run_session(a, data, so, log_a);
  // Interrupted after 10, resumed from the file by a fresh trainer.
  Trainer b(arch, cfg, data.io(), data.N, data.T);
  std::vector<double> log_b;
  so.iterations = 10;
  so.out = tmp("res_b.h5");
  run_session(b, data, so, log_b);
  Checkpoint ck = load_checkpoint(so.out);
  TrainConfig other = cfg;
  other.seed = 99;  // the seed only draws the initial weights, which the checkpoint replaces
  Trainer c(arch, other, data.io(), data.N, data.T);
  restore(c, ck);
  std::vector<double> log_c = ck.loss_log;
  so.iterations = 25;
  run_session(c, data, so, log_c);
  EXPECT_TRUE(bit_equal(a.theta(), c.theta()));
  EXPECT_TRUE(bit_equal(a.adam_state().m, c.adam_state().m));
  EXPECT_EQ(log_a, log_c);
  // A resume with another learning rate is refused and names the field.
  TrainConfig lr2 = cfg;
  lr2.lr = 0.5;
  Trainer d(arch, lr2, data.io(), data.N, data.T);
  EXPECT_NE(message_of([&] { restore(d, ck); }).find("learning rate"), std::string::npos);
}

TEST(MtrnnCheckpoint, DivergenceKeepsLastGoodCheckpoint) {
  mtrnn_test::SyntheticFeatures sf;
  sf.write(tmp("nan_features.h5"));
  TrainingData data = read_training_data(tmp("nan_features.h5"));
  Architecture arch = Architecture::grouped(data.F + data.D, 7, 3, 1.0, 4.0, 20.0, data.F);
  TrainConfig cfg;
  Trainer tr(arch, cfg, data.io(), data.N, data.T);
  SessionOptions so;
  so.iterations = 3;
  so.checkpoint_every = 1;
  so.out = tmp("nan_model.h5");
  std::vector<double> log;
  ASSERT_EQ(run_session(tr, data, so, log).status, SessionStatus::Finished);
  tr.theta()[0] = std::numeric_limits<float>::infinity();  // the weights blow up: the next loss is not finite
  so.iterations = 10;
  SessionResult r = run_session(tr, data, so, log);
  ASSERT_EQ(r.status, SessionStatus::Diverged);
  EXPECT_EQ(r.iteration, 3);
  Checkpoint ck = load_checkpoint(so.out);  // readable, and from before the divergence
  EXPECT_EQ(ck.iteration, 3);
  EXPECT_TRUE(std::isfinite(ck.loss));

  // A step that takes the weights to infinity from a finite loss: nothing is written.
  cfg.optimizer = OptimizerKind::Sgd;
  cfg.lr = 1e37;
  Trainer wild(arch, cfg, data.io(), data.N, data.T);
  so.out = tmp("nan_model_wild.h5");
  r = run_session(wild, data, so, log);
  EXPECT_EQ(r.status, SessionStatus::Diverged);
  EXPECT_EQ(r.saved_iteration, -1);
  EXPECT_FALSE(std::filesystem::exists(so.out));
}

TEST(MtrnnTraining, MaskedConnectionsStayZeroAndSurviveTheCheckpoint) {
  mtrnn_test::SyntheticFeatures sf;
  sf.write(tmp("mask_features.h5"));
  TrainingData data = read_training_data(tmp("mask_features.h5"));
  Architecture arch = Architecture::grouped(data.F + data.D, 6, 2, 1.0, 4.0, 20.0, data.F);
  arch.cut_io_cs();
  Trainer tr(arch, TrainConfig{}, data.io(), data.N, data.T);
  SessionOptions so;
  so.iterations = 30;
  so.out = tmp("mask_model.h5");
  std::vector<double> log;
  ASSERT_EQ(run_session(tr, data, so, log).status, SessionStatus::Finished);
  const int N = arch.N();
  ParamsView<float> p = tr.params();
  double cut = 0, kept = 0;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) (arch.mask[size_t(i) * N + j] ? kept : cut) += std::abs(p.W(i, j));
  EXPECT_EQ(cut, 0.0);
  EXPECT_GT(kept, 0.0);
  EXPECT_EQ(p.W(0, N - 1), 0.0f);  // Cs -> IO
  EXPECT_EQ(p.W(N - 1, 0), 0.0f);  // IO -> Cs
  Checkpoint ck = load_checkpoint(so.out);
  EXPECT_EQ(ck.arch.mask, arch.mask);
}

TEST(MtrnnData, BadInputIsRefusedWithItsPlace) {
  mtrnn_test::SyntheticFeatures mismatch;
  mismatch.bad_joint_T = 20;
  mismatch.write(tmp("bad_shape.h5"));
  const std::string m1 = message_of([&] { read_training_data(tmp("bad_shape.h5")); });
  EXPECT_NE(m1.find("[4, 24, 3]"), std::string::npos) << m1;
  EXPECT_NE(m1.find("[4, 20, 2]"), std::string::npos) << m1;
  mtrnn_test::SyntheticFeatures nan;
  nan.nan_sequence = 2;
  nan.nan_step = 5;
  nan.write(tmp("bad_nan.h5"));
  const std::string m2 = message_of([&] { read_training_data(tmp("bad_nan.h5")); });
  EXPECT_NE(m2.find("sequence 2, step 5"), std::string::npos) << m2;
  mtrnn_test::SyntheticFeatures goal;
  goal.experiments = true;
  goal.goal_F = 5;
  goal.write(tmp("bad_goal.h5"));
  const std::string m3 = message_of([&] { read_training_data(tmp("bad_goal.h5")); });
  EXPECT_NE(m3.find("goal_features"), std::string::npos) << m3;
  // Scaling maps the bounds to the ranges and back.
  mtrnn_test::SyntheticFeatures good;
  good.write(tmp("good.h5"));
  TrainingData d = read_training_data(tmp("good.h5"));
  float io[5];
  const float f[3] = {-1.f, 1.f, 0.f}, j[2] = {-1.f, 1.5f};
  d.norm.scale_rows(f, j, 1, io);
  EXPECT_FLOAT_EQ(io[0], -1.f);
  EXPECT_FLOAT_EQ(io[1], 1.f);
  EXPECT_FLOAT_EQ(io[3], -0.8f);
  EXPECT_FLOAT_EQ(io[4], 0.8f);
  double iod[5] = {io[0], io[1], io[2], io[3], io[4]};
  float f2[3], j2[2];
  d.norm.unscale_rows(iod, 1, f2, j2);
  EXPECT_FLOAT_EQ(f2[2], 0.f);
  EXPECT_FLOAT_EQ(j2[1], 1.5f);
}
