// cslens recognize: find, for each experiment of an evaluation features file, the Cs(0) that makes
// the trained MTRNN go from the experiment's initial state to its goal image (paper III-C, eq. (7)),
// with several restarts batched in one pass; then generate from it. Under `mpirun -np P` the ranks
// share the restarts and rank 0 writes the one recognized.h5, the same file as one process writes.
#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "options.hpp"
#include "core/progress.hpp"
#include "core/ranks.hpp"
#include "mtrnn/recognition.hpp"
#include "mtrnn/results_io.hpp"

namespace cslens::cli {
namespace {

struct RecognizeOptions {
  std::string model, eval, out;
  std::string targets = "experiments";  // or "recorded": every evaluation sequence to its own final frame
  mtrnn::RecognitionConfig cfg;
  bool quiet = false, json = false, leave_one_out = false;
};

mtrnn::RecognitionRun run_record(const RecognizeOptions& o) {
  mtrnn::RecognitionRun run;
  run.model = o.model;
  run.eval = o.eval;
  run.targets = o.targets;
  run.iterations = o.cfg.iterations;
  run.lr = o.cfg.lr;
  run.lr_end = o.cfg.lr_end;
  run.prior_weight = o.cfg.prior;
  run.leave_one_out = o.leave_one_out;
  return run;
}

void run(RecognizeOptions o) {
  require_input(o.eval, "--features");
  const bool root = ranks::root();
  if (!root) o.quiet = true, o.json = false;  // rank 0 speaks for the run
  o.cfg.over_ranks = true;
  const mtrnn::Checkpoint ck = mtrnn::load_checkpoint(o.model);
  // The evaluation set is scaled with the model's (training-set) bounds.
  const mtrnn::TrainingData ev = mtrnn::read_training_data(o.eval, &ck.norm);
  // The targets: the experiments (initial state and goal image), or every recorded evaluation
  // sequence from its first frame to its own recorded final frame (the detection grid).
  const bool recorded = o.targets == "recorded";
  std::vector<std::string> names = recorded ? ev.labels.name : ev.experiment_name;
  std::vector<int> sequence = ev.experiment_sequence;
  if (recorded) {
    sequence.clear();
    for (int n = 0; n < ev.N; ++n) sequence.push_back(n);
  }
  const long E = long(names.size());
  if (E == 0)
    throw std::runtime_error(o.eval + (recorded ? " has no sequences" : " has no /experiments") + ": nothing to recognise");
  if (ev.F + ev.D != ck.arch.n_io || ev.F != ck.arch.n_image)
    throw std::runtime_error(o.eval + " has " + std::to_string(ev.F) + " features + " + std::to_string(ev.D) +
                             " joints, the model " + o.model + " expects " + std::to_string(ck.arch.n_image) + " + " +
                             std::to_string(ck.arch.n_io - ck.arch.n_image));
  const mtrnn::MatR<float> frame0 = ev.io_frame(0);  // (N_eval, IO)
  mtrnn::RecognitionTask task;
  task.T = ck.T;
  task.io0.resize(E, ck.arch.n_io);
  for (long e = 0; e < E; ++e) task.io0.row(e) = frame0.row(sequence[e]);
  task.first = task.io0;  // the paper gives only the initial and the final state
  if (recorded) task.goal = ev.io_frame(ev.T - 1).leftCols(ev.F);  // (E, F) the recorded final frames
  else task.goal = ev.goal_scaled();
  if (o.leave_one_out) {
    // Validation on the training tasks: each is recognised without its own trained Cs(0).
    if (!recorded || ev.labels.name != ck.labels.name)
      throw std::invalid_argument("--leave-one-out needs --targets recorded and --features the model's own training features "
                                  "(the sequences of " + o.model + ")");
    for (long e = 0; e < E; ++e) task.exclude.push_back(int(e));
  }
  Progress bar("recognize", o.cfg.iterations, !o.quiet);
  char status[64];
  auto t0 = std::chrono::steady_clock::now();
  const mtrnn::RecognitionResult r =
      mtrnn::recognize(ck.arch, ck.params(), task, mtrnn::MatR<float>(ck.cs0()), o.cfg, [&](int it, double mean) {
        std::snprintf(status, sizeof status, "mean best error %.4g", mean);
        bar.update(it, status);
      });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.finish();
  if (!root) return;  // every rank holds the results; rank 0 writes them
  const mtrnn::Generated g = mtrnn::generate_unscaled(ck, r.cs0, task.io0.cast<double>(), ck.T, names);
  mtrnn::write_recognized(o.out, names, sequence, r, g, task.io0, run_record(o));
  // Nearest trained Cs(0) for each recognised one: a first reading of what was detected.
  // Distances also relative to the trained points' spacing (median nearest-neighbour distance), so
  // models whose Cs(0) spaces differ in scale compare.
  const mtrnn::MatR<double> trained = ck.cs0().cast<double>();
  const double spacing = mtrnn::candidate_spacing(ck.cs0());
  nlohmann::json rows = nlohmann::json::array();
  for (long e = 0; e < E; ++e) {
    Eigen::Index k = 0;
    const double d = (trained.rowwise() - r.cs0.row(e)).rowwise().norm().minCoeff(&k);
    const std::string nearest = ck.labels.name.empty() ? std::to_string(k) : ck.labels.name[k];
    rows.push_back({{"experiment", names[e]}, {"loss", r.loss[e]}, {"prior", r.prior[e]},
                    {"best_restart", r.best_restart[e]}, {"nearest_trained", nearest}, {"distance", d},
                    {"distance_relative", d / spacing}});
    if (!o.json)
      std::printf("%-6s error %.5g (restart %d)  nearest trained Cs(0): %s (distance %.3f = %.2f x the trained spacing)\n",
                  names[e].c_str(), r.loss[e], r.best_restart[e], nearest.c_str(), d, d / spacing);
  }
  if (o.json)
    std::printf("%s\n", nlohmann::json({{"out", o.out}, {"seconds", seconds}, {"restarts", r.restart_loss.cols()},
                                        {"ranks", ranks::size()}, {"threads", o.cfg.threads},
                                        {"trained_spacing", spacing}, {"prior_sigma", r.sigma}, {"experiments", rows}})
                           .dump()
                           .c_str());
  else
    std::printf("recognised %ld experiments x %ld restarts in %.1f s; wrote %s\n", E, long(r.restart_loss.cols()),
                seconds, o.out.c_str());
}

}  // namespace

void add_recognize(CLI::App& app) {
  auto o = std::make_shared<RecognizeOptions>();
  o->cfg = mtrnn::tuned_recognition_config();  // the tuned defaults, and why, are the library's
  CLI::App* c = app.add_subcommand("recognize", "Recognise Cs(0) of unknown tasks from initial state and goal image");
  c->add_option("--model", o->model, "model.h5 from train-mtrnn")->required();
  add_input(c, "--features", "--eval", &o->eval, "features file of the evaluation set, with /experiments (cslens encode --bounds)", true);
  c->add_option("--out", o->out, "recognized.h5 to write")->required();
  c->add_option("--targets", o->targets,
                "experiments: each experiment's goal image; recorded: every evaluation sequence to its own "
                "recorded final frame (the detection grid of cslens verdict)")
      ->check(CLI::IsMember({"experiments", "recorded"}))
      ->capture_default_str();
  c->add_flag("--leave-one-out", o->leave_one_out,
             "with --targets recorded on the model's own training features: recognise each task without its "
             "own trained Cs(0) among the starts and the prior's points (validation data for choosing settings)");
  c->add_option("--iterations", o->cfg.iterations, "Adam steps on Cs(0) (paper: 150000)")->capture_default_str();
  c->add_option("--lr", o->cfg.lr, "Adam step size on Cs(0)")->capture_default_str();
  c->add_option("--lr-end", o->cfg.lr_end, "final step size as a fraction of --lr (half-cosine decay)")
      ->capture_default_str();
  c->add_option("--restarts", o->cfg.restarts,
                "starts per experiment: zero + best-fitting trained Cs(0) values (0: zero + every trained one)")
      ->capture_default_str();
  c->add_option("--prior", o->cfg.prior, "weight of the prior keeping Cs(0) among the trained ones (0: eq. (7) alone)")
      ->capture_default_str();
  c->add_option("--prior-sigma", o->cfg.prior_sigma, "width of that prior, in Cs(0) units (0: the trained points' median nearest-neighbour distance)")
      ->capture_default_str();
  c->add_option("--threads", o->cfg.threads, "threads (per MPI rank); the restarts are split over them (the same result for any count)")
      ->capture_default_str()->check(CLI::Range(1, 256));
  c->add_flag("--quiet", o->quiet, "no progress bar");
  c->add_flag("--json", o->json, "print the results as one JSON object");
  c->callback([o] { run(*o); });
}

}  // namespace cslens::cli
