// Tests of `cslens train-cae`, `encode` and `decode` on synthetic frames: the whole pipeline,
// resume, refusals (frame shape, run options on resume, damaged checkpoints), the NaN stop that
// keeps the last good checkpoint, and numpy reproducing the encoding from the README's description.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/dataset.hpp"
#include "core/h5.hpp"
#include "nn/gemm.hpp"
#include "nn_synthetic.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace cslens;

namespace {

struct CmdResult {
  int code;
  std::string out;
};

CmdResult sh(const std::string& cmd) {
  CmdResult r{0, ""};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf;
  while (fgets(buf.data(), int(buf.size()), p)) r.out += buf.data();
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string cli() { return std::string(CSLENS_CLI); }

size_t occurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

class CaeCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = cslens_test::process_temp_dir("nn-cli").string();
    write_dataset(path("world.h5"), nntest::synthetic_dataset(2, 12, 48, 64));
    write_dataset(path("small.h5"), nntest::synthetic_dataset(1, 4, 40, 64));
    const CmdResult r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("cae.h5") +
                     " --epochs 2 --threads 2 --quiet --json");
    ASSERT_EQ(r.code, 0) << r.out;
    ASSERT_NE(r.out.find("\"epochs\":2"), std::string::npos) << r.out;
  }
  static std::string path(const std::string& name) { return dir_ + "/" + name; }
  static std::string dir_;
};
std::string CaeCli::dir_;

}  // namespace

TEST_F(CaeCli, ResumeContinuesAndRefusesAnotherSeed) {
  fs::copy_file(path("cae.h5"), path("resume.h5"), fs::copy_options::overwrite_existing);
  CmdResult r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("resume.h5") +
             " --epochs 3 --resume --quiet --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"epochs\":3"), std::string::npos) << r.out;
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("resume.h5") +
         " --epochs 4 --resume --seed 99 --quiet");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--seed 99 differs"), std::string::npos) << r.out;
}

// --precision bf16: recorded in the checkpoint, kept on resume, another precision on resume refused
// by name, an unknown one refused before anything is written; the model still encodes.
TEST_F(CaeCli, Bf16PrecisionIsRecordedKeptOnResumeAndChecked) {
  const std::string out = path("bf16.h5");
  CmdResult r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + out +
                   " --epochs 1 --threads 2 --precision bf16 --quiet --json");
  ASSERT_EQ(r.code, 0) << r.out;
  {
    H5::H5File f(out, H5F_ACC_RDONLY);
    EXPECT_EQ(h5::attr_string(h5::open_group(f, "training"), "precision"), "bf16");
  }
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + out + " --epochs 2 --resume --quiet --json");
  ASSERT_EQ(r.code, 0) << r.out;
  {
    H5::H5File f(out, H5F_ACC_RDONLY);
    EXPECT_EQ(h5::attr_string(h5::open_group(f, "training"), "precision"), "bf16") << "resume lost the precision";
  }
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + out +
         " --epochs 3 --resume --precision fp32 --quiet");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("--precision fp32 differs from the checkpoint's bf16"), std::string::npos) << r.out;
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("fp16.h5") +
         " --epochs 1 --precision fp16 --quiet");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--precision"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("fp16.h5")));
  {
    H5::H5File f(path("cae.h5"), H5F_ACC_RDONLY);  // the default run
    EXPECT_EQ(h5::attr_string(h5::open_group(f, "training"), "precision"), "fp32");
  }
  // --precision auto on resume means what auto picks on this CPU: the checkpoint's bf16 where it has AVX-512 BF16
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + out + " --epochs 3 --resume --precision auto --quiet");
  if (nn::auto_precision() == nn::Precision::Bf16) EXPECT_EQ(r.code, 0) << r.out;
  else EXPECT_NE(r.out.find("--precision fp32 differs from the checkpoint's bf16"), std::string::npos) << r.out;
  r = sh(cli() + " encode --cae " + out + " --dataset " + path("world.h5") + " --out " + path("bf16-features.h5"));
  EXPECT_EQ(r.code, 0) << r.out;
}

