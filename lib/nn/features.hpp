// The features file (HDF5, format "cslens-features" version 1) and the rescaling of features and
// joints to the MTRNN's ranges (the paper: features to [-1, 1], joints to [-0.8, 0.8]).
//
// Dimension legend: N = sequences, T = steps, F = features (20), D = joints (6), E = experiments.
//   /features float32 [N, T, F]   raw CAE code (tanh outputs)
//   /joints   float32 [N, T, D]   radians
//   /bounds/features_min, /bounds/features_max  float32 [F]   over the TRAINING set
//   /bounds/joints_min,   /bounds/joints_max    float32 [D]
//   root attributes feature_range_lo/hi (-1, 1), joint_range_lo/hi (-0.8, 0.8), cae, dataset
//   /labels/*  copied;  /experiments/{name, sequence} copied, /experiments/goal_features [E, F]
// Scaling, per dimension d:  scaled = lo + (hi - lo) (x - min_d) / (max_d - min_d)
//                            (max_d == min_d -> scaled = (lo + hi) / 2);  unscale inverts it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/dataset.hpp"

namespace cslens::nn {

inline constexpr const char* kFeaturesFormat = "cslens-features";
inline constexpr int kFeaturesVersion = 1;

struct Range {
  double lo = -1, hi = 1;
};
inline constexpr Range kFeatureRange{-1.0, 1.0};
inline constexpr Range kJointRange{-0.8, 0.8};

// min (dim), max (dim) over the rows of x (n, dim); throws std::invalid_argument if n == 0.
void min_max(const float* x, long n, int dim, std::vector<float>& min, std::vector<float>& max);
// out (n, dim) = scaled x (n, dim); out may alias x.
void scale(const float* x, long n, int dim, const float* min, const float* max, Range r, float* out);
// out (n, dim) = min + (max - min) (s - lo) / (hi - lo); constant dimensions map back to min.
void unscale(const float* s, long n, int dim, const float* min, const float* max, Range r, float* out);

struct Bounds {
  std::vector<float> features_min, features_max;  // (F)
  std::vector<float> joints_min, joints_max;      // (D)
};

struct FeaturesFile {
  int N = 0, T = 0, F = 0, D = 0;
  std::vector<float> features;  // (N, T, F)
  std::vector<float> joints;    // (N, T, D)
  Bounds bounds;
  Range feature_range = kFeatureRange, joint_range = kJointRange;
  std::string cae, dataset;     // source paths
  Labels labels;
  std::vector<std::string> experiment_name;  // (E)
  std::vector<int32_t> experiment_sequence;  // (E)
  std::vector<float> goal_features;          // (E, F)
};

void write_features(const std::string& path, const FeaturesFile& f);  // atomic
FeaturesFile read_features(const std::string& path);  // throws std::runtime_error naming file and field
// Only the bounds (and ranges) of a features file, for `encode --bounds`.
Bounds read_bounds(const std::string& path);

}  // namespace cslens::nn
