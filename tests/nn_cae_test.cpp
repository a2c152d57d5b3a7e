// Tests of the CAE model and its training: the whole model's gradient against finite differences,
// thread splitting, a tiny auto-encoder that must learn, determinism and bit-exact resume, the NaN
// stop, the checkpoint round trip and its refusals, the codec and the feature scaling.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "core/frame_source.hpp"
#include "core/gradcheck.hpp"
#include "core/h5.hpp"
#include "nn/augment.hpp"
#include "nn/codec.hpp"
#include "nn/features.hpp"
#include "nn/quality.hpp"
#include "nn/runner.hpp"
#include "nn/trainer.hpp"
#include "nn_synthetic.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace cslens;
using namespace cslens::nn;

namespace {

std::string tmp(const std::string& name) {
  return (cslens_test::process_temp_dir("nn-test") / name).string();
}

CaeConfig tiny_config() {  // 12 x 16 frames, two convolutions
  CaeConfig c;
  c.height = 12;
  c.width = 16;
  c.conv_channels = {3, 5};
  c.hidden = 7;
  c.features = 4;
  return c;
}

std::vector<float> frames_float(const Dataset& d) {
  std::vector<float> x(d.images.size());
  frames_to_float(d.images.data(), long(x.size()), x.data());
  return x;
}

CaeCheckpoint fresh(const CaeConfig& c, uint64_t seed, int batch, double lr) {
  CaeCheckpoint ck;
  ck.config = c;
  ck.params = Cae<float>(c).init_params(seed);
  ck.seed = seed;
  ck.batch = batch;
  ck.lr = lr;
  ck.holdout = 0.1;
  return ck;
}

}  // namespace

TEST(Cae, DefaultArchitectureMatchesTheReference) {
  Cae<float> m(CaeConfig{});
  EXPECT_EQ(m.num_params(), 3469059);  // torch_cae.py's parameter count
  EXPECT_EQ(m.num_layers(), 10);
  EXPECT_EQ(m.layer(2).out_shape(), (Shape3{6, 8, 128}));
  EXPECT_EQ(m.layer_name(m.code_layer()), "encoder/fc1");
  EXPECT_EQ(m.activation(m.num_layers() - 1), Activation::Sigmoid);
}

TEST(Cae, RefusesArchitecturesThatDoNotInvert) {
  CaeConfig c;
  c.height = 47;
  try {
    Cae<float> m(c);
    FAIL() << "47 rows accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("decoder"), std::string::npos) << e.what();
  }
  c = CaeConfig{};
  c.features = 0;
  EXPECT_THROW(Cae<float>{c}, std::invalid_argument);
}

TEST(Cae, WholeModelGradientMatchesFiniteDifferences) {
  CaeConfig c = tiny_config();
  c.stride = 2;
  c.kernel = 4;
  c.padding = 1;
  Cae<double> m(c);
  const int B = 3;
  auto d = nntest::synthetic_dataset(1, B, c.height, c.width);
  std::vector<double> x(d.images.size());
  for (size_t i = 0; i < x.size(); ++i) x[i] = d.images[i] / 255.0;
  const auto p0 = m.init_params(3);
  const long N = B * m.frame_size();
  Cae<double>::Workspace ws;
  std::vector<double> grad(p0.size(), 0.0);
  m.loss_grad(p0.data(), x.data(), B, N, ws, grad.data());
  auto loss = [&](const Eigen::VectorXd& p) {
    Cae<double>::Workspace w;
    std::vector<double> g(p0.size(), 0.0);
    return m.loss_grad(p.data(), x.data(), B, N, w, g.data()) / double(N);
  };
  std::vector<double> p = p0;
  auto r = check_gradient(loss, Eigen::Map<Eigen::VectorXd>(p.data(), long(p.size())),
                          Eigen::Map<Eigen::VectorXd>(grad.data(), long(grad.size())), 1e-6, 600);
  EXPECT_LT(r.max_rel_error, 1e-6) << "parameter " << r.worst << ": " << r.analytic << " vs " << r.numeric;
}

TEST(Cae, WeightedLossGradientMatchesFiniteDifferences) {
  CaeConfig c = tiny_config();
  Cae<double> m(c);
  const int B = 2;
  auto d = nntest::synthetic_dataset(2, B, c.height, c.width);
  std::vector<double> x(d.images.size()), w(d.images.size());
  for (size_t i = 0; i < x.size(); ++i) x[i] = d.images[i] / 255.0;
  for (size_t i = 0; i < w.size(); ++i) w[i] = 1.0 + double(i % 7);
  const auto p0 = m.init_params(4);
  const long N = B * m.frame_size();
  Cae<double>::Workspace ws;
  std::vector<double> grad(p0.size(), 0.0), plain(p0.size(), 0.0);
  const double s = m.loss_grad(p0.data(), x.data(), B, N, ws, grad.data(), w.data());
  EXPECT_GT(s, m.loss_grad(p0.data(), x.data(), B, N, ws, plain.data()));  // every weight is >= 1
  auto loss = [&](const Eigen::VectorXd& p) {
    Cae<double>::Workspace v;
    std::vector<double> g(p0.size(), 0.0);
    return m.loss_grad(p.data(), x.data(), B, N, v, g.data(), w.data()) / double(N);
  };
  std::vector<double> p = p0;
  auto r = check_gradient(loss, Eigen::Map<Eigen::VectorXd>(p.data(), long(p.size())),
                          Eigen::Map<Eigen::VectorXd>(grad.data(), long(grad.size())), 1e-6, 300);
  EXPECT_LT(r.max_rel_error, 1e-6) << "parameter " << r.worst << ": " << r.analytic << " vs " << r.numeric;
}

