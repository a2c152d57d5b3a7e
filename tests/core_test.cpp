// Tests of lib/core: .npy and HDF5 round trips, the dataset file, Adam against a hand computation,
// the gradient checker itself, atomic writes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/atomic_file.hpp"
#include "core/dataset.hpp"
#include "core/gradcheck.hpp"
#include "core/h5.hpp"
#include "core/npy.hpp"
#include "core/optim.hpp"
#include "core/paths.hpp"
#include "core/run_layout.hpp"

namespace fs = std::filesystem;
using namespace cslens;

static std::string tmp(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("cslens-core-test-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

TEST(Npy, RoundTripFloat32) {
  std::vector<float> v = {1.5f, -2.f, 3.25f, 0.f, 1e-3f, 7.f};
  npy::write_f32(tmp("a.npy"), v.data(), {2, 3});
  auto a = npy::read(tmp("a.npy"));
  EXPECT_EQ(a.dtype, "<f4");
  ASSERT_EQ(a.shape, (std::vector<size_t>{2, 3}));
  for (size_t i = 0; i < v.size(); ++i) EXPECT_EQ(a.values[i], v[i]);
}

TEST(Npy, HeaderIsPaddedTo64) {
  std::vector<uint8_t> v(24, 7);
  npy::write_u8(tmp("b.npy"), v.data(), {2, 3, 4});
  std::ifstream in(tmp("b.npy"), std::ios::binary);
  char h[10];
  in.read(h, 10);
  size_t hl = static_cast<unsigned char>(h[8]) | (static_cast<unsigned char>(h[9]) << 8);
  EXPECT_EQ((10 + hl) % 64, 0u);
  EXPECT_EQ(fs::file_size(tmp("b.npy")), 10 + hl + 24);
}

TEST(Npy, RefusesObjectArrays) {
  std::string p = tmp("obj.npy");
  std::string header = "{'descr': '|O', 'fortran_order': False, 'shape': (2,), }";
  header.append(64 - (10 + header.size() + 1) % 64, ' ');
  header += '\n';
  std::ofstream out(p, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  char le[2] = {char(header.size() & 0xff), char(header.size() >> 8)};
  out.write(le, 2);
  out << header;
  out.close();
  try {
    npy::read(p);
    FAIL() << "object array accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("object"), std::string::npos) << e.what();
  }
}

static Dataset tiny_dataset() {
  Dataset d;
  d.N = 2; d.T = 3; d.H = 4; d.W = 5; d.C = 3;
  d.images.resize(size_t(d.N) * d.T * d.H * d.W * d.C);
  for (size_t i = 0; i < d.images.size(); ++i) d.images[i] = uint8_t(i * 7);
  d.joints.resize(size_t(d.N) * d.T * 6);
  for (size_t i = 0; i < d.joints.size(); ++i) d.joints[i] = 0.01f * float(i);
  d.object_pose.assign(size_t(d.N) * d.T * 7, 0.5f);
  d.labels = {{"rake", "stick"}, {"ball", "tall box"}, {"pull low", "push high"},
              {"slides toward", "falls over"}, {"a", "b"}};
  d.config_json = "{\"x\": 1}";
  d.seed = 42;
  return d;
}

TEST(Dataset, RoundTrip) {
  Dataset d = tiny_dataset();
  write_dataset(tmp("d.h5"), d);
  Dataset e = read_dataset(tmp("d.h5"));
  EXPECT_EQ(e.images, d.images);
  EXPECT_EQ(e.joints, d.joints);
  EXPECT_EQ(e.labels.object, d.labels.object);
  EXPECT_EQ(e.config_json, d.config_json);
  EXPECT_EQ(e.seed, 42u);
  EXPECT_EQ(e.H, 4);
  EXPECT_EQ(e.W, 5);
}

TEST(Dataset, RefusesOtherFormatVersion) {
  Dataset d = tiny_dataset();
  write_dataset(tmp("v.h5"), d);
  {
    H5::H5File f(tmp("v.h5"), H5F_ACC_RDWR);
    h5::set_attr(f, "format_version", int64_t(99));
  }
  try {
    read_dataset(tmp("v.h5"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("version 99"), std::string::npos) << e.what();
  }
}

TEST(Dataset, RefusesTruncatedFile) {
  Dataset d = tiny_dataset();
  write_dataset(tmp("t.h5"), d);
  fs::resize_file(tmp("t.h5"), fs::file_size(tmp("t.h5")) / 2);
  EXPECT_THROW(read_dataset(tmp("t.h5")), std::runtime_error);
}

TEST(Dataset, ValidateNamesField) {
  Dataset d = tiny_dataset();
  d.labels.tool.pop_back();
  try {
    write_dataset(tmp("bad.h5"), d);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("labels/tool"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(tmp("bad.h5")));
}

TEST(Paths, RecordedSourceIsFoundBesideTheRecorder) {
  const std::string dir = tmp("moved_run");
  fs::create_directories(dir);
  std::ofstream(dir + "/cae.h5") << "x";
  EXPECT_EQ(resolve_recorded_path("runs/old/cae.h5", dir + "/model.h5"), dir + "/cae.h5");
  EXPECT_EQ(resolve_recorded_path(dir + "/cae.h5", "/elsewhere/model.h5"), dir + "/cae.h5");
  EXPECT_EQ(resolve_recorded_path("runs/old/none.h5", dir + "/model.h5"), "");
  EXPECT_EQ(resolve_recorded_path("", dir + "/model.h5"), "");
}

TEST(AtomicFile, UncommittedLeavesNothing) {
  std::string p = tmp("atomic.txt");
  {
    AtomicFile af(p);
    std::ofstream(af.temp_path()) << "half";
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_EQ(target_of("runs/a/model.h5.tmp-4242"), "runs/a/model.h5");
  EXPECT_EQ(target_of("runs/a/model.h5"), "runs/a/model.h5");
  EXPECT_EQ(target_of("runs/x.tmp-old/model.h5"), "runs/x.tmp-old/model.h5");
}

TEST(Adam, MatchesHandComputedSteps) {
  Adam<double> opt;
  opt.lr = 0.1;
  Eigen::VectorXd p(2), g(2);
  p << 1.0, -2.0;
  g << 0.5, -4.0;
  opt.step(p, g);
  // step 1: m = 0.1 g, v = 0.001 g^2; mhat = g, vhat = g^2 -> p -= 0.1 * g/(|g| + 1e-8)
  EXPECT_NEAR(p[0], 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-12);
  EXPECT_NEAR(p[1], -2.0 + 0.1 * 4.0 / (4.0 + 1e-8), 1e-12);
  Eigen::VectorXd g2(2);
  g2 << 1.0, 0.0;
  opt.step(p, g2);
  double m = 0.9 * 0.05 + 0.1 * 1.0, v = 0.999 * 0.00025 + 0.001 * 1.0;
  double mh = m / (1 - 0.81), vh = v / (1 - 0.999 * 0.999);
  EXPECT_NEAR(p[0], 1.0 - 0.1 * 0.5 / (0.5 + 1e-8) - 0.1 * mh / (std::sqrt(vh) + 1e-8), 1e-10);
}

TEST(GradCheck, DetectsWrongGradient) {
  auto f = [](const Eigen::VectorXd& x) { return x.squaredNorm() + std::sin(x[0]); };
  Eigen::VectorXd x(3);
  x << 0.3, -1.2, 2.0;
  Eigen::VectorXd g = 2 * x;
  g[0] += std::cos(x[0]);
  EXPECT_LT(check_gradient(f, x, g).max_rel_error, 1e-8);
  g[2] += 0.01;
  auto r = check_gradient(f, x, g);
  EXPECT_GT(r.max_rel_error, 1e-3);
  EXPECT_EQ(r.worst, 2);
}

// The run layout: every file a stage reads is made by an earlier stage, no file is made twice,
// and the command named for a missing file is the stage's own.
TEST(RunLayout, StagesReadOnlyWhatEarlierStagesWrote) {
  for (bool play : {true, false}) {
    std::set<std::string> made;
    for (const cslens::RunStage& s : cslens::run_stages("runs/r", play)) {
      for (const auto& f : s.needs) EXPECT_TRUE(made.count(f)) << s.name << " reads " << f << " before it is made";
      EXPECT_TRUE(made.insert(s.output).second) << s.output << " made twice";
      for (const auto& f : s.also) EXPECT_TRUE(made.insert(f).second) << f << " made twice";
    }
    EXPECT_EQ(made.count("play.h5"), size_t(play));
  }
  EXPECT_EQ(cslens::command_for("model.h5", "runs/r"), "cslens train-mtrnn --features runs/r/features.h5 --out runs/r/model.h5");
  EXPECT_EQ(cslens::command_for("report.md", "runs/r"),
            "cslens report --model runs/r/model.h5 --purity --out runs/r/report.json > runs/r/report.md");
  EXPECT_EQ(cslens::command_for("world.h5", "r"), "cslens simulate --out r --preview r/preview");
  EXPECT_EQ(cslens::command_for("nothing.h5", "r"), "cslens reproduce --out r");
}
