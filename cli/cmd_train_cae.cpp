// cslens train-cae: train the convolutional auto-encoder on a dataset's frames (shuffled
// minibatches, Adam, a held-out split), writing the checkpoint atomically after every fifth epoch
// (--checkpoint-every), the last, and the last good one when a loss turns NaN;
// --resume continues a checkpoint bit for bit; a NaN loss stops training and keeps the last good
// checkpoint. Under `mpirun -np P` the ranks share each minibatch's parts (the same model for any P
// and any thread count) and rank 0 alone writes the checkpoint and prints.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "core/background_save.hpp"
#include "options.hpp"
#include "core/frame_source.hpp"
#include "core/progress.hpp"
#include "core/ranks.hpp"
#include "nn/codec.hpp"
#include "nn/trainer.hpp"

namespace cslens::cli {
namespace {

struct TrainCaeOptions {
  std::string data, out, conv_channels = "32,64,128", init = "he", conv, precision = "fp32";
  std::vector<std::string> extra;  // more frames, e.g. play.h5
  int epochs = 90, bf16_epochs = 0, lr_step_epoch = 60, lr_cosine_epochs = 0, batch = 64, threads = 2, parts = 2, height = 48, width = 64, kernel = 4, stride = 2, padding = 1,
      hidden = 254, features = 20;
  double lr = 1e-3, lr_step_factor = 0.2, holdout = 0.05, augment_hue = 0.5, object_weight = 5, epoch_fraction = 1;
  long buffer_frames = 65536, lr_warmup_steps = 0, collapse_warmup = 135;
  int holdout_every = 5, checkpoint_every = 5;
  uint64_t seed = 1;
  bool resume = false, quiet = false, json = false;
};

double psnr(double mse) { return mse > 0 ? 10 * std::log10(1 / mse) : INFINITY; }

// With --resume, options that define the run must agree with the checkpoint unless left unset.
void check_same(const CLI::App& app, const char* opt, const std::string& given, const std::string& stored,
                const std::string& path) {
  if (app.count(opt) && given != stored)
    throw std::invalid_argument(std::string(opt) + " " + given + " differs from the checkpoint's " + stored + " (" +
                                path + "); a resumed run keeps its seed, batch, split and architecture");
}

// The checkpoint at o.out, its fixed settings checked against the command line; a new learning
// rate (and step) is allowed.
nn::CaeCheckpoint resumed_checkpoint(const CLI::App& app, const TrainCaeOptions& o) {
  nn::CaeCheckpoint ck = nn::load_checkpoint(o.out);
  const nn::CaeConfig& c = ck.config;
  check_same(app, "--seed", std::to_string(o.seed), std::to_string(ck.seed), o.out);
  check_same(app, "--batch", std::to_string(o.batch), std::to_string(ck.batch), o.out);
  check_same(app, "--holdout", std::to_string(o.holdout), std::to_string(ck.holdout), o.out);
  check_same(app, "--augment-hue", std::to_string(o.augment_hue), std::to_string(ck.augment_hue), o.out);
  check_same(app, "--object-weight", std::to_string(o.object_weight), std::to_string(ck.object_weight), o.out);
  check_same(app, "--epoch-fraction", std::to_string(o.epoch_fraction), std::to_string(ck.epoch_fraction), o.out);
  check_same(app, "--parts", std::to_string(o.parts), std::to_string(ck.parts), o.out);
  check_same(app, "--precision", nn::precision_name(nn::precision_from_option(o.precision)),
             nn::precision_name(c.precision), o.out);
  check_same(app, "--conv-channels", o.conv_channels, c.conv_channels_str(), o.out);
  for (auto [opt, v, s] : {std::tuple{"--height", o.height, c.height}, {"--width", o.width, c.width},
                           {"--kernel", o.kernel, c.kernel}, {"--stride", o.stride, c.stride},
                           {"--padding", o.padding, c.padding}, {"--hidden", o.hidden, c.hidden},
                           {"--features", o.features, c.features}})
    check_same(app, opt, std::to_string(v), std::to_string(s), o.out);
  if (app.count("--bf16-epochs")) ck.bf16_epochs = o.bf16_epochs;
  if (app.count("--lr")) ck.lr = o.lr;
  if (app.count("--lr-step-epoch")) ck.lr_step_epoch = o.lr_step_epoch;
  if (app.count("--lr-step-factor")) ck.lr_step_factor = o.lr_step_factor;
  if (app.count("--lr-cosine-epochs")) ck.lr_cosine_epochs = o.lr_cosine_epochs;
  if (app.count("--lr-warmup-steps")) ck.lr_warmup_steps = o.lr_warmup_steps;
  if (app.count("--lr-step-epoch") && !app.count("--lr-cosine-epochs")) ck.lr_cosine_epochs = 0;  // the step again
  return ck;
}

// A new model of the command line's architecture, initialised with its seed.
nn::CaeCheckpoint fresh_checkpoint(const TrainCaeOptions& o) {
  nn::CaeCheckpoint ck;
  nn::CaeConfig& c = ck.config;
  c.height = o.height;
  c.width = o.width;
  c.conv_channels = nn::CaeConfig::parse_channels(o.conv_channels);
  c.kernel = o.kernel;
  c.stride = o.stride;
  c.padding = o.padding;
  c.hidden = o.hidden;
  c.features = o.features;
  c.precision = nn::precision_from_option(o.precision);
  nn::Cae<float> model(c);  // validates the architecture
  if (o.init != "he" && o.init != "torch") throw std::invalid_argument("--init must be 'he' or 'torch', got '" + o.init + "'");
  ck.params = model.init_params(o.seed, o.init == "he" ? nn::Cae<float>::Init::He : nn::Cae<float>::Init::Torch);
  ck.bf16_epochs = o.bf16_epochs;
  ck.lr = o.lr;
  ck.lr_step_epoch = o.lr_step_epoch;
  ck.lr_step_factor = o.lr_step_factor;
  ck.lr_cosine_epochs = o.lr_cosine_epochs;
  ck.lr_warmup_steps = o.lr_warmup_steps;
  ck.batch = o.batch;
  ck.seed = o.seed;
  ck.holdout = o.holdout;
  ck.augment_hue = o.augment_hue;
  ck.object_weight = o.object_weight;
  ck.epoch_fraction = o.epoch_fraction;
  ck.parts = o.parts;
  return ck;
}

// The window of frames in memory. It decides the order of the frames only when they do not all
// fit in it, so a resumed run may change it only then.
void set_window(const CLI::App& app, const TrainCaeOptions& o, bool resuming, long M, nn::CaeCheckpoint& ck) {
  if (resuming && !app.count("--buffer-frames")) return;
  if (resuming && std::min(o.buffer_frames, M) != std::min(ck.buffer_frames, M))
    throw std::invalid_argument("--buffer-frames " + std::to_string(o.buffer_frames) + " differs from the checkpoint's " +
                                std::to_string(ck.buffer_frames) + " (" + o.out + ") on a dataset of " +
                                std::to_string(M) + " frames: a resumed run keeps its windows");
  ck.buffer_frames = o.buffer_frames;
}

void announce(const TrainCaeOptions& o, const nn::CaeCheckpoint& ck, long M, bool resuming) {
  const nn::CaeConfig& c = ck.config;
  char step[80] = "", warmup[64] = "";
  if (ck.lr_cosine_epochs > 0)
    std::snprintf(step, sizeof step, " (cosine decay over %d epochs)", ck.lr_cosine_epochs);
  else if (ck.lr_step_epoch > 0)
    std::snprintf(step, sizeof step, " (x %g after epoch %d)", ck.lr_step_factor, ck.lr_step_epoch);
  if (ck.lr_warmup_steps > 0) std::snprintf(warmup, sizeof warmup, " after a warmup of %ld steps", ck.lr_warmup_steps);
  std::fprintf(stderr, "%s CAE on %ld frames of %s (%dx%dx%d)%s, batch %d in %d parts, lr %g%s%s, seed %llu, %d thread(s)%s%s%s\n",
               resuming ? "resuming" : "training", M, ck.dataset.c_str(), c.height, c.width, c.channels,
               M > ck.buffer_frames ? (", read in windows of " + std::to_string(ck.buffer_frames) + " frames").c_str() : "",
               ck.batch, ck.parts, ck.lr, warmup, step, (unsigned long long)ck.seed, o.threads,
               ranks::size() > 1 ? (" on each of " + std::to_string(ranks::size()) + " MPI ranks").c_str() : "",
               resuming ? (" at epoch " + std::to_string(ck.epochs_done())).c_str() : "",
               c.precision == nn::Precision::Bf16 ? ", bf16 products"
               : ck.bf16_epochs > 0             ? (", bf16 products for the first " + std::to_string(ck.bf16_epochs) + " epochs").c_str()
                                                : "");
}

// A CAE whose held-out loss stays at that of the training frames' mean frame has stopped learning
// for good: its tanh code saturated in the first steps (every feature at +-1 for every frame) and
// no gradient reaches the encoder. 200 steps after the warmup a learning run is far below it (about
// 0.43 of it after two epochs of the default world, the collapsed seed 3 at 1.27; bench/RESULTS.md).
// A new run (not a resumed one) with a shorter warmup than --collapse-warmup starts again once from
// its initial weights with that warmup: the full-size first steps are what saturates the code.
struct Collapse {
  struct Restart {};  // thrown from the epoch hook to start again
  double mean_frame_loss = NAN;
  bool seen = false, may_restart = false, restarted = false;
  bool in(const nn::CaeCheckpoint& ck) const {
    return !ck.history.empty() && due(ck.adam_step, ck.lr_warmup_steps) &&
           ck.history.back().holdout_loss > 0.95 * mean_frame_loss;
  }
  static bool due(long adam_step, long warmup) { return adam_step >= warmup + 200; }
};

// The held-out loss after every --holdout-every-th epoch (train_cae adds the last) and after the
// epoch the collapse test needs: the first that ends 200 steps after the warmup. Skipping it
// changes nothing but the record of the epochs between (NaN there).
bool holdout_due(const TrainCaeOptions& o, const nn::CaeCheckpoint& ck, int epoch, long adam_step) {
  if (epoch % o.holdout_every == 0) return true;
  // ck.adam_step: the steps of the last committed epoch, before this one's
  return !Collapse::due(ck.adam_step, ck.lr_warmup_steps) && Collapse::due(adam_step, ck.lr_warmup_steps);
}

// A bar per epoch (one line per epoch in a log), and the checkpoint saved after every
// --checkpoint-every-th epoch and the last (`saved`: the epochs on disk): on a
// thread of its own while the next epoch trains, from `spare`, a copy of the epoch's checkpoint
// (the copy into the same vectors each time). A warning, once, when the CAE has collapsed.
nn::TrainHooks training_hooks(const TrainCaeOptions& o, const nn::CaeCheckpoint& ck, std::unique_ptr<Progress>& bar,
                              BackgroundSave& saver, nn::CaeCheckpoint& spare, int& saved, Collapse& collapse) {
  nn::TrainHooks hooks;
  hooks.holdout_due = [&o, &ck](int epoch, long adam_step) { return holdout_due(o, ck, epoch, adam_step); };
  hooks.on_mean_frame_loss = [&collapse](double loss) { collapse.mean_frame_loss = loss; };
  hooks.on_batch = [&o, &bar](int epoch, long done, long total, double loss) {
    if (o.quiet) return;
    if (done == 1) bar = std::make_unique<Progress>("epoch " + std::to_string(epoch) + "/" + std::to_string(o.epochs), total, true,
                                                   Progress::Piped::FinishOnly);
    char s[64];
    std::snprintf(s, sizeof s, "loss %.5f", loss);
    bar->update(done, s);
  };
  hooks.on_epoch = [&o, &bar, &saver, &spare, &saved, &collapse](const nn::CaeCheckpoint& now) {
    // atomic: the previous checkpoint survives a crash while this one is written
    if (ranks::root() && (now.epochs_done() % o.checkpoint_every == 0 || now.epochs_done() >= o.epochs)) {
      saver.wait();  // the previous save, its error if any
      spare = now;
      saved = now.epochs_done();
      saver.start([&o, &spare] { nn::save_checkpoint(o.out, spare); });
    }
    const nn::EpochRecord& r = now.history.back();
    if (!o.quiet && bar) {
      char s[160];
      if (std::isnan(r.holdout_loss))  // not measured after this epoch (--holdout-every), or no held-out frames
        std::snprintf(s, sizeof s, "train %.5f (%.1f dB), %.1f s", r.train_loss, psnr(r.train_loss), r.seconds);
      else
        std::snprintf(s, sizeof s, "train %.5f (%.1f dB), held-out %.5f (%.1f dB), %.1f s", r.train_loss,
                      psnr(r.train_loss), r.holdout_loss, psnr(r.holdout_loss), r.seconds);
      bar->finish(s);
    }
    if (collapse.in(now) && !collapse.seen) {
      collapse.seen = true;
      if (collapse.may_restart) {
        if (ranks::root())
          std::fprintf(stderr,
                       "the CAE has collapsed onto the mean frame: after epoch %d its held-out MSE %.5f is no lower than "
                       "the %.5f of the training frames' mean frame (its tanh code saturated in the first steps); "
                       "starting again from the same initial weights with a warmup of %ld steps (--collapse-warmup)\n",
                       now.epochs_done(), r.holdout_loss, collapse.mean_frame_loss, o.collapse_warmup);
        throw Collapse::Restart{};
      }
      if (ranks::root())
        std::fprintf(stderr,
                   "warning: after epoch %d the held-out MSE %.5f is no lower than the %.5f of the training frames' "
                   "mean frame: the CAE has learnt nothing but the mean frame (its tanh code has most likely "
                   "saturated, every feature at +-1 for every frame) and will not recover; train it again with "
                   "another --seed or a longer --lr-warmup-steps (now %ld)\n",
                   now.epochs_done(), r.holdout_loss, collapse.mean_frame_loss, now.lr_warmup_steps);
    }
  };
  return hooks;
}

void run(const CLI::App& app, TrainCaeOptions o) {
  require_input(o.data, "--dataset");
  if (!ranks::root()) o.quiet = true, o.json = false;  // rank 0 speaks for the run
  const bool resuming = o.resume && std::filesystem::exists(o.out);
  nn::CaeCheckpoint ck = resuming ? resumed_checkpoint(app, o) : fresh_checkpoint(o);
  if (resuming && ck.epochs_done() >= o.epochs) {  // a finished run (reproduce resumes every training stage)
    if (o.json)
      std::printf("%s\n", nlohmann::json{{"out", o.out}, {"epochs", ck.epochs_done()}, {"complete", true}}.dump().c_str());
    else if (!o.quiet)
      std::fprintf(stderr, "%s already holds %d of %d epochs: nothing to do\n", o.out.c_str(), ck.epochs_done(), o.epochs);
    return;
  }
  ck.config.conv = conv_algorithm(o.conv);
  ck.dataset = o.data;
  std::vector<std::string> paths{o.data};
  for (const std::string& path : o.extra) {  // the extra frames follow the dataset's
    paths.push_back(path);
    ck.dataset += " + " + path;
  }
  const DatasetFrames frames(paths);  // read a window at a time when they do not fit in --buffer-frames
  try {  // the extra files' frames have the first file's size (DatasetFrames checks it)
    nn::check_frame_shape(ck.config, frames.height, frames.width, frames.channels, o.data);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + "; set --height/--width for another frame size");
  }
  const long M = frames.frames();
  set_window(app, o, resuming, M, ck);
  if (!o.quiet) announce(o, ck, M, resuming);
  std::unique_ptr<Progress> bar;
  const uint64_t sent0 = ranks::bytes_sent();
  const long steps0 = ck.adam_step;
  nn::CaeCheckpoint spare;  // before the saver, which is destroyed first and so waits for a save of it
  BackgroundSave saver;
  int saved = ck.epochs_done();  // the epochs of the checkpoint on disk (a new run: none)
  Collapse collapse;
  collapse.may_restart = !resuming && o.collapse_warmup > ck.lr_warmup_steps;
  nn::TrainResult res;
  for (;;) {
    try {
      res = nn::train_cae(ck, frames, o.epochs, o.threads, training_hooks(o, ck, bar, saver, spare, saved, collapse));
      break;
    } catch (const Collapse::Restart&) {
      saver.wait();  // the collapsed epoch's checkpoint, replaced by the new run's first
      TrainCaeOptions again = o;
      again.lr_warmup_steps = o.collapse_warmup;
      nn::CaeCheckpoint fresh = fresh_checkpoint(again);
      fresh.config.conv = ck.config.conv;
      fresh.dataset = ck.dataset;
      fresh.buffer_frames = ck.buffer_frames;
      ck = std::move(fresh);
      collapse.seen = collapse.may_restart = false;
      collapse.restarted = true;
      saved = 0;  // what is on disk, if anything, is the collapsed run's
      bar.reset();
    }
  }
  saver.wait();  // the last epoch's checkpoint is on disk (or its error thrown) before anything is reported
  if (res.status == nn::TrainStatus::NonFiniteLoss && ranks::root() && ck.epochs_done() > saved)
    nn::save_checkpoint(o.out, ck);  // the last good epoch, which --checkpoint-every had not saved yet
  if (res.status == nn::TrainStatus::NonFiniteLoss)
    throw std::runtime_error(res.message + "; " + o.out + " keeps the last good checkpoint (epoch " +
                             std::to_string(ck.epochs_done()) + ")");
  if (ck.history.empty()) throw std::invalid_argument("--epochs " + std::to_string(o.epochs) + " trains nothing");
  const nn::EpochRecord& last = ck.history.back();
  if (o.json) {
    nlohmann::json j = {{"out", o.out}, {"epochs", ck.epochs_done()}, {"train_loss", last.train_loss},
                        {"holdout_loss", last.holdout_loss}, {"train_psnr", psnr(last.train_loss)},
                        {"holdout_psnr", psnr(last.holdout_loss)}, {"parameters", ck.params.size()},
                        {"mean_frame_loss", collapse.mean_frame_loss}, {"learnt_only_the_mean_frame", collapse.in(ck)},
                        {"restarted_after_collapse", collapse.restarted}, {"lr_warmup_steps", ck.lr_warmup_steps},
                        {"parts", ck.parts}, {"ranks", ranks::size()}, {"threads", o.threads},
                        {"epoch_seconds", last.seconds}, {"seconds_communicating", ranks::seconds_communicating()},
                        {"bytes_sent_per_step", double(ranks::bytes_sent() - sent0) / double(std::max(1L, ck.adam_step - steps0))}};
    std::printf("%s\n", j.dump().c_str());
  } else if (!o.quiet) {
    std::fprintf(stderr, "wrote %s after epoch %d: train MSE %.5f, held-out MSE %.5f%s\n", o.out.c_str(),
                 ck.epochs_done(), last.train_loss, last.holdout_loss,
                 collapse.in(ck) ? " (no lower than the mean frame's: the CAE has collapsed, see the warning above)" : "");
  }
}

}  // namespace