// loss_grad writes the whole gradient: the layers that add are zeroed first, the linear layers
// write theirs; so what the buffer held before does not matter, to the bit.
TEST(Cae, GradientIsWrittenWholeWhateverTheBufferHeld) {
  const CaeConfig c = tiny_config();
  Cae<float> m(c);
  auto d = nntest::synthetic_dataset(3, 4, c.height, c.width);
  auto x = frames_float(d);
  const auto p = m.init_params(6);
  const long N = 4 * m.frame_size();
  Cae<float>::Workspace ws;
  std::vector<float> clean(p.size(), 0.0f), dirty(p.size(), 0.0f);
  for (size_t i = 0; i < dirty.size(); ++i) dirty[i] = float(i % 13) - 6.5f;
  const double s0 = m.loss_grad(p.data(), x.data(), 4, N, ws, clean.data());
  const double s1 = m.loss_grad(p.data(), x.data(), 4, N, ws, dirty.data());
  EXPECT_EQ(s0, s1);
  bool some_linear = false;
  for (int i = 0; i < m.num_layers(); ++i) some_linear |= m.layer(i).writes_gradient();
  EXPECT_TRUE(some_linear);
  for (size_t i = 0; i < clean.size(); ++i) ASSERT_EQ(clean[i], dirty[i]) << "parameter " << i;
}

TEST(Runner, ThreadSplitSumsToTheSameGradient) {
  const CaeConfig c = tiny_config();
  Cae<float> m(c);
  auto d = nntest::synthetic_dataset(1, 7, c.height, c.width);
  auto x = frames_float(d);
  auto p = m.init_params(5);
  std::vector<float> g1, g3;
  CaeRunner<float> r1(m, 1), r3(m, 3);
  const double s1 = r1.loss_grad(p.data(), x.data(), 7, g1);
  const double s3 = r3.loss_grad(p.data(), x.data(), 7, g3);
  EXPECT_NEAR(s1, s3, 1e-5 * s1);
  for (size_t i = 0; i < g1.size(); ++i) ASSERT_NEAR(g1[i], g3[i], 1e-5 + 1e-4 * std::abs(g1[i])) << i;
  std::vector<float> f1(7 * c.features), f3(f1.size());
  r1.encode(p.data(), x.data(), 7, f1.data(), 2);
  r3.encode(p.data(), x.data(), 7, f3.data(), 2);
  for (size_t i = 0; i < f1.size(); ++i) EXPECT_NEAR(f1[i], f3[i], 1e-6);
}

// Each frame's features and decoded frame are the same bits in any chunk of frames (encode and
// decode compute 32 at a time by default, 128 before): with the tiny model and with one whose
// second and third convolutions take the Winograd path (8 and 16 input channels).
TEST(CaeRunner, EncodeAndDecodeDoNotDependOnTheChunk) {
  CaeConfig wide = tiny_config();
  wide.height = 24, wide.width = 32, wide.conv_channels = {8, 16, 16};
  for (const CaeConfig& c : {tiny_config(), wide}) {
    Cae<float> m(c);
    auto d = nntest::synthetic_dataset(1, 9, c.height, c.width);
    auto x = frames_float(d);
    auto p = m.init_params(7);
    CaeRunner<float> r(m, 2);
    const long n = 9, fs = m.frame_size();
    std::vector<float> f_ref(n * c.features), y_ref(n * fs);
    r.encode(p.data(), x.data(), n, f_ref.data(), 128);
    r.decode(p.data(), f_ref.data(), n, y_ref.data(), 128);
    for (int chunk : {1, 2, 4, 32}) {
      std::vector<float> f(f_ref.size()), y(y_ref.size());
      r.encode(p.data(), x.data(), n, f.data(), chunk);
      r.decode(p.data(), f_ref.data(), n, y.data(), chunk);
      for (size_t i = 0; i < f.size(); ++i) ASSERT_EQ(f[i], f_ref[i]) << "chunk " << chunk << ", feature " << i;
      for (size_t i = 0; i < y.size(); ++i) ASSERT_EQ(y[i], y_ref[i]) << "chunk " << chunk << ", pixel value " << i;
    }
  }
}

// `then` sees each element of the summed gradient once, already summed, and the gradient is the same
// bits as without it, for 1 and 3 parts on 1 and 2 threads (blocks of 8192 elements: P spans several).
TEST(Runner, ThenSeesEveryBlockOnceAlreadySummed) {
  CaeConfig c = tiny_config();
  c.hidden = 256;
  Cae<float> m(c);
  const long P = m.num_params();
  ASSERT_GT(P, 3 * 8192);
  auto d = nntest::synthetic_dataset(1, 7, c.height, c.width);
  auto x = frames_float(d);
  auto p = m.init_params(5);
  for (int parts : {1, 3})
    for (int threads : {1, 2}) {
      CaeRunner<float> plain(m, threads, parts), with(m, threads, parts);
      std::vector<float> g0, g1, seen(size_t(P), -1.0f);
      std::vector<int> calls(size_t(P), 0);
      const double s0 = plain.loss_grad(p.data(), x.data(), 7, g0);
      const CaeRunner<float>::Then then = [&](long i0, long i1) {
        for (long i = i0; i < i1; ++i) ++calls[size_t(i)], seen[size_t(i)] = g1[size_t(i)];
      };
      const double s1 = with.loss_grad(p.data(), x.data(), 7, g1, nullptr, &then);
      EXPECT_EQ(s0, s1);
      for (long i = 0; i < P; ++i) {
        ASSERT_EQ(calls[size_t(i)], 1) << "element " << i << ", " << parts << " parts, " << threads << " threads";
        ASSERT_EQ(g0[size_t(i)], g1[size_t(i)]) << i;
        ASSERT_EQ(seen[size_t(i)], g1[size_t(i)]) << i;
      }
    }
}

