// The commands that share their work over MPI ranks, run as a user runs them (`mpirun -np P cslens
// ...`, loopback, oversubscribed on this machine): the same seed gives the same model for P = 1, 2
// and 4 (the MTRNN checkpoint byte for byte, the CAE's weights and Adam state exactly) and the same
// as one process with any thread count; a resumed run under MPI is the uninterrupted one; sharded
// recognition writes the one-process recognized.h5 byte for byte; a sweep over ranks gives the
// seeds' models and recognitions of a one-process sweep; commands that run in one process, and too
// few parts for the ranks, are refused with a message.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_test_util.hpp"
#include "core/dataset.hpp"
#include "core/h5.hpp"
#include "mtrnn/checkpoint.hpp"
#include "mtrnn_test_util.hpp"
#include "nn_synthetic.hpp"

namespace fs = std::filesystem;
using cli_test::Result;
using cli_test::run;
using cli_test::slurp;
using mtrnn_test::tmp;

namespace {

std::string cli() { return CSLENS_CLI; }
// As root, OpenMPI runs only with its two consent variables set.
std::string mpirun(int np) {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + std::string(CSLENS_MPIEXEC) +
         " --oversubscribe -np " + std::to_string(np) + " " + cli();
}

// Every dataset of a checkpoint but the wall-clock seconds, as raw bytes.
std::string cae_state(const std::string& file) {
  H5::H5File f = cslens::h5::open_read(file);
  std::string all;
  for (const char* name : {"encoder/conv0/weight", "encoder/conv2/weight", "encoder/fc1/weight", "decoder/fc0/weight",
                           "decoder/deconv2/weight", "decoder/deconv2/bias", "training/adam_m", "training/adam_v"}) {
    const std::vector<float> v = cslens::h5::read<float>(f, name);
    all.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
  }
  for (const char* name : {"history/train_loss", "history/holdout_loss"}) {
    const std::vector<double> v = cslens::h5::read<double>(f, name);
    all.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  return all;
}

std::string features() { return mtrnn_test::experiment_features("mpi_features.h5"); }

}  // namespace

TEST(Mpi, MtrnnTrainingGivesTheSameModelForOneTwoAndFourRanks) {
  const std::string train = " train-mtrnn --features " + features() +
                            " --cf 12 --cs 3 --iterations 300 --checkpoint-every 100 --parts 4 --quiet --out ";
  const std::string ref = tmp("mpi_mtrnn_ref.h5");
  ASSERT_EQ(run(cli() + train + ref + " --threads 2").code, 0);
  for (int np : {1, 2, 4}) {
    const std::string out = tmp("mpi_mtrnn_" + std::to_string(np) + ".h5");
    const Result r = run(mpirun(np) + train + out + " --threads 1 --json");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("\"ranks\":" + std::to_string(np)), std::string::npos) << r.out;
    EXPECT_EQ(slurp(out), slurp(ref)) << np << " ranks trained another model than one process";
  }
}

TEST(Mpi, MtrnnResumeUnderMpiContinuesBitForBit) {
  // A run stopped at iteration 100 (a 100-iteration run of the same constant schedule, --decay 0)
  // and resumed under two ranks to 300: the uninterrupted one-process run.
  const std::string common = " train-mtrnn --features " + features() +
                             " --cf 12 --cs 3 --decay 0 --parts 4 --quiet --threads 1 --checkpoint-every 50 --out ";
  const std::string ref = tmp("mpi_resume_ref.h5"), out = tmp("mpi_resume.h5");
  ASSERT_EQ(run(cli() + common + ref + " --iterations 300").code, 0);
  fs::remove(out);
  ASSERT_EQ(run(mpirun(2) + common + out + " --iterations 100").code, 0);
  const Result r = run(mpirun(2) + common + out + " --iterations 300 --resume");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(cslens::mtrnn::load_checkpoint(out).theta.size(), cslens::mtrnn::load_checkpoint(ref).theta.size());
  EXPECT_TRUE(mtrnn_test::bit_equal(cslens::mtrnn::load_checkpoint(out).theta, cslens::mtrnn::load_checkpoint(ref).theta));
}

