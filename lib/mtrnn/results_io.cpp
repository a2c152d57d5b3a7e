#include "mtrnn/results_io.hpp"

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "mtrnn/session.hpp"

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
  }
  af.commit();
}

}  // namespace cslens::mtrnn