// The tiny CAE with channels enough for Winograd in its middle layers (conv 8->16, deconv 16->8).
static CaeConfig few_frames_config() {
  CaeConfig c = tiny_config();
  c.conv_channels = {8, 16};
  c.hidden = 32;
  return c;
}

TEST(Training, TinyAutoEncoderLearnsFewFrames) {
  const CaeConfig c = few_frames_config();
  auto d = nntest::synthetic_dataset(2, 8, c.height, c.width);
  CaeCheckpoint ck = fresh(c, 7, 4, 3e-3);
  ck.holdout = 0;
  auto res = train_cae(ck, d.images.data(), 16, 300, 1);
  ASSERT_EQ(res.status, TrainStatus::Completed) << res.message;
  const double first = ck.history.front().train_loss, last = ck.history.back().train_loss;
  EXPECT_LT(last, 0.1 * first) << "first " << first << " last " << last;
  EXPECT_LT(last, 2e-3);
}

// BF16 products (FP32 sums, weights and Adam) train the synthetic CAE of the test above, from the
// same start, to the FP32 run's loss within the stated margin: 25 % of it plus 2e-4 (a few tenths
// of a dB of PSNR at this loss). Every product runs BF16: Winograd's, im2col's and the linear layers'.
TEST(Training, Bf16TrainsTheSyntheticAutoEncoderToTheFp32Loss) {
  const CaeConfig c = few_frames_config();
  auto d = nntest::synthetic_dataset(2, 8, c.height, c.width);
  CaeCheckpoint f = fresh(c, 7, 4, 3e-3);
  f.holdout = 0;
  CaeConfig cb = c;
  cb.precision = Precision::Bf16;
  CaeCheckpoint b = fresh(cb, 7, 4, 3e-3), b2 = fresh(cb, 7, 4, 3e-3);
  b.holdout = b2.holdout = 0;
  ASSERT_EQ(f.params, b.params);  // the same start
  ASSERT_EQ(train_cae(f, d.images.data(), 16, 300, 1).status, TrainStatus::Completed);
  ASSERT_EQ(train_cae(b, d.images.data(), 16, 300, 1).status, TrainStatus::Completed);
  const double lf = f.history.back().train_loss, lb = b.history.back().train_loss;
  RecordProperty("fp32_loss", std::to_string(lf));
  RecordProperty("bf16_loss", std::to_string(lb));
  EXPECT_LT(lb, 1.25 * lf + 2e-4) << "fp32 " << lf << " bf16 " << lb;
  EXPECT_LT(lb, 2e-3);
  EXPECT_NE(f.params, b.params) << "the precision does not reach the products";
  // a fixed seed still gives the same bits, and the checkpoint keeps the precision
  ASSERT_EQ(train_cae(b2, d.images.data(), 16, 300, 1).status, TrainStatus::Completed);
  EXPECT_EQ(b.params, b2.params);
  save_checkpoint(tmp("bf16.h5"), b);
  EXPECT_EQ(load_checkpoint(tmp("bf16.h5")).config.precision, Precision::Bf16);
  EXPECT_EQ(CaeCodec(b).config().precision, Precision::Fp32) << "inference must run the FP32 products";
  save_checkpoint(tmp("fp32.h5"), f);
  EXPECT_EQ(load_checkpoint(tmp("fp32.h5")).config.precision, Precision::Fp32);
}

