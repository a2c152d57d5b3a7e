#include "mtrnn/recognition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <thread>
#include <stdexcept>

#include "core/optim.hpp"
#include "core/ranks.hpp"
#include "mtrnn/kernels.hpp"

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

Vec<double> soft_min_prior(const Eigen::Ref<const MatR<float>>& cs, const Eigen::Ref<const MatR<float>>& cand,
                           double sigma, double rho, MatR<float>* grad, const std::vector<int>* exclude) {
  const long B = cs.rows(), K = cand.rows();
  if (exclude && long(exclude->size()) != B) throw std::invalid_argument("soft_min_prior: one exclusion per row");
  Vec<double> P = Vec<double>::Zero(B);
  if (grad && (grad->rows() != B || grad->cols() != cs.cols()))
    throw std::invalid_argument("soft_min_prior: the gradient must have the shape of Cs(0)");
  if (K == 0) return P;
  if (cand.cols() != cs.cols()) throw std::invalid_argument("soft_min_prior: candidates and Cs(0) differ in width");
  const double s2 = sigma * sigma;
  Vec<double> d2(K), w(K);
  for (long b = 0; b < B; ++b) {
    for (long k = 0; k < K; ++k) d2[k] = (cs.row(b) - cand.row(k)).cast<double>().squaredNorm();
    const long skip = exclude ? (*exclude)[b] : -1;        // a left-out candidate weighs nothing
    if (skip >= 0 && skip < K) {
      if (K == 1) continue;
      d2[skip] = std::numeric_limits<double>::infinity();
    }
    const double m = d2.minCoeff();
    w = (-(d2.array() - m) / s2).exp();                    // exp(-(d_k^2 - min d^2) / sigma^2)
    const double z = w.sum();
    P[b] = m - s2 * std::log(z);                           // -sigma^2 log sum_k exp(-d_k^2 / sigma^2)
    if (!grad) continue;
    w /= z;                                                // softmax weights
    for (long k = 0; k < K; ++k)                           // += rho sum_k w_k 2 (c - c_k)
      grad->row(b) += float(2 * rho * w[k]) * (cs.row(b) - cand.row(k));
  }
  return P;
}

double candidate_spacing(const Eigen::Ref<const MatR<float>>& c) {
  const long K = c.rows();
  if (K < 2) return 1.0;
  std::vector<double> nn(K, std::numeric_limits<double>::infinity());
  for (long i = 0; i < K; ++i)
    for (long j = 0; j < K; ++j)
      if (i != j) nn[i] = std::min(nn[i], double((c.row(i) - c.row(j)).template cast<double>().norm()));
  std::nth_element(nn.begin(), nn.begin() + K / 2, nn.end());
  const double med = nn[K / 2];
  return med > 0 && std::isfinite(med) ? med : 1.0;
}

RecognitionConfig tuned_recognition_config() {
  RecognitionConfig c;
  c.prior = 30.0;
  c.prior_sigma = 0.1;
  c.lr_end = 0.1;
  c.iterations = 1000;
  c.threads = 2;
  return c;
}

void RecognitionConfig::validate() const {
  if (iterations < 0) throw std::invalid_argument("recognition iterations must be >= 0");
  if (!(lr > 0)) throw std::invalid_argument("recognition learning rate must be > 0");
  if (!(lr_end > 0 && lr_end <= 1)) throw std::invalid_argument("recognition lr_end must lie in (0, 1]");
  if (restarts < 0) throw std::invalid_argument("recognition restarts must be >= 0 (0: zero plus every candidate)");
  if (!(prior >= 0)) throw std::invalid_argument("recognition prior weight must be >= 0");
  if (!(prior_sigma >= 0)) throw std::invalid_argument("recognition prior width must be >= 0 (0: automatic)");
}

