// Tests of lib/core: .npy and HDF5 round trips, the dataset file, Adam against a hand computation,
// the gradient checker itself, atomic writes, the thread team.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/background_save.hpp"
#include "core/dataset.hpp"
#include "core/frame_source.hpp"
#include "core/gradcheck.hpp"
#include "core/h5.hpp"
#include "core/npy.hpp"
#include "core/optim.hpp"
#include "core/paths.hpp"
#include "core/run_layout.hpp"
#include "core/thread_team.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using namespace cslens;

static std::string tmp(const std::string& name) {
  return (cslens_test::process_temp_dir("core-test") / name).string();
}

// lib/core/allocation.cpp: blocks of 256 bytes and more start on a cache line (the networks'
// vector loops and Adam's update run at about twice the speed on aligned data); smaller ones keep
// malloc's alignment; every block is freed by operator delete whatever its size.
TEST(Allocation, LargeBlocksStartOnACacheLine) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "the sanitizer's own operator new is in use";
#endif
  const auto at = [](const void* p, size_t a) { return reinterpret_cast<uintptr_t>(p) % a; };
  for (size_t n : {64, 65, 100, 1000, 4099, 1 << 20, 40 << 20}) {  // floats; 64 floats are 256 bytes
    std::vector<float> v(n, 1.0f);
    EXPECT_EQ(at(v.data(), 64), 0u) << n << " floats";
    v.resize(3 * n + 1);  // a reallocation is aligned too
    EXPECT_EQ(at(v.data(), 64), 0u) << 3 * n + 1 << " floats";
  }
  for (size_t n : {0, 1, 3, 17, 63}) {
    std::vector<float> v(n, 2.0f);
    EXPECT_EQ(at(v.data(), alignof(std::max_align_t)), 0u) << n << " floats";
  }
  const auto a = std::make_unique<double[]>(1000);
  EXPECT_EQ(at(a.get(), 64), 0u);
  Adam<float> adam;  // its moments too
  adam.begin_step(1000);
  EXPECT_EQ(at(adam.state.m.data(), 64), 0u);
  EXPECT_EQ(at(adam.state.v.data(), 64), 0u);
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

TEST(Dataset, WrittenAPartAtATimeReadsBackAsTheWhole) {
  const Dataset d = tiny_dataset();
  Dataset header = d;
  header.images.clear();
  {
    DatasetWriter w(tmp("parts.h5"), header);
    Dataset second = d, first = d;  // sequence 1 first, then sequence 0: any order
    for (Dataset* p : {&first, &second}) p->N = 1;
    const size_t fi = d.images.size() / 2, fj = d.joints.size() / 2, fp = d.object_pose.size() / 2;
    first.images.resize(fi), first.joints.resize(fj), first.object_pose.resize(fp);
    second.images.erase(second.images.begin(), second.images.begin() + long(fi));
    second.joints.erase(second.joints.begin(), second.joints.begin() + long(fj));
    second.object_pose.erase(second.object_pose.begin(), second.object_pose.begin() + long(fp));
    w.write(1, second);
    EXPECT_THROW(w.finish(d), std::logic_error);  // sequence 0 is missing
    w.write(0, first);
    w.finish(d);
  }
  const Dataset e = read_dataset(tmp("parts.h5"));
  EXPECT_EQ(e.images, d.images);
  EXPECT_EQ(e.joints, d.joints);
  EXPECT_EQ(e.object_pose, d.object_pose);
  EXPECT_EQ(e.labels.name, d.labels.name);
  // Without its frames: every other field, and the shape of the frames.
  const Dataset header_only = read_dataset(tmp("parts.h5"), /*with_images=*/false);
  EXPECT_TRUE(header_only.images.empty());
  EXPECT_EQ(header_only.N, 2);
  EXPECT_EQ(header_only.H, 4);
  EXPECT_EQ(header_only.joints, d.joints);
  // A writer destroyed before finish() leaves nothing.
  { DatasetWriter w(tmp("unfinished.h5"), header); }
  EXPECT_FALSE(fs::exists(tmp("unfinished.h5")));
}

