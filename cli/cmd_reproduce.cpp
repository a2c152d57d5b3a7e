// cslens reproduce: the paper end to end in one run directory. Each stage is the documented
// command, run as a child process and printed with it, so any stage can be rerun by hand (after
// the training, short stages run two at a time: run_stages_of); a stage
// whose output exists is skipped (the run resumes) unless --force; the training stages, which
// checkpoint into their output as they go, always run with --resume and stop at once when finished.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "child_process.hpp"
#include "commands.hpp"

namespace cslens::cli {

namespace {

struct ReproduceOptions {
  std::string out = "runs/default";
  std::string config;
  int threads = 2;
  long seed = 0;
  bool force = false;
  std::string preset = "default";  // or "quick": fewer epochs and iterations, for trying things out
  int cae_epochs = 0, mtrnn_iterations = 0, recognition_iterations = 0;  // 0: the command's default (or the preset's)
  int cae_lr_step_epoch = -1;      // -1: two thirds of --cae-epochs (train-cae's default without it)
  std::string cae_epoch_fraction;  // "" = train-cae's default
  std::string cae_precision;       // "" = train-cae's default (fp32)
  std::string cae_bf16_epochs;     // "" = train-cae's default
  std::string cae_lr_warmup_steps; // "" = train-cae's default
  std::string cae_holdout_every;   // "" = train-cae's default
  std::string cae_batch;           // "" = train-cae's default
  std::string cae_checkpoint_every; // "" = train-cae's default
  int play = -1;  // play episodes for the CAE (-1: simulate's default, 0: none)
  int jobs = 0;   // short stages run side by side (0: 2 with --threads 2 or more, else 1)
  std::string prior, prior_sigma, io0_noise;  // "" = the command's default
  std::vector<std::string> skip;
};

// --preset quick: the CAE's 90 epochs of every frame become 24 epochs of a third of the frames (the
// step decay after 16, as 60 of 90) and the MTRNN's 50,000 iterations 15,000 (bench/RESULTS.md
// states what that costs in quality); recognition keeps its default 1,000 steps. Explicit options
// still win.
ReproduceOptions with_preset(ReproduceOptions o) {
  if (o.preset == "quick") {
    if (o.cae_epochs == 0) o.cae_epochs = 24;
    if (o.cae_epoch_fraction.empty()) o.cae_epoch_fraction = "0.33";
    if (o.mtrnn_iterations == 0) o.mtrnn_iterations = 15000;
  } else if (o.preset != "default") {
    throw std::invalid_argument("--preset must be default or quick, not '" + o.preset + "'");
  }
  return o;
}

// One stage's block of the log: its name, its command, and (for a stage run beside another, whose
// output went to a file meanwhile) what it printed.
void print_header(const RunStage& s, const std::string& d) {
  std::string line = "$ " + command_line(s.args);
  if (!s.stdout_to.empty()) line += " > " + d + "/" + s.stdout_to;
  std::printf("\n[%s]\n%s\n", s.name.c_str(), line.c_str());
}

// Runs the stages in order. The stages marked `alone` (the world's simulation, the trainings) run
// by themselves, their progress shown as it comes; after them, up to `jobs` of the short stages run side by side, each
// once the stages that write what it reads (RunStage::needs) have finished, each with the run's
// --threads (so every file is the same bits as one stage at a time) and its output printed whole
// when it ends. A failed stage lets the running ones finish, then stops the run.
void run_stages_of(std::vector<RunStage> stages, const ReproduceOptions& o, const std::string& d) {
  namespace fs = std::filesystem;
  using Clock = std::chrono::steady_clock;
  const auto t_all = Clock::now();
  enum class State { Pending, Running, Done };
  std::vector<State> state(stages.size(), State::Pending);
  std::vector<std::vector<size_t>> after(stages.size());  // the earlier stages writing what it reads
  for (size_t i = 0; i < stages.size(); ++i)
    for (size_t j = 0; j < i; ++j) {
      bool reads = false;
      for (const std::string& f : stages[i].needs) {
        reads = reads || f == stages[j].output;
        for (const std::string& a : stages[j].also) reads = reads || f == a;
      }
      if (reads) after[i].push_back(j);
    }
  for (size_t i = 0; i < stages.size(); ++i) {
    RunStage& s = stages[i];
    const std::string output = d + "/" + s.output;
    if (std::find(o.skip.begin(), o.skip.end(), s.name) != o.skip.end()) {
      state[i] = State::Done;
    } else if (!o.force && fs::exists(output) && !s.resumes) {
      std::printf("[%s] %s exists: skipped (--force to redo)\n", s.name.c_str(), output.c_str());
      state[i] = State::Done;
    } else if (o.force && s.resumes) {
      s.args.erase(std::find(s.args.begin(), s.args.end(), "--resume"));
    }
  }
  struct Running {
    size_t stage;
    pid_t pid;
    int log;  // its output, printed when it ends; -1 when it goes straight to the terminal
    std::string stdout_to;  // the file its standard output goes to, "" for none
    Clock::time_point t0;
  };
  std::vector<Running> running;
  std::string failed;  // the first failed stage's message
  auto finish = [&](const Running& r, int rc) {
    const RunStage& s = stages[r.stage];
    const double secs = std::chrono::duration<double>(Clock::now() - r.t0).count();
    if (r.log >= 0) {
      print_header(s, d);
      print_and_close(r.log);
    }
    state[r.stage] = State::Done;
    if (rc != 0) {
      if (!r.stdout_to.empty()) std::remove(r.stdout_to.c_str());
      std::fflush(stdout);
      if (failed.empty())
        failed = "stage " + s.name + " failed (exit " + std::to_string(rc) + "); fix it and rerun the same "
                 "cslens reproduce: finished stages are kept";
      return;
    }
    if (s.name == "verdict") std::printf("[verdict] written to %s/verdict.md\n", d.c_str());
    if (!r.stdout_to.empty() && s.name == "report") print_and_close(::open(r.stdout_to.c_str(), O_RDONLY));  // its table
    std::printf("[%s] done in %.1f s\n", s.name.c_str(), secs);
    std::fflush(stdout);
  };
  auto wait_one = [&] {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    for (size_t k = 0; k < running.size(); ++k)
      if (running[k].pid == pid) {
        const Running r = running[k];
        running.erase(running.begin() + long(k));
        finish(r, WIFEXITED(status) ? WEXITSTATUS(status) : 128);
        return;
      }
  };
  for (;;) {
    // Start what may start, in order: a stage that runs alone waits for the others to finish, and
    // no later stage passes it; a short stage waits for what it reads and for a free job.
    for (size_t i = 0; i < stages.size() && failed.empty(); ++i) {
      if (state[i] != State::Pending) continue;
      const RunStage& s = stages[i];
      bool ready = true;
      for (size_t j : after[i]) ready = ready && state[j] == State::Done;
      const bool alone = o.jobs <= 1 || s.alone;
      if (alone && !(ready && running.empty())) break;
      if (!ready || int(running.size()) >= o.jobs) continue;
      const std::string stdout_to = s.stdout_to.empty() ? "" : d + "/" + s.stdout_to;
      int log = -1;
      if (alone) {
        print_header(s, d);
      } else if ((log = anonymous_log()) < 0) {
        failed = "cannot make a temporary file for the output of stage " + s.name + " in " +
                 fs::temp_directory_path().string() + "; rerun with --jobs 1";
        break;
      }
      running.push_back({i, start_child(s.args, stdout_to, false, log), log, stdout_to, Clock::now()});
      state[i] = State::Running;
      if (alone) break;
    }
    if (running.empty()) break;  // all done, or a stage failed and the others have finished
    wait_one();
  }
  if (!failed.empty()) throw std::runtime_error(failed);
  const double secs = std::chrono::duration<double>(Clock::now() - t_all).count();
  std::printf("\nreproduce: all stages done in %.1f s; results in %s (figures in %s/figures)\n", secs, d.c_str(), d.c_str());
}

void run(const ReproduceOptions& given) {
  namespace fs = std::filesystem;
  ReproduceOptions o = with_preset(given);
  if (o.jobs == 0) o.jobs = o.threads >= 2 ? 2 : 1;
  const std::string d = o.out;
  fs::create_directories(d);
  const std::string threads = std::to_string(o.threads), seed = std::to_string(o.seed);
  // The run layout's stages (core/run_layout), each given this run's seed, threads and settings.
  std::vector<RunStage> stages = run_stages(d, o.play != 0);
  for (RunStage& s : stages) {
    auto add = [&](std::initializer_list<std::string> a) { s.args.insert(s.args.end(), a); };
    const bool recognition = s.name.rfind("recognize", 0) == 0;
    if (s.name == "simulate") {
      add({"--threads", threads, "--seed", seed});
      if (!o.config.empty()) add({"--config", o.config});
      if (o.play >= 0) add({"--play", std::to_string(o.play)});
    } else if (s.name == "train-cae") {
      add({"--seed", seed, "--threads", threads, "--resume"});
      if (o.cae_epochs > 0) add({"--epochs", std::to_string(o.cae_epochs)});
      if (o.cae_lr_step_epoch >= 0)
        add({"--lr-step-epoch", std::to_string(o.cae_lr_step_epoch)});
      else if (o.cae_epochs > 0)  // the step decay after two thirds of the epochs, as the default's 60 of 90
        add({"--lr-step-epoch", std::to_string(std::max(1L, std::lround(2.0 * o.cae_epochs / 3)))});
      if (!o.cae_epoch_fraction.empty()) add({"--epoch-fraction", o.cae_epoch_fraction});
      if (!o.cae_precision.empty()) add({"--precision", o.cae_precision});
      if (!o.cae_bf16_epochs.empty()) add({"--bf16-epochs", o.cae_bf16_epochs});
      if (!o.cae_lr_warmup_steps.empty()) add({"--lr-warmup-steps", o.cae_lr_warmup_steps});
      if (!o.cae_holdout_every.empty()) add({"--holdout-every", o.cae_holdout_every});
      if (!o.cae_batch.empty()) add({"--batch", o.cae_batch});
      if (!o.cae_checkpoint_every.empty()) add({"--checkpoint-every", o.cae_checkpoint_every});
    } else if (s.name == "train-mtrnn") {
      add({"--seed", seed, "--threads", threads, "--resume"});
      if (o.mtrnn_iterations > 0) add({"--iterations", std::to_string(o.mtrnn_iterations)});
      if (!o.io0_noise.empty()) add({"--io0-noise", o.io0_noise});
    } else if (recognition) {
      add({"--threads", threads});
      if (o.recognition_iterations > 0) add({"--iterations", std::to_string(o.recognition_iterations)});
      if (!o.prior.empty()) add({"--prior", o.prior});
      if (!o.prior_sigma.empty()) add({"--prior-sigma", o.prior_sigma});
    } else if (s.name.rfind("execute", 0) == 0) {
      add({"--threads", threads});
      if (!o.config.empty()) add({"--config", o.config});
    } else if (s.name.rfind("encode", 0) == 0 || s.name.rfind("generate", 0) == 0 || s.name == "verdict" ||
               s.name == "export-projector" || s.name == "export-html") {
      add({"--threads", threads});
    }
  }

  run_stages_of(stages, o, d);
}

}  // namespace

void add_reproduce(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  auto* c = app.add_subcommand("reproduce", "Run the paper end to end: world, CAE, MTRNN, recognition, execution, analysis, figures");
  c->add_option("--out", o->out, "run directory")->capture_default_str();
  c->add_option("--config", o->config, "World config JSON (default: the embedded one)")->check(CLI::ExistingFile);
  c->add_option("--threads", o->threads, "threads for the stages that use them")->capture_default_str()->check(CLI::Range(1, 256));
  c->add_option("--seed", o->seed, "seed of every stage")->capture_default_str();
  c->add_option("--preset", o->preset, "default, or quick: fewer CAE epochs and MTRNN iterations, for trying things out")
      ->capture_default_str()->check(CLI::IsMember({"default", "quick"}));
  c->add_option("--cae-epochs", o->cae_epochs, "CAE epochs (default: train-cae's); the rate steps down after two thirds (unless --cae-lr-step-epoch)");
  c->add_option("--cae-lr-step-epoch", o->cae_lr_step_epoch,
                "CAE epoch from which the rate steps down (default: two thirds of --cae-epochs, else train-cae's; 0: no step)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--cae-epoch-fraction", o->cae_epoch_fraction, "share of the frames each CAE epoch visits (default: train-cae's)");
  c->add_option("--cae-precision", o->cae_precision,
                "CAE products: fp32, bf16 (BF16 operands, FP32 sums) or auto (bf16 where the CPU has AVX-512 BF16, "
                "else fp32); default: train-cae's, fp32")
      ->check(CLI::IsMember({"auto", "fp32", "bf16"}));
  c->add_option("--cae-bf16-epochs", o->cae_bf16_epochs,
                "CAE epochs at the start of an fp32 run that take BF16 products (default: train-cae's)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--cae-lr-warmup-steps", o->cae_lr_warmup_steps,
                "CAE Adam steps over which the rate rises linearly to its value (default: train-cae's; 0: none)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--cae-holdout-every", o->cae_holdout_every,
                "measure the CAE's held-out loss after every this many epochs (and the last; default: train-cae's; "
                "1: every epoch); changes nothing but the record")
      ->check(CLI::PositiveNumber);
  c->add_option("--cae-batch", o->cae_batch,
                "CAE minibatch size (default: train-cae's)")
      ->check(CLI::PositiveNumber);
  c->add_option("--jobs", o->jobs,
                "short stages (after the training) run side by side, each with --threads, once what they read "
                "is written; the same files as one at a time (default: 2 with --threads 2 or more, else 1)")
      ->check(CLI::Range(1, 64));
  c->add_option("--cae-checkpoint-every", o->cae_checkpoint_every,
                "write the CAE's checkpoint after every this many epochs and the last (default: train-cae's; 1: every epoch)")
      ->check(CLI::PositiveNumber);
  c->add_option("--play", o->play, "play episodes whose frames the CAE also learns (default: simulate's; 0: none)")
      ->check(CLI::Range(0, 100000));
  c->add_option("--mtrnn-iterations", o->mtrnn_iterations, "MTRNN iterations (default: train-mtrnn's)");
  c->add_option("--recognition-iterations", o->recognition_iterations, "recognition iterations (default: recognize's)");
  c->add_option("--prior", o->prior, "recognition prior weight (default: recognize's; 0: eq. (7) alone, the paper's)");
  c->add_option("--prior-sigma", o->prior_sigma, "recognition prior width (default: recognize's)");
  c->add_option("--io0-noise", o->io0_noise, "noise on IO(0) in MTRNN training (default: train-mtrnn's; 0: none, the paper's)");
  c->add_option("--skip", o->skip, "stages to skip (repeatable), e.g. figures");
  c->add_flag("--force", o->force, "redo stages whose output exists");
  c->callback([o] { run(*o); });
}

}  // namespace cslens::cli
