// The CAE checkpoint (HDF5, format "cslens-cae" version 1): weights, architecture, training
// history and the optimiser state needed to resume bit for bit. Layout (documented in README.md):
//   root attributes  format, format_version, height, width, channels, conv_channels ("32,64,128"),
//                    kernel, stride, padding, hidden, features, parameters, layers (comma list),
//                    input_scale ("x = uint8 / 255")
//   /<layer>/weight, /<layer>/bias  float32, row-major; <layer> = encoder/conv0 .. decoder/deconv2
//       conv   weight [Cout, k, k, Cin]    linear weight [out, in]    deconv weight [Cin, k, k, Cout]
//       each group has attributes kind, activation, in_shape, out_shape (and kernel/stride/padding)
//   /history/train_loss, /history/holdout_loss, /history/seconds   float64 [epochs]
//   /training  attributes seed, batch, lr, lr_step_epoch, lr_step_factor, lr_cosine_epochs, lr_warmup_steps, holdout, augment_hue, object_weight, epoch_fraction, precision, bf16_epochs, parts, buffer_frames, frames, dataset, epochs_done, adam_step;
//              datasets adam_m, adam_v float32 [parameters]
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "nn/cae.hpp"

namespace cslens::nn {

inline constexpr const char* kCaeFormat = "cslens-cae";
inline constexpr int kCaeVersion = 1;

struct EpochRecord {
  double train_loss = 0;    // mean MSE over the epoch's minibatches (frames in [0, 1]; weighted when
                            // object_weight > 0)
  double holdout_loss = 0;  // MSE over the held-out frames after the epoch (NaN when none, or not measured then)
  double seconds = 0;       // wall time of the epoch
};

struct CaeCheckpoint {
  CaeConfig config;
  std::vector<float> params;       // (P) in the Cae's flat layout
  std::vector<float> adam_m, adam_v;  // Adam's moment estimates (P each; empty before training)
  long adam_step = 0;              // Adam steps taken
  double lr = 1e-3;
  int lr_step_epoch = 0;           // after this many epochs the rate is lr * lr_step_factor (0: never)
  double lr_step_factor = 1;
  int lr_cosine_epochs = 0;        // > 0: a cosine decay over this many epochs instead of the step (trainer.hpp)
  long lr_warmup_steps = 0;        // > 0: the rate rises linearly over the first this many Adam steps (trainer.hpp);
                                   // files written before it existed trained without
  int batch = 64;
  uint64_t seed = 1;
  double holdout = 0.05;           // fraction of frames held out
  double augment_hue = 0;          // probability that a training frame's hues are rotated (augment.hpp)
  double object_weight = 0;        // lambda of the object-weighted loss (augment.hpp; 0: plain MSE)
  double epoch_fraction = 1;       // share of the training frames each epoch visits (trainer.hpp)
  int bf16_epochs = 0;             // an FP32 run's first epochs with BF16 products (trainer.hpp; 0: none)
  int parts = 2;                   // fixed slices of each minibatch, gradients added in order (trainer.hpp);
                                   // files written before it existed trained with one slice per thread, 2 by default
  long buffer_frames = 65536;      // frames held in memory at once: a dataset with more is read window by
                                   // window (trainer.hpp); files written before it existed held all frames
  long frames = 0;                 // frames of the training dataset (checked on resume)
  std::string dataset;             // path it was trained on
  std::vector<EpochRecord> history;
  int epochs_done() const { return int(history.size()); }
};

// Writes atomically (temporary file then rename); throws std::runtime_error naming the path.
void save_checkpoint(const std::string& path, const CaeCheckpoint& ck);
// Throws std::runtime_error naming the path and what is wrong: not HDF5 / truncated, another
// format or version, a weight whose shape disagrees with the architecture attributes.
CaeCheckpoint load_checkpoint(const std::string& path);

}  // namespace cslens::nn
