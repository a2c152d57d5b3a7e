// kill -9 at random points, then resume: the result is bit for bit that of a run never interrupted.
// Training (MTRNN and CAE) and `reproduce` are killed at seeded random moments, resumed with the
// same command until it finishes, and compared with an uninterrupted run: the MTRNN checkpoint byte
// for byte, the CAE's weights and optimiser state exactly (its history records wall-clock seconds),
// and the end-to-end run's models, recognised Cs(0) and generated sequences exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "cli_test_util.hpp"
#include "core/dataset.hpp"
#include "core/h5.hpp"
#include "mtrnn/checkpoint.hpp"
#include "mtrnn_test_util.hpp"
#include "nn/checkpoint.hpp"
#include "nn_synthetic.hpp"

namespace fs = std::filesystem;
using cli_test::Result;
using cli_test::run;
using cli_test::slurp;
using mtrnn_test::tmp;

namespace {

std::string cli() { return CSLENS_CLI; }

// Starts `cmd`, sends it SIGKILL after `seconds` (if still running); true when it was killed.
bool killed_after(const std::string& cmd, double seconds) {
  const Result r = run("bash -c '" + cmd + " > /dev/null 2>&1 & p=$!; sleep " + std::to_string(seconds) +
                       "; kill -9 $p 2> /dev/null; wait $p; echo status=$?'");
  return r.out.find("status=137") != std::string::npos;
}

// Runs `cmd` to its end with kills at seeded random moments in [lo, hi] seconds, then once without;
// returns the number of kills that landed.
int run_with_kills(const std::string& cmd, double lo, double hi, uint64_t seed, int max_kills) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> delay(lo, hi);
  int kills = 0;
  for (int i = 0; i < max_kills; ++i) {
    if (!killed_after(cmd, delay(rng))) break;
    ++kills;
  }
  const Result last = run(cmd);
  EXPECT_EQ(last.code, 0) << cmd << "\n" << last.out;
  std::printf("%d kill(s) -9, then resumed to the end\n", kills);
  return kills;
}

template <class T>
std::vector<T> array(const std::string& file, const std::string& name) {
  H5::H5File f = cslens::h5::open_read(file);
  return cslens::h5::read<T>(f, name);
}

}  // namespace

// 20,000 iterations: about a second on two threads, long enough for the kills at 0.05 to 0.6 s to land.
TEST(KillAndResume, MtrnnTrainingIsBitIdenticalToAnUninterruptedRun) {
  mtrnn_test::SyntheticFeatures sf;
  const std::string features = tmp("kill_features.h5"), ref = tmp("kill_ref.h5"), out = tmp("kill_model.h5");
  sf.write(features);
  fs::remove(out);
  const std::string train = cli() + " train-mtrnn --features " + features +
                            " --cf 12 --cs 3 --iterations 20000 --checkpoint-every 200 --quiet --threads 2 --out ";
  ASSERT_EQ(run(train + ref).code, 0);
  const int kills = run_with_kills(train + out + " --resume", 0.05, 0.6, 17, 6);
  EXPECT_GE(kills, 2) << "the run ended before it could be killed twice; lengthen it";
  EXPECT_EQ(slurp(out), slurp(ref)) << "a killed and resumed model differs from the uninterrupted one (" << kills << " kills)";
  EXPECT_EQ(cslens::mtrnn::load_checkpoint(out).iteration, 20000);
}

TEST(KillAndResume, CaeTrainingIsBitIdenticalToAnUninterruptedRun) {
  const std::string data = tmp("kill_frames.h5"), ref = tmp("kill_cae_ref.h5"), out = tmp("kill_cae.h5");
  cslens::write_dataset(data, cslens::nntest::synthetic_dataset(4, 24, 48, 64));
  fs::remove(out);
  const std::string train = cli() + " train-cae --dataset " + data + " --epochs 8 --batch 8 --threads 2 --quiet --out ";
  ASSERT_EQ(run(train + ref).code, 0);
  const int kills = run_with_kills(train + out + " --resume", 0.1, 1.0, 23, 6);
  EXPECT_GE(kills, 2) << "the run ended before it could be killed twice; lengthen it";
  const cslens::nn::CaeCheckpoint a = cslens::nn::load_checkpoint(ref), b = cslens::nn::load_checkpoint(out);
  EXPECT_EQ(b.epochs_done(), 8);
  EXPECT_EQ(a.params, b.params) << kills << " kills";
  EXPECT_EQ(a.adam_m, b.adam_m);
  EXPECT_EQ(a.adam_v, b.adam_v);
  EXPECT_EQ(a.adam_step, b.adam_step);
  for (int e = 0; e < a.epochs_done() && e < b.epochs_done(); ++e) {
    EXPECT_EQ(a.history[e].train_loss, b.history[e].train_loss) << "epoch " << e;
    const double ha = a.history[e].holdout_loss, hb = b.history[e].holdout_loss;  // NaN: not measured (--holdout-every)
    EXPECT_TRUE(ha == hb || (std::isnan(ha) && std::isnan(hb))) << "epoch " << e << ": " << ha << " against " << hb;
  }
}

