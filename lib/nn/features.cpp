#include "nn/features.hpp"

#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "core/paths.hpp"

namespace cslens::nn {

void min_max(const float* x, long n, int dim, std::vector<float>& mn, std::vector<float>& mx) {
  if (n <= 0 || dim <= 0) throw std::invalid_argument("min_max: need at least one row and one dimension");
  mn.assign(x, x + dim);
  mx.assign(x, x + dim);
  for (long i = 1; i < n; ++i)
    for (int d = 0; d < dim; ++d) {
      mn[d] = std::min(mn[d], x[i * dim + d]);
      mx[d] = std::max(mx[d], x[i * dim + d]);
    }
}

void scale(const float* x, long n, int dim, const float* mn, const float* mx, Range r, float* out) {
  for (long i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) {
      const double span = double(mx[d]) - double(mn[d]);
      // scaled = lo + (hi - lo) (x - min) / (max - min);  (lo + hi) / 2 when max == min
      out[i * dim + d] = span > 0 ? float(r.lo + (r.hi - r.lo) * (double(x[i * dim + d]) - mn[d]) / span)
                                  : float(0.5 * (r.lo + r.hi));
    }
}

void unscale(const float* s, long n, int dim, const float* mn, const float* mx, Range r, float* out) {
  for (long i = 0; i < n; ++i)
    for (int d = 0; d < dim; ++d) {
      const double span = double(mx[d]) - double(mn[d]);
      // x = min + (max - min) (scaled - lo) / (hi - lo)
      out[i * dim + d] = float(mn[d] + span * (double(s[i * dim + d]) - r.lo) / (r.hi - r.lo));
    }
}

void write_features(const std::string& path, const FeaturesFile& ff) {
  using S = h5::Shape;
  const hsize_t N = ff.N, T = ff.T, F = ff.F, D = ff.D;
  if (ff.features.size() != N * T * F || ff.joints.size() != N * T * D)
    throw std::invalid_argument("write_features: features or joints size does not match [N, T, F/D]");
  if (ff.bounds.features_min.size() != F || ff.bounds.features_max.size() != F ||
      ff.bounds.joints_min.size() != D || ff.bounds.joints_max.size() != D)
    throw std::invalid_argument("write_features: bounds must have F and D entries");
  ensure_parent_dir(path);
  AtomicFile af(path);
  try {
    H5::H5File f = h5::create(af.temp_path());
    h5::write_format(f, kFeaturesFormat, kFeaturesVersion);
    h5::set_attr(f, "feature_range_lo", ff.feature_range.lo);
    h5::set_attr(f, "feature_range_hi", ff.feature_range.hi);
    h5::set_attr(f, "joint_range_lo", ff.joint_range.lo);
    h5::set_attr(f, "joint_range_hi", ff.joint_range.hi);
    h5::set_attr(f, "cae", recorded_path(ff.cae, path));
    h5::set_attr(f, "dataset", recorded_path(ff.dataset, path));
    h5::write(f, "features", ff.features.data(), S{N, T, F});
    h5::write(f, "joints", ff.joints.data(), S{N, T, D});
    h5::write(f, "bounds/features_min", ff.bounds.features_min.data(), S{F});
    h5::write(f, "bounds/features_max", ff.bounds.features_max.data(), S{F});
    h5::write(f, "bounds/joints_min", ff.bounds.joints_min.data(), S{D});
    h5::write(f, "bounds/joints_max", ff.bounds.joints_max.data(), S{D});
    write_labels(f, ff.labels);
    if (!ff.experiment_name.empty()) {
      const hsize_t E = ff.experiment_name.size();
      h5::write_strings(f, "experiments/name", ff.experiment_name);
      h5::write(f, "experiments/sequence", ff.experiment_sequence.data(), S{E});
      h5::write(f, "experiments/goal_features", ff.goal_features.data(), S{E, F});
    }
    h5::close(f, af.target_path());  // surfaces write errors before the rename
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot write features file " + path + ": " + e.getDetailMsg());
  }
  af.commit();
}

namespace {

std::vector<float> read_vec(const H5::Group& f, const std::string& name, hsize_t n) {
  h5::Shape s;
  auto v = h5::read<float>(f, name, &s);
  if (s != h5::Shape{n})
    throw std::runtime_error("/" + name + " has shape " + h5::shape_str(s) + ", expected [" + std::to_string(n) + "]");
  return v;
}

Bounds read_bounds_of(const H5::H5File& f, hsize_t F, hsize_t D) {
  Bounds b;
  b.features_min = read_vec(f, "bounds/features_min", F);
  b.features_max = read_vec(f, "bounds/features_max", F);
  b.joints_min = read_vec(f, "bounds/joints_min", D);
  b.joints_max = read_vec(f, "bounds/joints_max", D);
  return b;
}

}  // namespace

FeaturesFile read_features(const std::string& path) {
  H5::H5File f = h5::open_read(path);
  h5::check_format(f, path, kFeaturesFormat, kFeaturesVersion);
  FeaturesFile ff;
  try {
    h5::Shape s;
    ff.features = h5::read<float>(f, "features", &s);
    if (s.size() != 3) throw std::runtime_error("/features has shape " + h5::shape_str(s) + ", expected [N, T, F]");
    ff.N = int(s[0]); ff.T = int(s[1]); ff.F = int(s[2]);
    const h5::Shape fs = s;
    ff.joints = h5::read<float>(f, "joints", &s);
    if (s.size() != 3 || int(s[0]) != ff.N || int(s[1]) != ff.T)
      throw std::runtime_error("/joints has shape " + h5::shape_str(s) + " but /features has shape " + h5::shape_str(fs) +
                               "; both must be [N, T, .] with the same N and T");
    ff.D = int(s[2]);
    ff.bounds = read_bounds_of(f, ff.F, ff.D);
    // Optional for files made by other programs: the ranges (the paper's by default), the source
    // paths and the labels.
    if (h5::has_attr(f, "feature_range_lo")) {
      ff.feature_range = {h5::attr_double(f, "feature_range_lo"), h5::attr_double(f, "feature_range_hi")};
      ff.joint_range = {h5::attr_double(f, "joint_range_lo"), h5::attr_double(f, "joint_range_hi")};
    }
    if (h5::has_attr(f, "cae")) ff.cae = resolve_recorded_path(h5::attr_string(f, "cae"), path);
    if (h5::has_attr(f, "dataset")) ff.dataset = resolve_recorded_path(h5::attr_string(f, "dataset"), path);
    if (h5::exists(f, "labels/name")) ff.labels = read_labels(f);
    if (h5::exists(f, "experiments/name")) {
      ff.experiment_name = h5::read_strings(f, "experiments/name");
      ff.experiment_sequence = h5::read<int32_t>(f, "experiments/sequence");
      ff.goal_features = h5::read<float>(f, "experiments/goal_features", &s);
      if (s != h5::Shape{hsize_t(ff.experiment_name.size()), hsize_t(ff.F)})
        throw std::runtime_error("/experiments/goal_features has shape " + h5::shape_str(s) + ", expected [" +
                                 std::to_string(ff.experiment_name.size()) + ", " + std::to_string(ff.F) + "]");
      if (ff.experiment_sequence.size() != ff.experiment_name.size())
        throw std::runtime_error("/experiments/sequence has " + std::to_string(ff.experiment_sequence.size()) +
                                 " entries for " + std::to_string(ff.experiment_name.size()) + " experiments");
      for (size_t e = 0; e < ff.experiment_sequence.size(); ++e)
        if (ff.experiment_sequence[e] < 0 || ff.experiment_sequence[e] >= ff.N)
          throw std::runtime_error("/experiments/sequence[" + std::to_string(e) + "] = " +
                                   std::to_string(ff.experiment_sequence[e]) + " is not a sequence index");
    }
  } catch (const H5::Exception& e) {
    throw std::runtime_error(path + ": cannot read the features file (truncated or damaged?): " + e.getDetailMsg());
  } catch (const std::exception& e) {
    throw h5::in_file(path, e);
  }
  return ff;
}

Bounds read_bounds(const std::string& path) {
  H5::H5File f = h5::open_read(path);
  h5::check_format(f, path, kFeaturesFormat, kFeaturesVersion);
  try {
    const auto F = h5::shape_of(f, "bounds/features_min"), D = h5::shape_of(f, "bounds/joints_min");
    if (F.size() != 1 || D.size() != 1) throw std::runtime_error("/bounds datasets must be one-dimensional");
    return read_bounds_of(f, F[0], D[0]);
  } catch (const std::exception& e) {
    throw h5::in_file(path, e);
  }
}

}  // namespace cslens::nn