// --bf16-epochs: announced, recorded in the checkpoint (the model stays fp32), kept on resume, a
// negative count refused before anything is written.
TEST_F(CaeCli, Bf16EpochsAreAnnouncedRecordedAndKeptOnResume) {
  const std::string out = path("bf16-epochs.h5");
  fs::remove(out);
  CmdResult r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + out +
                   " --epochs 1 --bf16-epochs 1 --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("bf16 products for the first 1 epochs"), std::string::npos) << r.out;
  auto attrs = [&] {
    H5::H5File f(out, H5F_ACC_RDONLY);
    const H5::Group t = h5::open_group(f, "training");
    return std::pair{h5::attr_int(t, "bf16_epochs"), h5::attr_string(t, "precision")};
  };
  EXPECT_EQ(attrs(), (std::pair<int64_t, std::string>{1, "fp32"}));
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + out + " --epochs 2 --resume --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(attrs().first, 1) << "resume lost the setting";
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("neg.h5") + " --epochs 1 --bf16-epochs -2 --quiet");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--bf16-epochs"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("neg.h5")));
}

TEST_F(CaeCli, FramesBeyondTheBufferAreReadInWindowsAndTheWindowsSurviveTheCheckpoint) {
  // 24 frames in two sequences, a buffer of 12: one sequence in memory at a time.
  const std::string train = cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("win.h5") +
                            " --threads 2 --buffer-frames 12";
  fs::remove(path("win.h5"));
  CmdResult r = sh(train + " --epochs 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("read in windows of 12 frames"), std::string::npos) << r.out;
  r = sh(train + " --epochs 2 --resume --quiet");  // the stored window carries on
  ASSERT_EQ(r.code, 0) << r.out;
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("win.h5") +
         " --epochs 3 --resume --buffer-frames 100 --quiet");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--buffer-frames 100 differs from the checkpoint's 12"), std::string::npos) << r.out;
  // A buffer that holds every frame either way changes nothing, so a resume may name another one.
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("resume_big.h5") +
         " --epochs 1 --buffer-frames 1000 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("resume_big.h5") +
         " --epochs 2 --resume --buffer-frames 24 --quiet");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST_F(CaeCli, NanStopsTrainingAndKeepsTheLastGoodCheckpoint) {
  // minibatches of 8: the first step at lr 1e30 blows the weights up, the second sees NaN
  CmdResult r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("nan.h5") +
                   " --epochs 1 --batch 8 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string before = bytes_of(path("nan.h5"));
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("nan.h5") +
         " --epochs 5 --resume --lr 1e30 --quiet");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("NaN at epoch 2, minibatch 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("keeps the last good checkpoint (epoch 1)"), std::string::npos) << r.out;
  EXPECT_TRUE(bytes_of(path("nan.h5")) == before) << "the last good checkpoint was rewritten";
}

// A rate that rises without bound (lr 1e6 after 30 warmup steps) blows up some epochs in; the last
// good epoch is written even when --checkpoint-every had not come to it.
TEST_F(CaeCli, NanWritesTheLastGoodEpochThatCheckpointEveryHadNotSaved) {
  const CmdResult r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("nan5.h5") +
                         " --epochs 40 --batch 8 --lr 1e6 --lr-warmup-steps 30 --checkpoint-every 5 --quiet");
  EXPECT_EQ(r.code, 1) << r.out;
  const size_t at = r.out.find("keeps the last good checkpoint (epoch ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const int good = std::stoi(r.out.substr(at + 38));
  EXPECT_GT(good, 0) << r.out;
  H5::H5File f = h5::open_read(path("nan5.h5"));
  EXPECT_EQ(long(h5::read<double>(f, "history/train_loss").size()), good) << r.out;
}

