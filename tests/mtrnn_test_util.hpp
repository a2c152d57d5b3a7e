// Shared helpers of the MTRNN tests: a synthetic features file (format "cslens-features" v1)
// whose sequences are smooth, distinct curves, written with the core HDF5 helpers.
#pragma once
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <unistd.h>

#include <random>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "mtrnn/generation.hpp"
#include "mtrnn/recognition.hpp"
#include "temp_dir.hpp"

namespace mtrnn_test {

inline std::string tmp(const std::string& name) {
  return (cslens_test::process_temp_dir("mtrnn-test") / name).string();
}

// Same length and the same bits (a float vector of any Eigen type with size() and data()).
template <class V>
bool bit_equal(const V& a, const V& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(*a.data()) * size_t(a.size())) == 0;
}

// The message of the exception f throws, "" when it throws none.
inline std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// A recognition task with a known answer: a random network (IO 4, Cf 6, Cs 2, 3 image nodes) and
// the sequence it generates from Cs(0) = truth = (0.8, -0.5) and a fixed IO(0), T = 30 steps.
struct HeldOutTask {
  static constexpr int T = 30;
  cslens::mtrnn::Architecture arch = cslens::mtrnn::Architecture::grouped(4, 6, 2, 1.0, 3.0, 8.0, 3);
  cslens::mtrnn::Vec<float> theta;
  cslens::mtrnn::MatR<float> truth{1, 2}, io0{1, 4}, seq;  // seq (T, IO)
  cslens::mtrnn::RecognitionTask task;

  HeldOutTask() {
    std::mt19937 rng(11);
    std::normal_distribution<double> normal(0.0, 1.0);
    theta.resize(cslens::mtrnn::param_count(arch));
    for (long k = 0; k < theta.size(); ++k) theta[k] = float(0.6 * normal(rng));
    truth << 0.8f, -0.5f;
    io0 << 0.2f, -0.1f, 0.3f, 0.0f;
    seq = cslens::mtrnn::generate<float>(arch, params(), truth, io0, T);
    task.T = T;
    task.io0 = io0;
    task.first = seq.row(1);
    task.goal = seq.row(T - 1).head(3);
  }
  cslens::mtrnn::ParamsView<float> params() const { return {theta.data(), arch.N()}; }
};

struct SyntheticFeatures {
  int N = 4, T = 24, F = 3, D = 2;
  std::vector<float> features, joints;  // (N, T, F), (N, T, D)
  int bad_joint_T = -1;                 // != -1: /joints gets this many steps (shape mismatch)
  int nan_sequence = -1, nan_step = -1; // >= 0: a NaN in /features there
  bool experiments = false;
  int goal_F = -1;                      // != -1: goal features of this width

  SyntheticFeatures() {
    features.resize(size_t(N) * T * F);
    joints.resize(size_t(N) * T * D);
    for (int n = 0; n < N; ++n)
      for (int t = 0; t < T; ++t) {
        const double s = double(t) / (T - 1);
        for (int i = 0; i < F; ++i)
          features[(size_t(n) * T + t) * F + i] = float(0.6 * std::sin(3.0 * s * (i + 1) + 0.9 * n));
        for (int j = 0; j < D; ++j)
          joints[(size_t(n) * T + t) * D + j] = float(0.3 * (n + 1) * s * s * (j == 0 ? 1 : -1) + 0.1 * j);
      }
  }

  void write(const std::string& path) const {
    cslens::AtomicFile af(path);
    {
      H5::H5File f = cslens::h5::create(af.temp_path());
      cslens::h5::write_format(f, "cslens-features", 1);
      std::vector<float> fe = features;
      if (nan_sequence >= 0) fe[(size_t(nan_sequence) * T + nan_step) * F + 1] = std::nanf("");
      cslens::h5::write<float>(f, "features", fe.data(), {hsize_t(N), hsize_t(T), hsize_t(F)});
      const int jt = bad_joint_T > 0 ? bad_joint_T : T;
      std::vector<float> jo(size_t(N) * jt * D, 0.f);
      std::copy(joints.begin(), joints.begin() + std::min(jo.size(), joints.size()), jo.begin());
      cslens::h5::write<float>(f, "joints", jo.data(), {hsize_t(N), hsize_t(jt), hsize_t(D)});
      std::vector<float> fmin(F, -1.f), fmax(F, 1.f), jmin(D, -1.f), jmax(D, 1.5f);
      cslens::h5::write<float>(f, "bounds/features_min", fmin.data(), {hsize_t(F)});
      cslens::h5::write<float>(f, "bounds/features_max", fmax.data(), {hsize_t(F)});
      cslens::h5::write<float>(f, "bounds/joints_min", jmin.data(), {hsize_t(D)});
      cslens::h5::write<float>(f, "bounds/joints_max", jmax.data(), {hsize_t(D)});
      cslens::h5::set_attr(f, "feature_range_lo", -1.0);
      cslens::h5::set_attr(f, "feature_range_hi", 1.0);
      cslens::h5::set_attr(f, "joint_range_lo", -0.8);
      cslens::h5::set_attr(f, "joint_range_hi", 0.8);
      cslens::h5::set_attr(f, "cae", "cae.h5");
      cslens::h5::set_attr(f, "dataset", "world.h5");
      std::vector<std::string> tool, object, action, effect, name;
      for (int n = 0; n < N; ++n) {
        tool.push_back(n % 2 ? "rake" : "stick");
        object.push_back("ball");
        action.push_back(n < 2 ? "pull low" : "push high");
        effect.push_back("rolls");
        name.push_back(tool.back() + "/ball/" + action.back() + " " + std::to_string(n));
      }
      cslens::h5::write_strings(f, "labels/tool", tool);
      cslens::h5::write_strings(f, "labels/object", object);
      cslens::h5::write_strings(f, "labels/action", action);
      cslens::h5::write_strings(f, "labels/effect", effect);
      cslens::h5::write_strings(f, "labels/name", name);
      if (experiments) {  // experiment e starts from sequence e and aims at that sequence's last frame
        const int E = 2, gF = goal_F > 0 ? goal_F : F;
        cslens::h5::write_strings(f, "experiments/name", {"A_X", "A_Y"});
        std::vector<int32_t> seq = {1, 2};
        cslens::h5::write<int32_t>(f, "experiments/sequence", seq.data(), {hsize_t(E)});
        std::vector<float> goal(size_t(E) * gF, 0.f);
        for (int e = 0; e < E; ++e)
          for (int i = 0; i < std::min(F, gF); ++i) goal[size_t(e) * gF + i] = features[(size_t(seq[e]) * T + T - 1) * F + i];
        cslens::h5::write<float>(f, "experiments/goal_features", goal.data(), {hsize_t(E), hsize_t(gF)});
      }
    }
    af.commit();
  }
};

// A synthetic features file with /experiments at tmp(name), written once per test process.
inline std::string experiment_features(const std::string& name) {
  const std::string path = tmp(name);
  if (!std::filesystem::exists(path)) {
    SyntheticFeatures sf;
    sf.experiments = true;
    sf.write(path);
  }
  return path;
}

}  // namespace mtrnn_test
