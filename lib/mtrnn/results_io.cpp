#include "mtrnn/results_io.hpp"

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "core/paths.hpp"
#include "mtrnn/session.hpp"

#include <cmath>
#include <stdexcept>

namespace cslens::mtrnn {

namespace {
template <class T>
void check_finite(const std::vector<T>& v, const std::string& path, const std::string& name) {
  for (const T& x : v)
    if (!std::isfinite(x)) throw std::runtime_error(path + ": " + name + " holds NaN or infinite values");
}
}  // namespace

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
    h5::set_attr(f, "model", recorded_path(model, path));
    h5::set_attr(f, "cae", recorded_path(cae, path));
    h5::set_attr(f, "steps", int64_t(g.T));
    h5::close(f, af.target_path());  // surfaces write errors before the rename
  }
  af.commit();
}

// Every error names the file once (the h5 helpers' messages of a missing or truncated dataset
// do not name it).
Recognized read_recognized(const std::string& path) {
  H5::H5File f = h5::open_read(path);
  h5::check_format(f, path, kRecognitionFormat, 1);
  Recognized r;
  try {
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
      throw std::runtime_error(path + ": /io0 has shape " + h5::shape_str(is) + ", expected [" + std::to_string(E) +
                               ", IO]");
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
    check_finite(r.features, path, "/generated/features");
    check_finite(r.joints, path, "/generated/joints");
    if (h5::has_attr(f, "prior_weight")) r.prior_weight = h5::attr_double(f, "prior_weight");
    if (h5::has_attr(f, "prior_sigma")) r.prior_sigma = h5::attr_double(f, "prior_sigma");
    r.targets = h5::has_attr(f, "targets") ? h5::attr_string(f, "targets") : "experiments";
  } catch (const std::exception& e) {
    throw h5::in_file(path, e);
  }
  return r;
}

void write_recognized(const std::string& path, const std::vector<std::string>& names, const std::vector<int>& sequence,
                      const RecognitionResult& r, const Generated& g, const MatR<float>& io0, const RecognitionRun& run) {
  ensure_parent_dir(path);
  AtomicFile af(path);
  {
    H5::H5File f = h5::create(af.temp_path());
    h5::write_format(f, kRecognitionFormat, 1);
    const hsize_t E = r.cs0.rows(), Cs = r.cs0.cols(), R = r.restart_loss.cols();
    h5::write<double>(f, "cs0", r.cs0.data(), {E, Cs});
    h5::write<double>(f, "loss", r.loss.data(), {E});
    h5::write<double>(f, "prior", r.prior.data(), {E});
    h5::write_strings(f, "experiments/name", names);
    std::vector<int32_t> seq(sequence.begin(), sequence.end());
    h5::write<int32_t>(f, "experiments/sequence", seq.data(), {E});
    MatR<double> io0d = io0.cast<double>();
    h5::write<double>(f, "io0", io0d.data(), {E, hsize_t(io0.cols())});
    h5::write<double>(f, "restarts/loss", r.restart_loss.data(), {E, R});
    h5::write<double>(f, "restarts/start", r.restart_cs0.data(), {E, R, Cs});
    std::vector<int32_t> best(r.best_restart.begin(), r.best_restart.end());
    h5::write<int32_t>(f, "restarts/best", best.data(), {E});
    h5::write<double>(f, "generated/io", g.io.data(), {E, hsize_t(g.T), hsize_t(io0.cols())});
    h5::write<float>(f, "generated/features", g.features.data(), {E, hsize_t(g.T), hsize_t(g.F)});
    h5::write<float>(f, "generated/joints", g.joints.data(), {E, hsize_t(g.T), hsize_t(g.D)});
    h5::set_attr(f, "model", recorded_path(run.model, path));
    h5::set_attr(f, "eval", recorded_path(run.eval, path));
    h5::set_attr(f, "iterations", int64_t(run.iterations));
    h5::set_attr(f, "lr", run.lr);
    h5::set_attr(f, "lr_end", run.lr_end);
    h5::set_attr(f, "prior_weight", run.prior_weight);
    h5::set_attr(f, "prior_sigma", r.sigma);
    h5::set_attr(f, "steps", int64_t(g.T));
    h5::set_attr(f, "targets", run.targets);
    h5::set_attr(f, "leave_one_out", int64_t(run.leave_one_out));
    h5::close(f, af.target_path());  // surfaces write errors before the rename
  }
  af.commit();
}

