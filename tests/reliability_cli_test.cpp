// Writes that cannot lie, from the command line: with the file size capped (as a full disk does)
// a command fails naming its output and keeps the previous good file, with no temporary or lock
// left behind; HDF5's own exceptions end as a message, never as a crash; a second writer of a
// path is refused while the first is alive.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cli_test_util.hpp"
#include "mtrnn_test_util.hpp"

namespace fs = std::filesystem;
using mtrnn_test::tmp;
using cli_test::capped;
using cli_test::Result;
using cli_test::run;
using cli_test::slurp;

namespace {

std::string cli() { return CSLENS_CLI; }
// Nothing but `name` itself of the output's family: no "<name>.tmp-*" nor "<name>.lock".
int leftovers(const std::string& path) {
  int n = 0;
  const std::string base = fs::path(path).filename().string();
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path())) {
    const std::string f = e.path().filename().string();
    if (f.rfind(base + ".tmp-", 0) == 0 || f == base + ".lock") ++n;
  }
  return n;
}

std::string features() { return mtrnn_test::experiment_features("rel_features.h5"); }

}  // namespace

TEST(Reliability, FullDiskKeepsThePreviousModelAndRecognition) {
  const std::string model = tmp("rel_model.h5"), rec = tmp("rel_rec.h5");
  const std::string train = cli() + " train-mtrnn --features " + features() + " --cf 8 --cs 3 --quiet --iterations 40 --out " + model;
  ASSERT_EQ(run(train).code, 0);
  const std::string good = slurp(model);
  Result r = run(capped(train + " --seed 7", 4));
  EXPECT_EQ(r.code, 1) << r.out;  // an error, not a signal
  EXPECT_NE(r.out.find(model), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("terminate"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(model), good) << "the previous model was replaced";
  EXPECT_EQ(leftovers(model), 0);

  const std::string recognize = cli() + " recognize --model " + model + " --features " + features() +
                                " --iterations 20 --restarts 2 --quiet --out " + rec;
  ASSERT_EQ(run(recognize).code, 0);
  const std::string good_rec = slurp(rec);
  r = run(capped(recognize + " --prior 0", 4));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(rec), std::string::npos) << r.out;
  EXPECT_EQ(slurp(rec), good_rec);
  EXPECT_EQ(leftovers(rec), 0);
}

TEST(Reliability, FullDiskFailsTextOutputsLoudly) {
  const std::string pts = tmp("rel_points.csv"), labels = tmp("rel_labels.csv"), out = tmp("rel_assign.csv"),
                    js = tmp("rel_report.json");
  {
    std::ofstream p(pts), l(labels);
    l << "tool\n";
    for (int i = 0; i < 400; ++i) {
      p << (i % 2) * 5 + 0.01 * i << "," << 0.02 * i << "\n";
      l << (i % 2 ? "rake" : "stick") << "\n";
    }
  }
  const std::string cluster = cli() + " cluster --points " + pts + " --labels " + labels + " --k 2 --out " + out;
  ASSERT_EQ(run(cluster).code, 0);
  const std::string good = slurp(out);
  ASSERT_GT(good.size(), 1024u);
  Result r = run(capped(cluster, 1));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("cannot write " + out), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("written"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(out), good);
  EXPECT_EQ(leftovers(out), 0);

  const std::string report = cli() + " report --points " + pts + " --labels " + labels + " --json-out " + js;
  ASSERT_EQ(run(report).code, 0);
  const std::string good_js = slurp(js);
  r = run(capped(report, 0));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(slurp(js), good_js);
}

TEST(Reliability, HdfErrorsEndAsMessages) {
  // A points path that names a group, not a dataset.
  const std::string model = tmp("rel_model2.h5");
  ASSERT_EQ(run(cli() + " train-mtrnn --features " + features() + " --cf 8 --cs 3 --quiet --iterations 5 --out " + model).code, 0);
  const Result r = run(cli() + " pca --points " + model + ":/labels");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("cslens pca: error:"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("terminate"), std::string::npos) << r.out;
}

TEST(Reliability, StaleTemporariesAreRemovedAndLiveWritersRefused) {
  const std::string model = tmp("rel_model3.h5");
  // A temporary of a process that is gone (PID of a finished child).
  const std::string dead = run("bash -c 'sh -c \"echo \\$\\$\"'").out;
  const std::string stale = model + ".tmp-" + dead.substr(0, dead.find('\n'));
  std::ofstream(stale) << "half a file";
  ASSERT_EQ(run(cli() + " train-mtrnn --features " + features() + " --cf 8 --cs 3 --quiet --iterations 5 --out " + model).code, 0);
  EXPECT_FALSE(fs::exists(stale)) << stale;
  EXPECT_EQ(leftovers(model), 0);
  // While one process holds the output's lock, a second writer is refused with its PID.
  const std::string lock = model + ".lock";
  const Result r = run("bash -c 'exec 9>" + lock + "; flock -n 9; echo $$ >&9; " + cli() + " train-mtrnn --features " +
                       features() + " --cf 8 --cs 3 --quiet --iterations 5 --out " + model + "'");
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("another process (PID"), std::string::npos) << r.out;
  fs::remove(lock);
}