// An FP32 run's first bf16_epochs take BF16 products: the same bits as a BF16 run for those epochs,
// then the same bits as that run continued at FP32; a run resumed from the file inside the BF16
// stretch ends where the uninterrupted one does, and the file keeps the setting.
TEST(Training, Bf16EpochsRunBf16ProductsFirstThenFp32AndResumeExactly) {
  const CaeConfig c = few_frames_config();
  auto d = nntest::synthetic_dataset(2, 8, c.height, c.width);
  CaeConfig cb = c;
  cb.precision = Precision::Bf16;
  for (int threads : {1, 2}) {
    CaeCheckpoint h = fresh(c, 7, 4, 3e-3), r = fresh(c, 7, 4, 3e-3), b = fresh(cb, 7, 4, 3e-3), f = fresh(c, 7, 4, 3e-3);
    h.bf16_epochs = r.bf16_epochs = 2;
    ASSERT_EQ(train_cae(h, d.images.data(), 16, 4, threads).status, TrainStatus::Completed);
    ASSERT_EQ(train_cae(b, d.images.data(), 16, 2, threads).status, TrainStatus::Completed);
    ASSERT_EQ(train_cae(f, d.images.data(), 16, 2, threads).status, TrainStatus::Completed);
    for (int e : {0, 1}) {
      EXPECT_EQ(h.history[size_t(e)].train_loss, b.history[size_t(e)].train_loss) << "epoch " << e + 1;
      EXPECT_EQ(h.history[size_t(e)].holdout_loss, b.history[size_t(e)].holdout_loss) << "epoch " << e + 1;
      EXPECT_NE(h.history[size_t(e)].train_loss, f.history[size_t(e)].train_loss) << "epoch " << e + 1 << " ran FP32";
    }
    b.config.precision = Precision::Fp32;  // the BF16 run continued at FP32
    ASSERT_EQ(train_cae(b, d.images.data(), 16, 4, threads).status, TrainStatus::Completed);
    EXPECT_EQ(h.params, b.params) << threads << " thread(s)";
    EXPECT_EQ(h.adam_m, b.adam_m);
    // resumed from the file after epoch 1, inside the BF16 stretch
    ASSERT_EQ(train_cae(r, d.images.data(), 16, 1, threads).status, TrainStatus::Completed);
    save_checkpoint(tmp("bf16-epochs.h5"), r);
    CaeCheckpoint loaded = load_checkpoint(tmp("bf16-epochs.h5"));
    EXPECT_EQ(loaded.bf16_epochs, 2);
    EXPECT_EQ(loaded.config.precision, Precision::Fp32);
    ASSERT_EQ(train_cae(loaded, d.images.data(), 16, 4, threads).status, TrainStatus::Completed);
    EXPECT_EQ(loaded.params, h.params) << "resumed run differs, " << threads << " thread(s)";
  }
  CaeCheckpoint bad = fresh(c, 7, 4, 3e-3);
  bad.bf16_epochs = -1;
  EXPECT_THROW(train_cae(bad, d.images.data(), 16, 1, 1), std::invalid_argument);
}

TEST(Training, SameSeedAndThreadsIsBitIdenticalAndResumeContinuesExactly) {
  const CaeConfig c = tiny_config();
  auto d = nntest::synthetic_dataset(2, 10, c.height, c.width);
  for (int threads : {1, 2}) {
    CaeCheckpoint a = fresh(c, 11, 3, 1e-3), b = fresh(c, 11, 3, 1e-3), r = fresh(c, 11, 3, 1e-3);
    a.augment_hue = b.augment_hue = r.augment_hue = 0.5;  // the augmentation is seeded too
    a.object_weight = b.object_weight = r.object_weight = 2;  // and the weighted loss survives the file
    train_cae(a, d.images.data(), 20, 4, threads);
    train_cae(b, d.images.data(), 20, 4, threads);
    EXPECT_EQ(a.params, b.params) << threads << " thread(s)";
    // 2 epochs, through a checkpoint file, then 2 more
    train_cae(r, d.images.data(), 20, 2, threads);
    save_checkpoint(tmp("resume.h5"), r);
    CaeCheckpoint loaded = load_checkpoint(tmp("resume.h5"));
    train_cae(loaded, d.images.data(), 20, 4, threads);
    EXPECT_EQ(loaded.params, a.params) << "resumed run differs, " << threads << " thread(s)";
    EXPECT_EQ(loaded.epochs_done(), 4);
    EXPECT_EQ(loaded.history.back().train_loss, a.history.back().train_loss);
  }
  CaeCheckpoint other = fresh(c, 12, 3, 1e-3), a = fresh(c, 11, 3, 1e-3);
  train_cae(other, d.images.data(), 20, 1, 1);
  train_cae(a, d.images.data(), 20, 1, 1);
  EXPECT_NE(other.params, a.params);
  CaeCheckpoint weighted = fresh(c, 11, 3, 1e-3);
  weighted.object_weight = 4;
  train_cae(weighted, d.images.data(), 20, 1, 1);
  EXPECT_NE(weighted.params, a.params) << "the object weight does not reach the gradient";
}

TEST(Training, WindowsOfADatasetLargerThanTheBufferTrainLikeAllFramesInMemory) {
  // A dataset with more frames than ck.buffer_frames is read a window of sequences at a time.
  const CaeConfig c = tiny_config();
  auto d = nntest::synthetic_dataset(8, 10, c.height, c.width);  // 80 frames, sequences of 10
  const FramesInMemory by_sequence(d.images.data(), 80, c.height, c.width, 3, 10);
  // With room for every frame, the windows are the whole set in file order: the same model as
  // the frames handed over at once, however the frames are cut into sequences.
  CaeCheckpoint whole = fresh(c, 5, 4, 2e-3), cut = fresh(c, 5, 4, 2e-3);
  whole.augment_hue = cut.augment_hue = 0.5;
  train_cae(whole, d.images.data(), 80, 3, 1);
  train_cae(cut, by_sequence, 3, 2);
  EXPECT_EQ(whole.params, cut.params);
  // Windows of at most 25 frames (two sequences each): every training frame once per epoch, the
  // same bits on 1 and 2 threads and after a resume, and about the loss of training in memory.
  auto windowed = [&](int epochs, int threads, CaeCheckpoint ck) {
    long batches = 0;
    TrainHooks hooks;
    hooks.on_batch = [&](int, long, long total, double) { batches = total; };
    train_cae(ck, by_sequence, epochs, threads, hooks);
    EXPECT_EQ(batches, 4 * ((80 - 8) / 4 / 4 + 1)) << "four windows of about 18 training frames in batches of 4";
    return ck;
  };
  CaeCheckpoint w0 = fresh(c, 5, 4, 2e-3);
  w0.augment_hue = 0.5;
  w0.buffer_frames = 25;
  const CaeCheckpoint a = windowed(30, 1, w0), b = windowed(30, 2, w0);
  EXPECT_EQ(a.params, b.params);
  EXPECT_NE(a.params, whole.params);  // another order of the frames
  CaeCheckpoint half = windowed(15, 2, w0);
  save_checkpoint(tmp("windowed.h5"), half);
  CaeCheckpoint resumed = load_checkpoint(tmp("windowed.h5"));
  EXPECT_EQ(resumed.buffer_frames, 25);
  resumed = windowed(30, 1, resumed);
  EXPECT_EQ(resumed.params, a.params);
  CaeCheckpoint memory = fresh(c, 5, 4, 2e-3);
  memory.augment_hue = 0.5;
  train_cae(memory, d.images.data(), 80, 30, 1);
  const double lw = a.history.back().holdout_loss, lm = memory.history.back().holdout_loss;
  EXPECT_LT(lw, 0.5 * a.history.front().holdout_loss) << "windowed training does not learn";
  EXPECT_NEAR(lw, lm, 0.25 * lm) << "windowed " << lw << ", in memory " << lm;
}