TEST_F(CaeCli, RefusesFramesOfAnotherShape) {
  CmdResult r = sh(cli() + " train-cae --dataset " + path("small.h5") + " --out " + path("never.h5") + " --epochs 1 --quiet");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("frames are 40x64x3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("expects 48x64x3"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("never.h5")));
  r = sh(cli() + " encode --cae " + path("cae.h5") + " --dataset " + path("small.h5") + " --out " + path("never.h5"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("40x64x3"), std::string::npos) << r.out;
}

// The inputs' older spellings stay accepted for one version, hidden from the help (CHANGELOG.md).
TEST_F(CaeCli, OldInputFlagsStillWorkAndNewOnesAreRequired) {
  CmdResult r = sh(cli() + " encode --cae " + path("cae.h5") + " --data " + path("small.h5") + " --out " + path("never.h5"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("40x64x3"), std::string::npos) << r.out;  // --data was read as the dataset
  r = sh(cli() + " encode --cae " + path("cae.h5") + " --out " + path("never.h5"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--dataset is required"), std::string::npos) << r.out;
  r = sh(cli() + " train-cae --out " + path("never.h5"));
  EXPECT_NE(r.out.find("--dataset is required"), std::string::npos) << r.out;
  r = sh(cli() + " encode --help");
  EXPECT_NE(r.out.find("--dataset"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("--data "), std::string::npos) << r.out;
  r = sh(cli() + " recognize --help");
  EXPECT_NE(r.out.find("--features"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("--eval"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("never.h5")));
}

TEST_F(CaeCli, RefusesDamagedCheckpoints) {
  const std::string all = bytes_of(path("cae.h5"));
  std::ofstream(path("cut.h5"), std::ios::binary).write(all.data(), long(all.size() / 3));
  CmdResult r = sh(cli() + " encode --cae " + path("cut.h5") + " --dataset " + path("world.h5") + " --out " + path("f.h5"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("cut.h5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("error"), std::string::npos) << r.out;
  r = sh(cli() + " encode --cae " + path("world.h5") + " --dataset " + path("world.h5") + " --out " + path("f.h5"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("expected format cslens-cae"), std::string::npos) << r.out;
}

TEST_F(CaeCli, EncodeDecodeAndNumpyReproducesTheEncoding) {
  CmdResult r = sh(cli() + " encode --cae " + path("cae.h5") + " --dataset " + path("world.h5") + " --out " +
             path("features.h5") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  {
    H5::H5File f = h5::open_read(path("features.h5"));
    h5::check_format(f, "features.h5", "cslens-features", 1);
    EXPECT_EQ(h5::shape_of(f, "features"), (h5::Shape{2, 12, 20}));
    EXPECT_EQ(h5::shape_of(f, "joints"), (h5::Shape{2, 12, 6}));
    auto fmin = h5::read<float>(f, "bounds/features_min"), fmax = h5::read<float>(f, "bounds/features_max");
    auto feats = h5::read<float>(f, "features");
    for (size_t i = 0; i < feats.size(); ++i) {
      ASSERT_GE(feats[i], fmin[i % 20]);
      ASSERT_LE(feats[i], fmax[i % 20]);
    }
    EXPECT_EQ(h5::attr_double(f, "joint_range_lo"), -0.8);
  }
  r = sh(cli() + " encode --cae " + path("cae.h5") + " --dataset " + path("world.h5") + " --out " +
         path("features_b.h5") + " --bounds " + path("features.h5") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"bounds_from\":\"" + path("features.h5")), std::string::npos) << r.out;
  r = sh(cli() + " decode --cae " + path("cae.h5") + " --features " + path("features.h5") + " --out " +
         path("frames.h5") + " --compare " + path("world.h5") + " --grid " + path("grid.png") + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"psnr_db\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"ball\":{\"lost_frames\""), std::string::npos) << r.out;  // the disc of sequence 0
  EXPECT_TRUE(fs::file_size(path("grid.png")) > 100);
  {
    H5::H5File f = h5::open_read(path("frames.h5"));
    EXPECT_EQ(h5::shape_of(f, "images"), (h5::Shape{2, 12, 48, 64, 3}));
  }
  // numpy + h5py, following the README's description of the checkpoint
  std::string py;
  for (std::string cand : {std::string(CSLENS_PYTHON), std::string("/usr/bin/python3")})
    if (!cand.empty() && sh(cand + " -c 'import numpy, h5py'").code == 0) {
      py = cand;
      break;
    }
  if (py.empty()) GTEST_SKIP() << "no python3 with numpy and h5py";
  r = sh(py + " " + CSLENS_SOURCE_DIR + "/tests/nn_numpy_encode.py " + path("cae.h5") + " " + path("world.h5") + " " +
         path("features.h5") + " " + path("frames.h5") + " " + CSLENS_SOURCE_DIR + "/README.md");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("README snippet"), std::string::npos) << r.out;
}

TEST_F(CaeCli, ExtraDatasetsJoinTheTrainingFramesAndAreShapeChecked) {
  CmdResult r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --extra " + path("world.h5") + " --out " +
                   path("extra.h5") + " --epochs 1 --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("on 48 frames of " + path("world.h5") + " + " + path("world.h5")), std::string::npos) << r.out;
  r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --extra " + path("small.h5") + " --out " +
         path("never.h5") + " --epochs 1 --quiet");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find(path("small.h5")), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("frames are 40x64x3"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("never.h5")));
}

TEST_F(CaeCli, APipedLogHasOneLinePerEpoch) {
  // Into a pipe (as a reproduce log), the per-epoch bar prints its finishing line only.
  const CmdResult r = sh(cli() + " train-cae --dataset " + path("world.h5") + " --out " + path("log.h5") +
                         " --epochs 3 --batch 4 --threads 2");
  ASSERT_EQ(r.code, 0) << r.out;
  int epoch_lines = 0, done_lines = 0;
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("epoch ", 0) == 0) ++epoch_lines;
    if (line.find(" done: ") != std::string::npos) ++done_lines;
  }
  EXPECT_EQ(epoch_lines, 3) << r.out;
  EXPECT_EQ(done_lines, 3) << r.out;
  EXPECT_EQ(r.out.find('\r'), std::string::npos) << "no in-place redraws in a pipe";
}

// The warmup is announced, recorded and kept on resume. A CAE that has collapsed onto the mean frame
// (here: a rate that saturates its code at once) is named in a warning, once, and in the JSON
// summary, or by default trained again from its initial weights with a warmup; one that learns is
// not. A small CAE on 120 frames, 6 of them held out.
TEST_F(CaeCli, WarmupIsRecordedAndACollapseOntoTheMeanFrameIsNamed) {
  write_dataset(path("learn.h5"), nntest::synthetic_dataset(4, 30, 48, 64));
  const std::string small = " --dataset " + path("learn.h5") + " --conv-channels 8,16,32 --hidden 64 --features 8 --batch 8 --augment-hue 0 --threads 2";
  const std::string out = path("warmup.h5");
  fs::remove(out);
  CmdResult r = sh(cli() + " train-cae" + small + " --out " + out + " --epochs 1 --lr 3e-3 --lr-warmup-steps 20");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("after a warmup of 20 steps"), std::string::npos) << r.out;
  auto warmup = [](const std::string& file) {
    H5::H5File f(file, H5F_ACC_RDONLY);
    return h5::attr_int(h5::open_group(f, "training"), "lr_warmup_steps");
  };
  EXPECT_EQ(warmup(out), 20);
  r = sh(cli() + " train-cae --dataset " + path("learn.h5") + " --out " + out + " --epochs 40 --resume --quiet --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(warmup(out), 20) << "resume lost the setting";
  EXPECT_NE(r.out.find("\"learnt_only_the_mean_frame\":false"), std::string::npos) << r.out;  // 600 steps: 0.4 of it
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;

  fs::remove(path("collapse.h5"));
  r = sh(cli() + " train-cae" + small + " --out " + path("collapse.h5") + " --epochs 20 --lr 0.05 --collapse-warmup 0");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(occurrences(r.out, "warning: after epoch "), 1u) << r.out;
  EXPECT_NE(r.out.find("--lr-warmup-steps (now 0)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the CAE has collapsed"), std::string::npos) << r.out;  // again in the last line
  r = sh(cli() + " train-cae --dataset " + path("learn.h5") + " --out " + path("collapse.h5") + " --epochs 21 --resume --quiet --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"learnt_only_the_mean_frame\":true"), std::string::npos) << r.out;

  // By default a new run that collapses starts again, once, from its initial weights with a warmup.
  fs::remove(path("restart.h5"));
  r = sh(cli() + " train-cae" + small + " --out " + path("restart.h5") + " --epochs 20 --lr 0.05 --collapse-warmup 30 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(occurrences(r.out, "starting again from the same initial weights with a warmup of 30 steps"), 1u) << r.out;
  EXPECT_NE(r.out.find("\"restarted_after_collapse\":true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"epochs\":20"), std::string::npos) << r.out;
  EXPECT_EQ(warmup(path("restart.h5")), 30);
  H5::H5File f(path("restart.h5"), H5F_ACC_RDONLY);
  EXPECT_EQ(h5::read<double>(f, "history/seconds").size(), 20u) << "the new run's epochs only";
}

// --holdout-every N measures the held-out loss after every N-th epoch, the last, and the first 200
// steps after the warmup (the collapse test), and changes nothing else: the weights, Adam's state
// and the training losses are those of a run that measures it after every epoch.
TEST_F(CaeCli, HoldoutEveryMeasuresOnlyItsEpochsAndChangesNothingElse) {
  write_dataset(path("every.h5"), nntest::synthetic_dataset(4, 30, 48, 64));
  // 114 training frames in minibatches of 2: 57 steps an epoch, so step 200 falls in epoch 4. This
  // small CAE is still near the mean frame then, and a restart would change the epochs measured.
  const std::string run = cli() + " train-cae --dataset " + path("every.h5") +
                          " --conv-channels 8,16,32 --hidden 64 --features 8 --batch 2 --augment-hue 0 --threads 2 "
                          "--epochs 7 --collapse-warmup 0 --quiet --out ";
  fs::remove(path("every1.h5"));
  fs::remove(path("every3.h5"));
  CmdResult r = sh(run + path("every1.h5") + " --holdout-every 1");
  ASSERT_EQ(r.code, 0) << r.out;
  r = sh(run + path("every3.h5") + " --holdout-every 3 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("\"holdout_loss\":null"), std::string::npos) << "the last epoch is always measured: " << r.out;
  H5::H5File a(path("every1.h5"), H5F_ACC_RDONLY), b(path("every3.h5"), H5F_ACC_RDONLY);
  for (const char* name : {"encoder/conv0/weight", "decoder/deconv2/weight", "training/adam_m", "training/adam_v"})
    EXPECT_EQ(h5::read<float>(a, name), h5::read<float>(b, name)) << name;
  EXPECT_EQ(h5::read<double>(a, "history/train_loss"), h5::read<double>(b, "history/train_loss"));
  const std::vector<double> every = h5::read<double>(a, "history/holdout_loss"), some = h5::read<double>(b, "history/holdout_loss");
  ASSERT_EQ(every.size(), 7u);
  ASSERT_EQ(some.size(), 7u);
  for (int e = 1; e <= 7; ++e) {
    const bool measured = e == 3 || e == 4 || e == 6 || e == 7;  // every 3rd, step 200 (collapse test), the last
    EXPECT_FALSE(std::isnan(every[size_t(e - 1)])) << "epoch " << e;
    if (measured)
      EXPECT_EQ(some[size_t(e - 1)], every[size_t(e - 1)]) << "epoch " << e;
    else
      EXPECT_TRUE(std::isnan(some[size_t(e - 1)])) << "epoch " << e << " was measured: " << some[size_t(e - 1)];
  }
  r = sh(cli() + " train-cae --dataset " + path("every.h5") + " --out " + path("every3.h5") + " --holdout-every 0");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--holdout-every"), std::string::npos) << r.out;
}
