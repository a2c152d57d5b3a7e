#include "mtrnn/session.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/background_save.hpp"
#include "mtrnn/generation.hpp"

namespace cslens::mtrnn {
namespace {

void same(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("cannot resume: the checkpoint's " + what + " differs from this run's");
}

// First iteration whose step size or mixing differs from the constant ones (none: the largest long).
long phase_begin(const TrainConfig& c) {
  return c.decay_end > c.decay_begin ? c.decay_begin : std::numeric_limits<long>::max();
}

}  // namespace

void restore(Trainer& tr, const Checkpoint& ck) {
  const Architecture &a = tr.arch(), &b = ck.arch;
  same(a.n_io == b.n_io && a.n_cf == b.n_cf && a.n_cs == b.n_cs, "group sizes");
  same(a.tau == b.tau, "time constants");
  same(a.mask == b.mask, "connectivity mask");
  same(tr.B() == ck.S && tr.T() == ck.T, "number of sequences or steps");
  const TrainConfig &x = tr.config(), &y = ck.train;
  same(x.optimizer == y.optimizer, "optimiser");
  same(x.lr == y.lr, "learning rate");
  same(x.beta1 == y.beta1 && x.beta2 == y.beta2 && x.eps == y.eps, "Adam beta1/beta2/eps");
  same(x.mixing == y.mixing, "input mixing a");
  same(x.clip_norm == y.clip_norm, "gradient clip norm");
  // The final phase may differ (a longer run) as long as the checkpoint has not entered either one.
  if (ck.iteration > std::min(phase_begin(x), phase_begin(y))) {
    same(x.decay_begin == y.decay_begin && x.decay_end == y.decay_end && x.lr_end == y.lr_end,
         "final phase (decay_begin, decay_end, lr_end; they follow from --iterations and --decay)");
    same(x.mixing_at(x.decay_end) == y.mixing_at(y.decay_end), "final input mixing");
  }
  same(x.final_weight == y.final_weight, "final-frame image weight");
  same(x.cs0_l2 == y.cs0_l2, "Cs(0) L2 prior weight");
  same(x.io0_noise == y.io0_noise, "IO(0) noise sigma");
  same(x.parts == y.parts, "number of batch parts (--parts)");
  same(tr.theta().size() == ck.theta.size(), "parameter count");
  tr.theta() = ck.theta;
  tr.adam_state() = ck.adam;
  tr.set_iteration(ck.iteration);
}

SessionResult run_session(Trainer& tr, const TrainingData& data, const SessionOptions& opts,
                          std::vector<double>& loss_log, const std::function<void(long, double)>& progress) {
  if (opts.out.empty()) throw std::invalid_argument("training session needs an output path");
  if (opts.log_every < 1) throw std::invalid_argument("loss log period must be >= 1");
  SessionResult r;
  r.iteration = tr.iteration();
  // Each checkpoint is written on a thread of its own while training goes on (about 25 ms of
  // fsync and rename each); every return waits for it, and a save's error stops the session.
  BackgroundSave saver;
  while (tr.iteration() < opts.iterations) {
    const long it = tr.iteration();
    const StepResult s = tr.step();  // E(theta_it), then theta_it -> theta_it+1
    // A finite loss can still take a step to infinite weights: those are never written either.
    if (!s.finite || !tr.theta().allFinite()) {
      r.status = SessionStatus::Diverged;
      r.iteration = it;
      saver.wait();
      return r;  // the file on disk holds the last checkpoint written
    }
    r.loss = s.loss;
    r.iteration = tr.iteration();
    if (it % opts.log_every == 0) {
      loss_log.push_back(double(it));
      loss_log.push_back(s.loss);
    }
    if (progress) progress(r.iteration, s.loss);
    const bool last = tr.iteration() == opts.iterations;
    if (opts.write && (last || (opts.checkpoint_every > 0 && tr.iteration() % opts.checkpoint_every == 0))) {
      Checkpoint ck = snapshot(tr, data, loss_log);
      ck.loss = s.loss;
      saver.start([&out = opts.out, ck = std::move(ck)] { save_checkpoint(out, ck); });
      r.saved_iteration = tr.iteration();
    }
  }
  saver.wait();
  return r;
}

MatR<double> generate_sequences(const Checkpoint& ck, const Eigen::Ref<const MatR<double>>& cs0,
                                const Eigen::Ref<const MatR<double>>& io0, int T) {
  const Vec<double> theta = ck.theta_double();
  ParamsView<double> p(theta.data(), ck.arch.N());
  return generate<double>(ck.arch, p, cs0, io0, T);
}

GenerationQuality generation_quality(const Checkpoint& ck, const TrainingData& data) {
  if (data.N != ck.S || data.T != ck.T || data.F + data.D != ck.arch.n_io)
    throw std::invalid_argument("generation quality: the data (" + std::to_string(data.N) + " sequences of " +
                                std::to_string(data.T) + " steps) is not what the model was trained on (" +
                                std::to_string(ck.S) + " of " + std::to_string(ck.T) + ")");
  const MatR<double> cs0 = ck.cs0().cast<double>();
  const MatR<double> gen = generate_sequences(ck, cs0, ck.io0, ck.T);  // (T*S, IO)
  const int S = ck.S, T = ck.T, F = data.F, D = data.D;
  GenerationQuality q;
  std::vector<float> f(F), j(D);
  for (int n = 0; n < S; ++n) {
    double ej = 0, ef = 0;
    for (int t = 1; t < T; ++t) {
      ck.norm.unscale_rows(gen.row(long(t) * S + n).data(), 1, f.data(), j.data());
      for (int i = 0; i < F; ++i) ef += std::pow(double(f[i]) - data.features[(size_t(n) * T + t) * F + i], 2);
      for (int i = 0; i < D; ++i) ej += std::pow(double(j[i]) - data.joints[(size_t(n) * T + t) * D + i], 2);
    }
    q.joint_rmse.push_back(std::sqrt(ej / (double(T - 1) * D)));
    q.feature_rmse.push_back(std::sqrt(ef / (double(T - 1) * F)));
    q.max_joint_rmse = std::max(q.max_joint_rmse, q.joint_rmse.back());
    q.mean_joint_rmse += q.joint_rmse.back() / S;
  }
  return q;
}

}  // namespace cslens::mtrnn