// --checkpoint-every 3: a kill leaves no file or one of 3 or 6 epochs (never one in between), and the
// runs resumed from them end where the uninterrupted run ends, bit for bit.
TEST(KillAndResume, CaeCheckpointsEveryNthEpochAndResumesFromIt) {
  const std::string data = tmp("every_frames.h5"), ref = tmp("every_ref.h5"), out = tmp("every_cae.h5");
  cslens::write_dataset(data, cslens::nntest::synthetic_dataset(4, 24, 48, 64));
  fs::remove(out);
  const std::string train = cli() + " train-cae --dataset " + data + " --epochs 8 --batch 8 --threads 2 --quiet --out ";
  ASSERT_EQ(run(train + ref + " --checkpoint-every 1").code, 0);
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> delay(0.1, 1.0);
  int kills = 0;
  for (int i = 0; i < 6; ++i) {
    if (!killed_after(train + out + " --checkpoint-every 3 --resume", delay(rng))) break;
    ++kills;
    if (fs::exists(out)) {
      const int e = cslens::nn::load_checkpoint(out).epochs_done();
      EXPECT_TRUE(e == 3 || e == 6) << "killed with " << e << " epochs on disk";
    }
  }
  EXPECT_GE(kills, 2) << "the run ended before it could be killed twice; lengthen it";
  ASSERT_EQ(run(train + out + " --checkpoint-every 3 --resume").code, 0);
  const cslens::nn::CaeCheckpoint a = cslens::nn::load_checkpoint(ref), b = cslens::nn::load_checkpoint(out);
  EXPECT_EQ(b.epochs_done(), 8);  // the last epoch is always written
  EXPECT_EQ(a.params, b.params) << kills << " kills";
  EXPECT_EQ(a.adam_m, b.adam_m);
  EXPECT_EQ(a.adam_v, b.adam_v);
}

// The fixture's small run is the uninterrupted reference.
TEST(KillAndResume, ReproduceResumesToTheSameResults) {
  const std::string ref = std::string(CSLENS_BINARY_DIR) + "/test-runs/small";
  const std::string dir = std::string(CSLENS_BINARY_DIR) + "/test-runs/killed";
  ASSERT_TRUE(fs::exists(ref + "/recognized.h5")) << "the small_run fixture is missing";
  fs::remove_all(dir);
  const std::string cmd = cli() + " reproduce --out " + dir + " --config " + CSLENS_SOURCE_DIR +
                          "/tests/data/small_world.json --cae-epochs 1 --mtrnn-iterations 200 --recognition-iterations 30 "
                          "--play 3 --skip figures --skip export-notebook --skip export-projector --skip export-html";
  const int kills = run_with_kills(cmd, 0.5, 6.0, 31, 8);
  EXPECT_GE(kills, 3);
  EXPECT_EQ(cslens::nn::load_checkpoint(dir + "/cae.h5").params, cslens::nn::load_checkpoint(ref + "/cae.h5").params);
  EXPECT_EQ(cslens::mtrnn::load_checkpoint(dir + "/model.h5").theta, cslens::mtrnn::load_checkpoint(ref + "/model.h5").theta);
  for (const char* f : {"features.h5", "eval_features.h5"})
    EXPECT_EQ(array<float>(dir + "/" + f, "features"), array<float>(ref + "/" + f, "features")) << f;
  for (const char* f : {"recognized.h5", "recognized_grid.h5", "recognized_validation.h5"})
    EXPECT_EQ(array<double>(dir + "/" + f, "cs0"), array<double>(ref + "/" + f, "cs0")) << f;
  EXPECT_EQ(array<uint8_t>(dir + "/generated.h5", "frames"), array<uint8_t>(ref + "/generated.h5", "frames"));
  EXPECT_EQ(array<uint8_t>(dir + "/executed.h5", "images"), array<uint8_t>(ref + "/executed.h5", "images"));
  EXPECT_EQ(slurp(dir + "/verdict.json").size() > 0, true);
}
