#include "mtrnn/checkpoint.hpp"

#include <cmath>

#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "core/paths.hpp"

namespace cslens::mtrnn {
namespace {

void write_f64(H5::Group& g, const std::string& name, const Eigen::Ref<const Vec<float>>& v, const h5::Shape& s) {
  std::vector<double> d(v.data(), v.data() + v.size());
  h5::write<double>(g, name, d.data(), s);
}

std::vector<float> read_as_float(const H5::Group& g, const std::string& name, const h5::Shape& expect) {
  h5::Shape s;
  std::vector<double> d = h5::read<double>(g, name, &s);
  if (s != expect)
    throw std::runtime_error("/" + name + " has shape " + h5::shape_str(s) + ", expected " + h5::shape_str(expect));
  return std::vector<float>(d.begin(), d.end());
}

}  // namespace

void save_checkpoint(const std::string& path, const Checkpoint& ck) {
  const Architecture& a = ck.arch;
  const hsize_t N = a.N(), P = param_count(a), S = ck.S, Cs = a.n_cs, IO = a.n_io;
  if (ck.theta.size() != long(P + S * Cs))
    throw std::invalid_argument("checkpoint: theta has " + std::to_string(ck.theta.size()) + " values, expected " +
                                std::to_string(P + S * Cs));
  ensure_parent_dir(path);
  AtomicFile af(path);
  {
    H5::H5File f = h5::create(af.temp_path());
    h5::write_format(f, kModelFormat, kModelVersion);
    write_f64(f, "W", ck.theta.head(N * N), {N, N});
    write_f64(f, "b", ck.theta.segment(N * N, N), {N});
    h5::write<double>(f, "tau", a.tau.data(), {N});
    const int32_t groups[3] = {a.n_io, a.n_cf, a.n_cs};
    h5::write<int32_t>(f, "groups", groups, {3});
    std::vector<uint8_t> mask = a.masked() ? a.mask : std::vector<uint8_t>(N * N, 1);
    h5::write<uint8_t>(f, "mask", mask.data(), {N, N});
    write_f64(f, "cs0", ck.theta.tail(S * Cs), {S, Cs});
    if (ck.io0.rows() != long(S) || ck.io0.cols() != long(IO))
      throw std::invalid_argument("checkpoint: io0 must be (S, IO)");
    h5::write<double>(f, "io0", ck.io0.data(), {S, IO});
    if (!ck.labels.name.empty()) write_labels(f, ck.labels);
    const Normalisation& n = ck.norm;
    h5::write<float>(f, "bounds/features_min", n.features_min.data(), {n.features_min.size()});
    h5::write<float>(f, "bounds/features_max", n.features_max.data(), {n.features_max.size()});
    h5::write<float>(f, "bounds/joints_min", n.joints_min.data(), {n.joints_min.size()});
    h5::write<float>(f, "bounds/joints_max", n.joints_max.data(), {n.joints_max.size()});
    h5::set_attr(f, "feature_range_lo", n.feature_lo);
    h5::set_attr(f, "feature_range_hi", n.feature_hi);
    h5::set_attr(f, "joint_range_lo", n.joint_lo);
    h5::set_attr(f, "joint_range_hi", n.joint_hi);
    h5::set_attr(f, "n_image", a.n_image);
    h5::set_attr(f, "steps", ck.T);
    h5::set_attr(f, "iteration", int64_t(ck.iteration));
    h5::set_attr(f, "loss", ck.loss);
    h5::set_attr(f, "features", recorded_path(ck.features, path));
    h5::set_attr(f, "cae", recorded_path(ck.cae, path));
    h5::set_attr(f, "dataset", recorded_path(ck.dataset, path));
    h5::set_attr(f, "scalar", "float32");
    const TrainConfig& t = ck.train;
    h5::set_attr(f, "optimizer", to_string(t.optimizer));
    h5::set_attr(f, "lr", t.lr);
    h5::set_attr(f, "beta1", t.beta1);
    h5::set_attr(f, "beta2", t.beta2);
    h5::set_attr(f, "eps", t.eps);
    h5::set_attr(f, "mixing", t.mixing);
    h5::set_attr(f, "clip_norm", t.clip_norm);
    h5::set_attr(f, "init_scale", t.init_scale);
    h5::set_attr(f, "seed", int64_t(t.seed));
    h5::set_attr(f, "decay_begin", int64_t(t.decay_begin));
    h5::set_attr(f, "decay_end", int64_t(t.decay_end));
    h5::set_attr(f, "lr_end", t.lr_end);
    h5::set_attr(f, "mixing_end", t.mixing_end);
    h5::set_attr(f, "final_weight", t.final_weight);
    h5::set_attr(f, "cs0_l2", t.cs0_l2);
    h5::set_attr(f, "io0_noise", t.io0_noise);
    h5::set_attr(f, "parts", t.parts);
    H5::Group tg = h5::require_group(f, "train");
    const hsize_t Pt = ck.theta.size();
    const bool has = long(ck.adam.m.size()) == long(Pt) && long(ck.adam.v.size()) == long(Pt);
    Vec<float> m = has ? Vec<float>(Eigen::Map<const Vec<float>>(ck.adam.m.data(), long(Pt))) : Vec<float>::Zero(Pt);
    Vec<float> v = has ? Vec<float>(Eigen::Map<const Vec<float>>(ck.adam.v.data(), long(Pt))) : Vec<float>::Zero(Pt);
    write_f64(tg, "adam_m", m, {Pt});
    write_f64(tg, "adam_v", v, {Pt});
    h5::set_attr(tg, "adam_t", int64_t(has ? ck.adam.t : 0));
    h5::write<double>(tg, "loss", ck.loss_log.data(), {ck.loss_log.size() / 2, 2});
    h5::close(f, af.target_path());  // surfaces write errors before the rename
  }
  af.commit();
}

namespace {

Architecture read_architecture(H5::H5File& f) {
  h5::Shape s;
  auto groups = h5::read<int32_t>(f, "groups", &s);
  if (s != h5::Shape{3}) throw std::runtime_error("/groups has shape " + h5::shape_str(s) + ", expected [3]");
  // Each group's size checked before any is added up (a damaged file's sizes overflowed N; fuzz/).
  constexpr int32_t kMaxGroup = 1 << 20;
  for (int k = 0; k < 3; ++k)
    if (groups[k] < 0 || groups[k] > kMaxGroup)
      throw std::runtime_error("/groups[" + std::to_string(k) + "] is " + std::to_string(groups[k]) +
                               " nodes; a group holds 0 to " + std::to_string(kMaxGroup));
  Architecture a;
  a.n_io = groups[0];
  a.n_cf = groups[1];
  a.n_cs = groups[2];
  a.n_image = int(h5::attr_int(f, "n_image"));
  const hsize_t N = hsize_t(a.N());
  a.tau = h5::read<double>(f, "tau", &s);
  if (s != h5::Shape{N}) throw std::runtime_error("/tau has shape " + h5::shape_str(s) + ", expected [N]");
  auto mask = h5::read<uint8_t>(f, "mask", &s);
  if (s != h5::Shape{N, N}) throw std::runtime_error("/mask has shape " + h5::shape_str(s) + ", expected [N, N]");
  bool full = true;
  for (uint8_t m : mask) full = full && m;
  if (!full) a.mask = mask;
  a.validate();
  return a;
}

// W, b and Cs(0) into ck.theta, every value finite; IO(0); the labels, one per Cs(0) row.
void read_sequences_and_weights(H5::H5File& f, Checkpoint& ck) {
  const Architecture& a = ck.arch;
  const hsize_t N = hsize_t(a.N()), Cs = hsize_t(a.n_cs), IO = hsize_t(a.n_io);
  ck.S = int(h5::shape_of(f, "cs0").at(0));
  ck.T = int(h5::attr_int(f, "steps"));
  if (ck.T < 2) throw std::runtime_error("attribute steps is " + std::to_string(ck.T) + "; a model needs at least 2 steps");
  if (ck.S < 1) throw std::runtime_error("/cs0 holds no sequence");
  const hsize_t S = hsize_t(ck.S), P = hsize_t(param_count(a));
  ck.theta.resize(long(P + S * Cs));
  auto W = read_as_float(f, "W", {N, N});
  auto b = read_as_float(f, "b", {N});
  auto cs0 = read_as_float(f, "cs0", {S, Cs});
  std::copy(W.begin(), W.end(), ck.theta.data());
  std::copy(b.begin(), b.end(), ck.theta.data() + N * N);
  std::copy(cs0.begin(), cs0.end(), ck.theta.data() + P);
  for (auto [name, v] : {std::pair<const char*, const std::vector<float>*>{"W", &W}, {"b", &b}, {"cs0", &cs0}})
    for (size_t i = 0; i < v->size(); ++i)
      if (!std::isfinite((*v)[i]))
        throw std::runtime_error("/" + std::string(name) + " holds a NaN or infinite value (entry " + std::to_string(i) +
                                 "); the model is unusable");
  h5::Shape s;
  auto io0 = h5::read<double>(f, "io0", &s);
  if (s != h5::Shape{S, IO}) throw std::runtime_error("/io0 has shape " + h5::shape_str(s) + ", expected [S, IO]");
  ck.io0 = Eigen::Map<MatR<double>>(io0.data(), long(S), long(IO));
  if (!h5::exists(f, "labels/name")) return;
  ck.labels = read_labels(f);
  for (auto [name, col] : {std::pair<const char*, const std::vector<std::string>*>{"tool", &ck.labels.tool},
                           {"object", &ck.labels.object}, {"action", &ck.labels.action},
                           {"effect", &ck.labels.effect}, {"name", &ck.labels.name}})
    if (long(col->size()) != ck.S)
      throw std::runtime_error("/labels/" + std::string(name) + " has " + std::to_string(col->size()) +
                               " entries, but /cs0 has " + std::to_string(ck.S) + " rows");
}

Normalisation read_normalisation(H5::H5File& f, const Architecture& a) {
  Normalisation n;
  n.features_min = h5::read<float>(f, "bounds/features_min");
  n.features_max = h5::read<float>(f, "bounds/features_max");
  n.joints_min = h5::read<float>(f, "bounds/joints_min");
  n.joints_max = h5::read<float>(f, "bounds/joints_max");
  n.feature_lo = h5::attr_double(f, "feature_range_lo");
  n.feature_hi = h5::attr_double(f, "feature_range_hi");
  n.joint_lo = h5::attr_double(f, "joint_range_lo");
  n.joint_hi = h5::attr_double(f, "joint_range_hi");
  n.validate();
  if (n.F() + n.D() != a.n_io || n.F() != a.n_image)
    throw std::runtime_error("bounds cover " + std::to_string(n.F()) + " features + " + std::to_string(n.D()) +
                             " joints, but the network has " + std::to_string(a.n_io) + " IO nodes of which " +
                             std::to_string(a.n_image) + " image nodes");
  return n;
}

TrainConfig read_train_config(H5::H5File& f) {
  TrainConfig t;
  t.optimizer = optimizer_from_string(h5::attr_string(f, "optimizer"));
  t.lr = h5::attr_double(f, "lr");
  t.beta1 = h5::attr_double(f, "beta1");
  t.beta2 = h5::attr_double(f, "beta2");
  t.eps = h5::attr_double(f, "eps");
  t.mixing = h5::attr_double(f, "mixing");
  t.clip_norm = h5::attr_double(f, "clip_norm");
  t.init_scale = h5::attr_double(f, "init_scale");
  t.seed = uint64_t(h5::attr_int(f, "seed"));
  // Settings added after the first models: absent means the constant schedule and plain eq. (4).
  auto opt_int = [&](const char* k, long dflt) { return h5::has_attr(f, k) ? long(h5::attr_int(f, k)) : dflt; };
  auto opt_dbl = [&](const char* k, double dflt) { return h5::has_attr(f, k) ? h5::attr_double(f, k) : dflt; };
  t.decay_begin = opt_int("decay_begin", 0);
  t.decay_end = opt_int("decay_end", 0);
  t.lr_end = opt_dbl("lr_end", 1.0);
  t.mixing_end = opt_dbl("mixing_end", -1.0);
  t.final_weight = opt_dbl("final_weight", 1.0);
  t.cs0_l2 = opt_dbl("cs0_l2", 0.0);
  t.io0_noise = opt_dbl("io0_noise", 0.0);
  t.parts = int(opt_int("parts", 1));
  return t;
}

// The optimiser's state and the loss log (/train).
void read_optimiser(H5::H5File& f, Checkpoint& ck) {
  H5::Group tg = h5::open_group(f, "train");
  const hsize_t Pt = hsize_t(ck.theta.size());
  auto m = read_as_float(tg, "adam_m", {Pt});
  auto v = read_as_float(tg, "adam_v", {Pt});
  ck.adam.t = long(h5::attr_int(tg, "adam_t"));
  if (ck.adam.t > 0) {
    ck.adam.m.assign(m.data(), m.data() + long(Pt));
    ck.adam.v.assign(v.data(), v.data() + long(Pt));
  }
  ck.loss_log = h5::read<double>(tg, "loss");
}

}  // namespace

Checkpoint load_checkpoint(const std::string& path) {
  H5::H5File f = h5::open_read(path);
  h5::check_format(f, path, kModelFormat, kModelVersion);
  Checkpoint ck;
  try {
    ck.arch = read_architecture(f);
    read_sequences_and_weights(f, ck);
    ck.norm = read_normalisation(f, ck.arch);
    ck.iteration = long(h5::attr_int(f, "iteration"));
    ck.loss = h5::attr_double(f, "loss");
    ck.features = resolve_recorded_path(h5::attr_string(f, "features"), path);
    ck.cae = resolve_recorded_path(h5::attr_string(f, "cae"), path);
    ck.dataset = resolve_recorded_path(h5::attr_string(f, "dataset"), path);
    ck.train = read_train_config(f);
    read_optimiser(f, ck);
  } catch (const std::exception& e) {
    throw h5::in_file(path, e);
  }
  return ck;
}

TrainedPoints read_trained_points(const std::string& path) {
  H5::H5File f = h5::open_read(path);
  h5::check_format(f, path, kModelFormat, kModelVersion);
  TrainedPoints out;
  try {
    h5::Shape s;
    std::vector<double> v = h5::read<double>(f, "cs0", &s);
    if (s.size() != 2 || s[0] < 1)
      throw std::runtime_error("/cs0 has shape " + h5::shape_str(s) + "; Cs(0) must be a 2-D array [S, Cs]");
    for (size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]))
        throw std::runtime_error("/cs0 holds a NaN or infinite value (entry " + std::to_string(i) + ")");
    out.cs0 = Eigen::Map<MatR<double>>(v.data(), long(s[0]), long(s[1]));
    if (!h5::exists(f, "/labels")) return out;
    H5::Group g = h5::open_group(f, "/labels");
    for (const std::string& name : h5::member_names(g)) {
      std::vector<std::string> col = h5::read_strings(g, name);
      if (col.size() != s[0])
        throw std::runtime_error("/labels/" + name + " holds " + std::to_string(col.size()) + " labels but /cs0 has " +
                                 std::to_string(s[0]) + " rows");
      out.labels.emplace_back(name, std::move(col));
    }
  } catch (const std::exception& e) {
    throw h5::in_file(path, e);
  }
  return out;
}