TEST(FrameSource, ReadsTheFramesOfSeveralDatasetsBySequenceAndByRange) {
  const Dataset a = tiny_dataset();
  Dataset b = tiny_dataset();
  b.T = 2;  // other sequence lengths in the second file
  b.images.resize(size_t(b.N) * b.T * b.frame_size());
  for (size_t i = 0; i < b.images.size(); ++i) b.images[i] = uint8_t(200 - i);
  b.joints.resize(size_t(b.N) * b.T * 6);
  b.object_pose.resize(size_t(b.N) * b.T * 7);
  write_dataset(tmp("fa.h5"), a);
  write_dataset(tmp("fb.h5"), b);
  const DatasetFrames src({tmp("fa.h5"), tmp("fb.h5")});
  ASSERT_EQ(src.sequences(), 4);
  ASSERT_EQ(src.frames(), 2 * 3 + 2 * 2);
  EXPECT_EQ(src.first_frame(3), 8);
  EXPECT_EQ(src.sequence_of(7), 2);
  std::vector<uint8_t> all = a.images;
  all.insert(all.end(), b.images.begin(), b.images.end());
  const size_t fs_ = size_t(src.frame_size());
  std::vector<uint8_t> got(all.size());
  src.read_frames(0, src.frames(), got.data());
  EXPECT_EQ(got, all);
  std::vector<uint8_t> part(4 * fs_);  // frames 5 to 8 cross both files and three sequences
  src.read_frames(5, 4, part.data());
  EXPECT_TRUE(std::equal(part.begin(), part.end(), all.begin() + long(5 * fs_)));
  std::vector<uint8_t> seq(2 * fs_);
  src.read(3, seq.data());
  EXPECT_TRUE(std::equal(seq.begin(), seq.end(), all.begin() + long(8 * fs_)));
  const FramesInMemory mem(all.data(), 10, 4, 5, 3, 4);  // sequences of 4, 4 and 2 frames
  EXPECT_EQ(mem.sequences(), 3);
  EXPECT_EQ(mem.length(2), 2);
  std::vector<uint8_t> from_mem(3 * fs_);
  mem.read_frames(3, 3, from_mem.data());
  EXPECT_TRUE(std::equal(from_mem.begin(), from_mem.end(), all.begin() + long(3 * fs_)));
  // Frames of another size are refused, naming the file.
  Dataset c = tiny_dataset();
  c.W = 6;
  c.images.resize(size_t(c.N) * c.T * c.frame_size());
  write_dataset(tmp("fc.h5"), c);
  try {
    DatasetFrames bad({tmp("fa.h5"), tmp("fc.h5")});
    FAIL() << "frames of two sizes accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fc.h5"), std::string::npos) << e.what();
  }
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