TEST(Mpi, CaeTrainingGivesTheSameModelForOneTwoAndFourRanksAndResumes) {
  const std::string data = tmp("mpi_frames.h5");
  cslens::write_dataset(data, cslens::nntest::synthetic_dataset(4, 24, 48, 64));
  // --holdout-every 1: the one-epoch run below measures its last epoch, so the reference does too
  const std::string train = " train-cae --dataset " + data +
                            " --epochs 2 --batch 16 --parts 4 --conv-channels 4,8,16 --hidden 16 --holdout-every 1 --quiet --out ";
  const std::string ref = tmp("mpi_cae_ref.h5");
  ASSERT_EQ(run(cli() + train + ref + " --threads 2").code, 0);
  const std::string want = cae_state(ref);
  for (int np : {1, 2, 4}) {
    const std::string out = tmp("mpi_cae_" + std::to_string(np) + ".h5");
    const Result r = run(mpirun(np) + train + out + " --threads 1 --json");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("\"ranks\":" + std::to_string(np)), std::string::npos) << r.out;
    EXPECT_EQ(cae_state(out), want) << np << " ranks trained another CAE than one process";
  }
  // Frames read a window at a time (--buffer-frames 30: one sequence of 24 per window): the
  // windows are drawn alike on every rank, so two ranks train the one-process model.
  const std::string windowed = " train-cae --dataset " + data + " --buffer-frames 30" +
                               " --epochs 2 --batch 16 --parts 4 --conv-channels 4,8,16 --hidden 16 --holdout-every 1 --quiet --out ";
  ASSERT_EQ(run(cli() + windowed + tmp("mpi_cae_win_ref.h5") + " --threads 2").code, 0);
  ASSERT_EQ(run(mpirun(2) + windowed + tmp("mpi_cae_win_2.h5") + " --threads 1").code, 0);
  EXPECT_EQ(cae_state(tmp("mpi_cae_win_2.h5")), cae_state(tmp("mpi_cae_win_ref.h5")));
  EXPECT_NE(cae_state(tmp("mpi_cae_win_ref.h5")), want) << "the windows change the order of the frames";
  // One epoch, then --resume to two under two ranks: the uninterrupted two epochs.
  const std::string resumed = tmp("mpi_cae_resumed.h5");
  const std::string one = " train-cae --dataset " + data +
                          " --epochs 1 --batch 16 --parts 4 --conv-channels 4,8,16 --hidden 16 --holdout-every 1 --quiet --threads 1 --out ";
  ASSERT_EQ(run(mpirun(2) + one + resumed).code, 0);
  const Result r = run(mpirun(2) + train + resumed + " --threads 1 --resume");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(cae_state(resumed), want);
  // Fewer parts than ranks: refused, naming the option.
  const Result few = run(mpirun(4) + " train-cae --dataset " + data + " --epochs 1 --parts 2 --quiet --out " + tmp("never.h5"));
  EXPECT_NE(few.code, 0);
  EXPECT_NE(few.out.find("--parts 4"), std::string::npos) << few.out;
  EXPECT_FALSE(fs::exists(tmp("never.h5")));
}

TEST(Mpi, ShardedRecognitionWritesTheOneProcessFile) {
  const std::string model = tmp("mpi_rec_model.h5");
  ASSERT_EQ(run(cli() + " train-mtrnn --features " + features() + " --cf 8 --cs 3 --iterations 200 --quiet --out " + model).code, 0);
  for (const std::string targets : {"experiments", "recorded"}) {
    const std::string rec = " recognize --model " + model + " --features " + features() + " --targets " + targets +
                            " --iterations 60 --restarts 5 --quiet --out ";
    const std::string ref = tmp("mpi_rec_ref.h5");
    ASSERT_EQ(run(cli() + rec + ref + " --threads 2").code, 0);
    for (int np : {2, 3}) {
      const std::string out = tmp("mpi_rec_" + std::to_string(np) + ".h5");
      const Result r = run(mpirun(np) + rec + out + " --threads 1");
      ASSERT_EQ(r.code, 0) << r.out;
      EXPECT_EQ(slurp(out), slurp(ref)) << targets << ", " << np << " ranks";
    }
  }
}

TEST(Mpi, SingleProcessCommandsAreRefused) {
  const Result r = run(mpirun(2) + " pca --points " + features() + ":/cs0");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("cslens pca runs in one process"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("without mpirun"), std::string::npos) << r.out;
}

// A sweep of two seeds on a shared CAE over two ranks, against the same sweep in one process: the
// same CAE, the same MTRNN per seed and the same recognitions (the files record their own paths,
// so the arrays are compared), and one summary.
TEST(Mpi, SweepOverRanksMatchesTheOneProcessSweep) {
  const std::string tiny = std::string(" --config ") + CSLENS_SOURCE_DIR +
                           "/tests/data/small_world.json --cae-epochs 1 --mtrnn-iterations 150 "
                           "--recognition-iterations 20 --play 3 --seeds 2 --share-cae";
  const std::string one = tmp("mpi_sweep_1"), two = tmp("mpi_sweep_2");
  fs::remove_all(one);
  fs::remove_all(two);
  Result a = run(cli() + " sweep --jobs 2 --threads 2 --out " + one + tiny);
  ASSERT_EQ(a.code, 0) << a.out;
  Result b = run(mpirun(2) + " sweep --jobs 1 --threads 1 --out " + two + tiny);
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_TRUE(fs::exists(two + "/sweep.json"));
  EXPECT_EQ(cae_state(one + "/shared-cae/cae.h5").size(), cae_state(two + "/shared-cae/cae.h5").size());
  EXPECT_EQ(cae_state(one + "/shared-cae/cae.h5"), cae_state(two + "/shared-cae/cae.h5"));
  for (const char* seed : {"seed-0", "seed-1"}) {
    EXPECT_TRUE(mtrnn_test::bit_equal(cslens::mtrnn::load_checkpoint(one + "/" + seed + "/model.h5").theta,
                                      cslens::mtrnn::load_checkpoint(two + "/" + seed + "/model.h5").theta))
        << seed;
    for (const char* file : {"recognized.h5", "recognized_grid.h5"}) {
      H5::H5File f1 = cslens::h5::open_read(one + "/" + seed + "/" + file);
      H5::H5File f2 = cslens::h5::open_read(two + "/" + seed + "/" + file);
      EXPECT_EQ(cslens::h5::read<double>(f1, "cs0"), cslens::h5::read<double>(f2, "cs0")) << seed << " " << file;
    }
  }
  EXPECT_NE(b.out.find("sweep: 2 of 2 seeds"), std::string::npos) << b.out;
}
