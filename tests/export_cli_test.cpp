// The exports of the small end-to-end run (fixture "small_run": build/test-runs/small, made by
// test_reproduce), checked with the peers that define their formats (tests/export_check.py):
// nbformat and nbclient for the notebook, the projector's file conventions, headless Chromium for
// the page. Also: the same run gives the same notebook byte for byte; a moved run directory still
// works; a run lacking files is exported without those parts, each named with its command.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

const std::string kRun = std::string(CSLENS_BINARY_DIR) + "/test-runs/small";

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Result {
  int code;
  std::string out;
};
Result sh(const std::string& cmd) {
  const std::string log = fs::temp_directory_path() / ("cslens-export-test-" + std::to_string(::getpid()) + ".log");
  const int rc = std::system((cmd + " > " + log + " 2>&1").c_str());
  Result r{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(log)};
  fs::remove(log);
  return r;
}
std::string cli() { return std::string(CSLENS_CLI); }
std::string check() { return std::string(CSLENS_PYTHON) + " " + CSLENS_SOURCE_DIR + "/tests/export_check.py"; }

int lines(const std::string& path) {
  std::ifstream in(path);
  std::string l;
  int n = 0;
  while (std::getline(in, l)) ++n;
  return n;
}

class Export : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kRun + "/report.html")) GTEST_FAIL() << kRun << " is missing: run the fixture test_reproduce first";
  }
};

}  // namespace

TEST_F(Export, NotebookValidatesExecutesAndAgreesWithPca) {
  const Result r = sh(check() + " notebook " + kRun + "/report.ipynb " + cli() + " " + kRun);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("as cslens pca --json says"), std::string::npos) << r.out;
}

TEST_F(Export, NotebookIsTheSameByteForByte) {
  const std::string again = kRun + "/report_again.ipynb";
  const Result r = sh(cli() + " export notebook --run " + kRun + " --out " + again);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(slurp(again), slurp(kRun + "/report.ipynb"));
  fs::remove(again);
}

TEST_F(Export, ProjectorFilesParseBack) {
  const Result r = sh(check() + " projector " + kRun + "/projector");
  EXPECT_EQ(r.code, 0) << r.out;
  // One row per trained and recognised Cs(0): 14 trained tasks, 4 experiments, the 8 tasks of the
  // detection grid, the 14 of the validation set.
  EXPECT_EQ(lines(kRun + "/projector/tensors.tsv"), 14 + 4 + 8 + 14);
  EXPECT_EQ(lines(kRun + "/projector/metadata.tsv"), 1 + 14 + 4 + 8 + 14);
  EXPECT_EQ(lines(kRun + "/projector/steps_metadata.tsv"), 1 + (14 + 4 + 8 + 14) * 144);
}

TEST_F(Export, PageLoadsInChromiumWithEveryPoint) {
  const int points = lines(kRun + "/projector/tensors.tsv");
  const std::string shot = kRun + "/report_screenshot.png";
  const Result r = sh(check() + " html " + kRun + "/report.html " + std::to_string(points) + " " + shot);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(shot));
}

TEST_F(Export, MovedRunDirectoryStillWorks) {
  const std::string moved = fs::temp_directory_path() / ("cslens-moved-run-" + std::to_string(::getpid()));
  fs::remove_all(moved);
  fs::copy(kRun, moved, fs::copy_options::recursive);
  // The notebook written in the original folder runs in the copy: its paths are relative.
  Result r = sh(check() + " notebook " + moved + "/report.ipynb " + cli() + " " + moved);
  EXPECT_EQ(r.code, 0) << r.out;
  // Every source a file records is a path relative to the file's own folder, present in the copy.
  const std::string py = std::string(CSLENS_PYTHON) + " -c \"import h5py, glob, os, sys\n"
      "bad = []\n"
      "for p in sorted(glob.glob('" + moved + "/*.h5')):\n"
      "  f = h5py.File(p, 'r')\n"
      "  for obj in (f, f.get('training')):\n"
      "    for a in ('cae', 'features', 'dataset', 'model', 'eval', 'source'):\n"
      "      v = obj.attrs.get(a) if obj is not None else None\n"
      "      if isinstance(v, bytes): v = v.decode()\n"
      "      if not isinstance(v, str) or not v: continue\n"
      "      for part in v.split(' + '):\n"
      "        if os.path.isabs(part) or not os.path.isfile(os.path.join(os.path.dirname(p), part)): bad.append((p, a, part))\n"
      "print(bad); sys.exit(1 if bad else 0)\"";
  r = sh(py);
  EXPECT_EQ(r.code, 0) << r.out;
  const std::string gen = cli() + " generate --model " + moved + "/model.h5 --recognized " + moved +
                          "/recognized.h5 --out " + moved + "/generated_again.h5";
  const std::string has_frames = std::string(CSLENS_PYTHON) + " -c \"import h5py, sys; sys.exit(0 if 'frames' in h5py.File('" +
                                 moved + "/generated_again.h5', 'r') else 1)\"";
  r = sh(gen);  // generate finds the model's CAE from the model's folder
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(sh(has_frames).code, 0) << "no frames decoded in the moved run";
  // A model.h5 of an older version records its CAE as a path from the working directory of the
  // command that wrote it: generate finds it beside.
  ASSERT_EQ(sh(std::string(CSLENS_PYTHON) + " -c \"import h5py; f = h5py.File('" + moved +
               "/model.h5', 'r+'); f.attrs['cae'] = 'elsewhere/gone/cae.h5'\"").code, 0);
  r = sh(gen);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(sh(has_frames).code, 0) << "no frames decoded from an older model.h5";
  fs::remove(moved + "/cae.h5");  // and when it is nowhere, generate says so
  r = sh(gen);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("no frames decoded: the CAE " + moved + "/elsewhere/gone/cae.h5"), std::string::npos) << r.out;
  fs::remove_all(moved);
}

