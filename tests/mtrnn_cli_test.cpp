// End-to-end tests of the MTRNN commands: train-mtrnn -> generate -> recognize on a small synthetic
// features file; the README's numpy/h5py regeneration snippet against `cslens generate` (when a
// python3 with numpy and h5py is available); bad input turned into messages that name the problem.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/h5.hpp"
#include "mtrnn/checkpoint.hpp"
#include "mtrnn/results_io.hpp"
#include "nn/checkpoint.hpp"
#include "mtrnn_test_util.hpp"

using mtrnn_test::tmp;
namespace nn = cslens::nn;

namespace {

struct CmdResult {
  int code;
  std::string out;  // stdout and stderr
};

CmdResult run(const std::string& cmd) {
  CmdResult r{0, ""};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string cli() { return CSLENS_CLI; }

// A small model trained once per test process (each test runs in its own process under ctest).
std::string trained_model() {
  const std::string model = tmp("cli_model.h5");
  if (std::filesystem::exists(model)) return model;
  mtrnn_test::SyntheticFeatures sf;
  sf.experiments = true;
  sf.write(tmp("cli_features.h5"));
  CmdResult r = run(cli() + " train-mtrnn --features " + tmp("cli_features.h5") + " --out " + model +
              " --iterations 300 --cf 8 --cs 3 --tau-cs 12 --lr 0.01 --quiet --json");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("max_joint_rmse_rad"), std::string::npos) << r.out;
  return model;
}

std::string python_with_numpy_h5py() {
  for (std::string py : {std::string(CSLENS_PYTHON), std::string("/usr/bin/python3")}) {
    if (py.empty()) continue;
    if (run(py + " -c 'import numpy, h5py'").code == 0) return py;
  }
  return "";
}

}  // namespace

TEST(MtrnnCli, TrainGenerateRecognize) {
  const std::string model = trained_model();
  CmdResult g = run(cli() + " generate --model " + model + " --out " + tmp("cli_gen.h5") + " --features " +
              tmp("cli_features.h5") + " --cae none --json");
  ASSERT_EQ(g.code, 0) << g.out;
  EXPECT_NE(g.out.find("joint_rmse_rad"), std::string::npos) << g.out;
  H5::H5File f = cslens::h5::open_read(tmp("cli_gen.h5"));
  cslens::h5::check_format(f, "gen", "cslens-generation", 1);
  EXPECT_EQ(cslens::h5::shape_of(f, "joints"), (cslens::h5::Shape{4, 24, 2}));
  CmdResult r = run(cli() + " recognize --model " + model + " --features " + tmp("cli_features.h5") + " --out " +
              tmp("cli_rec.h5") + " --iterations 200 --restarts 3 --quiet --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"A_Y\""), std::string::npos) << r.out;
  H5::H5File rf = cslens::h5::open_read(tmp("cli_rec.h5"));
  cslens::h5::check_format(rf, "rec", "cslens-recognition", 1);
  EXPECT_EQ(cslens::h5::shape_of(rf, "cs0"), (cslens::h5::Shape{2, 3}));
  EXPECT_EQ(cslens::h5::shape_of(rf, "restarts/loss"), (cslens::h5::Shape{2, 3}));
  // Generation from the recognised Cs(0) values.
  CmdResult g2 = run(cli() + " generate --model " + model + " --recognized " + tmp("cli_rec.h5") + " --out " +
               tmp("cli_gen2.h5") + " --cae none");
  EXPECT_EQ(g2.code, 0) << g2.out;
}

