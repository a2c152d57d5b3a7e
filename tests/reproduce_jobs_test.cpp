// `reproduce` runs its short stages (after the training) two at a time: the files are those of one
// stage at a time, and the log still holds each stage whole. The small run (fixture small_run, made
// with the default two jobs) is compared with its training files taken through `--jobs 1`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_test_util.hpp"
#include "core/h5.hpp"
#include "core/run_layout.hpp"

namespace fs = std::filesystem;
using cli_test::run;
using cli_test::slurp;

namespace {

template <class T>
std::vector<T> array(const std::string& file, const std::string& name) {
  H5::H5File f = cslens::h5::open_read(file);
  return cslens::h5::read<T>(f, name);
}

nlohmann::json verdict_of(const std::string& dir) {
  nlohmann::json j = nlohmann::json::parse(slurp(dir + "/verdict.json"));
  j.erase("run");  // the run directory's path
  return j;
}

const std::string kRef = std::string(CSLENS_BINARY_DIR) + "/test-runs/small";

// A new run folder `name` holding the small run's training files (eval_features.h5 when asked).
std::string run_from_the_training_files(const std::string& name, bool eval_features) {
  const std::string dir = std::string(CSLENS_BINARY_DIR) + "/test-runs/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"world.h5", "eval.h5", "play.h5", "cae.h5", "features.h5", "eval_features.h5", "model.h5"})
    if (eval_features || std::string(f) != "eval_features.h5") fs::copy_file(kRef + "/" + f, dir + "/" + f);
  return dir;
}

// reproduce with the small run's settings and `more`
cli_test::Result reproduce(const std::string& dir, const std::string& more) {
  return run(std::string(CSLENS_CLI) + " reproduce --out " + dir + " --config " + CSLENS_SOURCE_DIR +
             "/tests/data/small_world.json --cae-epochs 1 --mtrnn-iterations 200 --recognition-iterations 30 --play 3" +
             more);
}

}  // namespace

TEST(ReproduceJobs, ShortStagesSideBySideWriteWhatOneAtATimeWrites) {
  const std::string& ref = kRef;
  ASSERT_TRUE(fs::exists(ref + "/verdict.json")) << "the small_run fixture is missing";
  const std::string dir = run_from_the_training_files("one-job", true);
  const cli_test::Result r = reproduce(dir, " --jobs 1");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"recognized.h5", "recognized_grid.h5", "recognized_validation.h5"})
    EXPECT_EQ(array<double>(dir + "/" + f, "cs0"), array<double>(ref + "/" + f, "cs0")) << f;
  for (const char* f : {"generated.h5", "generated_training.h5"})
    EXPECT_EQ(array<uint8_t>(dir + "/" + f, "frames"), array<uint8_t>(ref + "/" + f, "frames")) << f;
  for (const char* f : {"executed.h5", "executed_grid.h5", "executed_validation.h5"})
    EXPECT_EQ(array<uint8_t>(dir + "/" + f, "images"), array<uint8_t>(ref + "/" + f, "images")) << f;
  EXPECT_EQ(verdict_of(dir), verdict_of(ref));
  EXPECT_EQ(slurp(dir + "/placement.json"), slurp(ref + "/placement.json"));

  // The fixture's log (two jobs): every short stage once, its command line followed by its own
  // output, and the report's table after its command.
  const std::string log = slurp(ref + ".log");
  for (const cslens::RunStage& s : cslens::run_stages(ref)) {
    const std::string head = "\n[" + s.name + "]\n$ " + cslens::command_line(s.args);
    const size_t at = log.find(head);
    ASSERT_NE(at, std::string::npos) << s.name << "\n" << log;
    EXPECT_EQ(log.find(head, at + 1), std::string::npos) << s.name << " twice";
    const size_t done = log.find("[" + s.name + "] done in ", at);
    ASSERT_NE(done, std::string::npos) << s.name;
    const std::string block = log.substr(at, done - at);  // up to its "done in" line
    for (size_t k = block.find("\n[", 1); k != std::string::npos; k = block.find("\n[", k + 1))
      EXPECT_EQ(block.compare(k + 2, s.name.size() + 1, s.name + "]"), 0)
          << "another stage's line inside " << s.name << "'s block:\n" << block;
  }
  const size_t report = log.find("\n[report]\n");
  ASSERT_NE(report, std::string::npos);
  EXPECT_LT(log.find("| factor |", report), log.find("[report] done in", report));
}

// A short stage that fails stops the run once the stages beside it have ended: its own message is
// in the log, the stage is named, and nothing after it is written.
TEST(ReproduceJobs, AFailedShortStageStopsTheRunWithItsMessage) {
  ASSERT_TRUE(fs::exists(kRef + "/verdict.json")) << "the small_run fixture is missing";
  const std::string dir = run_from_the_training_files("failed-job", false);
  {
    std::ofstream bad(dir + "/eval_features.h5");
    bad << "not an HDF5 file";
  }
  const cli_test::Result r = reproduce(dir, "");
  EXPECT_NE(r.code, 0) << r.out;
  // recognize and recognize-grid read it and run side by side: the first to end is named
  EXPECT_TRUE(r.out.find("stage recognize failed (exit 1)") != std::string::npos ||
              r.out.find("stage recognize-grid failed (exit 1)") != std::string::npos) << r.out;
  const std::string own = "cslens recognize: error: cannot open " + dir + "/eval_features.h5";
  const size_t first = r.out.find(own);  // each one's own message, in its block
  ASSERT_NE(first, std::string::npos) << r.out;
  EXPECT_NE(r.out.find(own, first + 1), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/recognized.h5"));
  EXPECT_FALSE(fs::exists(dir + "/verdict.json"));
  EXPECT_FALSE(fs::exists(dir + "/figures/README.md"));
}