void write_trained_points(const std::string& path, const MatR<double>& cs0, const Labels& labels) {
  ensure_parent_dir(path);
  AtomicFile af(path);
  {
    H5::H5File f = h5::create(af.temp_path());
    h5::write_format(f, kModelFormat, kModelVersion);
    h5::write<double>(f, "cs0", cs0.data(), {hsize_t(cs0.rows()), hsize_t(cs0.cols())});
    write_labels(f, labels);
    h5::close(f, af.target_path());  // surfaces write errors before the rename
  }
  af.commit();
}

Checkpoint snapshot(const Trainer& tr, const TrainingData& data, const std::vector<double>& loss_log) {
  Checkpoint ck;
  ck.arch = tr.arch();
  ck.train = tr.config();
  ck.S = tr.B();
  ck.T = tr.T();
  ck.theta = tr.theta();
  ck.io0 = data.io_frame(0).cast<double>();
  ck.labels = data.labels;
  ck.norm = data.norm;
  ck.features = data.path;
  ck.cae = data.cae;
  ck.dataset = data.dataset;
  ck.iteration = tr.iteration();
  ck.loss = loss_log.empty() ? 0.0 : loss_log.back();
  ck.adam = tr.adam_state();
  ck.loss_log = loss_log;
  return ck;
}

}  // namespace cslens::mtrnn
