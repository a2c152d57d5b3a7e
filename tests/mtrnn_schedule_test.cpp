// The training settings beyond the paper's constant ones: the final phase (cosine step-size decay,
// input mixing moving to mixing_end), the weight on the last frame's image nodes, the L2 prior on
// Cs(0); their checkpoint round trip and a bit-exact resume across the phase; and recognition's
// prior that keeps the recognised Cs(0) among the candidates.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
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

TEST(MtrnnSchedule, StepSizeAndMixingOfTheFinalPhase) {
  TrainConfig c;
  c.lr = 0.01;
  c.mixing = 0.2;
  c.decay_begin = 100;
  c.decay_end = 200;
  c.lr_end = 0.1;
  c.mixing_end = 0.0;
  EXPECT_EQ(c.lr_at(0), 0.01);
  EXPECT_EQ(c.lr_at(100), 0.01);
  EXPECT_NEAR(c.lr_at(150), 0.01 * (0.1 + 0.9 * 0.5), 1e-15);  // half way down the half cosine
  EXPECT_NEAR(c.lr_at(200), 0.001, 1e-15);
  EXPECT_NEAR(c.lr_at(10000), 0.001, 1e-15);
  EXPECT_EQ(c.mixing_at(50), 0.2);
  EXPECT_NEAR(c.mixing_at(150), 0.1, 1e-15);
  EXPECT_EQ(c.mixing_at(250), 0.0);
  TrainConfig unchanged = c;
  unchanged.mixing_end = -1;  // a stays
  EXPECT_EQ(unchanged.mixing_at(250), 0.2);
  TrainConfig none;  // no final phase: constant
  none.lr = 0.003;
  EXPECT_EQ(none.lr_at(123456), 0.003);
  TrainConfig bad = c;
  bad.lr_end = 0;
  EXPECT_NE(message_of([&] { bad.validate(); }).find("lr_end"), std::string::npos);
  bad = c;
  bad.mixing_end = 1.5;
  EXPECT_NE(message_of([&] { bad.validate(); }).find("final input mixing"), std::string::npos);
  bad = c;
  bad.cs0_l2 = -1;
  EXPECT_NE(message_of([&] { bad.validate(); }).find("prior"), std::string::npos);
}

TEST(MtrnnSchedule, TheTrainerStepsWithTheScheduledStepSize) {
  mtrnn_test::SyntheticFeatures sf;
  sf.write(tmp("lr_features.h5"));
  TrainingData data = read_training_data(tmp("lr_features.h5"));
  Architecture arch = Architecture::grouped(data.F + data.D, 7, 3, 1.0, 4.0, 20.0, data.F);
  TrainConfig cfg;
  cfg.optimizer = OptimizerKind::Sgd;
  cfg.lr = 1e-3;
  cfg.decay_begin = 1;
  cfg.decay_end = 2;
  cfg.lr_end = 1e-3;  // from iteration 2 on: lr 1e-6
  Trainer tr(arch, cfg, data.io(), data.N, data.T);
  std::vector<double> step;
  for (int i = 0; i < 3; ++i) {
    const Vec<float> before = tr.theta();
    ASSERT_TRUE(tr.step().finite);
    step.push_back(double((tr.theta() - before).norm()));
  }
  EXPECT_GT(step[0], 0.0);
  EXPECT_LT(step[2], 0.01 * step[1]) << "the step size must fall to lr * lr_end";
}

TEST(MtrnnSchedule, FinalWeightAndPriorEnterTheLossAndTheGradient) {
  mtrnn_test::SyntheticFeatures sf;
  sf.write(tmp("fw_features.h5"));
  TrainingData data = read_training_data(tmp("fw_features.h5"));
  Architecture arch = Architecture::grouped(data.F + data.D, 7, 3, 1.0, 4.0, 20.0, data.F);
  TrainConfig plain;
  plain.init_scale = 0.3;
  plain.mixing = 0.4;
  Trainer a(arch, plain, data.io(), data.N, data.T);
  // Give Cs(0) values so the prior is not zero (the trainer starts from Cs(0) = 0).
  const long P = param_count(arch);
  for (long k = P; k < a.theta().size(); ++k) a.theta()[k] = float(0.1 * double(k - P) - 0.4);
  TrainConfig weighted = plain;
  weighted.final_weight = 4.0;
  weighted.cs0_l2 = 0.5;
  Trainer b(arch, weighted, data.io(), data.N, data.T);
  b.theta() = a.theta();
  // E_b = E_a + 3 * (last frame's image SSE) + 0.5 |Cs(0)|^2
  MatR<float> io0 = data.io_frame(0);
  Trajectory<float> tr;
  forward<float>(arch, a.params(), a.cs0(), data.io(), plain.mixing, data.T, tr);
  const MatR<float> teacher = data.io();
  double sse = 0;
  for (int n = 0; n < data.N; ++n)
    for (int i = 0; i < data.F; ++i)
      sse += std::pow(double(tr.y(data.T - 1)(n, i)) - teacher(long(data.T - 1) * data.N + n, i), 2);
  const double l2 = double(a.cs0().cast<double>().squaredNorm());
  EXPECT_NEAR(b.loss(), a.loss() + 3.0 * sse + 0.5 * l2, 1e-4 * b.loss());
  EXPECT_NEAR(b.prior(), 0.5 * l2, 1e-9 * l2);
  // The gradient: one SGD step of size h moves theta by -h dE/dtheta. The prior's share of the
  // Cs(0) gradient is 2 * 0.5 * Cs(0); the weighting's share is compared with central differences.
  TrainConfig sgd = weighted;
  sgd.optimizer = OptimizerKind::Sgd;
  sgd.lr = 1e-3;
  Trainer c(arch, sgd, data.io(), data.N, data.T);
  c.theta() = a.theta();
  const Vec<float> before = c.theta();
  ASSERT_TRUE(c.step().finite);
  const Vec<double> g = (before - c.theta()).cast<double>() / 1e-3;
  for (long k : {P, P + 4, P + long(data.N) * arch.n_cs - 1, 3L, P - 5}) {
    Trainer d(arch, weighted, data.io(), data.N, data.T);
    const double h = 1e-2;
    d.theta() = before;
    d.theta()[k] += float(h);
    const double up = d.loss();
    d.theta()[k] -= float(2 * h);
    const double down = d.loss();
    const double fd = (up - down) / (2 * h);
    EXPECT_NEAR(g[k], fd, 0.02 * std::abs(fd) + 0.05) << "coordinate " << k;
  }
}

