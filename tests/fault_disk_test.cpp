// A full disk for every command that writes: each runs with its file size capped (ulimit -f, SIGXFSZ
// ignored, so writes fail with EFBIG as on a full disk) over a copy of the small run, where its
// output already exists. Each must exit 1 with a message naming the output, leave the previous
// file byte for byte as it was, and leave no temporary or lock file behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli_test_util.hpp"

namespace fs = std::filesystem;
using cli_test::capped;
using cli_test::Result;
using cli_test::run;
using cli_test::slurp;

namespace {

std::string cli() { return CSLENS_CLI; }

std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[e.path().string()] = slurp(e.path().string());
  return files;
}

struct Case {
  std::string name, command, output;  // output: the file (or folder) whose previous content must survive
};

}  // namespace

TEST(FullDisk, EveryCommandThatWritesKeepsThePreviousFile) {
  const std::string ref = std::string(CSLENS_BINARY_DIR) + "/test-runs/small";
  ASSERT_TRUE(fs::exists(ref + "/report.html")) << "the small_run fixture is missing";
  const std::string d = std::string(CSLENS_BINARY_DIR) + "/test-runs/full-disk";
  fs::remove_all(d);
  fs::copy(ref, d, fs::copy_options::recursive);
  const std::string cfg = std::string(CSLENS_SOURCE_DIR) + "/tests/data/small_world.json";
  const std::vector<Case> cases{
      {"simulate", "simulate --quiet --play 0 --config " + cfg + " --out " + d, d + "/world.h5"},
      {"train-cae", "train-cae --dataset " + d + "/world.h5 --epochs 1 --quiet --out " + d + "/cae.h5", d + "/cae.h5"},
      {"encode", "encode --cae " + d + "/cae.h5 --dataset " + d + "/world.h5 --out " + d + "/features.h5", d + "/features.h5"},
      {"decode", "decode --cae " + d + "/cae.h5 --features " + d + "/features.h5 --out " + d + "/decoded.h5", d + "/decoded.h5"},
      {"decode --grid", "decode --cae " + d + "/cae.h5 --dataset " + d + "/world.h5 --grid " + d + "/grid.png", d + "/grid.png"},
      {"train-mtrnn", "train-mtrnn --features " + d + "/features.h5 --iterations 5 --quiet --out " + d + "/model.h5",
       d + "/model.h5"},
      {"recognize", "recognize --model " + d + "/model.h5 --features " + d + "/eval_features.h5 --iterations 3 --quiet --out " + d +
                        "/recognized.h5", d + "/recognized.h5"},
      {"generate", "generate --model " + d + "/model.h5 --recognized " + d + "/recognized.h5 --out " + d + "/generated.h5",
       d + "/generated.h5"},
      {"execute", "execute --generated " + d + "/recognized.h5 --config " + cfg + " --out " + d + "/executed.h5",
       d + "/executed.h5"},
      {"cluster", "cluster --points " + d + "/model.h5:/cs0 --k 2 --out " + d + "/clusters.csv", d + "/clusters.csv"},
      {"report", "report --model " + d + "/model.h5 --out " + d + "/report.json", d + "/report.json"},
      {"frames", "frames --predicted " + d + "/world.h5:0 --reference " + d + "/world.h5:1 --steps 0,60 --out " + d +
                     "/frames.png", d + "/frames.png"},
      {"verdict", "verdict --run " + d, d + "/verdict.json"},
      {"export notebook", "export notebook --run " + d, d + "/report.ipynb"},
      {"export projector", "export projector --run " + d, d + "/projector"},
      {"export html", "export html --run " + d, d + "/report.html"},
      // Last: the exports above embed the figures. A figure that fails is reported and the others
      // are made, so the folder's README changes; each figure named as failed keeps its bytes.
      {"figures", "figures --run " + d + " --out " + d + "/figures", d + "/figures"},
  };
  int survived = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string cmd = cli() + " " + c.command;
    if (!fs::exists(c.output)) {  // not in the small run: make the previous file first
      const Result r = run(cmd);
      ASSERT_EQ(r.code, 0) << r.out;
    }
    const bool folder = fs::is_directory(c.output);
    const auto before = folder ? snapshot(c.output) : std::map<std::string, std::string>{{c.output, slurp(c.output)}};
    long bytes = 0;
    for (const auto& [p, s] : before) bytes = std::max<long>(bytes, long(s.size()));
    // Half the largest file: the write begins and fails part way. A small file (a report, a CSV) is
    // capped at zero: its new content may be shorter than half the old (report --model writes less
    // than reproduce's report), and would then fit. An image of 16 KB and more (frames.png) keeps its
    // half: a command that plots starts PLplot, which first writes its list of drivers to a
    // temporary file (under 1 KB) and aborts the process when it cannot.
    const Result r = run(capped(cmd, bytes < 16 * 1024 ? 0 : bytes / 2048));
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("error:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(folder ? c.output : fs::path(c.output).filename().string()), std::string::npos)
        << "the message does not name the output\n" << r.out;
    EXPECT_EQ(r.out.find("terminate"), std::string::npos) << r.out;
    const auto after = folder ? snapshot(c.output) : std::map<std::string, std::string>{{c.output, slurp(c.output)}};
    EXPECT_EQ(after.size(), before.size());
    bool same = true;
    for (const auto& [p, s] : before) {
      const auto it = after.find(p);
      // In a folder whose command goes on past a failure, the files it names as failed must be kept.
      const bool failed_here = !folder || c.name != "figures" || r.out.find("cannot write " + p) != std::string::npos;
      const bool ok = it != after.end() && (!failed_here || it->second == s);
      EXPECT_TRUE(ok) << p << " was replaced or removed";
      same = same && ok;
    }
    if (c.name == "figures") {
      EXPECT_NE(r.out.find("cannot write " + c.output + "/"), std::string::npos) << r.out;
    }
    if (same && r.code == 1) ++survived;
  }
  // No temporary or lock file anywhere in the run.
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    const std::string f = e.path().filename().string();
    EXPECT_TRUE(f.find(".tmp-") == std::string::npos && f.find(".lock") == std::string::npos) << e.path();
  }
  std::printf("%d of %zu writing commands failed cleanly on a full disk, previous file kept\n", survived, cases.size());
}