namespace {

void check_task(const Architecture& arch, const RecognitionTask& task, const Eigen::Ref<const MatR<float>>& candidates) {
  const long E = task.io0.rows(), Cs = arch.n_cs;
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
  if (!task.exclude.empty() && long(task.exclude.size()) != E)
    throw std::invalid_argument("recognition: one excluded candidate per task (" + std::to_string(E) + ")");
}

// The R starting points of each task (row e*R + r): zero, then the candidates with the lowest
// eq. (7) error for that task (its excluded one left out), then zero jittered by a fixed pattern.
MatR<S> starting_points(const Architecture& arch, const ParamsView<float>& p, const RecognitionTask& task,
                        const Eigen::Ref<const MatR<float>>& candidates, int R) {
  const long E = task.io0.rows(), Cs = arch.n_cs, K = candidates.rows();
  const auto excluded = [&](long e, long k) { return !task.exclude.empty() && task.exclude[e] == k; };
  MatR<S> start = MatR<S>::Zero(E * R, Cs);  // (E*R, Cs)
  if (K > 0 && R > 1) {
    LossSpec<S> spec = recognition_spec(arch, task, int(K));
    MatR<S> cs(E * K, Cs);
    for (long e = 0; e < E; ++e) cs.middleRows(e * K, K) = candidates;
    Trajectory<S> tr;
    forward<S>(arch, p, cs, repeat_rows(task.io0, int(K)), 0.0, task.T, tr);
    Vec<double> per;
    loss<S>(tr, spec, arch.n_io, &per);
    for (long e = 0; e < E; ++e) {
      std::vector<long> order(K);
      std::iota(order.begin(), order.end(), 0L);
      std::stable_sort(order.begin(), order.end(), [&](long i, long j) { return per[e * K + i] < per[e * K + j]; });
      order.erase(std::remove_if(order.begin(), order.end(), [&](long k) { return excluded(e, k); }), order.end());
      for (int r = 1; r < R && r - 1 < long(order.size()); ++r) start.row(e * R + r) = candidates.row(order[r - 1]);
    }
  }
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 0.5);
  for (long e = 0; e < E; ++e)
    for (long r = std::min<long>(R, K + 1); r < R; ++r)
      for (long c = 0; c < Cs; ++c) start(e * R + r, c) = S(normal(rng));
  return start;
}

// The descent of every restart row from its starting point, and the best point each one met.
struct Descent {
  const Architecture& arch;
  const ParamsView<float>& p;
  const RecognitionTask& task;
  const Eigen::Ref<const MatR<float>>& candidates;
  const RecognitionConfig& cfg;
  const std::function<void(int, double)>& progress;
  const MatR<S>& start;  // (B, Cs), B = E*R
  int R;
  bool with_prior;
  double sigma;
  MatR<S> best_cs;                    // (B, Cs)
  Vec<double> best, best7, bestP;     // (B) objective, its eq. (7) error and prior

  // Rows [g0, g1) of the E*R restarts (row e*R + r: task e, restart r); every row's descent is its
  // own (weights frozen, Adam elementwise), so the rows can be split over threads and ranks.
  void rows(long g0, long g1, bool report) {
    const long Cs = arch.n_cs;
    const int T = task.T;
    const long Bc = g1 - g0;
    if (Bc <= 0) return;
    RecognitionTask sub;  // one task per row, so the spec and IO(0) rows line up with the restarts
    sub.io0.resize(Bc, task.io0.cols());
    sub.first.resize(Bc, task.first.cols());
    sub.goal.resize(Bc, task.goal.cols());
    for (long b = 0; b < Bc; ++b) {
      const long e = (g0 + b) / R;
      sub.io0.row(b) = task.io0.row(e);
      sub.first.row(b) = task.first.row(e);
      sub.goal.row(b) = task.goal.row(e);
    }
    sub.T = T;
    const LossSpec<S> spec = recognition_spec(arch, sub, 1);
    const MatR<S>& io0 = sub.io0;  // (Bc, IO)
    Vec<S> cs = Eigen::Map<const Vec<S>>(start.data() + g0 * Cs, Bc * Cs);  // flat (Bc*Cs), row-major rows
    Vec<S> grad(Bc * Cs);
    Vec<double> per;
    std::vector<int> exclude_rows;  // (Bc) per restart row
    if (!task.exclude.empty())
      for (long b = 0; b < Bc; ++b) exclude_rows.push_back(task.exclude[(g0 + b) / R]);
    MatR<S> prior_grad;  // (Bc, Cs) prior * dP/dCs(0)
    Adam<S> adam;
    Trajectory<S> tr;
    BackwardWorkspace<S> ws;
    Weights<S> w;  // frozen: made once for every iteration
    prepare_weights(arch, p, w);
    const int every = std::max(1, cfg.iterations / 100);
    for (int it = 0; it <= cfg.iterations; ++it) {
      Eigen::Map<const MatR<S>> csm(cs.data(), Bc, Cs);
      forward<S>(arch, p, csm, io0, 0.0, T, tr, &w);  // closed loop from IO(0), Cs(0)
      loss<S>(tr, spec, arch.n_io, &per);            // eq. (7) per row
      grad.setZero();
      Eigen::Map<MatR<S>> dcs(grad.data(), Bc, Cs);
      const bool last = it == cfg.iterations;
      if (with_prior) prior_grad.setZero(Bc, Cs);
      const Vec<double> P = with_prior ? soft_min_prior(csm, candidates, sigma, cfg.prior, last ? nullptr : &prior_grad,
                                                       exclude_rows.empty() ? nullptr : &exclude_rows)
                                       : Vec<double>::Zero(Bc);
      if (with_prior && !last) dcs += prior_grad;
      for (long b = 0; b < Bc; ++b) {
        const double obj = per[b] + cfg.prior * P[b];  // eq. (7) + prior P
        const long g = g0 + b;
        if (obj < best[g]) { best[g] = obj; best7[g] = per[b]; bestP[g] = P[b]; best_cs.row(g) = csm.row(b); }
      }
      if (report && progress && (it % every == 0 || last)) progress(it, best7.segment(g0, Bc).mean());
      if (last) break;
      backward<S>(arch, p, tr, spec, nullptr, dcs, ws, nullptr, &w);  // += dE/dCs(0) only; weights frozen
      for (long k = 0; k < grad.size(); ++k)
        if (!std::isfinite(grad[k])) grad[k] = 0;        // a diverged restart stops moving
      const double q = cfg.iterations > 1 ? double(it) / double(cfg.iterations - 1) : 0.0;
      adam.lr = half_cosine_lr(cfg.lr, cfg.lr_end, q);
      adam.step(cs, grad);                               // Cs(0) -= Adam(dE/dCs(0))
    }
  }
};

}  // namespace