TEST(Training, LearningRateStepsAfterItsEpochAndSurvivesTheCheckpoint) {
  const CaeConfig c = tiny_config();
  auto d = nntest::synthetic_dataset(2, 10, c.height, c.width);
  CaeCheckpoint ck = fresh(c, 11, 3, 1e-3);
  ck.lr_step_epoch = 2;
  ck.lr_step_factor = 0;  // a zero rate from the third epoch on leaves the weights where they are
  EXPECT_EQ(learning_rate(ck, 1), 1e-3);
  EXPECT_EQ(learning_rate(ck, 2), 0.0);
  train_cae(ck, d.images.data(), 20, 2, 1);
  const std::vector<float> after2 = ck.params;
  save_checkpoint(tmp("step.h5"), ck);
  CaeCheckpoint loaded = load_checkpoint(tmp("step.h5"));
  EXPECT_EQ(loaded.lr_step_epoch, 2);
  EXPECT_EQ(loaded.lr_step_factor, 0.0);
  train_cae(loaded, d.images.data(), 20, 3, 1);
  EXPECT_EQ(loaded.params, after2);
  ck.lr_step_factor = 1;  // no step: the third epoch moves them
  train_cae(ck, d.images.data(), 20, 3, 1);
  EXPECT_NE(ck.params, after2);
}

TEST(Training, CosineRateDecaysToZeroOverItsEpochsAndSurvivesTheCheckpoint) {
  const CaeConfig c = tiny_config();
  CaeCheckpoint ck = fresh(c, 11, 3, 1e-3);
  ck.lr_step_epoch = 2;  // ignored while the cosine is on
  ck.lr_step_factor = 0.2;
  ck.lr_cosine_epochs = 4;
  const double pi = std::acos(-1.0);
  for (int e = 0; e < 4; ++e) EXPECT_DOUBLE_EQ(learning_rate(ck, e), 1e-3 * 0.5 * (1 + std::cos(pi * (e + 0.5) / 4)));
  EXPECT_GT(learning_rate(ck, 0), 0.95e-3);
  for (int e = 1; e < 4; ++e) EXPECT_LT(learning_rate(ck, e), learning_rate(ck, e - 1));
  EXPECT_EQ(learning_rate(ck, 4), learning_rate(ck, 3));  // past the decay: the last epoch's rate
  EXPECT_EQ(learning_rate(ck, 40), learning_rate(ck, 3));
  EXPECT_GT(learning_rate(ck, 3), 0.0);
  save_checkpoint(tmp("cosine.h5"), ck);
  EXPECT_EQ(load_checkpoint(tmp("cosine.h5")).lr_cosine_epochs, 4);
  ck.lr_cosine_epochs = 0;  // the step again
  EXPECT_EQ(learning_rate(ck, 1), 1e-3);
  EXPECT_EQ(learning_rate(ck, 2), 1e-3 * ck.lr_step_factor);
}

