#include "nn/trainer.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <stdexcept>

#include "core/frame_source.hpp"
#include "core/optim.hpp"
#include "core/ranks.hpp"
#include "nn/adam_kernel.hpp"
#include "nn/augment.hpp"
#include "nn/runner.hpp"

namespace cslens::nn {

namespace {

void shuffle(std::vector<long>& v, uint64_t seed) {  // Fisher-Yates, platform independent
  std::mt19937_64 rng(seed);
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng() % i]);
}

// fn(begin, end) on up to team.size() contiguous ranges of s, side by side; each range has at least
// `grain` elements (small ranges: one thread).
void parallel(ThreadTeam& team, ranks::Span s, const std::function<void(long, long)>& fn, long grain = 65536) {
  const long n = s.size();
  const int T = int(std::max<long>(1, std::min<long>(team.size(), n / grain)));
  team.run(T, [&](int t) { fn(s.begin + n * t / T, s.begin + n * (t + 1) / T); });
}

// The windows of an epoch: the sequences whose frames are in memory together, in loading order.
// One window of every sequence in file order when all frames fit in `capacity`; otherwise the
// sequences, shuffled with `seed` unless it is 0 (file order), cut greedily into windows of at most
// `capacity` frames (a longer sequence is a window of its own).
std::vector<std::vector<long>> windows_of(const FrameSource& src, long capacity, uint64_t seed) {
  std::vector<long> seqs(size_t(src.sequences()));
  for (long s = 0; s < src.sequences(); ++s) seqs[size_t(s)] = s;
  if (src.frames() <= capacity) return {seqs};
  if (seed != 0) shuffle(seqs, seed);
  std::vector<std::vector<long>> out(1);
  long in_window = 0;
  for (long s : seqs) {
    if (!out.back().empty() && in_window + src.length(s) > capacity) out.emplace_back(), in_window = 0;
    out.back().push_back(s);
    in_window += src.length(s);
  }
  return out;
}

// The frames of one window, read from the source when another window is asked for.
class Window {
 public:
  explicit Window(const FrameSource& src) : src_(src), row_(size_t(src.sequences()), -1) {}
  void load(const std::vector<long>& seqs) {
    if (seqs == loaded_) return;
    for (long s : loaded_) row_[size_t(s)] = -1;
    long rows = 0;
    for (long s : seqs) rows += src_.length(s);
    bytes_.resize(size_t(rows) * size_t(src_.frame_size()));
    rows = 0;
    for (long s : seqs) {
      row_[size_t(s)] = rows;
      src_.read(s, bytes_.data() + size_t(rows) * size_t(src_.frame_size()));
      rows += src_.length(s);
    }
    loaded_ = seqs;
  }
  bool holds(long s) const { return row_[size_t(s)] >= 0; }
  const FrameSource& source() const { return src_; }
  const uint8_t* frame(long f) const {
    const long s = src_.sequence_of(f);
    return bytes_.data() + size_t(row_[size_t(s)] + f - src_.first_frame(s)) * size_t(src_.frame_size());
  }

 private:
  const FrameSource& src_;
  std::vector<long> row_;     // (S): each loaded sequence's first row in bytes_, -1 when not loaded
  std::vector<long> loaded_;  // the sequences in bytes_, in order
  std::vector<uint8_t> bytes_;
};

}  // namespace

void frames_to_float(const uint8_t* in, long count, float* out) {
  for (long i = 0; i < count; ++i) out[i] = float(in[i]) / 255.0f;
}

void split_frames(long M, double holdout, uint64_t seed, std::vector<long>& train, std::vector<long>& held) {
  if (!(holdout >= 0 && holdout < 1)) throw std::invalid_argument("holdout fraction must be in [0, 1)");
  std::vector<long> all(M);
  for (long i = 0; i < M; ++i) all[i] = i;
  shuffle(all, seed);
  const long nh = std::lround(holdout * double(M));
  train.assign(all.begin(), all.end() - nh);
  held.assign(all.end() - nh, all.end());
}

