// Every reader against corrupted files: valid files written by cslens, then seeded mutations (bytes
// flipped, blocks zeroed, the file cut short), each read by the command a user would run on it.
// Whatever the damage, the command must end with exit 0 or a message and exit 1: never a signal,
// an abort or std::terminate. Each run is a child process, so a crash is seen, not suffered.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "cli_test_util.hpp"
#include "mtrnn_test_util.hpp"

namespace fs = std::filesystem;
using mtrnn_test::tmp;
using cli_test::Result;
using cli_test::run;
using cli_test::slurp;

namespace {

std::string cli() { return CSLENS_CLI; }

// The k-th mutation of `good`: a few bytes flipped, a block zeroed, or the file cut short.
std::string mutate(const std::string& good, int k) {
  std::mt19937_64 rng(0xf022 + uint64_t(k));
  std::string s = good;
  const size_t n = s.size();
  switch (k % 3) {
    case 0:
      for (int i = 0; i < 1 + int(rng() % 8); ++i) s[rng() % n] ^= char(1 + rng() % 255);
      break;
    case 1: {
      const size_t at = rng() % n, len = std::min<size_t>(n - at, 16 + rng() % 512);
      std::fill(s.begin() + long(at), s.begin() + long(at + len), '\0');
      break;
    }
    default:
      s.resize(rng() % n);
  }
  return s;
}

struct Target {
  std::string name, file, command;  // command reads FILE (replaced by the mutated copy)
};

}  // namespace

TEST(FuzzReaders, CorruptedFilesEndInAMessageNeverACrash) {
  // Valid inputs.
  mtrnn_test::SyntheticFeatures sf;
  sf.experiments = true;
  const std::string features = tmp("fz_features.h5"), model = tmp("fz_model.h5"), rec = tmp("fz_rec.h5");
  sf.write(features);
  ASSERT_EQ(run(cli() + " train-mtrnn --features " + features + " --cf 6 --cs 2 --iterations 5 --quiet --out " + model).code, 0);
  ASSERT_EQ(run(cli() + " recognize --model " + model + " --features " + features + " --iterations 5 --restarts 2 --quiet --out " + rec).code, 0);
  const std::string npy = tmp("fz_points.npy"), csv = tmp("fz_points.csv");
  ASSERT_EQ(run(cli() + " pca --points " + model + ":/cs0 --json > /dev/null").code, 0);
  {
    std::ofstream c(csv);
    for (int i = 0; i < 30; ++i) c << i * 0.1 << "," << (i % 3) * 0.7 << "," << (i % 5) * 0.2 << "\n";
  }
  ASSERT_EQ(run("/usr/bin/python3 -c \"import numpy as np; np.save('" + npy + "', np.arange(60.0).reshape(20, 3))\"").code, 0);
  const std::string world_dir = tmp("fz_world");
  ASSERT_EQ(run(cli() + " simulate --quiet --play 0 --config " + CSLENS_SOURCE_DIR + "/tests/data/small_world.json --out " +
                world_dir).code, 0);

  const std::vector<Target> targets{
      {"features.h5", features, cli() + " train-mtrnn --features FILE --cf 6 --cs 2 --iterations 2 --quiet --out " + tmp("fz_out.h5")},
      {"model.h5", model, cli() + " generate --model FILE --cae none --out " + tmp("fz_gen.h5")},
      {"model.h5 points", model, cli() + " pca --points FILE:/cs0 --json"},
      {"recognized.h5", rec, cli() + " generate --model " + model + " --recognized FILE --cae none --out " + tmp("fz_gen2.h5")},
      {"points.npy", npy, cli() + " pca --points FILE --json"},
      {"points.csv", csv, cli() + " pca --points FILE --json"},
      {"world.h5", world_dir + "/world.h5",
       cli() + " frames --predicted FILE:0 --reference FILE:1 --steps 0,60 --out " + tmp("fz_frames.png")},
      {"eval.h5", world_dir + "/eval.h5",
       cli() + " frames --predicted FILE:A_X --reference FILE:goal:A_X --steps 0,60 --out " + tmp("fz_frames2.png")},
  };
  const int per_target = 20;
  int errors = 0, ok = 0;
  for (const Target& t : targets) {
    const std::string good = slurp(t.file);
    ASSERT_GT(good.size(), 16u) << t.file;
    const std::string bad = tmp("fz_bad" + fs::path(t.file).extension().string());
    std::string cmd = t.command;
    cmd.replace(cmd.find("FILE"), 4, bad);
    for (int k = 0; k < per_target; ++k) {
      std::ofstream(bad, std::ios::binary) << mutate(good, k);
      const Result r = run(cmd);
      if (r.code != 0 && r.code != 1) fs::copy_file(bad, bad + ".crash-" + std::to_string(k), fs::copy_options::overwrite_existing);
      EXPECT_TRUE(r.code == 0 || r.code == 1) << t.name << " mutation " << k << ": exit " << r.code << " (input kept in "
                                              << bad << ".crash-" << k << ")\n" << r.out;
      EXPECT_EQ(r.out.find("terminate"), std::string::npos) << t.name << " mutation " << k << "\n" << r.out;
      if (r.code == 1) {
        ++errors;
        EXPECT_NE(r.out.find("error:"), std::string::npos) << t.name << " mutation " << k << "\n" << r.out;
      } else {
        ++ok;
      }
    }
  }
  std::printf("%zu readers x %d mutations: %d refused with a message, %d read (damage in unused bytes)\n",
              targets.size(), per_target, errors, ok);
}