// The warmup: step t of W takes t / W of the rate (PyTorch's LinearLR per step), so Adam's first
// step, which moves every weight with a gradient by the rate itself, moves none by more than
// lr / W; a run resumed inside the warmup through a checkpoint file continues exactly.
TEST(Training, WarmupRaisesTheRateStepByStepAndResumesInsideIt) {
  const CaeConfig c = tiny_config();
  auto d = nntest::synthetic_dataset(2, 10, c.height, c.width);  // 20 frames: 18 trained, 6 steps of 3 an epoch
  CaeCheckpoint ck = fresh(c, 11, 3, 1e-3);
  ck.lr_warmup_steps = 8;
  EXPECT_EQ(warmup_factor(ck, 1), 1.0 / 8);
  EXPECT_EQ(warmup_factor(ck, 6), 6.0 / 8);
  EXPECT_EQ(warmup_factor(ck, 8), 1.0);
  EXPECT_EQ(warmup_factor(ck, 1000), 1.0);
  CaeCheckpoint none = ck;
  none.lr_warmup_steps = 0;
  EXPECT_EQ(warmup_factor(none, 1), 1.0);

  auto largest_move = [&](CaeCheckpoint k) {  // of the first step alone: an epoch of one minibatch
    const std::vector<float> before = k.params;
    k.batch = 18;
    train_cae(k, d.images.data(), 20, 1, 1);
    EXPECT_EQ(k.adam_step, 1);
    double m = 0;
    for (size_t i = 0; i < before.size(); ++i) m = std::max(m, std::abs(double(k.params[i]) - double(before[i])));
    return m;
  };
  EXPECT_NEAR(largest_move(none), 1e-3, 1e-5);
  EXPECT_NEAR(largest_move(ck), 1e-3 / 8, 1e-6);

  CaeCheckpoint whole = ck;  // 3 epochs, 18 steps: the warmup ends inside the second epoch
  train_cae(whole, d.images.data(), 20, 3, 1);
  CaeCheckpoint part = ck;
  train_cae(part, d.images.data(), 20, 1, 1);  // 6 of the 8 warmup steps
  save_checkpoint(tmp("warmup.h5"), part);
  CaeCheckpoint resumed = load_checkpoint(tmp("warmup.h5"));
  EXPECT_EQ(resumed.lr_warmup_steps, 8);
  train_cae(resumed, d.images.data(), 20, 3, 1);
  EXPECT_EQ(resumed.params, whole.params);
  train_cae(none, d.images.data(), 20, 3, 1);
  EXPECT_NE(none.params, whole.params);
}

TEST(Training, NonFiniteLossStopsAndKeepsTheLastGoodState) {
  const CaeConfig c = tiny_config();
  auto d = nntest::synthetic_dataset(2, 6, c.height, c.width);
  CaeCheckpoint ck = fresh(c, 3, 4, 1e-3);
  ASSERT_EQ(train_cae(ck, d.images.data(), 12, 1, 1).status, TrainStatus::Completed);
  const auto good = ck.params;
  ck.lr = 1e30;  // the first step overflows the weights
  int saved = 0;
  TrainHooks hooks;
  hooks.on_epoch = [&](const CaeCheckpoint&) { ++saved; };
  auto res = train_cae(ck, d.images.data(), 12, 5, 1, hooks);
  EXPECT_EQ(res.status, TrainStatus::NonFiniteLoss);
  EXPECT_NE(res.message.find("epoch 2"), std::string::npos) << res.message;
  EXPECT_EQ(ck.epochs_done(), 1);
  EXPECT_EQ(ck.params, good);
  EXPECT_EQ(saved, 0);
}

TEST(Training, RefusesAnotherDatasetOnResume) {
  const CaeConfig c = tiny_config();
  auto d = nntest::synthetic_dataset(2, 6, c.height, c.width);
  CaeCheckpoint ck = fresh(c, 3, 4, 1e-3);
  train_cae(ck, d.images.data(), 12, 1, 1);
  EXPECT_THROW(train_cae(ck, d.images.data(), 6, 2, 1), std::invalid_argument);
}

TEST(Checkpoint, RoundTripKeepsEverything) {
  const CaeConfig c = tiny_config();
  auto d = nntest::synthetic_dataset(1, 6, c.height, c.width);
  CaeCheckpoint ck = fresh(c, 9, 2, 2e-3);
  ck.dataset = tmp("synthetic.h5");
  ck.object_weight = 3;
  train_cae(ck, d.images.data(), 6, 2, 1);
  save_checkpoint(tmp("rt.h5"), ck);
  CaeCheckpoint b = load_checkpoint(tmp("rt.h5"));
  EXPECT_EQ(b.params, ck.params);
  EXPECT_EQ(b.adam_m, ck.adam_m);
  EXPECT_EQ(b.adam_v, ck.adam_v);
  EXPECT_EQ(b.adam_step, ck.adam_step);
  EXPECT_EQ(b.config.conv_channels, c.conv_channels);
  EXPECT_EQ(b.config.features, c.features);
  EXPECT_EQ(b.seed, 9u);
  EXPECT_EQ(b.lr, 2e-3);
  EXPECT_EQ(b.object_weight, 3);
  EXPECT_EQ(b.dataset, tmp("synthetic.h5"));  // recorded relative to rt.h5, found from there
  ASSERT_EQ(b.history.size(), 2u);
  EXPECT_EQ(b.history[1].train_loss, ck.history[1].train_loss);
  // the weights sit where the README says, row-major [Cout, k, k, Cin]
  H5::H5File f = h5::open_read(tmp("rt.h5"));
  EXPECT_EQ(h5::shape_of(f, "encoder/conv0/weight"), (h5::Shape{3, 4, 4, 3}));
  EXPECT_EQ(h5::shape_of(f, "decoder/deconv1/weight"), (h5::Shape{3, 4, 4, 3}));
  EXPECT_EQ(h5::shape_of(f, "encoder/fc0/weight"), (h5::Shape{7, 3 * 4 * 5}));
  EXPECT_EQ(h5::read<float>(f, "encoder/conv0/weight")[1], ck.params[1]);
}

