// cslens sweep: K independent repetitions of the paper (cslens reproduce) into DIR/seed-N, J at a
// time, then one summary of how often each experiment and grid sequence satisfied the condition
// (verdict/sweep_summary.hpp). --share-cae trains the world's CAE once (DIR/shared-cae) and varies
// only the MTRNN seed; --models-from reuses another sweep's trained models to vary recognition
// alone. Every seed folder resumes like reproduce: a deleted one is redone, a finished one skipped.
// Under `mpirun -np P` the seeds are shared over the ranks (rank r runs its share, --jobs at a time,
// after rank 0 has made the shared CAE) and rank 0 writes the one summary.
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "commands.hpp"
#include "core/ranks.hpp"
#include "core/text_file.hpp"
#include "verdict/sweep_summary.hpp"

namespace cslens::cli {

namespace {

namespace fs = std::filesystem;

struct SweepOptions {
  std::string out, config, models_from, prior, prior_sigma, io0_noise, preset, cae_epoch_fraction, cae_precision, cae_bf16_epochs, cae_lr_warmup_steps, cae_holdout_every, cae_batch, cae_checkpoint_every;
  int seeds = 0, jobs = 2, threads = 2, cae_epochs = 0, cae_lr_step_epoch = -1, mtrnn_iterations = 0, recognition_iterations = 0, play = -1;
  long cae_seed = 0;
  std::vector<long> seed_list;
  bool share_cae = false;
};

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) return nullptr;
  try {
    return nlohmann::json::parse(f);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}

// Links `name` in `dir` to the same file in `from` (relative when both are in the sweep).
void link_input(const fs::path& from, const fs::path& dir, const std::string& name) {
  const fs::path target = from / name, link = dir / name;
  if (!fs::exists(target)) return;
  if (fs::exists(fs::symlink_status(link))) return;
  fs::create_symlink(fs::relative(fs::absolute(target), fs::absolute(dir)), link);
}

std::vector<std::string> common_args(const SweepOptions& o) {
  std::vector<std::string> a;
  if (!o.config.empty()) a.insert(a.end(), {"--config", o.config});
  if (!o.preset.empty()) a.insert(a.end(), {"--preset", o.preset});
  if (!o.cae_epoch_fraction.empty()) a.insert(a.end(), {"--cae-epoch-fraction", o.cae_epoch_fraction});
  if (o.cae_epochs > 0) a.insert(a.end(), {"--cae-epochs", std::to_string(o.cae_epochs)});
  if (o.cae_lr_step_epoch >= 0) a.insert(a.end(), {"--cae-lr-step-epoch", std::to_string(o.cae_lr_step_epoch)});
  if (!o.cae_precision.empty()) a.insert(a.end(), {"--cae-precision", o.cae_precision});
  if (!o.cae_bf16_epochs.empty()) a.insert(a.end(), {"--cae-bf16-epochs", o.cae_bf16_epochs});
  if (!o.cae_lr_warmup_steps.empty()) a.insert(a.end(), {"--cae-lr-warmup-steps", o.cae_lr_warmup_steps});
  if (!o.cae_holdout_every.empty()) a.insert(a.end(), {"--cae-holdout-every", o.cae_holdout_every});
  if (!o.cae_batch.empty()) a.insert(a.end(), {"--cae-batch", o.cae_batch});
  if (!o.cae_checkpoint_every.empty()) a.insert(a.end(), {"--cae-checkpoint-every", o.cae_checkpoint_every});
  if (o.mtrnn_iterations > 0) a.insert(a.end(), {"--mtrnn-iterations", std::to_string(o.mtrnn_iterations)});
  if (o.recognition_iterations > 0) a.insert(a.end(), {"--recognition-iterations", std::to_string(o.recognition_iterations)});
  if (o.play >= 0) a.insert(a.end(), {"--play", std::to_string(o.play)});
  if (!o.prior.empty()) a.insert(a.end(), {"--prior", o.prior});
  if (!o.prior_sigma.empty()) a.insert(a.end(), {"--prior-sigma", o.prior_sigma});
  if (!o.io0_noise.empty()) a.insert(a.end(), {"--io0-noise", o.io0_noise});
  return a;
}

// The world, the CAE and the features once, into DIR/shared-cae; every later stage is the seeds' own.
void make_shared_cae(const SweepOptions& o, const std::vector<std::string>& common, const fs::path& shared) {
  std::vector<std::string> a = {"reproduce", "--out", shared.string(), "--seed", std::to_string(o.cae_seed),
                                "--threads", std::to_string(o.threads)};
  a.insert(a.end(), common.begin(), common.end());
  for (const char* s : {"train-mtrnn", "recognize", "recognize-grid", "recognize-validation", "generate",
                        "generate-training", "execute", "execute-grid", "execute-validation", "report", "place",
                        "verdict", "figures", "export-notebook", "export-projector", "export-html"})
    a.insert(a.end(), {"--skip", s});
  std::printf("[shared-cae] $ %s\n", command_line(a).c_str());
  if (run_child(a, "") != 0) throw std::runtime_error("the shared CAE stages failed; rerun the same cslens sweep to resume");
}

// Starts seed's reproduce in DIR/seed-N (its log beside it), linking the shared or reused models.
pid_t start_seed(const SweepOptions& o, const std::vector<std::string>& common, const fs::path& shared, long seed,
                 int threads) {
  const fs::path dir = fs::path(o.out) / ("seed-" + std::to_string(seed));
  fs::create_directories(dir);
  const std::vector<std::string> shared_files = {"world.h5", "eval.h5", "play.h5", "cae.h5", "features.h5",
                                                 "eval_features.h5", "preview"};
  if (o.share_cae)
    for (const auto& f : shared_files) link_input(shared, dir, f);
  if (!o.models_from.empty()) {
    const fs::path src = fs::path(o.models_from) / dir.filename();
    if (!fs::exists(src / "model.h5"))
      throw std::runtime_error((src / "model.h5").string() + " is missing: --models-from needs a finished sweep with this seed");
    for (const auto& f : shared_files) link_input(src, dir, f);
    link_input(src, dir, "model.h5");
  }
  std::vector<std::string> a = {"reproduce", "--out", dir.string(), "--seed", std::to_string(seed), "--threads",
                                std::to_string(threads)};
  a.insert(a.end(), common.begin(), common.end());
  // The linked models are another folder's: their training stages are not this seed's to resume.
  if (o.share_cae || !o.models_from.empty()) a.insert(a.end(), {"--skip", "train-cae"});
  if (!o.models_from.empty()) a.insert(a.end(), {"--skip", "train-mtrnn"});
  const std::string log = dir.string() + ".log";
  std::printf("[seed %ld] $ %s > %s\n", seed, command_line(a).c_str(), log.c_str());
  return start_child(a, log, true);
}

// Runs this rank's seeds, --jobs at a time; each seed's exit status (every seed's, over the ranks).
std::map<long, int> run_seeds(const SweepOptions& o, const std::vector<long>& seeds, const std::vector<std::string>& common,
                              const fs::path& shared) {
  const int threads_each = std::max(1, o.threads / std::max(1, o.jobs));
  std::map<pid_t, long> running;
  std::map<long, int> status;
  const ranks::Span mine = ranks::my_share(long(seeds.size()));  // this rank's seeds (all of them in one process)
  size_t next = size_t(mine.begin);
  while (next < size_t(mine.end) || !running.empty()) {
    while (next < size_t(mine.end) && int(running.size()) < std::max(1, o.jobs)) {
      const long seed = seeds[next++];
      running[start_seed(o, common, shared, seed, threads_each)] = seed;
    }
    int st = 0;
    const pid_t pid = waitpid(-1, &st, 0);
    if (pid < 0) break;
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const int rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128;
    status[it->second] = rc;
    std::printf("[seed %ld] %s\n", it->second, rc == 0 ? "done" : ("failed (exit " + std::to_string(rc) + "), see its log").c_str());
    std::fflush(stdout);
    running.erase(it);
  }
  if (ranks::size() > 1) {  // every seed's exit status to every rank
    std::vector<int> codes(seeds.size(), 0);
    for (size_t i = 0; i < seeds.size(); ++i) codes[i] = status.count(seeds[i]) ? status[seeds[i]] : 0;
    ranks::gather(codes.data(), long(seeds.size()));
    for (size_t i = 0; i < seeds.size(); ++i) status[seeds[i]] = codes[i];
  }
  return status;
}

// sweep.json, sweep.md and sweep.png from the finished seeds' verdicts and reports.
void write_summary(const SweepOptions& o, const std::vector<long>& seeds, std::map<long, int>& status,
                   const std::vector<std::string>& common, std::chrono::steady_clock::time_point t0) {
  std::vector<verdict::SeedResult> results;
  std::vector<std::string> failed;
  for (long seed : seeds) {
    const fs::path dir = fs::path(o.out) / ("seed-" + std::to_string(seed));
    nlohmann::json v = read_json((dir / "verdict.json").string());
    if (status[seed] != 0 || v.is_null()) {
      failed.push_back("seed-" + std::to_string(seed));
      continue;
    }
    results.push_back({dir.filename().string(), seed, v, read_json((dir / "report.json").string())});
  }
  if (results.empty()) throw std::runtime_error("no seed finished; see the logs in " + o.out);
  nlohmann::json summary = verdict::summarise(results);
  summary["settings"] = {{"share_cae", o.share_cae}, {"models_from", o.models_from}, {"args", common}};
  summary["failed"] = failed;
  std::string md = verdict::summary_markdown(summary);
  if (!failed.empty()) {
    md += "\n## Seeds that did not finish\n\n";
    for (auto& f : failed) md += "- " + f + " (log: " + o.out + "/" + f + ".log)\n";
  }
  write_text_file(o.out + "/sweep.json", summary.dump(1));
  write_text_file(o.out + "/sweep.md", md);
  verdict::summary_figure(summary, o.out + "/sweep.png");
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s\nsweep: %zu of %zu seeds in %.0f s; wrote %s/sweep.md, sweep.json, sweep.png\n", md.c_str(), results.size(),
              seeds.size(), secs, o.out.c_str());
  if (!failed.empty()) throw std::runtime_error(std::to_string(failed.size()) + " seeds failed (the summary holds the others)");
}