TEST_F(Export, MissingFilesAreLeftOutAndNamed) {
  const std::string part = fs::temp_directory_path() / ("cslens-partial-run-" + std::to_string(::getpid()));
  fs::remove_all(part);
  fs::create_directories(part);
  fs::copy_file(kRun + "/model.h5", part + "/model.h5");
  fs::copy_file(kRun + "/world.h5", part + "/world.h5");
  Result r = sh(cli() + " export notebook --run " + part);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Fig. 5 left out: " + part + "/recognized.h5 is missing; make it with: cslens recognize"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(part + "/verdict.md is missing; make it with: cslens verdict --run " + part), std::string::npos) << r.out;
  EXPECT_NE(slurp(part + "/report.ipynb").find("is missing; make it with"), std::string::npos);
  r = sh(check() + " notebook " + part + "/report.ipynb " + cli() + " " + part);
  EXPECT_EQ(r.code, 0) << r.out;  // never a notebook that fails to execute

  r = sh(cli() + " export projector --run " + part);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("cae.h5 is missing; make it with: cslens train-cae"), std::string::npos) << r.out;
  EXPECT_EQ(lines(part + "/projector/tensors.tsv"), 14);
  r = sh(cli() + " export html --run " + part);
  ASSERT_EQ(r.code, 0) << r.out;
  r = sh(check() + " html " + part + "/report.html 14 " + part + "/shot.png");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(slurp(part + "/report.html").find("No verdict: " + part + "/verdict.json is missing"), std::string::npos);
  fs::remove_all(part);
}

TEST_F(Export, RunWithoutModelIsRefused) {
  Result r = sh(cli() + " export html --run /nonexistent/run");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("run directory /nonexistent/run does not exist"), std::string::npos) << r.out;
  const std::string empty = fs::temp_directory_path() / ("cslens-empty-run-" + std::to_string(::getpid()));
  fs::create_directories(empty);
  for (const char* kind : {"notebook", "projector", "html"}) {
    r = sh(cli() + " export " + kind + " --run " + empty);
    EXPECT_NE(r.code, 0) << kind;
    EXPECT_NE(r.out.find(empty + "/model.h5 is missing; make it with: cslens train-mtrnn"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(fs::exists(empty + "/report.html"));
  EXPECT_FALSE(fs::exists(empty + "/report.ipynb"));
  fs::remove_all(empty);
}

// EIPL's layout loads as the README's snippet loads it (numpy and EIPL's normalisation convention).
TEST(Eipl, ReadmeSnippetLoadsTheLayout) {
  const std::string out = fs::temp_directory_path() / ("cslens-eipl-" + std::to_string(::getpid()));
  fs::remove_all(out);
  Result r = sh(cli() + " simulate --quiet --play 0 --format eipl --config " + CSLENS_SOURCE_DIR +
                "/tests/data/small_world.json --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"joint_bounds.npy", "meta.json", "labels.csv", "train/images.npy", "train/joints.npy",
                        "test/images.npy", "test/joints.npy", "eval/images.npy", "eval/joints.npy"})
    EXPECT_TRUE(fs::exists(out + "/eipl/" + f)) << f;
  EXPECT_FALSE(fs::exists(out + "/eipl/train/joint_bounds.npy"));  // one, beside train/ and test/
  const std::string readme = slurp(std::string(CSLENS_SOURCE_DIR) + "/README.md");
  const size_t a = readme.find("<!-- eipl-snippet -->\n```python\n"), b = readme.find("```\n<!-- /eipl-snippet -->");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  std::string code = readme.substr(a + 32, b - a - 32);
  const std::string from = "d = \"runs/world/eipl\"";
  ASSERT_NE(code.find(from), std::string::npos) << code;
  code.replace(code.find(from), from.size(), "d = \"" + out + "/eipl\"");
  code += "assert x_joint.min() >= 0.1 - 1e-6 and x_joint.max() <= 0.9 + 1e-6\n"
          "assert len(labels) == 14 and images.dtype == np.uint8\n"
          "test = np.load(f\"{d}/test/joints.npy\")\n"
          "assert normalization(test, bounds, minmax).min() >= 0.1 - 1e-6  # the bounds cover test/ too\n"
          "assert not np.array_equal(np.load(f\"{d}/test/images.npy\"), images)  # held-out recordings, not a copy\n";
  std::ofstream(out + "/snippet.py") << code;
  r = sh(std::string(CSLENS_PYTHON) + " " + out + "/snippet.py");
  EXPECT_EQ(r.code, 0) << r.out << code;
  EXPECT_NE(r.out.find("(14, 144, 3, 48, 64) (14, 144, 6)"), std::string::npos) << r.out;
  fs::remove_all(out);
}