TEST(Checkpoint, RefusesOtherVersionsTruncatedFilesAndWrongShapes) {
  const CaeConfig c = tiny_config();
  CaeCheckpoint ck = fresh(c, 1, 2, 1e-3);
  save_checkpoint(tmp("ok.h5"), ck);
  auto expect_refusal = [](const std::string& path, const std::string& needle) {
    try {
      load_checkpoint(path);
      ADD_FAILURE() << path << " accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  {  // another version
    fs::copy_file(tmp("ok.h5"), tmp("v2.h5"), fs::copy_options::overwrite_existing);
    H5::H5File f(tmp("v2.h5"), H5F_ACC_RDWR);
    f.removeAttr("format_version");
    h5::set_attr(f, "format_version", 2);
  }
  expect_refusal(tmp("v2.h5"), "version");
  {  // truncated to half its size
    std::ifstream in(tmp("ok.h5"), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream out(tmp("half.h5"), std::ios::binary);
    out.write(bytes.data(), long(bytes.size() / 2));
  }
  expect_refusal(tmp("half.h5"), "half.h5");
  {  // a weight whose shape disagrees with the attributes
    fs::copy_file(tmp("ok.h5"), tmp("shape.h5"), fs::copy_options::overwrite_existing);
    H5::H5File f(tmp("shape.h5"), H5F_ACC_RDWR);
    H5::Group g = f.openGroup("encoder");
    g.unlink("conv0/weight");
    std::vector<float> w(10, 0.f);
    H5::Group conv = g.openGroup("conv0");
    h5::write(conv, "weight", w.data(), {10});
  }
  expect_refusal(tmp("shape.h5"), "conv0/weight has shape [10]");
  {  // a precision this version does not know
    fs::copy_file(tmp("ok.h5"), tmp("fp16.h5"), fs::copy_options::overwrite_existing);
    H5::H5File f(tmp("fp16.h5"), H5F_ACC_RDWR);
    H5::Group t = f.openGroup("training");
    t.removeAttr("precision");
    h5::set_attr(t, "precision", std::string("fp16"));
  }
  expect_refusal(tmp("fp16.h5"), "fp16.h5: /training attribute precision 'fp16' is not fp32 or bf16");
  expect_refusal(tmp("missing.h5"), "missing.h5");
}

TEST(Codec, EncodesAndDecodesLikeTheModel) {
  const CaeConfig c = tiny_config();
  auto d = nntest::synthetic_dataset(1, 5, c.height, c.width);
  CaeCheckpoint ck = fresh(c, 4, 2, 1e-3);
  CaeCodec codec(ck);
  auto f = codec.encode(d.images.data(), 5, 2);
  ASSERT_EQ(f.size(), size_t(5 * c.features));
  for (float v : f) EXPECT_LE(std::abs(v), 1.f);  // tanh outputs
  Cae<float> m(c);
  auto x = frames_float(d);
  Cae<float>::Workspace ws;
  std::vector<float> ref(f.size()), frames(x.size());
  m.encode(ck.params.data(), x.data(), 5, ws, ref.data());
  for (size_t i = 0; i < f.size(); ++i) EXPECT_NEAR(f[i], ref[i], 1e-6);
  auto y = codec.decode(f.data(), 5);
  auto y8 = codec.decode_u8(f.data(), 5);
  m.decode(ck.params.data(), ref.data(), 5, ws, frames.data());
  for (size_t i = 0; i < y.size(); ++i) {
    EXPECT_NEAR(y[i], frames[i], 1e-6);
    EXPECT_EQ(y8[i], uint8_t(std::lround(y[i] * 255)));
  }
  // decode_u8 works 512 frames at a time: over more frames than that, on 2 threads, the same bytes
  // as the floats of all frames at once
  std::vector<float> many(1100 * size_t(c.features));
  for (size_t i = 0; i < many.size(); ++i) many[i] = std::sin(0.37f * float(i));
  const auto all = codec.decode(many.data(), 1100, 2);
  const auto bytes = codec.decode_u8(many.data(), 1100, 2);
  ASSERT_EQ(bytes.size(), all.size());
  for (size_t i = 0; i < all.size(); ++i)
    ASSERT_EQ(bytes[i], uint8_t(std::lround(std::clamp(all[i], 0.0f, 1.0f) * 255.0f))) << i;
  EXPECT_THROW(check_frame_shape(c, 13, 16, 3, "x.h5"), std::invalid_argument);
}

TEST(Codec, EncodesAStreamedSourceToTheSameBitsAsAllFramesAtOnce) {
  CaeConfig c = tiny_config();
  CaeCheckpoint ck = fresh(c, 3, 4, 1e-3);
  const CaeCodec codec(ck);
  const long M = CaeCodec::kEncodeWindow + 300;  // a window and a part, sequences cut by the windows
  std::vector<uint8_t> frames(size_t(M) * codec.frame_size());
  std::mt19937 rng(1);
  for (auto& v : frames) v = uint8_t(rng() & 0xff);
  const FramesInMemory src(frames.data(), M, c.height, c.width, c.channels, 144);
  EXPECT_EQ(codec.encode(src, 2), codec.encode(frames.data(), M, 1));
}

TEST(Features, ScaleAndUnscaleInvertEachOther) {
  const float x[] = {0.2f, -3.f, 5.f, 0.6f, -1.f, 5.f, -0.2f, 1.f, 5.f};  // (3, 3); last column constant
  std::vector<float> mn, mx, s(9), back(9);
  min_max(x, 3, 3, mn, mx);
  EXPECT_EQ(mn, (std::vector<float>{-0.2f, -3.f, 5.f}));
  EXPECT_EQ(mx, (std::vector<float>{0.6f, 1.f, 5.f}));
  scale(x, 3, 3, mn.data(), mx.data(), kJointRange, s.data());
  EXPECT_NEAR(s[0], 0.0f, 1e-6);  // -0.8 + 1.6 * (0.2 + 0.2) / 0.8
  EXPECT_FLOAT_EQ(s[6], -0.8f);   // the minimum
  EXPECT_FLOAT_EQ(s[3], 0.8f);    // the maximum
  EXPECT_FLOAT_EQ(s[2], 0.0f);    // constant dimension -> (lo + hi) / 2
  unscale(s.data(), 3, 3, mn.data(), mx.data(), kJointRange, back.data());
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(back[i], x[i], 1e-6) << i;
  EXPECT_THROW(min_max(x, 0, 3, mn, mx), std::invalid_argument);
}

TEST(Augment, HueRotationKeepsGreysAndTurnsSaturatedColours) {
  // pixels: grey, the table's beige, pure red, a saturated orange
  std::vector<float> px = {0.5f, 0.5f, 0.5f, 0.8f, 0.74f, 0.62f, 1.f, 0.f, 0.f, 0.9f, 0.5f, 0.1f};
  std::vector<float> same = px;
  rotate_hue(same.data(), 4, 0.0);
  for (size_t i = 0; i < px.size(); ++i) EXPECT_NEAR(same[i], px[i], 1e-6);
  std::vector<float> q = px;
  rotate_hue(q.data(), 4, 2 * M_PI / 3);  // a third of a turn: red -> green
  for (int i = 0; i < 6; ++i) EXPECT_EQ(q[i], px[i]) << "grey or table changed at " << i;
  EXPECT_NEAR(q[6], 0.f, 1e-6);
  EXPECT_NEAR(q[7], 1.f, 1e-6);
  EXPECT_NEAR(q[8], 0.f, 1e-6);
  EXPECT_NEAR(q[9] + q[10] + q[11], px[9] + px[10] + px[11], 1e-5);  // the rotation keeps r + g + b
  EXPECT_NEAR(q[10], 0.9f, 1e-5);  // orange (r, g, b) -> (b, r, g)
}

TEST(Augment, ObjectWeightsCountToolsAndObjectsOnly) {
  // grey, the table's beige (saturation 0.225), pure red, a half-saturated pixel (s = 0.35: w = 0.5)
  std::vector<float> px = {0.5f, 0.5f, 0.5f, 0.8f, 0.74f, 0.62f, 1.f, 0.f, 0.f, 0.8f, 0.52f, 0.52f};
  std::vector<float> w(px.size());
  object_weights(px.data(), 4, 4.0, w.data());
  const float expect[4] = {1.f, 1.f, 5.f, 3.f};
  for (int i = 0; i < 4; ++i)
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(w[3 * i + ch], expect[i], 1e-5) << "pixel " << i;
}

// generate --dataset's measure: how far the object's centroid moved between two frames.
TEST(Quality, ObjectCentroidShiftsFindMovedLostAndRecolouredObjects) {
  const int H = 16, W = 16, K = 4;
  const long fs = long(H) * W * 3;
  const Rgb table{200, 180, 150}, red{220, 30, 30}, orange{220, 120, 30};
  std::vector<uint8_t> recorded(size_t(K) * fs), other(size_t(K) * fs), colour(size_t(K) * fs);
  auto fill = [&](std::vector<uint8_t>& f, int k, Rgb c, int x0, int y0, int side) {
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        const bool in = side > 0 && x >= x0 && x < x0 + side && y >= y0 && y < y0 + side;
        for (int ch = 0; ch < 3; ++ch) f[size_t(k * fs + (y * W + x) * 3 + ch)] = in ? c[ch] : table[ch];
      }
  };
  fill(recorded, 0, red, 4, 4, 3), fill(other, 0, red, 7, 4, 3);     // moved 3 px right
  fill(recorded, 1, red, 0, 0, 0), fill(other, 1, red, 7, 4, 3);     // not in the recording
  fill(recorded, 2, red, 4, 4, 3), fill(other, 2, red, 0, 0, 0);     // lost
  fill(recorded, 3, red, 4, 4, 3), fill(other, 3, orange, 8, 4, 3);  // redrawn orange, 4 px right
  for (int k = 0; k < K; ++k) fill(colour, k, orange, 4, 4, 3);      // where the decoder draws it orange
  const std::vector<std::vector<Rgb>> scenes(K, {table, {128, 128, 128}, red});
  const std::vector<double> d = object_centroid_shifts(recorded.data(), other.data(), K, H, W, scenes, 3);
  EXPECT_NEAR(d[0], 3.0, 1e-12);
  EXPECT_TRUE(std::isnan(d[1]));
  EXPECT_TRUE(std::isinf(d[2]));
  EXPECT_TRUE(std::isinf(d[3]));  // by its true colour the orange object is lost
  const std::vector<double> c = object_centroid_shifts(recorded.data(), other.data(), K, H, W, scenes, 3, colour.data());
  EXPECT_NEAR(c[3], 4.0, 1e-12);  // by the colour the decoder gives it, it moved 4 px
  EXPECT_THROW(object_centroid_shifts(recorded.data(), other.data(), K, H, W, {}, 3), std::invalid_argument);
}
