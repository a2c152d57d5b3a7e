#include "mtrnn/results_io.hpp"

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "mtrnn/session.hpp"

#include <cmath>
#include <stdexcept>

namespace cslens::mtrnn {

Generated generate_unscaled(const Checkpoint& ck, const MatR<double>& cs0, const MatR<double>& io0, int T,
                            std::vector<std::string> names) {
  if (T < 2) throw std::invalid_argument("generation needs at least 2 steps");
  if (cs0.rows() != io0.rows() || cs0.cols() != ck.arch.n_cs || io0.cols() != ck.arch.n_io)
    throw std::invalid_argument("generation: Cs(0) must be (B, " + std::to_string(ck.arch.n_cs) + ") and IO(0) (B, " +
                                std::to_string(ck.arch.n_io) + ")");
  Generated g;
  g.B = int(cs0.rows());
  g.T = T;
  g.F = ck.norm.F();
  g.D = ck.norm.D();
  g.names = std::move(names);
  g.cs0 = cs0;
  g.io0 = io0;
  const MatR<double> steps = generate_sequences(ck, cs0, io0, T);  // (T*B, IO)
  const int IO = ck.arch.n_io;
  g.io.resize(size_t(g.B) * T * IO);
  g.features.resize(size_t(g.B) * T * g.F);
  g.joints.resize(size_t(g.B) * T * g.D);
  for (int n = 0; n < g.B; ++n)
    for (int t = 0; t < T; ++t) {
      const double* row = steps.row(long(t) * g.B + n).data();
      std::copy(row, row + IO, &g.io[(size_t(n) * T + t) * IO]);
      ck.norm.unscale_rows(row, 1, &g.features[(size_t(n) * T + t) * g.F], &g.joints[(size_t(n) * T + t) * g.D]);
    }
  return g;
}

void write_generated(const std::string& path, const Generated& g, const std::string& model, const std::string& cae) {
  ensure_parent_dir(path);
  AtomicFile af(path);
  {
    H5::H5File f = h5::create(af.temp_path());
    h5::write_format(f, kGenerationFormat, 1);
    const hsize_t B = g.B, T = g.T, IO = g.io0.cols(), Cs = g.cs0.cols();
    h5::write_strings(f, "names", g.names);
    h5::write<double>(f, "cs0", g.cs0.data(), {B, Cs});
    h5::write<double>(f, "io0", g.io0.data(), {B, IO});
    h5::write<double>(f, "io", g.io.data(), {B, T, IO});
    h5::write<float>(f, "features", g.features.data(), {B, T, hsize_t(g.F)});
    h5::write<float>(f, "joints", g.joints.data(), {B, T, hsize_t(g.D)});
    if (!g.frames.empty())
      h5::write<uint8_t>(f, "frames", g.frames.data(), {B, T, hsize_t(g.H), hsize_t(g.W), 3}, 1);
    h5::set_attr(f, "model", model);
    h5::set_attr(f, "cae", cae);
    h5::set_attr(f, "steps", int64_t(g.T));
    h5::close(f, af.target_path());  // surfaces write errors before the rename
  }
  af.commit();
}

Recognized read_recognized(const std::string& path) {
  H5::H5File f = h5::open_read(path);
  h5::check_format(f, path, kRecognitionFormat, 1);
  Recognized r;
  h5::Shape cs, fs, js;
  std::vector<double> c = h5::read<double>(f, "cs0", &cs);
  if (cs.size() != 2) throw std::runtime_error(path + ": /cs0 has shape " + h5::shape_str(cs) + ", expected [E, Cs]");
  const long E = long(cs[0]);
  r.cs0 = Eigen::Map<MatR<double>>(c.data(), E, long(cs[1]));
  for (double v : c)
    if (!std::isfinite(v)) throw std::runtime_error(path + ": /cs0 holds NaN or infinite values");
  h5::Shape is;
  std::vector<double> io = h5::read<double>(f, "io0", &is);
  if (is.size() != 2 || long(is[0]) != E)
    throw std::runtime_error(path + ": /io0 has shape " + h5::shape_str(is) + ", expected [" + std::to_string(E) + ", IO]");
  r.io0 = Eigen::Map<MatR<double>>(io.data(), E, long(is[1]));
  r.names = h5::read_strings(f, "experiments/name");
  std::vector<int32_t> seq = h5::read<int32_t>(f, "experiments/sequence");
  r.sequence.assign(seq.begin(), seq.end());
  r.loss = h5::read<double>(f, "loss");
  r.prior = h5::exists(f, "prior") ? h5::read<double>(f, "prior") : std::vector<double>(E, 0.0);
  r.features = h5::read<float>(f, "generated/features", &fs);
  r.joints = h5::read<float>(f, "generated/joints", &js);
  if (long(r.names.size()) != E || long(r.sequence.size()) != E || long(r.loss.size()) != E ||
      long(r.prior.size()) != E)
    throw std::runtime_error(path + ": /experiments/name, /experiments/sequence, /loss and /prior must have " +
                             std::to_string(E) + " rows like /cs0");
  if (fs.size() != 3 || js.size() != 3 || long(fs[0]) != E || long(js[0]) != E || fs[1] != js[1] || fs[1] < 2)
    throw std::runtime_error(path + ": /generated/features " + h5::shape_str(fs) + " and /generated/joints " +
                             h5::shape_str(js) + " must be [E, T, F] and [E, T, D] with E = " + std::to_string(E));
  r.T = int(fs[1]);
  r.F = int(fs[2]);
  r.D = int(js[2]);
  if (h5::has_attr(f, "prior_weight")) r.prior_weight = h5::attr_double(f, "prior_weight");
  if (h5::has_attr(f, "prior_sigma")) r.prior_sigma = h5::attr_double(f, "prior_sigma");
  r.targets = h5::has_attr(f, "targets") ? h5::attr_string(f, "targets") : "experiments";
  return r;
}

}  // namespace cslens::mtrnn
