#include "mtrnn/training_data.hpp"

#include <cmath>
#include <stdexcept>

#include "nn/features.hpp"

namespace cslens::mtrnn {
namespace {

inline float scale1(float x, float mn, float mx, double lo, double hi) {
  if (mx == mn) return float((lo + hi) / 2);
  return float(lo + (hi - lo) * (double(x) - mn) / (double(mx) - mn));  // lo + (hi-lo)(x-min)/(max-min)
}
inline float unscale1(double s, float mn, float mx, double lo, double hi) {
  return float(mn + (double(mx) - mn) * (s - lo) / (hi - lo));         // min + (max-min)(s-lo)/(hi-lo)
}

void check_finite(const std::vector<float>& v, int T, int d, const std::string& what) {
  for (size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k])) {
      const size_t row = k / d;
      throw std::runtime_error(what + " has a non-finite value (" + std::to_string(v[k]) + ") at sequence " +
                               std::to_string(row / T) + ", step " + std::to_string(row % T) + ", dimension " +
                               std::to_string(k % d));
    }
}

}  // namespace

void Normalisation::validate() const {
  if (features_min.size() != features_max.size() || joints_min.size() != joints_max.size())
    throw std::invalid_argument("normalisation bounds: min and max have different lengths");
  auto check = [](const std::vector<float>& mn, const std::vector<float>& mx, const char* name) {
    for (size_t i = 0; i < mn.size(); ++i)
      if (!std::isfinite(mn[i]) || !std::isfinite(mx[i]) || mx[i] < mn[i])
        throw std::invalid_argument(std::string("normalisation bounds: ") + name + "[" + std::to_string(i) +
                                    "] is not a finite interval");
  };
  check(features_min, features_max, "features");
  check(joints_min, joints_max, "joints");
  if (!(feature_hi > feature_lo) || !(joint_hi > joint_lo))
    throw std::invalid_argument("normalisation ranges must have hi > lo");
}

void Normalisation::scale_rows(const float* features, const float* joints, long n, float* io) const {
  const int F = this->F(), D = this->D();
  for (long r = 0; r < n; ++r) {
    for (int i = 0; i < F; ++i)
      io[r * (F + D) + i] = scale1(features[r * F + i], features_min[i], features_max[i], feature_lo, feature_hi);
    for (int j = 0; j < D; ++j)
      io[r * (F + D) + F + j] = scale1(joints[r * D + j], joints_min[j], joints_max[j], joint_lo, joint_hi);
  }
}

void Normalisation::unscale_rows(const double* io, long n, float* features, float* joints) const {
  const int F = this->F(), D = this->D();
  for (long r = 0; r < n; ++r) {
    for (int i = 0; i < F; ++i)
      features[r * F + i] = unscale1(io[r * (F + D) + i], features_min[i], features_max[i], feature_lo, feature_hi);
    for (int j = 0; j < D; ++j)
      joints[r * D + j] = unscale1(io[r * (F + D) + F + j], joints_min[j], joints_max[j], joint_lo, joint_hi);
  }
}

MatR<float> TrainingData::io_frame(int t) const {
  MatR<float> out(N, F + D);
  for (int n = 0; n < N; ++n)
    norm.scale_rows(&features[(size_t(n) * T + t) * F], &joints[(size_t(n) * T + t) * D], 1, out.row(n).data());
  return out;
}

MatR<float> TrainingData::io() const {
  MatR<float> out(long(T) * N, F + D);  // row t*N + n
  for (int t = 0; t < T; ++t) out.middleRows(long(t) * N, N) = io_frame(t);
  return out;
}

MatR<float> TrainingData::goal_scaled() const {
  const long E = long(experiment_name.size());
  MatR<float> out(E, F);
  std::vector<float> none(D, 0.0f), io(F + D);
  for (long e = 0; e < E; ++e) {
    norm.scale_rows(&goal_features[e * F], none.data(), 1, io.data());
    for (int i = 0; i < F; ++i) out(e, i) = io[i];
  }
  return out;
}

TrainingData read_training_data(const std::string& path, const Normalisation* bounds) {
  nn::FeaturesFile ff = nn::read_features(path);  // the format's one reader: format, version, shapes
  TrainingData d;
  d.path = path;
  try {
    d.N = ff.N, d.T = ff.T, d.F = ff.F, d.D = ff.D;
    if (d.N < 1 || d.T < 2)
      throw std::runtime_error("needs at least one sequence of at least 2 steps, found " + std::to_string(d.N) +
                               " of " + std::to_string(d.T));
    d.features = std::move(ff.features);
    d.joints = std::move(ff.joints);
    check_finite(d.features, d.T, d.F, "/features");
    check_finite(d.joints, d.T, d.D, "/joints");
    if (bounds) {
      d.norm = *bounds;
    } else {
      d.norm.features_min = ff.bounds.features_min;
      d.norm.features_max = ff.bounds.features_max;
      d.norm.joints_min = ff.bounds.joints_min;
      d.norm.joints_max = ff.bounds.joints_max;
      d.norm.feature_lo = ff.feature_range.lo, d.norm.feature_hi = ff.feature_range.hi;
      d.norm.joint_lo = ff.joint_range.lo, d.norm.joint_hi = ff.joint_range.hi;
    }
    d.norm.validate();
    if (d.norm.F() != d.F || d.norm.D() != d.D)
      throw std::runtime_error("bounds are for " + std::to_string(d.norm.F()) + " features and " +
                               std::to_string(d.norm.D()) + " joints, the data has " + std::to_string(d.F) +
                               " and " + std::to_string(d.D));
    d.cae = ff.cae;
    d.dataset = ff.dataset;
    d.labels = ff.labels;
    d.experiment_name = ff.experiment_name;
    d.experiment_sequence.assign(ff.experiment_sequence.begin(), ff.experiment_sequence.end());
    d.goal_features = ff.goal_features;
    check_finite(d.goal_features, 1, d.F, "/experiments/goal_features");
  } catch (const std::exception& e) {
    throw h5::in_file(path, e);
  }
  return d;
}

}  // namespace cslens::mtrnn
