// cslens train-mtrnn: learn the training sequences of a features file with the MTRNN (BPTT, Adam or
// SGD, per-sequence Cs(0)); atomic periodic checkpoints, --resume, closed-loop quality at the end.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "core/progress.hpp"
#include "core/ranks.hpp"
#include "mtrnn/session.hpp"

namespace cslens::cli {
namespace {

struct TrainMtrnnOptions {
  std::string features, out, optimizer = "adam", mask = "full";
  long iterations = 50000, checkpoint_every = 1000, log_every = 50;
  int cf = 50, cs = 6, threads = 2;
  double tau_io = 1, tau_cf = 5, tau_cs = 40;
  double decay = 0.3;  // fraction of the iterations that forms the final phase
  mtrnn::TrainConfig cfg;
  bool resume = false, quiet = false, json = false;
};

void apply_mask(mtrnn::Architecture& a, const std::string& kind) {
  if (kind == "full") return;
  if (kind != "no-io-cs") throw std::invalid_argument("--mask must be 'full' or 'no-io-cs', got '" + kind + "'");
  a.cut_io_cs();
}

// The training settings of the command line; the final phase is the last `--decay` of the run.
mtrnn::TrainConfig train_config(const TrainMtrnnOptions& o, int sequences) {
  mtrnn::TrainConfig cfg = o.cfg;
  cfg.optimizer = mtrnn::optimizer_from_string(o.optimizer);
  if (!(o.decay >= 0 && o.decay <= 1)) throw std::invalid_argument("--decay must lie in [0, 1]");
  cfg.decay_end = o.decay > 0 ? o.iterations : 0;
  cfg.decay_begin = o.decay > 0 ? o.iterations - std::lround(o.decay * double(o.iterations)) : 0;
  cfg.parts = std::min(cfg.parts, sequences);  // no more parts than sequences (stored in model.h5)
  return cfg;
}

nlohmann::json settings_json(const mtrnn::TrainConfig& cfg) {
  return {{"lr", cfg.lr}, {"mixing", cfg.mixing}, {"decay_begin", cfg.decay_begin}, {"decay_end", cfg.decay_end},
          {"lr_end", cfg.lr_end}, {"mixing_end", cfg.mixing_at(cfg.decay_end)}, {"cs0_l2", cfg.cs0_l2},
          {"final_weight", cfg.final_weight}, {"io0_noise", cfg.io0_noise}};
}

void run(TrainMtrnnOptions o) {
  const bool root = ranks::root();
  if (!root) o.quiet = true, o.json = false;  // rank 0 speaks for the run
  mtrnn::TrainingData data = mtrnn::read_training_data(o.features);
  mtrnn::Architecture arch =
      mtrnn::Architecture::grouped(data.F + data.D, o.cf, o.cs, o.tau_io, o.tau_cf, o.tau_cs, data.F);
  apply_mask(arch, o.mask);
  const mtrnn::TrainConfig cfg = train_config(o, data.N);
  mtrnn::Trainer tr(arch, cfg, data.io(), data.N, data.T, o.threads, /*over_ranks=*/true);
  std::vector<double> log;
  if (o.resume && std::filesystem::exists(o.out)) {
    mtrnn::Checkpoint ck = mtrnn::load_checkpoint(o.out);
    mtrnn::restore(tr, ck);
    log = ck.loss_log;
    if (ck.iteration >= o.iterations) {  // a finished run (reproduce resumes every training stage)
      if (o.json) {
        std::printf("%s\n", nlohmann::json{{"model", o.out}, {"iterations", ck.iteration}, {"complete", true}}.dump().c_str());
      } else if (root) {
        std::printf("%s already holds %ld of %ld iterations: nothing to do\n", o.out.c_str(), ck.iteration, o.iterations);
      }
      return;
    }
    if (!o.quiet) std::fprintf(stderr, "resuming %s at iteration %ld\n", o.out.c_str(), ck.iteration);
  }
  if (!o.quiet)
    std::fprintf(stderr, "MTRNN %s, %d sequences x %d steps, %s lr %g, a = %g, %ld iterations\n",
                 arch.describe().c_str(), data.N, data.T, o.optimizer.c_str(), cfg.lr, cfg.mixing, o.iterations);
  if (!o.quiet && cfg.decay_end > cfg.decay_begin)
    std::fprintf(stderr, "final phase from iteration %ld: lr to %g, a to %g\n", cfg.decay_begin, cfg.lr * cfg.lr_end,
                 cfg.mixing_at(cfg.decay_end));
  mtrnn::SessionOptions so;
  so.iterations = o.iterations;
  so.checkpoint_every = o.checkpoint_every;
  so.log_every = o.log_every;
  so.out = o.out;
  so.write = root;
  const long start = tr.iteration();
  Progress bar("train-mtrnn", o.iterations - start, !o.quiet);
  const double per_value = double(data.N) * (data.T - 1) * (data.F + data.D);
  char status[64];
  auto t0 = std::chrono::steady_clock::now();
  const uint64_t sent0 = ranks::bytes_sent();
  mtrnn::SessionResult r = mtrnn::run_session(tr, data, so, log, [&](long it, double loss) {
    if ((it - start) % 20 == 0 || it == o.iterations) {
      std::snprintf(status, sizeof status, "loss %.4g (mse %.3g)", loss, loss / per_value);
      bar.update(it - start, status);
    }
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.status == mtrnn::SessionStatus::Diverged)
    throw std::runtime_error("training diverged (loss became NaN or infinite) at iteration " +
                             std::to_string(r.iteration) + "; " +
                             (r.saved_iteration >= 0 ? "the last good checkpoint (iteration " +
                                                           std::to_string(r.saved_iteration) + ") is kept in " + o.out
                                                     : std::string("no checkpoint was written")) +
                             ". Lower --lr or set --clip.");
  bar.finish("loss " + std::to_string(r.loss));
  if (!root) return;  // rank 0 wrote the model; it alone checks and reports it
  mtrnn::Checkpoint ck = mtrnn::load_checkpoint(o.out);
  mtrnn::GenerationQuality q = mtrnn::generation_quality(ck, data);
  if (o.json) {
    nlohmann::json j = {{"model", o.out}, {"iterations", r.iteration}, {"loss", r.loss},
                        {"mse", r.loss / per_value}, {"seconds", seconds},
                        {"iterations_per_second", double(r.iteration - start) / std::max(seconds, 1e-9)},
                        {"ranks", ranks::size()}, {"threads", o.threads}, {"parts", cfg.parts}, {"seconds_communicating", ranks::seconds_communicating()},
                        {"bytes_sent_per_iteration", double(ranks::bytes_sent() - sent0) / double(std::max(1L, r.iteration - start))},
                        {"closed_loop_joint_rmse_rad", q.joint_rmse}, {"max_joint_rmse_rad", q.max_joint_rmse},
                        {"mean_joint_rmse_rad", q.mean_joint_rmse}, {"closed_loop_feature_rmse", q.feature_rmse},
                        {"settings", settings_json(cfg)}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("trained %ld iterations in %.1f s: loss %.5g (mse %.4g); wrote %s\n", r.iteration, seconds, r.loss,
                r.loss / per_value, o.out.c_str());
    std::printf("closed-loop generation from each Cs(0): joint RMSE mean %.4f rad, max %.4f rad\n",
                q.mean_joint_rmse, q.max_joint_rmse);
  }
}

}  // namespace

void add_train_mtrnn(CLI::App& app) {
  auto o = std::make_shared<TrainMtrnnOptions>();
  o->cfg.mixing = 0.1;  // mostly closed loop: what generation and recognition run
  o->cfg.clip_norm = 100.0;
  // Measured on the world with two CAEs (bench/RESULTS.md): the last 30 % with the step size falling
  // to 5 % and a moving to 0 (what generation runs), and a small prior on Cs(0), bring the decoded
  // final frames within 2 px where the CAE allows it and keep the trained Cs(0) space compact.
  o->cfg.lr_end = 0.05;
  o->cfg.mixing_end = 0.0;
  o->cfg.cs0_l2 = 0.1;
  // Noise on IO(0)'s image nodes (bench/RESULTS.md, "Experiment A"): without it, generation from a
  // trained Cs(0) but the first frame of an unknown scene leaves the trained motions.
  o->cfg.io0_noise = 0.6;
  // Four fixed parts: two threads compute the batch 1.8x as fast as one (bench/RESULTS.md), and the
  // model is the same for 1, 2 or 4 threads.
  o->cfg.parts = 4;
  CLI::App* c = app.add_subcommand("train-mtrnn", "Train the MTRNN on a features file (BPTT, per-sequence Cs(0))");
  c->add_option("--features", o->features, "features.h5 written by `cslens encode`")->required();
  c->add_option("--out", o->out, "model.h5 to write (checkpointed atomically)")->required();
  c->add_option("--iterations", o->iterations, "total training iterations (paper: 150000)")->capture_default_str();
  c->add_option("--lr", o->cfg.lr, "learning rate (Adam step size, or alpha of SGD)")->capture_default_str();
  c->add_option("--optimizer", o->optimizer, "adam | sgd (plain gradient descent, as the paper)")->capture_default_str();
  c->add_option("--mixing", o->cfg.mixing, "input mixing a: x_io = a T + (1-a) y_io; 1 open loop, 0 closed loop")
      ->capture_default_str();
  c->add_option("--clip", o->cfg.clip_norm, "gradient L2-norm clip (0 = off)")->capture_default_str();
  c->add_option("--decay", o->decay, "fraction of the run forming the final phase (lr cosine decay, a to --mixing-end)")
      ->capture_default_str();
  c->add_option("--lr-end", o->cfg.lr_end, "step size at the end of the final phase, as a fraction of --lr")
      ->capture_default_str();
  c->add_option("--mixing-end", o->cfg.mixing_end, "input mixing at the end of the final phase (-1: keep --mixing)")
      ->capture_default_str();
  c->add_option("--final-weight", o->cfg.final_weight, "error weight of the last frame's image nodes (eq. (4): 1)")
      ->capture_default_str();
  c->add_option("--cs0-l2", o->cfg.cs0_l2, "L2 prior weight on each Cs(0) (keeps the space compact; 0 = off)")
      ->capture_default_str();
  c->add_option("--io0-noise", o->cfg.io0_noise,
                "sigma of Gaussian noise on IO(0)'s image nodes as input (the scene goes into Cs(0); 0 = off)")
      ->capture_default_str();
  c->add_option("--seed", o->cfg.seed, "seed of the initial weights")->capture_default_str();
  c->add_option("--parts", o->cfg.parts, "fixed slices of the batch whose gradients are added in order (the result depends on this, not on --threads)")
      ->capture_default_str()->check(CLI::Range(1, 4096));
  c->add_option("--threads", o->threads, "threads (per MPI rank) computing the parts side by side (the same model for any count)")
      ->capture_default_str()->check(CLI::Range(1, 256));
  c->add_option("--init-scale", o->cfg.init_scale, "initial weights ~ N(0, s^2)")->capture_default_str();
  c->add_option("--cf", o->cf, "fast context nodes")->capture_default_str();
  c->add_option("--cs", o->cs, "slow context nodes")->capture_default_str();
  c->add_option("--tau-io", o->tau_io, "IO time constant")->capture_default_str();
  c->add_option("--tau-cf", o->tau_cf, "Cf time constant")->capture_default_str();
  c->add_option("--tau-cs", o->tau_cs, "Cs time constant")->capture_default_str();
  c->add_option("--mask", o->mask, "connectivity: full | no-io-cs (no direct IO <-> Cs links)")->capture_default_str();
  c->add_option("--checkpoint-every", o->checkpoint_every, "iterations between checkpoints (0 = only at the end)")
      ->capture_default_str();
  c->add_option("--log-every", o->log_every, "iterations between loss-log entries")->capture_default_str();
  c->add_flag("--resume", o->resume, "continue from --out if it exists (bit for bit)");
  c->add_flag("--quiet", o->quiet, "no progress bar");
  c->add_flag("--json", o->json, "print the summary as one JSON object");
  c->callback([o] { run(*o); });
}

}  // namespace cslens::cli