void run(const SweepOptions& o) {
  std::vector<long> seeds = o.seed_list;
  if (seeds.empty())
    for (long s = 0; s < o.seeds; ++s) seeds.push_back(s);
  if (seeds.empty()) throw std::invalid_argument("give --seeds K (K >= 1) or --seed-list 0,3,7");
  if (o.share_cae && !o.models_from.empty())
    throw std::invalid_argument("--share-cae and --models-from exclude each other (--models-from already shares the models)");
  if (!o.models_from.empty() && !fs::is_directory(o.models_from))
    throw std::invalid_argument("--models-from " + o.models_from + " is not a directory (a sweep's --out)");
  fs::create_directories(o.out);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> common = common_args(o);
  const fs::path shared = fs::path(o.out) / "shared-cae";
  if (o.share_cae && ranks::root()) make_shared_cae(o, common, shared);
  ranks::barrier();  // the shared CAE is made before any rank starts its seeds
  std::map<long, int> status = run_seeds(o, seeds, common, shared);
  if (ranks::root()) write_summary(o, seeds, status, common, t0);  // rank 0 writes the summary
}

}  // namespace

void add_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  auto* c = app.add_subcommand("sweep", "Repeat the paper over seeds and say how often Table II was satisfied");
  c->add_option("--out", o->out, "sweep directory: seed-N/ per seed, sweep.md, sweep.json, sweep.png")->required();
  auto* k = c->add_option("--seeds", o->seeds, "seeds 0..K-1")->check(CLI::Range(1, 100000));
  c->add_option("--seed-list", o->seed_list, "these seeds instead (comma-separated)")->delimiter(',')->excludes(k);
  c->add_flag("--share-cae", o->share_cae, "train the world and the CAE once (seed --cae-seed) and vary only the MTRNN");
  c->add_option("--cae-seed", o->cae_seed, "seed of the shared world and CAE")->capture_default_str();
  c->add_option("--models-from", o->models_from, "another sweep whose trained models each seed reuses (vary recognition only)");
  c->add_option("--jobs", o->jobs, "seeds run at once (per MPI rank)")->capture_default_str()->check(CLI::Range(1, 64));
  c->add_option("--threads", o->threads, "threads in all, per MPI rank (each job gets threads / jobs)")->capture_default_str()->check(CLI::Range(1, 256));
  c->add_option("--config", o->config, "World config JSON (default: the embedded one)")->check(CLI::ExistingFile);
  c->add_option("--preset", o->preset, "reproduce's preset: default or quick")->check(CLI::IsMember({"default", "quick"}));
  c->add_option("--cae-epochs", o->cae_epochs, "CAE epochs (default: train-cae's)");
  c->add_option("--cae-lr-step-epoch", o->cae_lr_step_epoch, "CAE epoch from which the rate steps down (reproduce's default)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--cae-epoch-fraction", o->cae_epoch_fraction, "share of the frames each CAE epoch visits (default: train-cae's)");
  c->add_option("--cae-precision", o->cae_precision, "CAE products: fp32, bf16 or auto (bf16 where the CPU has AVX-512 BF16); default: train-cae's, fp32")
      ->check(CLI::IsMember({"auto", "fp32", "bf16"}));
  c->add_option("--cae-bf16-epochs", o->cae_bf16_epochs, "CAE epochs at the start of an fp32 run with BF16 products (default: train-cae's)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--cae-lr-warmup-steps", o->cae_lr_warmup_steps, "CAE Adam steps of the rate's linear warmup (default: train-cae's; 0: none)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--cae-holdout-every", o->cae_holdout_every, "CAE epochs between held-out measurements (default: train-cae's; 1: every epoch)")
      ->check(CLI::PositiveNumber);
  c->add_option("--cae-batch", o->cae_batch, "CAE minibatch size (default: train-cae's)")->check(CLI::PositiveNumber);
  c->add_option("--cae-checkpoint-every", o->cae_checkpoint_every,
                "CAE epochs between checkpoints (default: train-cae's; 1: every epoch)")->check(CLI::PositiveNumber);
  c->add_option("--mtrnn-iterations", o->mtrnn_iterations, "MTRNN iterations (default: train-mtrnn's)");
  c->add_option("--recognition-iterations", o->recognition_iterations, "recognition iterations (default: recognize's)");
  c->add_option("--play", o->play, "play episodes (default: simulate's)")->check(CLI::Range(0, 100000));
  c->add_option("--prior", o->prior, "recognition prior weight (0: eq. (7) alone, the paper's)");
  c->add_option("--prior-sigma", o->prior_sigma, "recognition prior width");
  c->add_option("--io0-noise", o->io0_noise, "IO(0) noise in MTRNN training (0: the paper's)");
  c->callback([o] { run(*o); });
}

}  // namespace cslens::cli