RecognitionResult recognize(const Architecture& arch, const ParamsView<float>& p, const RecognitionTask& task,
                            const Eigen::Ref<const MatR<float>>& candidates, const RecognitionConfig& cfg,
                            const std::function<void(int, double)>& progress) {
  cfg.validate();
  check_task(arch, task, candidates);
  const long E = task.io0.rows(), Cs = arch.n_cs, K = candidates.rows();
  const int R = cfg.restarts > 0 ? cfg.restarts : int(K) + 1;
  const MatR<S> start = starting_points(arch, p, task, candidates, R);
  const long B = E * R;
  const double inf = std::numeric_limits<double>::infinity();
  const bool with_prior = cfg.prior > 0 && K > 0;
  const double sigma = cfg.prior_sigma > 0 ? cfg.prior_sigma : candidate_spacing(candidates);
  Descent d{arch, p, task, candidates, cfg, progress, start, R, with_prior, sigma,
            start, Vec<double>::Constant(B, inf), Vec<double>::Constant(B, inf), Vec<double>::Zero(B)};
  // Blocks of kRowBlock rows, so that every row is computed exactly as in one batch of all rows
  // (kernels.hpp): the same result for any thread count or rank count. Rank r takes its share of the
  // blocks, its threads split that share, and the ranks then exchange their rows.
  const long blocks = (B + kernel::kRowBlock - 1) / kernel::kRowBlock;
  const ranks::Span mine = cfg.over_ranks ? ranks::my_share(blocks) : ranks::Span{0, blocks};
  const int nt = int(std::min<long>(std::max(1, cfg.threads), std::max<long>(1, mine.size())));
  auto bound = [&](int t) { return std::min(B, kernel::kRowBlock * (mine.begin + mine.size() * t / nt)); };
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t) pool.emplace_back([&d, &bound, t] { d.rows(bound(t), bound(t + 1), false); });
  d.rows(bound(0), bound(1), true);
  for (auto& th : pool) th.join();
  if (cfg.over_ranks && ranks::size() > 1) {
    std::vector<long> rows(size_t(blocks) + 1), values(size_t(blocks) + 1);
    for (long k = 0; k <= blocks; ++k) {
      rows[size_t(k)] = std::min(B, kernel::kRowBlock * k);
      values[size_t(k)] = rows[size_t(k)] * Cs;
    }
    ranks::gather(d.best.data(), rows);
    ranks::gather(d.best7.data(), rows);
    ranks::gather(d.bestP.data(), rows);
    ranks::gather(d.best_cs.data(), values);
  }

  RecognitionResult res;  // each task's best restart (lowest objective)
  res.sigma = with_prior ? sigma : 0.0;
  res.cs0.resize(E, Cs);
  res.loss.resize(E);
  res.prior.resize(E);
  res.restart_loss.resize(E, R);
  res.restart_cs0 = start.cast<double>();
  res.best_restart.assign(E, 0);
  for (long e = 0; e < E; ++e) {
    int rb = 0;
    for (int r = 0; r < R; ++r) {
      res.restart_loss(e, r) = d.best7[e * R + r];
      if (d.best[e * R + r] < d.best[e * R + rb]) rb = r;
    }
    res.best_restart[e] = rb;
    res.loss[e] = d.best7[e * R + rb];
    res.prior[e] = d.bestP[e * R + rb];
    res.cs0.row(e) = d.best_cs.row(e * R + rb).cast<double>();
  }
  return res;
}

}  // namespace cslens::mtrnn
