// Every input on which fuzz/ found a crash, a hang, a runaway allocation or an escaped exception
// (tests/data/fuzz/<target>-*), read by the command a user would run on it: each must end in a
// message and exit 1. And each read by the library readers its fuzz target calls (replay_<target>,
// the target built without libFuzzer): nothing but the toolkit's own error may leave a reader.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_test_util.hpp"

namespace fs = std::filesystem;

TEST(FuzzRegressions, EveryFoundInputEndsInAMessage) {
  const std::string cli = CSLENS_CLI, out = (fs::temp_directory_path() / "cslens-fuzz-regression.out").string();
  // The command that reads a file of each target's kind.
  auto command = [&](const std::string& target, const std::string& f) -> std::string {
    if (target == "cae") return cli + " encode --cae " + f + " --dataset /nonexistent.h5 --out " + out;
    if (target == "dataset") return cli + " train-cae --dataset " + f + " --epochs 1 --quiet --out " + out;
    if (target == "features") return cli + " train-mtrnn --features " + f + " --iterations 1 --quiet --out " + out;
    if (target == "mtrnn") return cli + " generate --model " + f + " --cae none --out " + out;
    if (target == "npy") return cli + " pca --points " + f + " --json";
    if (target == "recognition") return cli + " execute --generated " + f + " --out " + out;
    if (target == "generation")
      return cli + " frames --predicted " + f + ":0 --reference " + f + ":0 --steps 0 --out " + out + ".png";
    return "";
  };
  int n = 0;
  for (const auto& e : fs::directory_iterator(std::string(CSLENS_SOURCE_DIR) + "/tests/data/fuzz")) {
    const std::string name = e.path().filename().string(), target = name.substr(0, name.find('-'));
    // npy and generation (FILE.h5:KEY): the reader sees the extension
    std::string f = e.path().string();
    if (target == "npy" || target == "generation") {
      f = (fs::temp_directory_path() / (name + (target == "npy" ? ".npy" : ".h5"))).string();
      fs::copy_file(e.path(), f, fs::copy_options::overwrite_existing);
    }
    const std::string cmd = command(target, f);
    ASSERT_FALSE(cmd.empty()) << "no command for " << name;
    const cli_test::Result r = cli_test::run(cmd);
    EXPECT_EQ(r.code, 1) << name << "\n" << r.out;
    EXPECT_NE(r.out.find("error:"), std::string::npos) << name << "\n" << r.out;
    EXPECT_NE(r.out.find(f), std::string::npos) << name << ": the message does not name the file\n" << r.out;
    EXPECT_EQ(r.out.find(f + ": " + f + ":"), std::string::npos) << name << ": the file is named twice\n" << r.out;
    ++n;
  }
  EXPECT_GE(n, 6);
}

TEST(FuzzRegressions, TheReadersLetOnlyTheToolkitsErrorsOut) {
  int n = 0;
  auto replay = [&](const std::string& target, const std::string& file) {
    // Within 2 GiB of address space: an allocation the file's size cannot justify fails (the
    // target aborts on std::bad_alloc).
    const cli_test::Result r =
        cli_test::run("ulimit -v 2097152; " + std::string(CSLENS_FUZZ_REPLAY_DIR) + "/replay_" + target + " " + file);
    // 0: read or refused with a std::exception; 1 with a message: the release build's guard ended
    // a fault inside HDF5 (lib/core/h5.cpp). A signal, std::terminate or a failed allocation is a
    // failure.
    EXPECT_TRUE(r.code == 0 || (r.code == 1 && r.out.find("cslens: error:") != std::string::npos))
        << target << " " << file << ": exit " << r.code << "\n" << r.out;
    ++n;
  };
  const std::string src = CSLENS_SOURCE_DIR;
  for (const auto& e : fs::directory_iterator(src + "/tests/data/fuzz")) {
    const std::string name = e.path().filename().string();
    replay(name.substr(0, name.find('-')), e.path().string());
  }
  for (const auto& dir : fs::directory_iterator(src + "/fuzz/corpus"))  // the seeds are read too
    for (const auto& e : fs::directory_iterator(dir.path())) replay(dir.path().filename().string(), e.path().string());
  EXPECT_GE(n, 20);
}