void add_train_cae(CLI::App& app) {
  auto o = std::make_shared<TrainCaeOptions>();
  CLI::App* c = app.add_subcommand("train-cae", "Train the convolutional auto-encoder on a dataset's frames");
  add_input(c, "--dataset", "--data", &o->data, "dataset (cslens-dataset HDF5), e.g. world.h5", true);
  c->add_option("--out", o->out, "checkpoint to write as training goes (--checkpoint-every), e.g. cae.h5")->required();
  c->add_option("--extra", o->extra, "more datasets whose frames join the training frames, e.g. play.h5 from simulate");
  c->add_option("--epochs", o->epochs, "total epochs (a resumed run continues up to this count)")->capture_default_str();
  c->add_option("--batch", o->batch, "minibatch size")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--lr", o->lr, "Adam learning rate")->capture_default_str()->check(CLI::PositiveNumber);
  c->add_option("--lr-step-epoch", o->lr_step_epoch, "after this many epochs the rate is lr * --lr-step-factor (0: never)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_option("--lr-step-factor", o->lr_step_factor, "factor of the learning rate after --lr-step-epoch")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  c->add_option("--lr-cosine-epochs", o->lr_cosine_epochs,
                "instead of the step: a cosine decay of the rate from --lr to zero over this many epochs, each epoch "
                "at the rate of its middle (PyTorch's CosineAnnealingLR, eta_min 0, per epoch); later epochs keep "
                "the last rate (0: the step)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_option("--lr-warmup-steps", o->lr_warmup_steps,
                "the rate rises linearly to --lr over the first this many Adam steps (counted over the epochs; "
                "PyTorch's LinearLR per step); 0: none. Recorded in the checkpoint; a resumed run may change it")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_option("--collapse-warmup", o->collapse_warmup,
                "when a new run's CAE collapses onto the mean frame (its held-out MSE 200 steps after the warmup no "
                "lower than that of the training frames' mean frame), start again once from the same initial "
                "weights with a warmup of this many steps; 0: only warn")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_option("--seed", o->seed, "seed of the initial weights, the split and the shuffles")->capture_default_str();
  c->add_option("--threads", o->threads, "threads (per MPI rank) computing the parts side by side (the same model for any count)")
      ->capture_default_str()->check(CLI::Range(1, 256));
  c->add_option("--parts", o->parts,
                "fixed parts of each minibatch whose gradients are added in order: the model depends on this, "
                "not on --threads or the MPI ranks (at least one part per rank)")
      ->capture_default_str()->check(CLI::Range(1, 4096));
  c->add_option("--buffer-frames", o->buffer_frames,
                "frames held in memory at once (9,216 bytes each at 64x48): a dataset with more is read from its "
                "files a window of sequences at a time, the windows drawn anew every epoch")
      ->capture_default_str()->check(CLI::Range(1L, 1L << 40));
  c->add_option("--holdout", o->holdout, "fraction of frames held out to report the loss on")
      ->capture_default_str()->check(CLI::Range(0.0, 0.9));
  c->add_option("--holdout-every", o->holdout_every,
                "measure the held-out loss after every this many epochs, the last, and the first 200 steps after "
                "the warmup (the collapse test); NaN in /history/holdout_loss between. It changes nothing else "
                "(Keras' validation_freq, Lightning's check_val_every_n_epoch); 1: after every epoch")
      ->capture_default_str()->check(CLI::Range(1, 1 << 30));
  c->add_option("--checkpoint-every", o->checkpoint_every,
                "write the checkpoint after every this many epochs and after the last (and keep the last good "
                "epoch when a loss turns NaN); a crash loses at most this many epochs less one")
      ->capture_default_str()->check(CLI::Range(1, 1 << 30));
  c->add_option("--augment-hue", o->augment_hue, "probability that a training frame's tool and object hues are rotated")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  c->add_option("--epoch-fraction", o->epoch_fraction,
                "share of the training frames each epoch visits, a seeded subset drawn anew every epoch")
      ->capture_default_str()->check(CLI::Range(1e-6, 1.0));
  c->add_option("--object-weight", o->object_weight,
                "extra loss weight lambda of tool and object pixels: each weighs 1 + lambda (0: plain MSE)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_option("--height", o->height, "frame height the CAE expects")->capture_default_str();
  c->add_option("--width", o->width, "frame width the CAE expects")->capture_default_str();
  c->add_option("--conv-channels", o->conv_channels, "encoder convolution channels")->capture_default_str();
  c->add_option("--kernel", o->kernel, "convolution kernel size")->capture_default_str();
  c->add_option("--stride", o->stride, "convolution stride")->capture_default_str();
  c->add_option("--padding", o->padding, "convolution zero padding")->capture_default_str();
  c->add_option("--hidden", o->hidden, "fully connected layer beside the code")->capture_default_str();
  c->add_option("--features", o->features, "image features (the code)")->capture_default_str();
  c->add_option("--init", o->init, "initial weights: he (sqrt(6/fan_in), zero biases) or torch (1/sqrt(fan_in))")
      ->capture_default_str();
  add_conv_option(c, &o->conv);
  c->add_option("--precision", o->precision,
                "CAE products: fp32, bf16 (BF16 operands, FP32 sums, FP32 weights and Adam; fastest on a CPU with "
                "AVX-512 BF16), or auto: bf16 where the CPU has AVX-512 BF16 (this one: " +
                    nn::precision_name(nn::auto_precision()) +
                "), else fp32. Recorded in the checkpoint; a resumed run keeps it")
      ->capture_default_str()->check(CLI::IsMember({"auto", "fp32", "bf16"}));
  c->add_option("--bf16-epochs", o->bf16_epochs,
                "with --precision fp32: the first this many epochs take BF16 products (FP32 weights, sums and Adam), "
                "the rest FP32; 0: none. Recorded in the checkpoint; a resumed run may change it")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  c->add_flag("--resume", o->resume, "continue the checkpoint at --out if it exists");
  c->add_flag("--quiet", o->quiet, "no progress output");
  c->add_flag("--json", o->json, "print a JSON summary on stdout");
  c->callback([c, o]() { run(*c, *o); });
}

}  // namespace cslens::cli
