// What the MTRNN learns from: a features file (format "cslens-features" v1, see notes in README)
// turned into scaled IO vectors, and the scaling that maps them back.
//
// Dimension legend:  N = sequences, T = frames, F = image features (20), D = joints (6),
//                    IO = F + D (image features first), E = experiments.
// IO node values:  scaled = lo + (hi - lo) (x - min) / (max - min)   (max == min -> (lo + hi) / 2)
//   features to [feature_lo, feature_hi] = [-1, 1], joints to [joint_lo, joint_hi] = [-0.8, 0.8],
//   with min/max taken from the features file's /bounds (the training set's).
#pragma once
#include <string>
#include <vector>

#include "core/dataset.hpp"
#include "mtrnn/bptt.hpp"

namespace cslens::mtrnn {

struct Normalisation {
  std::vector<float> features_min, features_max;  // (F)
  std::vector<float> joints_min, joints_max;      // (D)
  double feature_lo = -1, feature_hi = 1, joint_lo = -0.8, joint_hi = 0.8;
  int F() const { return int(features_min.size()); }
  int D() const { return int(joints_min.size()); }

  // x: n rows of [F features | D joints] in raw units -> scaled IO (n, F + D), and back.
  void scale_rows(const float* features, const float* joints, long n, float* io) const;
  void unscale_rows(const double* io, long n, float* features, float* joints) const;
  void validate() const;  // throws std::invalid_argument naming the bound that is wrong
};

struct TrainingData {
  std::string path, cae, dataset;  // the features file and where it came from
  int N = 0, T = 0, F = 0, D = 0;
  std::vector<float> features;     // (N, T, F) raw CAE code
  std::vector<float> joints;       // (N, T, D) radians
  Normalisation norm;
  Labels labels;
  std::vector<std::string> experiment_name;  // (E)
  std::vector<int> experiment_sequence;      // (E)
  std::vector<float> goal_features;          // (E, F) raw

  MatR<float> io() const;                // (T*N, IO) step-major scaled IO (bptt.hpp layout)
  MatR<float> io_frame(int t) const;     // (N, IO) scaled IO at frame t
  MatR<float> goal_scaled() const;       // (E, F) scaled goal image features
};

// Reads and checks a features file: shapes of /features and /joints must agree (the message names
// both), values and bounds must be finite (a NaN is reported with its sequence and step).
// `bounds` (when given) replaces the file's own bounds: an evaluation set is scaled like training.
TrainingData read_training_data(const std::string& path, const Normalisation* bounds = nullptr);

}  // namespace cslens::mtrnn