std::string format_of(const std::string& path) {
  H5::H5File f = h5::open_read(path);
  return h5::has_attr(f, "format") ? h5::attr_string(f, "format") : "";
}

// Every error names the file once (the h5 helpers' messages of a missing or truncated dataset
// do not name it).
GeneratedFile read_generated(const std::string& path) {
  H5::H5File f = h5::open_read(path);
  h5::check_format(f, path, kGenerationFormat, 1);
  GeneratedFile out;
  try {
    Generated& g = out.g;
    g.names = h5::read_strings(f, "names");
    h5::Shape cs, is, ios, fs, js;
    std::vector<double> c = h5::read<double>(f, "cs0", &cs), i0 = h5::read<double>(f, "io0", &is);
    g.io = h5::read<double>(f, "io", &ios);
    g.features = h5::read<float>(f, "features", &fs);
    g.joints = h5::read<float>(f, "joints", &js);
    const hsize_t B = g.names.size();
    auto rows = [&](const h5::Shape& s, size_t rank, const char* name, const char* expected) {
      if (s.size() != rank || s[0] != B)
        throw std::runtime_error(path + ": /" + name + " has shape " + h5::shape_str(s) + ", expected " + expected +
                                 " with B = " + std::to_string(B) + " (/names)");
    };
    rows(cs, 2, "cs0", "[B, Cs]");
    rows(is, 2, "io0", "[B, IO]");
    rows(ios, 3, "io", "[B, T, IO]");
    rows(fs, 3, "features", "[B, T, F]");
    rows(js, 3, "joints", "[B, T, D]");
    if (ios[1] != fs[1] || js[1] != fs[1] || ios[2] != is[1] || fs[1] < 1)
      throw std::runtime_error(path + ": /io " + h5::shape_str(ios) + ", /features " + h5::shape_str(fs) +
                               " and /joints " + h5::shape_str(js) + " must share B and T, and /io the IO width of /io0 " +
                               h5::shape_str(is));
    g.B = int(B), g.T = int(fs[1]), g.F = int(fs[2]), g.D = int(js[2]);
    g.cs0 = Eigen::Map<MatR<double>>(c.data(), long(B), long(cs[1]));
    g.io0 = Eigen::Map<MatR<double>>(i0.data(), long(B), long(is[1]));
    check_finite(c, path, "/cs0");
    check_finite(g.features, path, "/features");
    check_finite(g.joints, path, "/joints");
    if (h5::exists(f, "frames")) {
      h5::Shape s;
      g.frames = h5::read<uint8_t>(f, "frames", &s);
      if (s.size() != 5 || s[0] != B || int(s[1]) != g.T || s[4] != 3)
        throw std::runtime_error(path + ": /frames has shape " + h5::shape_str(s) + ", expected [" + std::to_string(B) +
                                 ", " + std::to_string(g.T) + ", H, W, 3]");
      g.H = int(s[2]), g.W = int(s[3]);
    }
    out.model = h5::has_attr(f, "model") ? resolve_recorded_path(h5::attr_string(f, "model"), path) : "";
    out.cae = h5::has_attr(f, "cae") ? resolve_recorded_path(h5::attr_string(f, "cae"), path) : "";
  } catch (const std::exception& e) {
    throw h5::in_file(path, e);
  }
  return out;
}

}  // namespace cslens::mtrnn