TEST(MtrnnSchedule, ResumeAcrossTheFinalPhaseIsBitExact) {
  mtrnn_test::SyntheticFeatures sf;
  sf.write(tmp("ph_features.h5"));
  TrainingData data = read_training_data(tmp("ph_features.h5"));
  Architecture arch = Architecture::grouped(data.F + data.D, 7, 3, 1.0, 4.0, 20.0, data.F);
  TrainConfig cfg;
  cfg.mixing = 0.5;
  cfg.decay_begin = 8;
  cfg.decay_end = 24;
  cfg.lr_end = 0.05;
  cfg.mixing_end = 0.1;
  cfg.final_weight = 3.0;
  cfg.cs0_l2 = 0.01;
  cfg.io0_noise = 0.2;
  SessionOptions so;
  so.log_every = 2;
  so.checkpoint_every = 5;
  Trainer a(arch, cfg, data.io(), data.N, data.T);
  std::vector<double> log_a;
  so.iterations = 24;
  so.out = tmp("ph_a.h5");
  run_session(a, data, so, log_a);
  Trainer b(arch, cfg, data.io(), data.N, data.T);
  std::vector<double> log_b;
  so.iterations = 15;  // inside the final phase
  so.out = tmp("ph_b.h5");
  run_session(b, data, so, log_b);
  Checkpoint ck = load_checkpoint(so.out);
  EXPECT_EQ(ck.train.decay_begin, 8);
  EXPECT_EQ(ck.train.decay_end, 24);
  EXPECT_EQ(ck.train.lr_end, 0.05);
  EXPECT_EQ(ck.train.mixing_end, 0.1);
  EXPECT_EQ(ck.train.final_weight, 3.0);
  EXPECT_EQ(ck.train.cs0_l2, 0.01);
  EXPECT_EQ(ck.train.io0_noise, 0.2);
  Trainer c(arch, cfg, data.io(), data.N, data.T);
  restore(c, ck);
  std::vector<double> log_c = ck.loss_log;
  so.iterations = 24;
  run_session(c, data, so, log_c);
  EXPECT_TRUE(bit_equal(a.theta(), c.theta()));
  EXPECT_EQ(log_a, log_c);
  // The constant run differs (the schedule did something).
  TrainConfig flat = cfg;
  flat.decay_end = 0;
  Trainer e(arch, flat, data.io(), data.N, data.T);
  std::vector<double> log_e;
  so.out = tmp("ph_e.h5");
  run_session(e, data, so, log_e);
  EXPECT_FALSE(bit_equal(a.theta(), e.theta()));
  // Inside the phase, another schedule is refused; before it, a longer run may take a new one.
  TrainConfig longer = cfg;
  longer.decay_begin = 30;
  longer.decay_end = 60;
  Trainer f(arch, longer, data.io(), data.N, data.T);
  EXPECT_NE(message_of([&] { restore(f, ck); }).find("final phase"), std::string::npos);
  Checkpoint early = ck;
  early.iteration = 5;
  EXPECT_EQ(message_of([&] { restore(f, early); }), "");
  TrainConfig other_prior = cfg;
  other_prior.cs0_l2 = 0.02;
  Trainer g(arch, other_prior, data.io(), data.N, data.T);
  EXPECT_NE(message_of([&] { restore(g, ck); }).find("prior"), std::string::npos);
  TrainConfig other_noise = cfg;
  other_noise.io0_noise = 0.1;
  Trainer h(arch, other_noise, data.io(), data.N, data.T);
  EXPECT_NE(message_of([&] { restore(h, ck); }).find("IO(0) noise"), std::string::npos);
}