double learning_rate(const CaeCheckpoint& ck, int e) {
  if (ck.lr_cosine_epochs > 0) {
    const double N = ck.lr_cosine_epochs, t = (std::min(double(e), N - 1) + 0.5) / N;
    return ck.lr * 0.5 * (1 + std::cos(M_PI * t));
  }
  return ck.lr_step_epoch > 0 && e >= ck.lr_step_epoch ? ck.lr * ck.lr_step_factor : ck.lr;
}

double warmup_factor(const CaeCheckpoint& ck, long t) {
  return ck.lr_warmup_steps > 0 && t < ck.lr_warmup_steps ? double(t) / double(ck.lr_warmup_steps) : 1.0;
}

TrainResult train_cae(CaeCheckpoint& ck, const uint8_t* frames, long M, int epochs, int threads,
                      const TrainHooks& hooks) {
  const CaeConfig& c = ck.config;
  return train_cae(ck, FramesInMemory(frames, M, c.height, c.width, c.channels, std::max(1L, M)), epochs, threads, hooks);
}

namespace {

void check_training_inputs(const CaeCheckpoint& ck, const Cae<float>& model, const FrameSource& src) {
  const long fs = model.frame_size(), M = src.frames();
  if (src.frame_size() != fs)
    throw std::invalid_argument("train_cae: frames of " + std::to_string(src.frame_size()) + " values, the CAE takes " +
                                std::to_string(fs));
  if (long(ck.params.size()) != model.num_params())
    throw std::invalid_argument("train_cae: params has " + std::to_string(ck.params.size()) + " values, need " +
                                std::to_string(model.num_params()));
  if (ck.batch < 1) throw std::invalid_argument("batch must be at least 1");
  if (ck.buffer_frames < 1) throw std::invalid_argument("train_cae: the window must hold at least one frame");
  if (ck.frames != 0 && ck.frames != M)
    throw std::invalid_argument("the checkpoint was trained on " + std::to_string(ck.frames) +
                                " frames, this dataset has " + std::to_string(M));
  if (ck.parts < 1) throw std::invalid_argument("train_cae: parts must be at least 1, got " + std::to_string(ck.parts));
  if (ck.lr_warmup_steps < 0) throw std::invalid_argument("train_cae: warmup steps " + std::to_string(ck.lr_warmup_steps) + " is negative");
  if (ck.bf16_epochs < 0) throw std::invalid_argument("train_cae: bf16 epochs " + std::to_string(ck.bf16_epochs) + " is negative");
  if (!(ck.epoch_fraction > 0 && ck.epoch_fraction <= 1))
    throw std::invalid_argument("train_cae: epoch fraction " + std::to_string(ck.epoch_fraction) + " is outside (0, 1]");
}

// Adam continued from the checkpoint's state, if it holds one.
void restore_adam(const CaeCheckpoint& ck, long P, Adam<float>& adam) {
  if (ck.adam_m.empty()) return;
  if (long(ck.adam_m.size()) != P || long(ck.adam_v.size()) != P)
    throw std::invalid_argument("train_cae: Adam state size differs from the parameter count");
  adam.state.m = ck.adam_m;
  adam.state.v = ck.adam_v;
  adam.state.t = ck.adam_step;
}

// An epoch's plan: its windows and, in each, its training frames in the split's order, shuffled,
// the first ceil(fraction * count) kept.
struct EpochPlan {
  std::vector<std::vector<long>> windows;  // sequences of each window, in loading order
  std::vector<std::vector<long>> order;    // training frames of each window, in training order
  long batches = 0;
};

EpochPlan plan_epoch(const CaeCheckpoint& ck, const FrameSource& src, const std::vector<long>& train, int e) {
  EpochPlan plan;
  plan.windows = windows_of(src, ck.buffer_frames, ck.seed + 2000003ull * uint64_t(e + 1));
  std::vector<int> window_of(size_t(src.sequences()));  // (S)
  for (size_t w = 0; w < plan.windows.size(); ++w)
    for (long s : plan.windows[w]) window_of[size_t(s)] = int(w);
  plan.order.resize(plan.windows.size());
  for (long f : train) plan.order[size_t(window_of[size_t(src.sequence_of(f))])].push_back(f);
  for (size_t w = 0; w < plan.order.size(); ++w) {
    std::vector<long>& o = plan.order[w];
    shuffle(o, ck.seed + 1000003ull * uint64_t(e + 1) + 0x9E3779B97F4A7C15ull * w);
    const long n = long(o.size());
    o.resize(size_t(n == 0 ? 0 : std::min<long>(n, std::max<long>(1, long(std::ceil(ck.epoch_fraction * double(n)))))));
    plan.batches += (long(o.size()) + ck.batch - 1) / ck.batch;
  }
  return plan;
}

// Frame `f`, the j-th of epoch e, as the network's input x (fs values) with its hue augmentation
// and, when weighted, its object weights.
void prepare_frame(const CaeCheckpoint& ck, const uint8_t* frame, long fs, int e, uint64_t j, float* x, float* weight) {
  frames_to_float(frame, fs, x);
  if (ck.augment_hue > 0 && ck.config.channels == 3) {
    std::mt19937_64 rng(ck.seed ^ (uint64_t(e) << 32) ^ j);
    const double u = double(rng() >> 11) * 0x1.0p-53, angle = double(rng() >> 11) * 0x1.0p-53;
    if (u < ck.augment_hue) rotate_hue(x, fs / 3, 2 * M_PI * angle);
  }
  if (weight) object_weights(x, fs / 3, ck.object_weight, weight);
}

// The held-out frames' MSE about the mean of the training frames in the first window (all of
// them when one window holds every frame): what a CAE that outputs that mean frame scores.
double mean_frame_loss(Window& window, const std::vector<std::vector<long>>& windows, const std::vector<long>& train,
                       const std::vector<long>& held) {
  const FrameSource& src = window.source();
  const long fs = src.frame_size();
  std::vector<double> mean(size_t(fs), 0.0);  // (H, W, C)
  window.load(windows.front());
  long n = 0;
  for (long f : train) {
    if (!window.holds(src.sequence_of(f))) continue;
    const uint8_t* p = window.frame(f);
    for (long i = 0; i < fs; ++i) mean[size_t(i)] += double(p[i]);
    ++n;
  }
  for (double& m : mean) m /= 255.0 * double(std::max(1L, n));
  double sse = 0;
  for (const std::vector<long>& w : windows) {
    window.load(w);
    for (long f : held) {
      if (!window.holds(src.sequence_of(f))) continue;
      const uint8_t* p = window.frame(f);
      for (long i = 0; i < fs; ++i) {
        const double d = double(p[i]) / 255.0 - mean[size_t(i)];
        sse += d * d;
      }
    }
  }
  return sse / (double(held.size()) * double(fs));
}

// The held-out frames' squared error, window by window in file order (one window: all of them).
double held_out_sse(CaeRunner<float>& runner, Window& window, const std::vector<std::vector<long>>& windows,
                    const std::vector<long>& held, const float* params) {
  const FrameSource& src = window.source();
  const long fs = src.frame_size();
  double sse = 0;
  std::vector<float> x;  // (held in a window, H, W, C)
  for (const std::vector<long>& w : windows) {
    window.load(w);
    std::vector<long> here;  // the held-out frames in this window, in the split's order
    for (long f : held)
      if (window.holds(src.sequence_of(f))) here.push_back(f);
    x.resize(here.size() * fs);
    for (size_t i = 0; i < here.size(); ++i) frames_to_float(window.frame(here[i]), fs, x.data() + i * fs);
    sse += runner.squared_error(params, x.data(), long(here.size()));
  }
  return sse;
}

// The finished epoch into the checkpoint: parameters, the whole optimiser state, the record.
// `params` gets the previous epoch's parameters' buffer, to be written over by the next epoch (a
// new buffer of 14 MB each epoch was 3,500 page faults).
void commit_epoch(CaeCheckpoint& ck, std::vector<float>& params, Adam<float>& adam, const EpochRecord& rec) {
  const long P = long(params.size());
  ranks::all_gather_slices(adam.state.m.data(), P);
  ranks::all_gather_slices(adam.state.v.data(), P);
  ck.params.swap(params);
  ck.adam_m.assign(adam.state.m.data(), adam.state.m.data() + P);
  ck.adam_v.assign(adam.state.v.data(), adam.state.v.data() + P);
  ck.adam_step = adam.state.t;
  ck.history.push_back(rec);
}

std::string stopped_at(const CaeCheckpoint& ck) {
  return "; training stopped at the last finished epoch (" + std::to_string(ck.epochs_done()) +
         "); a lower learning rate may help";
}

}  // namespace