// Reading a file's structure throws the toolkit's error naming the object (the readers add the
// file, as for every h5 helper), where HDF5's C++ API would throw its own exceptions (not
// std::exception): a missing group, a dataset where a group is expected and the other way round.
TEST(H5, StructureReadsThrowTheToolkitsErrorNamingTheObject) {
  const std::string path = tmp("structure.h5");
  {
    H5::H5File f = h5::create(path);
    const double x[2] = {1, 2};
    h5::write<double>(f, "labels/a", x, {2});
    h5::write_strings(f, "labels/b", {"u", "v"});
    const uint8_t px[3] = {0, 1, 2};
    h5::write<uint8_t>(f, "frames", px, {3});
    h5::close(f, path);
  }
  H5::H5File f = h5::open_read(path);
  EXPECT_EQ(h5::member_names(h5::open_group(f, "labels")), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(h5::is_string_dataset(f, "labels/b"));
  EXPECT_FALSE(h5::is_string_dataset(f, "labels/a"));
  EXPECT_TRUE(h5::is_uint8_dataset(f, "frames"));
  EXPECT_FALSE(h5::is_uint8_dataset(f, "labels/a"));
  auto message = [&](auto&& read) -> std::string {
    try {
      read();
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(message([&] { h5::open_group(f, "train"); }), "missing group train");
  EXPECT_EQ(message([&] { h5::open_group(f, "frames"); }), "frames is not a group");
  EXPECT_EQ(message([&] { h5::is_string_dataset(f, "labels"); }), "labels is not a dataset");
  EXPECT_EQ(message([&] { h5::is_uint8_dataset(f, "nothing"); }), "missing dataset nothing");
}

// A reader names its file once: it adds the path to a helper's message, unless the message (a
// damaged file's) begins with it already.
TEST(H5, InFileNamesThePathOnce) {
  EXPECT_STREQ(h5::in_file("m.h5", std::runtime_error("missing group train")).what(), "m.h5: missing group train");
  EXPECT_STREQ(h5::in_file("m.h5", std::runtime_error("m.h5: dataset /a claims 9 bytes")).what(),
               "m.h5: dataset /a claims 9 bytes");
  EXPECT_STREQ(h5::in_file("m.h5", std::runtime_error("m.h5x: other file")).what(), "m.h5: m.h5x: other file");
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

TEST(Paths, SourcesAreRecordedRelativeToTheRecordersFolder) {
  EXPECT_EQ(recorded_path("runs/a/cae.h5", "runs/a/model.h5"), "cae.h5");
  EXPECT_EQ(recorded_path("runs/a/x/../play.h5", "runs/a/sub/../cae.h5"), "play.h5");
  EXPECT_EQ(recorded_path("runs/a/w.h5 + runs/a/p.h5", "runs/a/cae.h5"), "w.h5 + p.h5");
  EXPECT_EQ(recorded_path("/data/world.h5", "runs/a/model.h5"), "/data/world.h5");  // outside: absolute
  EXPECT_EQ(recorded_path("runs/b/cae.h5", "runs/a/model.h5"), (fs::current_path() / "runs/b/cae.h5").string());
  EXPECT_EQ(recorded_path("", "runs/a/model.h5"), "");
}

TEST(Paths, RecordedSourceIsFoundFromTheRecordersFolder) {
  const std::string dir = tmp("moved_run");
  fs::create_directories(dir);
  std::ofstream(dir + "/cae.h5") << "x";
  EXPECT_EQ(resolve_recorded_path("cae.h5", dir + "/model.h5"), dir + "/cae.h5");
  EXPECT_EQ(resolve_recorded_path(recorded_path(dir + "/cae.h5", dir + "/model.h5"), dir + "/model.h5"), dir + "/cae.h5");
  // Files of older versions recorded paths from the writer's working directory.
  EXPECT_EQ(resolve_recorded_path("runs/old/cae.h5", dir + "/model.h5"), dir + "/cae.h5");
  EXPECT_EQ(resolve_recorded_path(dir + "/cae.h5", "/elsewhere/model.h5"), dir + "/cae.h5");
  EXPECT_EQ(resolve_recorded_path("none.h5", dir + "/model.h5"), dir + "/none.h5");  // where it should be
  EXPECT_EQ(resolve_recorded_path("cae.h5 + none.h5", dir + "/model.h5"), dir + "/cae.h5 + " + dir + "/none.h5");
  EXPECT_EQ(resolve_recorded_path("", dir + "/model.h5"), "");
  // An absolute path of a run that has moved: the file of the same name beside.
  EXPECT_EQ(resolve_recorded_path("/gone/run/cae.h5", dir + "/model.h5"), dir + "/cae.h5");
  EXPECT_EQ(resolve_recorded_path("/gone/run/none.h5", dir + "/model.h5"), "/gone/run/none.h5");
  // A recorder reached through a link in another folder: its sources are beside the link's target.
  const std::string other = tmp("elsewhere");
  fs::create_directories(other);
  fs::remove(other + "/model.h5");
  std::ofstream(dir + "/model.h5") << "x";
  fs::create_symlink(dir + "/model.h5", other + "/model.h5");
  EXPECT_EQ(resolve_recorded_path("cae.h5", other + "/model.h5"), fs::weakly_canonical(dir + "/cae.h5").string());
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

TEST(ThreadTeam, RunsEveryIndexOnceOnItsOwnThreadCallAfterCall) {
  cslens::ThreadTeam team(3);
  ASSERT_EQ(team.size(), 3);
  for (int call = 0; call < 2000; ++call) {  // many short calls: the spinning and the sleeping hand-overs
    const int n = 1 + call % 4;                // 4 is clamped to the team's 3
    std::vector<int> hits(4, 0);
    std::vector<std::thread::id> ids(4);
    team.run(n, [&](int t) {
      ++hits[size_t(t)];
      ids[size_t(t)] = std::this_thread::get_id();
    });
    const int m = std::min(n, 3);
    for (int t = 0; t < 4; ++t) ASSERT_EQ(hits[size_t(t)], t < m ? 1 : 0) << "call " << call << ", index " << t;
    EXPECT_EQ(ids[0], std::this_thread::get_id());  // index 0 on the caller
    for (int t = 1; t < m; ++t) EXPECT_NE(ids[size_t(t)], ids[0]);
    if (call % 500 == 499) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // past the spin: asleep
  }
}

TEST(ThreadTeam, RethrowsTheLowestIndexsErrorAfterAllHaveReturnedAndStaysUsable) {
  cslens::ThreadTeam team(2);
  std::atomic<int> returned{0};
  try {
    team.run(2, [&](int t) {
      std::this_thread::sleep_for(std::chrono::milliseconds(t == 1 ? 20 : 0));
      ++returned;
      throw std::runtime_error("index " + std::to_string(t));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "index 0");
  }
  EXPECT_EQ(returned.load(), 2);
  int sum = 0;
  std::mutex m;
  team.run(2, [&](int t) {
    std::lock_guard<std::mutex> lock(m);
    sum += t + 1;
  });
  EXPECT_EQ(sum, 3);
  EXPECT_THROW(cslens::ThreadTeam(0), std::invalid_argument);
}

// for_each_index: every index once, each thread's worker made once, at most n threads; the errors of
// two indices thrown on whichever threads: the lower index's is rethrown, whatever the thread count,
// after the other indices ran; its type kept.
TEST(ForEachIndex, VisitsEveryIndexOnceAndRethrowsTheLowestIndexsError) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<int> hits(50, 0);
    std::atomic<int> workers{0};
    std::mutex m;
    std::set<std::thread::id> ids;
    cslens::for_each_index(50, threads, [&] {
      ++workers;
      return [&](long i) {
        ++hits[size_t(i)];
        std::lock_guard<std::mutex> lock(m);
        ids.insert(std::this_thread::get_id());
      };
    });
    EXPECT_EQ(hits, std::vector<int>(50, 1)) << threads << " thread(s)";
    EXPECT_EQ(workers.load(), std::min(threads, 50));
    EXPECT_LE(int(ids.size()), threads);
    std::atomic<int> ran{0};
    try {
      cslens::for_each_index(20, threads, [&] {
        return [&](long i) {
          ++ran;
          if (i == 13) throw std::out_of_range("index 13");
          if (i == 7) {
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
            throw std::runtime_error("index 7");
          }
        };
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "index 7") << threads << " thread(s)";
    }
    EXPECT_EQ(ran.load(), 20) << "an error stopped the other indices";
  }
  int calls = 0;
  cslens::for_each_index(0, 2, [&] { ++calls; return [](long) {}; });
  cslens::for_each_index(3, 2, [&] { ++calls; return [](long) {}; });
  EXPECT_EQ(calls, 2);  // none for no indices; two threads for three
}

// A background save runs while the caller goes on; the next start or wait waits for it and
// rethrows its error once; the destructor waits for a save under way.
TEST(BackgroundSave, RunsOneSaveAtATimeAndRethrowsItsError) {
  std::atomic<int> done{0};
  std::vector<int> order;
  {
    BackgroundSave s;
    for (int i = 0; i < 3; ++i)
      s.start([&, i] {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        order.push_back(i);  // one save at a time: no two of these run together
        ++done;
      });
    s.wait();
    EXPECT_EQ(done.load(), 3);
    EXPECT_EQ(order, (std::vector<int>{0, 1, 2}));
    s.start([] { throw std::runtime_error("cannot write cae.h5: disk full"); });
    try {
      s.wait();
      ADD_FAILURE() << "the save's error was not rethrown";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "cannot write cae.h5: disk full");
    }
    EXPECT_NO_THROW(s.wait());  // once only
    s.start([] { throw std::runtime_error("full"); });
    EXPECT_THROW(s.start([&] { ++done; }), std::runtime_error);  // the error of the save before
    s.start([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      ++done;
    });
  }  // the destructor waits for the last save
  EXPECT_EQ(done.load(), 4);
}