TEST(MtrnnSchedule, Io0NoisePerturbsTheStepNotLossAndRepeatsForASeed) {
  mtrnn_test::SyntheticFeatures sf;
  sf.write(tmp("nz_features.h5"));
  TrainingData data = read_training_data(tmp("nz_features.h5"));
  Architecture arch = Architecture::grouped(data.F + data.D, 7, 3, 1.0, 4.0, 20.0, data.F);
  TrainConfig cfg;
  cfg.mixing = 0.0;  // closed loop: IO(0) is the only teacher input
  TrainConfig noisy = cfg;
  noisy.io0_noise = 0.3;
  Trainer clean(arch, cfg, data.io(), data.N, data.T), a(arch, noisy, data.io(), data.N, data.T),
      b(arch, noisy, data.io(), data.N, data.T);
  const double before = clean.loss();
  EXPECT_EQ(a.loss(), before);  // loss() reports the clean IO(0)
  const StepResult rc = clean.step(), ra = a.step();
  EXPECT_NE(ra.loss, rc.loss);  // the step saw a perturbed IO(0) ...
  EXPECT_NEAR(rc.loss, before, 1e-6 * before);  // ... where the clean run sees what loss() does (the
                                                // step sums it in the BPTT pass, in another order)
  for (int k = 0; k < 4; ++k) b.step();
  for (int k = 0; k < 3; ++k) a.step();
  EXPECT_TRUE(bit_equal(a.theta(), b.theta()));  // same seed and iterations: same noise (that it comes
                                                 // from them alone, not a member RNG: the resume test)
  TrainConfig bad = noisy;
  bad.io0_noise = -0.1;
  EXPECT_NE(message_of([&] { bad.validate(); }).find("IO(0) noise"), std::string::npos);
}

TEST(MtrnnRecognitionPrior, KeepsTheRecognisedPointAmongTheCandidates) {
  // A random network; the task is generated from a Cs(0) between two candidates, but nearer to
  // neither: without the prior recognition finds it, with a strong prior it lands by a candidate.
  const mtrnn_test::HeldOutTask h;
  const Architecture& arch = h.arch;
  const ParamsView<float> p = h.params();
  const RecognitionTask& task = h.task;
  MatR<float> candidates(3, 2);
  candidates << 0.2f, -0.5f, 1.4f, -0.5f, -1.0f, 1.0f;
  EXPECT_NEAR(candidate_spacing(candidates), 1.2, 1e-6);  // nearest-neighbour distances 1.2, 1.2, 1.92
  RecognitionConfig rc;
  rc.iterations = 1200;
  rc.restarts = 0;  // zero + all three candidates
  RecognitionResult free = recognize(arch, p, task, candidates, rc);
  EXPECT_EQ(free.restart_loss.cols(), 4);
  EXPECT_LT(free.loss[0], 1e-5);
  EXPECT_EQ(free.prior[0], 0.0);
  rc.prior = 50.0;
  rc.prior_sigma = 0.1;
  RecognitionResult held = recognize(arch, p, task, candidates, rc);
  const auto nearest = [&](const MatR<double>& c) {
    return (candidates.cast<double>().rowwise() - c.row(0)).rowwise().norm().minCoeff();
  };
  EXPECT_GT(nearest(free.cs0), 0.5) << free.cs0;
  EXPECT_LT(nearest(held.cs0), 0.1) << held.cs0;
  EXPECT_GT(held.loss[0], free.loss[0]);  // eq. (7) is given up for the prior
  // P and its gradient: the formula, and central differences.
  MatR<float> c(2, 2);
  c << 0.5f, -0.2f, 1.1f, 0.3f;
  MatR<float> grad = MatR<float>::Zero(2, 2);
  const double sg = 0.7, rho = 1.5;
  const Vec<double> P = soft_min_prior(c, candidates, sg, rho, &grad);
  for (int b = 0; b < 2; ++b) {
    double z = 0;
    for (int k = 0; k < 3; ++k) z += std::exp(-(c.row(b) - candidates.row(k)).cast<double>().squaredNorm() / (sg * sg));
    EXPECT_NEAR(P[b], -sg * sg * std::log(z), 1e-9);
    for (int j = 0; j < 2; ++j) {
      MatR<float> up = c, down = c;
      up(b, j) += 1e-3f;
      down(b, j) -= 1e-3f;
      const double fd = rho * (soft_min_prior(up, candidates, sg, 0)[b] - soft_min_prior(down, candidates, sg, 0)[b]) /
                        double(up(b, j) - down(b, j));
      EXPECT_NEAR(grad(b, j), fd, 1e-3) << b << ", " << j;
    }
  }
  RecognitionConfig bad = rc;
  bad.prior = -1;
  EXPECT_THROW(recognize(arch, p, task, candidates, bad), std::invalid_argument);
}