TrainResult train_cae(CaeCheckpoint& ck, const FrameSource& src, int epochs, int threads, const TrainHooks& hooks) {
  Cae<float> model(ck.config);
  check_training_inputs(ck, model, src);
  const long fs = model.frame_size(), M = src.frames();
  ck.frames = M;
  std::vector<long> train, held;
  split_frames(M, ck.holdout, ck.seed, train, held);
  if (train.empty()) throw std::invalid_argument("no training frames left after the held-out split");

  CaeRunner<float> main_runner(model, threads, ck.parts, /*over_ranks=*/true);  // the same model for any threads or ranks
  // The held-out loss is always that of the FP32 products (those encode and decode run), also when
  // training runs BF16 products.
  CaeConfig fp32_config = ck.config;
  fp32_config.precision = Precision::Fp32;
  const Cae<float> fp32_model(fp32_config);
  std::optional<CaeRunner<float>> fp32_runner;
  if (ck.config.precision != Precision::Fp32) fp32_runner.emplace(fp32_model, threads, ck.parts, /*over_ranks=*/true);
  CaeRunner<float>& held_runner = fp32_runner ? *fp32_runner : main_runner;
  // The first ck.bf16_epochs epochs of an FP32 run take BF16 products (see above).
  std::optional<Cae<float>> bf16_model;
  std::optional<CaeRunner<float>> bf16_runner;
  if (ck.config.precision == Precision::Fp32 && ck.epochs_done() < ck.bf16_epochs) {
    CaeConfig bf16_config = ck.config;
    bf16_config.precision = Precision::Bf16;
    bf16_model.emplace(bf16_config);
    bf16_runner.emplace(*bf16_model, threads, ck.parts, /*over_ranks=*/true);
  }
  Adam<float> adam;  // its state lives in Eigen vectors local to this function (see layer.hpp); lr set per epoch
  const long P = model.num_params();
  restore_adam(ck, P, adam);
  std::vector<float> grad(static_cast<size_t>(P));                           // (P)
  const ranks::Span my_parts = ranks::my_share(ck.parts);        // the parts of each minibatch it computes
  std::vector<float> x(size_t(ck.batch) * fs);                    // (B, H, W, C)
  const bool weighted = ck.object_weight > 0 && ck.config.channels == 3;
  std::vector<float> weight(weighted ? x.size() : 0);             // (B, H, W, C)
  Window window(src);
  const std::vector<std::vector<long>> held_windows = windows_of(src, ck.buffer_frames, 0);

  if (hooks.on_mean_frame_loss) hooks.on_mean_frame_loss(held.empty() ? std::nan("") : mean_frame_loss(window, held_windows, train, held));
  TrainResult result;
  std::vector<float> params;  // the epoch's working copy: ck stays the last good state
  for (int e = ck.epochs_done(); e < epochs; ++e) {
    const auto t0 = std::chrono::steady_clock::now();
    if (bf16_runner && e >= ck.bf16_epochs) bf16_runner.reset();  // its threads and work buffers freed
    CaeRunner<float>& runner = bf16_runner ? *bf16_runner : main_runner;
    const double epoch_lr = learning_rate(ck, e);
    const EpochPlan plan = plan_epoch(ck, src, train, e);
    params.assign(ck.params.begin(), ck.params.end());
    Eigen::Map<Eigen::VectorXf> p(params.data(), P);
    Eigen::Map<const Eigen::VectorXf> g(grad.data(), P);
    double sse = 0;
    long seen = 0, done = 0;
    for (size_t w = 0; w < plan.windows.size(); ++w) {
      window.load(plan.windows[w]);
      const std::vector<long>& ow = plan.order[w];
      for (long b0 = 0; b0 < long(ow.size()); b0 += ck.batch) {
        const long B = std::min<long>(ck.batch, long(ow.size()) - b0);
        // The frames of this process's parts only (all of them in one process): each rank prepares
        // the images it computes; a frame's augmentation depends on its place j in the epoch alone.
        // Split over the threads: the hue rotation and the object weights are computed per frame, and
        // on one thread alone they would leave the others idle.
        parallel(runner.team(), {B * my_parts.begin / ck.parts, B * my_parts.end / ck.parts}, [&](long i0, long i1) {
          for (long i = i0; i < i1; ++i)
            prepare_frame(ck, window.frame(ow[size_t(b0 + i)]), fs, e, uint64_t(seen + i), x.data() + i * fs,
                          weighted ? weight.data() + i * fs : nullptr);
        }, 8);
        // Adam on this process's share of the parameters (all of them in one process), block by
        // block as the runner sums the parts' gradients, on the threads that summed them; under MPI
        // every rank then has the others' updated shares. A step whose loss or gradient is not finite
        // is thrown away with `params` (ck and Adam's committed state are the last good epoch's).
        adam.lr = epoch_lr * warmup_factor(ck, adam.state.t + 1);
        const Adam<float>::Step st = adam.begin_step(P);
        const AdamConstants k{st.b1, st.b2, st.step, st.inv_sqrt_c2, st.e};
        std::atomic<bool> finite{true};
        const CaeRunner<float>::Then update = [&](long i0, long i1) {
          if (!adam_update(k, p.data(), g.data(), adam.state.m.data(), adam.state.v.data(), i0, i1))
            finite.store(false, std::memory_order_relaxed);
        };
        const double s = runner.loss_grad(params.data(), x.data(), int(B), grad, weighted ? weight.data() : nullptr, &update);
        ++done;
        if (!ranks::every(std::isfinite(s) && finite.load())) {
          result.status = TrainStatus::NonFiniteLoss;
          result.epoch = e + 1;
          result.batch = done;
          result.message = "the loss became " + std::string(std::isnan(s) ? "NaN" : "infinite or its gradient not finite") +
                           " at epoch " + std::to_string(e + 1) + ", minibatch " + std::to_string(done) + stopped_at(ck);
          return result;
        }
        ranks::all_gather_slices(params.data(), P);
        sse += s;
        seen += B;
        if (hooks.on_batch) hooks.on_batch(e + 1, done, plan.batches, sse / double(seen * fs));
      }
    }
    EpochRecord rec;
    rec.train_loss = sse / double(seen * fs);
    const bool measure = !held.empty() && (e + 1 == epochs || !hooks.holdout_due || hooks.holdout_due(e + 1, adam.state.t));
    rec.holdout_loss = measure ? held_out_sse(held_runner, window, held_windows, held, params.data()) / double(held.size() * fs)
                               : std::nan("");
    rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!std::isfinite(rec.train_loss) || (measure && !std::isfinite(rec.holdout_loss))) {
      result.status = TrainStatus::NonFiniteLoss;  // e.g. the last step blew the weights up
      result.epoch = e + 1;
      result.message = "the held-out loss became " + std::to_string(rec.holdout_loss) + " after epoch " +
                       std::to_string(e + 1) + stopped_at(ck);
      return result;
    }
    commit_epoch(ck, params, adam, rec);
    if (hooks.on_epoch) hooks.on_epoch(ck);
  }
  result.epoch = ck.epochs_done();
  result.message = "trained " + std::to_string(ck.epochs_done()) + " epochs";
  return result;
}

}  // namespace cslens::nn