TEST(MtrnnCli, ReadmeNumpySnippetMatchesGenerate) {
  const std::string py = python_with_numpy_h5py();
  if (py.empty()) GTEST_SKIP() << "no python3 with numpy and h5py";
  // The snippet, exactly as README.md shows it.
  std::ifstream in(std::string(CSLENS_SOURCE_DIR) + "/README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string readme = ss.str();
  const size_t a = readme.find("<!-- mtrnn-regenerate-begin -->"), b = readme.find("<!-- mtrnn-regenerate-end -->");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  std::string block = readme.substr(a, b - a);
  const size_t c0 = block.find("```python\n") + 10, c1 = block.rfind("```");
  const std::string snippet = block.substr(c0, c1 - c0);
  ASSERT_NE(snippet.find("h5py.File(\"model.h5\""), std::string::npos);
  const std::string dir = tmp("snippet");
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(trained_model(), dir + "/model.h5", std::filesystem::copy_options::overwrite_existing);
  CmdResult g = run(cli() + " generate --model " + dir + "/model.h5 --sequence 0 --out " + dir + "/gen.h5 --cae none");
  ASSERT_EQ(g.code, 0) << g.out;
  std::ofstream(dir + "/check.py") << snippet
                                   << "g = h5py.File('gen.h5', 'r')\n"
                                      "d = np.abs(joints - g['joints'][0]).max()\n"
                                      "di = np.abs(io - g['io'][0]).max()\n"
                                      "print('max difference', d, di)\n"
                                      "assert d < 1e-5 and di < 1e-6, (d, di)\n"
                                      "assert np.abs(joints).max() > 0.05\n";
  CmdResult r = run("cd " + dir + " && " + py + " check.py");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(MtrnnCli, BadInputMessages) {
  mtrnn_test::SyntheticFeatures mismatch;
  mismatch.bad_joint_T = 20;
  mismatch.write(tmp("cli_bad.h5"));
  CmdResult r = run(cli() + " train-mtrnn --features " + tmp("cli_bad.h5") + " --out " + tmp("never.h5") + " --quiet");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("cslens train-mtrnn: error:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[4, 20, 2]"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(tmp("never.h5")));
  // A diverging run stops with a message naming the kept checkpoint.
  mtrnn_test::SyntheticFeatures ok;
  ok.write(tmp("cli_ok.h5"));
  CmdResult d = run(cli() + " train-mtrnn --features " + tmp("cli_ok.h5") + " --out " + tmp("div.h5") +
              " --optimizer sgd --lr 1e37 --clip 0 --checkpoint-every 1 --iterations 20 --cf 5 --cs 2 --quiet");
  EXPECT_EQ(d.code, 1) << d.out;
  EXPECT_NE(d.out.find("diverged"), std::string::npos) << d.out;
  // Its first step already takes the weights to infinity: no checkpoint of infinite weights.
  EXPECT_NE(d.out.find("no checkpoint was written"), std::string::npos) << d.out;
  EXPECT_FALSE(std::filesystem::exists(tmp("div.h5")));
}

TEST(MtrnnCli, GenerateDecodesFramesWithTheCae) {
  const std::string model = trained_model();
  nn::CaeCheckpoint cae;  // an untrained CAE with the synthetic data's 3 features: shapes are what count
  cae.config.conv_channels = {4, 8, 8};
  cae.config.hidden = 16;
  cae.config.features = 3;
  cae.params = nn::Cae<float>(cae.config).init_params(5);
  nn::save_checkpoint(tmp("cli_cae.h5"), cae);
  CmdResult g = run(cli() + " generate --model " + model + " --sequence 1 --sequence 3 --cae " + tmp("cli_cae.h5") +
                    " --out " + tmp("cli_frames.h5"));
  ASSERT_EQ(g.code, 0) << g.out;
  H5::H5File f = cslens::h5::open_read(tmp("cli_frames.h5"));
  EXPECT_EQ(cslens::h5::shape_of(f, "frames"), (cslens::h5::Shape{2, 24, 48, 64, 3}));
  EXPECT_EQ(cslens::h5::attr_string(f, "cae"), "cli_cae.h5");  // relative to generated.h5's folder
  EXPECT_EQ(cslens::mtrnn::read_generated(tmp("cli_frames.h5")).cae, tmp("cli_cae.h5"));  // found from there
  // A CAE with another code size is refused with both sizes named.
  cae.config.features = 5;
  cae.params = nn::Cae<float>(cae.config).init_params(5);
  nn::save_checkpoint(tmp("cli_cae5.h5"), cae);
  CmdResult bad = run(cli() + " generate --model " + model + " --cae " + tmp("cli_cae5.h5") + " --out " + tmp("x.h5"));
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("has 5 features, the model 3"), std::string::npos) << bad.out;
}
