#include "mtrnn/recognition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "core/optim.hpp"

namespace cslens::mtrnn {
namespace {

using S = float;

// eq. (7) spec for B = E*R rows, row e*R + r carrying task e.
LossSpec<S> recognition_spec(const Architecture& arch, const RecognitionTask& task, int R) {
  const long E = task.io0.rows(), B = E * R;
  MatR<S> target = MatR<S>::Zero(long(task.T) * B, arch.n_io);  // (T*B, IO), only frames 1 and T-1 used
  for (long e = 0; e < E; ++e)
    for (int r = 0; r < R; ++r) {
      const long row = e * R + r;
      target.row(B + row) = task.first.row(e);                                  // frame 1: all IO
      target.row(long(task.T - 1) * B + row).head(arch.n_image) = task.goal.row(e);  // frame T-1: image
    }
  return LossSpec<S>::recognition(target, task.T, arch.n_io, arch.n_image);
}

MatR<S> repeat_rows(const MatR<S>& m, int R) {  // (E, d) -> (E*R, d), row e*R + r = m.row(e)
  MatR<S> out(m.rows() * R, m.cols());
  for (long e = 0; e < m.rows(); ++e)
    for (int r = 0; r < R; ++r) out.row(e * R + r) = m.row(e);
  return out;
}

}  // namespace

void RecognitionConfig::validate() const {
  if (iterations < 0) throw std::invalid_argument("recognition iterations must be >= 0");
  if (!(lr > 0)) throw std::invalid_argument("recognition learning rate must be > 0");
  if (restarts < 1) throw std::invalid_argument("recognition needs at least one restart");
}

RecognitionResult recognize(const Architecture& arch, const ParamsView<float>& p, const RecognitionTask& task,
                            const Eigen::Ref<const MatR<float>>& candidates, const RecognitionConfig& cfg,
                            const std::function<void(int, double)>& progress) {
  cfg.validate();
  const long E = task.io0.rows(), Cs = arch.n_cs;
  const int R = cfg.restarts, T = task.T;
  if (E < 1) throw std::invalid_argument("recognition needs at least one task");
  if (task.io0.cols() != arch.n_io || task.first.rows() != E || task.first.cols() != arch.n_io)
    throw std::invalid_argument("recognition: IO(0) and first-frame targets must be (E, " +
                                std::to_string(arch.n_io) + ")");
  if (task.goal.rows() != E || task.goal.cols() != arch.n_image)
    throw std::invalid_argument("recognition: goal is (" + std::to_string(task.goal.rows()) + ", " +
                                std::to_string(task.goal.cols()) + "), expected (E, n_image) = (" +
                                std::to_string(E) + ", " + std::to_string(arch.n_image) + ")");
  if (candidates.rows() > 0 && candidates.cols() != Cs)
    throw std::invalid_argument("recognition: candidate Cs(0) values must have " + std::to_string(Cs) + " columns");

  // Starting points: zero, then the candidates with the lowest eq. (7) error for each task.
  const long K = candidates.rows();
  MatR<S> start = MatR<S>::Zero(E * R, Cs);  // (E*R, Cs)
  if (K > 0 && R > 1) {
    LossSpec<S> spec = recognition_spec(arch, task, int(K));
    MatR<S> cs(E * K, Cs);
    for (long e = 0; e < E; ++e) cs.middleRows(e * K, K) = candidates;
    Trajectory<S> tr;
    forward<S>(arch, p, cs, repeat_rows(task.io0, int(K)), 0.0, T, tr);
    Vec<double> per;
    loss<S>(tr, spec, arch.n_io, &per);
    for (long e = 0; e < E; ++e) {
      std::vector<long> order(K);
      std::iota(order.begin(), order.end(), 0L);
      std::stable_sort(order.begin(), order.end(), [&](long i, long j) { return per[e * K + i] < per[e * K + j]; });
      for (int r = 1; r < R && r - 1 < K; ++r) start.row(e * R + r) = candidates.row(order[r - 1]);
    }
  }
  std::mt19937_64 rng(7);  // restarts beyond the candidates: zero jittered by a fixed pattern
  std::normal_distribution<double> normal(0.0, 0.5);
  for (long e = 0; e < E; ++e)
    for (long r = std::min<long>(R, K + 1); r < R; ++r)
      for (long c = 0; c < Cs; ++c) start(e * R + r, c) = S(normal(rng));

  const long B = E * R;
  const LossSpec<S> spec = recognition_spec(arch, task, R);
  const MatR<S> io0 = repeat_rows(task.io0, R);  // (B, IO)
  Vec<S> cs = Eigen::Map<const Vec<S>>(start.data(), B * Cs);  // flat (B*Cs), row-major rows
  Vec<S> grad(B * Cs);
  MatR<S> best_cs = start;                       // (B, Cs)
  Vec<double> best = Vec<double>::Constant(B, std::numeric_limits<double>::infinity()), per;
  Adam<S> adam;
  adam.lr = cfg.lr;
  Trajectory<S> tr;
  BackwardWorkspace<S> ws;
  const int every = std::max(1, cfg.iterations / 100);
  for (int it = 0; it <= cfg.iterations; ++it) {
    Eigen::Map<const MatR<S>> csm(cs.data(), B, Cs);
    forward<S>(arch, p, csm, io0, 0.0, T, tr);     // closed loop from IO(0), Cs(0)
    loss<S>(tr, spec, arch.n_io, &per);            // eq. (7) per row
    for (long b = 0; b < B; ++b)
      if (per[b] < best[b]) { best[b] = per[b]; best_cs.row(b) = csm.row(b); }
    if (progress && (it % every == 0 || it == cfg.iterations)) progress(it, best.mean());
    if (it == cfg.iterations) break;
    grad.setZero();
    Eigen::Map<MatR<S>> dcs(grad.data(), B, Cs);
    backward<S>(arch, p, tr, spec, nullptr, dcs, ws);  // dE/dCs(0) only; weights frozen
    for (long k = 0; k < grad.size(); ++k)
      if (!std::isfinite(grad[k])) grad[k] = 0;        // a diverged restart stops moving
    adam.step(cs, grad);                               // Cs(0) -= Adam(dE/dCs(0))
  }

  RecognitionResult res;
  res.cs0.resize(E, Cs);
  res.loss.resize(E);
  res.restart_loss.resize(E, R);
  res.restart_cs0 = start.cast<double>();
  res.best_restart.assign(E, 0);
  for (long e = 0; e < E; ++e) {
    int rb = 0;
    for (int r = 0; r < R; ++r) {
      res.restart_loss(e, r) = best[e * R + r];
      if (best[e * R + r] < best[e * R + rb]) rb = r;
    }
    res.best_restart[e] = rb;
    res.loss[e] = best[e * R + rb];
    res.cs0.row(e) = best_cs.row(e * R + rb).cast<double>();
  }
  return res;
}

}  // namespace cslens::mtrnn
