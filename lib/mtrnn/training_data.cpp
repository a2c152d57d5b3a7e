#include "mtrnn/training_data.hpp"

#include <cmath>
#include <stdexcept>

#include "core/h5.hpp"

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
  H5::H5File f = h5::open_read(path);
  h5::check_format(f, path, "cslens-features", 1);
  TrainingData d;
  d.path = path;
  try {
    h5::Shape fs, js;
    d.features = h5::read<float>(f, "features", &fs);
    d.joints = h5::read<float>(f, "joints", &js);
    if (fs.size() != 3 || js.size() != 3 || fs[0] != js[0] || fs[1] != js[1])
      throw std::runtime_error("/features has shape " + h5::shape_str(fs) + " but /joints has shape " +
                               h5::shape_str(js) + "; both must be [N, T, .] with the same N and T");
    d.N = int(fs[0]);
    d.T = int(fs[1]);
    d.F = int(fs[2]);
    d.D = int(js[2]);
    if (d.N < 1 || d.T < 2) throw std::runtime_error("needs at least one sequence of at least 2 steps, found " +
                                                     h5::shape_str(fs));
    check_finite(d.features, d.T, d.F, "/features");
    check_finite(d.joints, d.T, d.D, "/joints");
    if (bounds) {
      d.norm = *bounds;
    } else {
      d.norm.features_min = h5::read<float>(f, "bounds/features_min");
      d.norm.features_max = h5::read<float>(f, "bounds/features_max");
      d.norm.joints_min = h5::read<float>(f, "bounds/joints_min");
      d.norm.joints_max = h5::read<float>(f, "bounds/joints_max");
      if (h5::has_attr(f, "feature_range_lo")) {
        d.norm.feature_lo = h5::attr_double(f, "feature_range_lo");
        d.norm.feature_hi = h5::attr_double(f, "feature_range_hi");
        d.norm.joint_lo = h5::attr_double(f, "joint_range_lo");
        d.norm.joint_hi = h5::attr_double(f, "joint_range_hi");
      }
    }
    d.norm.validate();
    if (d.norm.F() != d.F || d.norm.D() != d.D)
      throw std::runtime_error("bounds are for " + std::to_string(d.norm.F()) + " features and " +
                               std::to_string(d.norm.D()) + " joints, the data has " + std::to_string(d.F) +
                               " and " + std::to_string(d.D));
    if (h5::has_attr(f, "cae")) d.cae = h5::attr_string(f, "cae");
    if (h5::has_attr(f, "dataset")) d.dataset = h5::attr_string(f, "dataset");
    if (h5::exists(f, "labels/name")) {
      d.labels = read_labels(f);
    }
    if (h5::exists(f, "experiments/name")) {
      d.experiment_name = h5::read_strings(f, "experiments/name");
      auto seq = h5::read<int32_t>(f, "experiments/sequence");
      d.experiment_sequence.assign(seq.begin(), seq.end());
      h5::Shape gs;
      d.goal_features = h5::read<float>(f, "experiments/goal_features", &gs);
      if (gs.size() != 2 || gs[0] != d.experiment_name.size() || int(gs[1]) != d.F)
        throw std::runtime_error("/experiments/goal_features has shape " + h5::shape_str(gs) + ", expected [" +
                                 std::to_string(d.experiment_name.size()) + ", " + std::to_string(d.F) + "]");
      for (size_t e = 0; e < d.experiment_sequence.size(); ++e)
        if (d.experiment_sequence[e] < 0 || d.experiment_sequence[e] >= d.N)
          throw std::runtime_error("/experiments/sequence[" + std::to_string(e) + "] = " +
                                   std::to_string(d.experiment_sequence[e]) + " is not a sequence index");
      check_finite(d.goal_features, 1, d.F, "/experiments/goal_features");
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return d;
}

}  // namespace cslens::mtrnn
