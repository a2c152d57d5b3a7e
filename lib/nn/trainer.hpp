// Training the CAE: shuffled minibatches, Adam, a held-out split, one checkpoint per epoch.
//
// Dimension legend: M = frames in the dataset, (H, W, C) = frame, B = minibatch.
// The split and every epoch's order come from the seed alone (mt19937_64), and each minibatch is
// split into ck.parts fixed parts whose gradients are added in part order (runner.hpp), so the model
// is the same for any thread count and any number of MPI ranks (each rank computes its share of
// the parts; every rank takes the same Adam step), and a run resumed after epoch e continues
// exactly as the uninterrupted run would:
//   split    : frames shuffled with seed; the last round(holdout * M) are held out
//   window   : the frames in memory together (a dataset larger than memory is read a window at a
//              time). When all M frames fit in ck.buffer_frames, one window of every sequence,
//              loaded once; otherwise in epoch e the sequences shuffled with seed + 2000003 (e + 1)
//              and cut into windows of at most buffer_frames frames, read one after the other
//   epoch e  : in each window w, its training frames (in the split's order) shuffled with
//              seed + 1000003 (e + 1) + 0x9E3779B97F4A7C15 w; the first
//              ceil(ck.epoch_fraction * count) of that order (consecutive frames of a task are
//              nearly alike, so an epoch may visit a seeded share of them; over the epochs every
//              frame is visited); minibatches of B in that order, the last one of each window
//              smaller when B does not divide the number
//   rate     : Adam's learning rate in epoch e (0-based) is ck.lr, times ck.lr_step_factor from
//              e = ck.lr_step_epoch on (a step decay for the last epochs; lr_step_epoch 0: none);
//              with ck.lr_cosine_epochs = N > 0 instead a cosine decay to zero over N epochs, taken at
//              each epoch's middle: ck.lr (1 + cos(pi (min(e, N - 1) + 1/2) / N)) / 2 (epochs past N
//              keep the last one's rate); with ck.lr_warmup_steps = W > 0, Adam's step t (1-based,
//              counted over the epochs) takes that rate times min(1, t / W): a linear warmup
//              (PyTorch's LinearLR with start_factor 1/W, total_iters W - 1, per step). Full-size
//              first steps can saturate the tanh code layer within a few steps (every feature at
//              +-1 for every frame, bench/RESULTS.md), from which training never recovers
//   products : epochs e < ck.bf16_epochs of an FP32 run take BF16 products (FP32 weights, sums and
//              Adam, gemm.hpp), the later ones FP32: the cheaper products for the first stretch,
//              the last epochs at the precision encode and decode run
//   augment  : the j-th frame of epoch e (counted over the windows) gets its hues rotated (augment.hpp) with probability
//              ck.augment_hue, angle uniform in [0, 2 pi), from mt19937_64(seed ^ (e << 32) ^ j)
//   held-out : MSE over the held-out frames in chunks of 128, added in chunk order, window by
//              window with the windows in file order
//   loss     : MSE; with ck.object_weight = lambda > 0 each value of the (augmented) frame weighs
//              1 + lambda w(p), w the saturated-pixel blend of augment.hpp (tools and objects), so
//              that the few pixels of the object, which carry the effect, count more than the table
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "nn/checkpoint.hpp"

namespace cslens {
class FrameSource;
}

namespace cslens::nn {

enum class TrainStatus { Completed, NonFiniteLoss };

struct TrainResult {
  TrainStatus status = TrainStatus::Completed;
  int epoch = 0;       // the epoch that was running when training stopped (1-based)
  long batch = 0;      // the minibatch of that epoch (1-based), NonFiniteLoss only
  std::string message; // what happened, for the user
};

struct TrainHooks {
  // After every minibatch: done and total minibatches of this epoch, running mean loss.
  std::function<void(int epoch, long done, long total, double loss)> on_batch;
  // After every finished epoch, with the state to store (the CLI writes the checkpoint here).
  std::function<void(const CaeCheckpoint&)> on_epoch;
  // Once before the first epoch: the held-out frames' MSE about the training frames' mean frame
  // (those of the first window), what a CAE that has learnt nothing but that frame scores (NaN
  // without held-out frames).
  std::function<void(double)> on_mean_frame_loss;
  // Whether the held-out loss is computed after epoch `epoch` (1-based) whose last Adam step was
  // `adam_step`; the epoch's record holds NaN when not (it changes nothing but the record). Unset:
  // after every epoch. The last epoch of a call is always measured.
  std::function<bool(int epoch, long adam_step)> holdout_due;
};

// Adam's learning rate in epoch e (0-based) before the warmup, and the warmup's factor of step t
// (1-based; see above).
double learning_rate(const CaeCheckpoint& ck, int e);
double warmup_factor(const CaeCheckpoint& ck, long t);

// The split of frame indices [0, M) into training and held-out frames (see above).
void split_frames(long M, double holdout, uint64_t seed, std::vector<long>& train, std::vector<long>& held);

// Continues `ck` (fresh: empty history and params from init_params) on frames (M, H, W, C) uint8 up
// to `epochs` epochs in total. Throws std::invalid_argument for caller mistakes (frame count that
// differs from ck.frames, bad batch or threads); a NaN or infinite loss returns NonFiniteLoss with
// `ck` left at the last finished epoch.
TrainResult train_cae(CaeCheckpoint& ck, const uint8_t* frames, long M, int epochs, int threads,
                      const TrainHooks& hooks = {});
// The same on the frames of `src` (core/frame_source.hpp), e.g. datasets read a window at a time.
TrainResult train_cae(CaeCheckpoint& ck, const FrameSource& src, int epochs, int threads, const TrainHooks& hooks = {});

// Frames uint8 (n, H, W, C) -> float in [0, 1]: x = float(v) / 255 (a division, as numpy does it).
void frames_to_float(const uint8_t* in, long count, float* out);

}  // namespace cslens::nn
